"""The fully parameterized two-node 3D ANCF beam element (digit code 3243)."""

import numpy as np
from ..local_points import local_points
from .beam_element import ElementBeamANCF
from .hermite_cubic import hermite_cubic


class ElementBeamANCF3243(ElementBeamANCF):
    """Fully parameterized 3D ANCF beam, digit code 3243 (Shabana (2023), eq. 2-3).

    3 dimensions, 2 nodes, 4 vectors per node, 3 components: 24 coordinates
    e = [e^1, e^2], e^k = [r^k, r_x1^k, r_x2^k, r_x3^k] (Shabana 2023, MSD,
    "An overview of the ANCF approach", sec. 3.5; Dmitrochenko-Mikkola code)::

        x2
        |   node 1 (xi = 0)                  node 2 (xi = 1)
        +---o================================o---> x1 (length l)
           [r, r_x1, r_x2, r_x3]            [r, r_x1, r_x2, r_x3]

    This is the scalar element with the eight shape functions of Shabana (2023), eq. 3,
    in the local point coordinates (xi, x2, x3), xi = x1 / l in [0, 1] and x2,
    x3 the physical cross-section coordinates:

        s1 = 1 - 3 xi^2 + 2 xi^3,  s2 = l (xi - 2 xi^2 + xi^3),
        s3 = x2 (1 - xi),          s4 = x3 (1 - xi),
        s5 = 3 xi^2 - 2 xi^3,      s6 = l (-xi^2 + xi^3),
        s7 = x2 xi,                s8 = x3 xi.

    Use it as ``ElementVector(ElementBeamANCF3243(), dim=3)``, whose DOF
    order per node is exactly e^k (xyz inside each vector), with a
    :class:`~ancf_fem.mapping.MappingANCF` that supplies the element lengths
    and the reference geometry X = S e0. Quadrature points have three rows
    (xi, x2, x3); points with a single row lie on the centreline.
    """

    nodal_dofs = 4
    maxdeg = 3
    dofnames = ["u", "u_x1", "u_x2", "u_x3"]
    doflocs = np.array([[0.0]] * 4 + [[1.0]] * 4)
    n_shape_functions = 8
    #: Names of the nodal vectors, in DOF order.
    nodal_vectors = ("r", "r_x1", "r_x2", "r_x3")
    #: Smallest (n_axial, n_section) Gauss rule without zero-energy modes besides rigid motion.
    minimum_rule = (3, 2)
    #: The axial points where the interpolation of the section gradients is exact, with weights.
    nodal_rule = (np.array([0.0, 1.0]), np.array([0.5, 0.5]))
    #: Power p_i of the element length l in s_i: s_i = l^p_i s_i(l = 1) (the slope functions s2, s6).
    length_powers = (0, 1, 0, 0, 0, 1, 0, 0)

    def shape_function(self, i, X, lengths):
        """Value of s_{i+1} and its derivatives with respect to (xi, x2, x3).

        ``X`` are local points of shape (3, n_points) or (3, n_elements,
        n_points), ``lengths`` the element lengths (n_elements,). Returns the
        value (n_elements, n_points) and the derivatives (3, n_elements,
        n_points).
        """
        X = local_points(X)
        shape = (len(lengths), X.shape[-1])
        xi, x2, x3 = (np.broadcast_to(X[k], shape) for k in range(3))
        length = np.asarray(lengths)[:, None]
        node, kind = divmod(i, 4)
        if kind < 2:
            hermite, dhermite, _ = hermite_cubic(xi)
            scale = length if kind == 1 else 1.0
            value = scale * hermite[2 * node + kind]
            dvalue = (scale * dhermite[2 * node + kind],
                      np.zeros(shape), np.zeros(shape))
        else:
            linear = xi if node == 1 else 1 - xi
            sign = 1.0 if node == 1 else -1.0
            transverse = x2 if kind == 2 else x3
            value = linear * transverse
            dvalue = (sign * transverse,
                      linear if kind == 2 else np.zeros(shape),
                      linear if kind == 3 else np.zeros(shape))
        return value, np.array(dvalue)
