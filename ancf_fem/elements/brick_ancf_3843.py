"""The fully parameterized eight-node 3D ANCF brick element (digit code 3843)."""

import numpy as np
from skfem.refdom import RefHex

from .incomplete_cubic import ElementIncompleteCubic


class ElementBrickANCF3843(ElementIncompleteCubic):
    """Fully parameterized 3D ANCF brick, digit code 3843: 8 nodes, 4 vectors, 3 components.

    96 coordinates, e^k = [r^k, r_x1^k, r_x2^k, r_x3^k] at each corner of a
    parameter element of sizes a x b x c along x1, x2, x3 (Shabana (2023),
    sec. 3.1: r = S e; the ANCF solid element of sec. 5.4): the solid brick
    of Olshevskiy, Dmitrochenko and Kim, ASME J. Comput. Nonlinear Dyn. 9
    (2014) 021001 (cited by Shabana (2023)), Chrono's
    ``ChElementHexaANCF_3843``. Local points are xi = (x1 / a, x2 / b, x3 /
    c) in [0, 1]^3.

    Node order: that of scikit-fem's ``MeshHex()`` (its ``p[:, t[:, 0]]``),
    node k at the corner :attr:`nodes` [k]; Chrono's unit-test element
    (``tests/data/UT_ANCFBrick_3843_*``, whose mass matrix pins it) numbers
    the corners A (0,0,0), B (1,0,0), C (1,1,0), D (0,1,0), E (0,0,1),
    F (1,0,1), G (1,1,1), H (0,1,1), so node k here is Chrono's::

        k        0  1  2  3  4  5  6  7
        Chrono   A  E  D  B  H  F  C  G

    Chrono's order cannot be the element's: scikit-fem numbers an element's
    DOFs by its vertices ``t[:, e]`` and takes its faces from ``RefHex``'s
    vertex numbering, which Chrono's order breaks. Every element of the
    parameter mesh must list its vertices at the corners of :attr:`nodes`
    from its corner of smallest (x1, x2, x3) (``MeshHex()`` does;
    ``MeshHex.init_tensor`` in scikit-fem 12.0.2 lists them with the axes
    cycled, (x1, x2, x3) -> (x2, x3, x1): reorder its columns). xi is not
    scikit-fem's own reference coordinate of ``MeshHex()``, which is
    reflected (``RefHex.p = 1 - MeshHex().p``): xi comes with the ANCF
    mapping X = S e0.

    The 32 scalar shape functions, with the one-dimensional L, H, G of a
    node's corner along each xi (:mod:`~ancf_fem.elements.incomplete_cubic`),
    are, for node k::

        s_r  = H(xi1) L(xi2) L(xi3) + L(xi1) H(xi2) L(xi3) + L(xi1) L(xi2) H(xi3)
               - 2 L(xi1) L(xi2) L(xi3),
        s_x1 = a G(xi1) L(xi2) L(xi3),   s_x2 = b L(xi1) G(xi2) L(xi3),
        s_x3 = c L(xi1) L(xi2) G(xi3);

    at node 0 (Chrono's A): s1 = (1 - xi1)(1 - xi2)(1 - xi3)(1 + xi1 + xi2 +
    xi3 - 2 xi1^2 - 2 xi2^2 - 2 xi3^2), s2 = a xi1 (1 - xi1)^2 (1 - xi2)(1 -
    xi3), s3 and s4 alike along xi2, xi3; the other nodes' by the reflections
    xi -> 1 - xi (which turn the sign of a slope function). They span the
    monomials xi1^p xi2^q xi3^r, p, q, r <= 3, with at most one exponent
    above 1: complete to degree 3, so every cubic field (and every affine
    map) is reproduced exactly.

    Conformity (Shabana (2023), sec. 5.4): on a face, say xi3 = 0, the
    functions of the four off-face nodes vanish with their in-face
    derivatives, s_x3 of the face nodes too, and s_r, s_x1, s_x2 of the face
    nodes are the plate's (:class:`~ancf_fem.elements.ElementPlateANCF3443`):
    the position on a face is fixed by the r, r_x1, r_x2 of its four nodes
    alone, so two bricks sharing the face have the same position and the
    same in-face gradients on it (a conforming element). The gradient across
    the face brings in the off-face nodes: it is not continuous in general
    (it is at the nodes, where it is the nodal r_x3).

    Use it as ``ElementVector(ElementBrickANCF3843(), dim=3)`` (DOF order per
    node e^k, xyz inside each vector).
    """

    name = "brick 3843"
    refdom = RefHex
    #: Corners (xi1, xi2, xi3) of the nodes: scikit-fem's MeshHex() vertex order.
    nodes = ((0, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 1, 1), (1, 0, 1), (1, 1, 0), (1, 1, 1))
    doflocs = np.repeat(np.array(nodes, dtype=float), 4, axis=0)
    n_shape_functions = 32
    #: Powers p_ik of the extents (a, b, c) in s_i = prod_k size_k^p_ik s_i(sizes = 1).
    size_powers = np.tile(np.vstack([np.zeros(3, int), np.eye(3, dtype=int)]), (8, 1))
