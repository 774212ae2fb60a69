"""The spatial two-node ANCF cable element (digit code 3223)."""

from skfem import ElementVector

from .hermite_cubic import ElementLineHermiteCubic


class ElementCableANCF3223(ElementVector):
    """Spatial gradient-deficient ANCF cable, digit code 3223.

    3 dimensions, 2 nodes, 2 vectors per node, 3 components: 12 coordinates
    e = [e^1, e^2], e^k = [r^k, r_x^k] with x the arc length of the reference
    centreline (Gerstmayr and Shabana 2006; Shabana (2023), sec. 3.3: gradient-deficient,
    the position-gradient matrix is the single column r_x)::

            node 1 (xi = 0)              node 2 (xi = 1)
        ----o============================o----> x (length l)
           [r, r_x] in R^3              [r, r_x] in R^3

    r(x) = S(x) e with S = [s1 I, s2 I, s3 I, s4 I] and the cubic Hermite
    functions of :class:`~ancf_fem.elements.hermite_cubic.ElementLineHermiteCubic`
    (xyz inside each vector). It has no section orientation, hence no torsion:
    the strain energy uses the axial strain and the curvature vector of the
    centreline (``ancf_fem.forms.cable``). Build e0 with
    :func:`~ancf_fem.elements.hermite_cubic.cable_coordinates`.
    """

    def __init__(self):
        super().__init__(ElementLineHermiteCubic(), dim=3)
