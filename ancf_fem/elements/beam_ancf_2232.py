"""The fully parameterized two-node planar ANCF beam element (digit code 2232)."""

import numpy as np

from ..local_points import local_points
from .beam_element import ElementBeamANCF
from .hermite_cubic import hermite_cubic


class ElementBeamANCF2232(ElementBeamANCF):
    """Fully parameterized planar ANCF beam, digit code 2232.

    2 dimensions, 2 nodes, 3 vectors per node, 2 components: 12 coordinates
    e = [e^1, e^2], e^k = [r^k, r_x1^k, r_x2^k] (the planar shear-deformable
    beam of Omar and Shabana 2001, J. Sound Vib. 243, 565-576, with the
    transverse gradient r_x2 as coordinate; the planar case of Shabana (2023), sec. 3.5
    and Shabana (2023), eq. 3: a complete, square 2 x 2 position-gradient matrix
    J = [r_x1, r_x2])::

        x2
        |   node 1 (xi = 0)                  node 2 (xi = 1)
        +---o================================o---> x1 (length l)
           [r, r_x1, r_x2]                  [r, r_x1, r_x2]

    The six scalar shape functions, in the local point coordinates (xi, x2),
    xi = x1 / l in [0, 1] and x2 the physical coordinate across the height,
    are those of Shabana (2023), eq. 3 without x3:

        s1 = 1 - 3 xi^2 + 2 xi^3,  s2 = l (xi - 2 xi^2 + xi^3),  s3 = x2 (1 - xi),
        s4 = 3 xi^2 - 2 xi^3,      s5 = l (-xi^2 + xi^3),        s6 = x2 xi:

    r and r_x1 are cubic Hermite in xi, r_x2 linear in xi and constant
    across the height. Use it as ``ElementVector(ElementBeamANCF2232(),
    dim=2)``, whose DOF order per node is exactly e^k (xy inside each
    vector), with a :class:`~ancf_fem.mapping.MappingANCF` that supplies the
    element lengths and the planar reference geometry X = S e0
    (:class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` builds both).
    Quadrature points have two rows (xi, x2); points with a single row lie
    on the centreline.
    """

    nodal_dofs = 3
    maxdeg = 3
    dofnames = ["u", "u_x1", "u_x2"]
    doflocs = np.array([[0.0]] * 3 + [[1.0]] * 3)
    n_shape_functions = 6
    #: Names of the nodal vectors, in DOF order.
    nodal_vectors = ("r", "r_x1", "r_x2")
    #: Smallest (n_axial, n_section) Gauss rule without zero-energy modes besides rigid motion.
    minimum_rule = (3, 2)
    #: The axial points where the interpolation of r_x2 is exact (the nodes), with weights.
    nodal_rule = (np.array([0.0, 1.0]), np.array([0.5, 0.5]))
    #: Power p_i of the element length l in s_i: s_i = l^p_i s_i(l = 1) (the slope functions s2, s5).
    length_powers = (0, 1, 0, 0, 1, 0)

    def shape_function(self, i, X, lengths):
        """Value of s_{i+1} and its derivatives with respect to (xi, x2).

        ``X`` are local points of shape (2, n_points) or (2, n_elements,
        n_points), ``lengths`` the element lengths (n_elements,). Returns the
        value (n_elements, n_points) and the derivatives (2, n_elements,
        n_points).
        """
        X = local_points(X, rows=2)
        shape = (len(lengths), X.shape[-1])
        xi, x2 = (np.broadcast_to(X[k], shape) for k in range(2))
        node, kind = divmod(i, 3)
        if kind < 2:
            hermite, dhermite, _ = hermite_cubic(xi)
            scale = np.asarray(lengths)[:, None] if kind == 1 else 1.0
            return scale * hermite[2 * node + kind], np.array(
                [scale * dhermite[2 * node + kind], np.zeros(shape)])
        linear = xi if node == 1 else 1 - xi
        return linear * x2, np.array([(1.0 if node == 1 else -1.0) * x2, linear])
