"""The four-node 3D ANCF shell element with a position and a transverse gradient per node (3423)."""

import numpy as np
from skfem.refdom import RefQuad

from .ancf_element import ElementCornerANCF
from .incomplete_cubic import multilinear


class ElementShellANCF3423(ElementCornerANCF):
    """3D ANCF shell, digit code 3423: 4 nodes, 2 vectors, 3 components.

    24 coordinates e = [e^A, e^B, e^C, e^D], e^k = [r^k, r_x3^k]: the
    mid-surface and the transverse gradient (the director) are interpolated
    bilinearly over a parameter element of sizes a x b along x1, x2 and of
    thickness h along x3,

        r(xi1, xi2, x3) = sum_k L_k(xi1, xi2) (r^k + x3 r_x3^k),

    L_k the bilinear function of node k (Shabana (2023), sec. 3.1: r = S e;
    the bilinear shear-deformable shell of Yamashita, Valkeapaa, Jayakumar
    and Sugiyama, J. Comput. Nonlinear Dyn. 10 (2015) 051012, Chrono's
    ``ChElementShellANCF_3423``). Local points are X = (xi1, xi2, x3): xi1 =
    x1 / a, xi2 = x2 / b in [0, 1] and x3 in [-h/2, h/2] the physical
    thickness coordinate; node order A (0, 0), B (1, 0), C (1, 1), D (0, 1)
    as the 3443's (:class:`~ancf_fem.elements.ElementPlateANCF3443`).

    The functions of node k are s_r = L_k and s_x3 = x3 L_k. They span
    {1, xi1, xi2, xi1 xi2} (x {1, x3}): the element reproduces every affine
    map, and on an edge a node's functions are the edge's linear functions,
    so r and r_x3 are continuous across edges (C0-conforming). The position
    is only bilinear in the plane: plain continuum strains of this field
    lock in transverse shear and in the thickness strain of a curved or bent
    element; :mod:`ancf_fem.forms.assumed_strain` gives the assumed
    natural strains that relieve them (:class:`~ancf_fem.model.bodies.shell.Shell`).

    Use it as ``ElementVector(ElementShellANCF3423(), dim=3)`` (DOF order per
    node e^k, xyz inside each vector).
    """

    name = "shell 3423"
    refdom = RefQuad
    nodal_dofs = 2
    maxdeg = 2
    dofnames = ["u", "u_x3"]
    #: Names of the nodal vectors, in DOF order.
    nodal_vectors = ("r", "r_x3")
    #: Corners (xi1, xi2) of the nodes A, B, C, D.
    nodes = ((0, 0), (1, 0), (1, 1), (0, 1))
    doflocs = np.repeat(np.array(nodes, dtype=float), 2, axis=0)
    n_shape_functions = 8
    #: No function carries an extent (no in-plane slope vectors).
    size_powers = np.zeros((8, 2))

    def _node_function(self, corner, kind, X, sizes):
        value, dvalue = np.zeros(X.shape[1:]), np.zeros(X.shape)
        value[...], dvalue[:2] = multilinear(X[:2], corner)
        if kind:  # x3 L_k
            dvalue *= X[2]
            dvalue[2] = value
            value = X[2] * value
        return value, dvalue
