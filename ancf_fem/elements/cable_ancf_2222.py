"""The planar two-node ANCF cable element (digit code 2222)."""

from skfem import ElementVector

from .hermite_cubic import ElementLineHermiteCubic


class ElementCableANCF2222(ElementVector):
    """Planar gradient-deficient ANCF cable, digit code 2222.

    2 dimensions, 2 nodes, 2 vectors per node, 2 components: 8 coordinates
    e = [e^1, e^2], e^k = [r^k, r_x^k] with x the arc length of the reference
    centreline (Berzeri and Shabana 2000; Gerstmayr and Shabana 2006; Shabana
    (2023), sec. 3.3: only x is a spatial coordinate, so the position-gradient matrix
    is the single column r_x)::

            node 1 (xi = 0)              node 2 (xi = 1)
        ----o============================o----> x (length l)
           [r, r_x] in R^2              [r, r_x] in R^2

    r(x) = S(x) e with S = [s1 I, s2 I, s3 I, s4 I] and the cubic Hermite
    functions of :class:`~ancf_fem.elements.hermite_cubic.ElementLineHermiteCubic`
    (xy inside each vector). It is an Euler-Bernoulli rod: the strain energy
    uses the axial strain and the curvature of the centreline
    (``ancf_fem.forms.cable``). Build e0 with
    :func:`~ancf_fem.elements.hermite_cubic.cable_coordinates`.
    """

    def __init__(self):
        super().__init__(ElementLineHermiteCubic(), dim=2)
