"""The fully parameterized four-node 3D ANCF plate element (digit code 3443)."""

import numpy as np
from skfem.refdom import RefQuad

from .incomplete_cubic import ElementIncompleteCubic


class ElementPlateANCF3443(ElementIncompleteCubic):
    """Fully parameterized 3D ANCF plate, digit code 3443: 4 nodes, 4 vectors, 3 components.

    48 coordinates e = [e^A, e^B, e^C, e^D], e^k = [r^k, r_x1^k, r_x2^k,
    r_x3^k] (Shabana (2023), sec. 3.1: r = S e; the fully parameterized plate
    of sec. 3.3 and Fig. 1), on a parameter element of sizes a x b along x1,
    x2 and of thickness h along x3::

        x2
        |  D (0, 1) o-----------o C (1, 1)
        |           |           |
        |           |           | b
        |  A (0, 0) o-----------o B (1, 0)
        +----------------- a ------------> x1

    Local points are X = (xi1, xi2, x3): xi1 = x1 / a, xi2 = x2 / b in [0, 1]
    and x3 in [-h/2, h/2] the physical thickness coordinate (as a beam's x2,
    x3); points of two rows (xi1, xi2) lie on the mid-surface. The node order
    A, B, C, D is scikit-fem's (``RefQuad``, ``MeshQuad().t``) and Chrono's
    (``ChElementShellANCF_3443``, whose unit-test matrices are
    ``tests/data/UT_ANCFShell_3443_*``). It requires every element of the
    parameter mesh to list its vertices counter-clockwise from its corner of
    smallest (x1, x2): ``MeshQuad.init_tensor`` lists them from that corner
    clockwise (A, D, C, B), so its columns must be reordered.

    The 16 scalar shape functions: the mid-surface is the 12-term incomplete
    cubic of the Adini-Clough (1961) plate, as in the ANCF thin plate of
    Dufva and Shabana, Proc. IMechE K 219 (2005) 345-355 (nodal r, r_x1,
    r_x2; no twist vector r_x1x2), and the
    transverse gradient r_x3 is interpolated bilinearly (the 3443 of Ebel,
    Matikainen, Hurskainen and Mikkola, Adv. Mech. Eng. 9 (2017), cited by
    Shabana (2023)). With the one-dimensional L, H, G of a node's corner along
    each xi (:mod:`~ancf_fem.elements.incomplete_cubic`), the functions
    s_{4k+1}..s_{4k+4} of node k are::

        s_r  = H(xi1) L(xi2) + L(xi1) H(xi2) - L(xi1) L(xi2),
        s_x1 = a G(xi1) L(xi2),   s_x2 = b L(xi1) G(xi2),
        s_x3 = x3 L(xi1) L(xi2);

    at node A: s1 = (1 - xi1)(1 - xi2)(1 + xi1 + xi2 - 2 xi1^2 - 2 xi2^2),
    s2 = a xi1 (1 - xi1)^2 (1 - xi2), s3 = b xi2 (1 - xi2)^2 (1 - xi1),
    s4 = x3 (1 - xi1)(1 - xi2); the other nodes' by the reflections xi -> 1 -
    xi (which turn the sign of a slope function). The mid-surface functions
    span the monomials xi1^p xi2^q, p, q <= 3, min(p, q) <= 1: complete to
    degree 3, so every cubic mid-surface (and every affine map of the plate)
    is reproduced exactly.

    Conformity (Shabana (2023), sec. 5.4): on an edge, say xi2 = 0, the
    functions of the off-edge nodes vanish and those of the edge nodes are
    the edge's cubic Hermite functions (s_r = H(xi1), s_x1 = a G(xi1), s_x2 =
    0, s_x3 = x3 L(xi1)): the position, its gradient along the edge and r_x3
    are continuous across an edge shared by two elements. The slope across
    the edge is not: r_x2 = (1 - xi1) r_x2^A + xi1 r_x2^B plus terms in
    (r^A - r^D) / b, a (r_x1^A - r_x1^D) / b and the same of B, C whose
    factors vanish at the nodes: it depends on each element's off-edge nodes
    and is not continuous in general (it is at the nodes, where it is the
    nodal r_x2). The Adini plate is non-conforming; the measured jump is in
    ``tests/test_element_shapes_plate_brick.py``.

    Use it as ``ElementVector(ElementPlateANCF3443(), dim=3)`` (DOF order per
    node e^k, xyz inside each vector).
    """

    name = "plate 3443"
    refdom = RefQuad
    #: Corners (xi1, xi2) of the nodes A, B, C, D.
    nodes = ((0, 0), (1, 0), (1, 1), (0, 1))
    doflocs = np.repeat(np.array(nodes, dtype=float), 4, axis=0)
    n_shape_functions = 16
    #: Powers p_ik of the extents (a, b, h) in s_i = prod_k size_k^p_ik s_i(sizes = 1).
    size_powers = np.tile([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0]], (4, 1))
