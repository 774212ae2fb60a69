"""The scalar cubic Hermite line element shared by the ANCF cables, their e0 builder and quadrature rules."""

import numpy as np
from skfem import MeshLine1
from skfem.element import DiscreteField, Element
from skfem.refdom import RefLine

#: Largest | |r_x| - 1 | accepted at a node: x must be the arc length of the reference centreline.
UNIT_TANGENT_TOLERANCE = 1e-10


def hermite_cubic(xi):
    """Cubic Hermite polynomials H1..H4 on [0, 1] with their first and second xi-derivatives.

    H1 = 1 - 3 xi^2 + 2 xi^3, H2 = xi - 2 xi^2 + xi^3, H3 = 3 xi^2 - 2 xi^3,
    H4 = -xi^2 + xi^3. Returns three tuples of four arrays shaped like ``xi``.
    """
    values = (1 - 3 * xi**2 + 2 * xi**3, xi - 2 * xi**2 + xi**3,
              3 * xi**2 - 2 * xi**3, -xi**2 + xi**3)
    first = (-6 * xi + 6 * xi**2, 1 - 4 * xi + 3 * xi**2,
             6 * xi - 6 * xi**2, -2 * xi + 3 * xi**2)
    second = (-6 + 12 * xi, -4 + 6 * xi, 6 - 12 * xi, -2 + 6 * xi)
    return values, first, second


class ElementLineHermiteCubic(Element):
    """Scalar C1 cubic Hermite element in the arc-length parameter x, nodal DOFs [u, u_x].

    The four shape functions of an element of length l, xi = (x - x_node1) / l,
    are those of the ANCF cable (Gerstmayr and Shabana 2006; the axial part of
    Shabana (2023), eq. 3)::

        s1 = H1(xi),  s2 = l H2(xi),  s3 = H3(xi),  s4 = l H4(xi).

    :meth:`gbasis` returns the value, ``grad`` = ds/dx of shape (1, n_elements,
    n_points) and ``hess`` = d2s/dx2 of shape (1, 1, n_elements, n_points). The
    length l is read from the mapping's DF = dx/dxi, so the mesh must be a
    :class:`skfem.MeshLine1` in parameter space (one coordinate row, the
    reference arc length) with scikit-fem's default affine mapping. The vector
    cables are ``ElementVector`` of this element (see ``cable_ancf_2222`` and
    ``cable_ancf_3223``).
    """

    nodal_dofs = 2
    maxdeg = 3
    dofnames = ["u", "u_x"]
    doflocs = np.array([[0.0], [0.0], [1.0], [1.0]])
    refdom = RefLine

    def gbasis(self, mapping, X, i, tind=None):
        """Shape function s_{i+1} with its first and second x-derivatives."""
        if not 0 <= i < 4:
            self._index_error()
        DF = mapping.DF(X, tind)
        if DF.shape[:2] != (1, 1):
            raise ValueError("mapping: expected dx/dxi of shape (1, 1, ...) from a MeshLine1 in "
                             f"parameter space (one coordinate row), got shape {DF.shape[:2]}")
        length = DF[0, 0]  # (n_elements, n_points)
        xi = np.broadcast_to(X[0], length.shape)
        value, first, second = (polynomials[i] for polynomials in hermite_cubic(xi))
        scale = length if i % 2 else 1.0  # derivative DOFs: d/dx = d/dxi / l
        return (DiscreteField(value=scale * value, grad=(scale * first / length)[None],
                              hess=(scale * second / length**2)[None, None]),)


def cable_coordinates(mesh, centreline):
    """Reference coordinates e0 of a cable from its centreline, node by node [r, r_x].

    Parameters
    ----------
    mesh : skfem.MeshLine1
        Mesh in parameter space: its single coordinate row is the arc length x.
    centreline : callable
        ``centreline(x) -> (r, r_x)`` for the node coordinates x (n_nodes,),
        each of shape (dim, n_nodes) with dim = 2 or 3; r_x must be unit
        vectors (x is arc length). A straight cable is ``lambda x: (origin +
        outer(d, x), outer(d, ones))``, an arc of radius R in the plane
        ``lambda x: (R (sin(x/R), 1 - cos(x/R)), (cos(x/R), sin(x/R)))``.

    Returns
    -------
    ndarray, shape (2 dim n_nodes,)
        The DOF order of ``ElementVector(ElementLineHermiteCubic(), dim)``.
    """
    if not isinstance(mesh, MeshLine1) or mesh.p.shape[0] != 1:
        raise ValueError("mesh: expected a MeshLine1 with one coordinate row (the arc length), got "
                         f"{type(mesh).__name__} with points of shape {np.shape(mesh.p)}")
    x = mesh.p[0]
    value = centreline(x)
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise ValueError(f"centreline: expected a function returning (r, r_x) for the node "
                         f"coordinates, got {type(value).__name__}"
                         + (f" of {len(value)} parts" if isinstance(value, (tuple, list)) else ""))
    position, tangent = (np.asarray(a, dtype=float) for a in value)
    if position.shape != tangent.shape or position.shape not in ((2, x.size), (3, x.size)):
        raise ValueError(f"centreline: expected r and r_x of shape (2 or 3, {x.size}), got "
                         f"shapes {position.shape} and {tangent.shape}")
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(tangent))):
        raise ValueError("centreline: expected finite r and r_x, got non-finite entries")
    stretch = np.linalg.norm(tangent, axis=0)
    worst = int(np.argmax(abs(stretch - 1)))
    if not abs(stretch[worst] - 1) <= UNIT_TANGENT_TOLERANCE:  # NaN-safe
        raise ValueError("centreline: expected unit tangents r_x (x is the arc length), got "
                         f"|r_x| = {float(stretch[worst])!r} at node {worst} (x = {x[worst]:g})")
    return np.stack([position.T, tangent.T], axis=1).ravel()


#: The axial rules of :func:`cable_quadrature` (its ``axial_rule``; ``Cable(axial_rule=...)``).
AXIAL_RULES = ("lobatto3", "gauss3", "gauss5")
#: Gauss points of each term's rule, and of the axial Gauss rules by name.
_GAUSS_POINTS = {"mass": 4, "bending": 3, "gauss3": 3, "gauss5": 5}


def cable_quadrature(term, axial_rule="lobatto3"):
    """Quadrature (X, W) on the reference line [0, 1] for one term of a cable: X (1, n), sum W = 1.

    - ``"mass"``: 4 Gauss points, exact for rho A int S^T S dx (degree 6).
    - ``"axial"``: the rule ``axial_rule`` (one of :data:`AXIAL_RULES`; the
      other terms check it and do not use it):

      - ``"lobatto3"`` (default): 3 Gauss-Lobatto points (Simpson: xi = 0,
        1/2, 1, weights 1/6, 2/3, 1/6), exact for polynomials of degree 3.
        Exact for uniform strain (the stretch patch test) and rank-complete:
        a free cable keeps only its rigid-body modes (2 Gauss points leave one
        zero-energy mode, equal nodal gradient changes at every node). It
        removes the membrane locking of the Gauss rules; the linear axial
        stiffness (degree 4) is not integrated exactly.
      - ``"gauss3"``: 3 Gauss points, exact to degree 5 (the linear axial
        stiffness is).
      - ``"gauss5"``: 5 Gauss points, exact to degree 9 (Exudyn's default
        rule for its ``ObjectANCFCable2D``, with 3 Gauss points bending).

    - ``"bending"``: 3 Gauss points, exact for the linear bending stiffness
      EI int s_i'' s_j'' dx of a straight cable (degree 2).

    Which axial rule: ``"lobatto3"`` for slender cables in statics (the table
    below: the Gauss rules lock as L/h grows, Lobatto does not); ``"gauss5"``
    for moderately slender cables that stretch a lot in dynamics. Measured on the 16-element flexible pendulum
    (:mod:`ancf_fem.studies.scenes.pendulum`, L/h ~ 133, 35-50 % axial strain
    at the whip): the Lobatto rule makes the upper axial branch 30-60 % too
    stiff (largest frequency 1935 rad/s against 1431 with 5 Gauss points; the
    continuum's 750-956), excites 4 to 6 times the high-frequency content at
    the whip, and generalized-alpha (rho_inf = 0.8) tip errors at t = 1 s
    stall: 1.355e-2, 3.363e-3, 2.391e-3, 2.021e-3, 3.999e-4 L at h = 2e-3,
    1e-3, 5e-4, 2.5e-4, 1.25e-4 s, against 6.288e-3, 7.992e-4, 4.843e-4,
    1.633e-4, 4.147e-5 L with ``"gauss5"`` (equal to Exudyn's to 4 digits).
    The spatial error of the tip at t = 1 s against 128 elements is 1.22e-2,
    4.14e-3, 3.88e-4 L (Lobatto) and 6.80e-3, 1.74e-3, 6.14e-5 L (5 Gauss) at
    16, 32, 64 elements. ``"gauss3"``, the fewest Gauss points exact for the
    linear axial stiffness, locks as ``"gauss5"`` does (the table below).

    Measured on the planar tip-loaded cantilever (k = P L^2/(EI) = 3, L = 2,
    square section, clamped position and gradient, engineering strain and
    elastica curvature), tip error in L against the extensible rod, 2, 4, 8,
    16, 32 elements:

    ========  ===============  ===============================================
    L/h       axial, bending   tip error / L
    ========  ===============  ===============================================
    20        Lobatto 3, G3    1.5e-3  1.0e-4  6.4e-6  4.0e-7  2.6e-8  (O(h^4))
    20        G5, G3 (full)    2.2e-2  1.4e-3  3.0e-5  5.5e-7  2.2e-8
    1e4       Lobatto 3, G3    1.5e-3  1.0e-4  6.3e-6  3.9e-7  2.4e-8  (O(h^4))
    1e4       G5, G3 (full)    3.3e-1  9.0e-2  3.8e-3  4.6e-4  1.0e-4  (O(h^2))
    1e4       G3, G3           2.8e-2  1.0e-2  2.0e-3  4.6e-4  1.0e-4  (O(h^2))
    1e4       G2, G3           2.6e-3  2.0e-4  1.3e-5  7.9e-7  5.0e-8  (zero mode)
    ========  ===============  ===============================================

    With the Lobatto rule the error does not grow with the slenderness (no
    locking); the Gauss rules with 3 to 5 axial points lock: at L/h = 1e4 and 16
    elements they are 1200 times less accurate and converge at O(h^2). 4 and 5
    bending points change the errors by 12 % at 2 elements and by less than 1 %
    from 8 elements on; 2 bending points are 3 to 5 times less accurate.
    """
    if not isinstance(term, str) or term not in ("mass", "axial", "bending"):
        raise ValueError(f"term: expected one of 'mass', 'axial', 'bending', got {term!r}")
    if not isinstance(axial_rule, str) or axial_rule not in AXIAL_RULES:
        raise ValueError(f"axial_rule: expected one of {', '.join(map(repr, AXIAL_RULES))}, "
                         f"got {axial_rule!r}")
    rule = axial_rule if term == "axial" else term
    if rule == "lobatto3":
        return np.array([[0.0, 0.5, 1.0]]), np.array([1.0, 4.0, 1.0]) / 6
    x, w = np.polynomial.legendre.leggauss(_GAUSS_POINTS[rule])
    return 0.5 * (x[None] + 1), 0.5 * w
