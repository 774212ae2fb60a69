"""The fully parameterized three-node 3D ANCF beam element (digit code 3333)."""

import numpy as np

from ..local_points import local_points
from .beam_element import ElementBeamANCF


def lagrange_quadratic(xi):
    """Quadratic Lagrange polynomials of the nodes xi = 0, 1, 1/2 and their xi-derivatives.

    N_A = (1 - xi)(1 - 2 xi), N_B = xi (2 xi - 1), N_C = 4 xi (1 - xi).
    """
    values = ((1 - xi) * (1 - 2 * xi), xi * (2 * xi - 1), 4 * xi * (1 - xi))
    first = (4 * xi - 3, 4 * xi - 1, 4 - 8 * xi)
    return values, first


class ElementBeamANCF3333(ElementBeamANCF):
    """Fully parameterized 3D ANCF beam, digit code 3333: 3 nodes, 3 vectors, 3 components.

    27 coordinates e = [e^A, e^B, e^C], e^k = [r^k, r_x2^k, r_x3^k], with the
    end nodes A (xi = 0), B (xi = 1) and the middle node C (xi = 1/2), which
    scikit-fem numbers as interior DOFs after the nodal ones (the order of
    the Chrono unit-test element, middle node last; the 3D shear-deformable
    beam of Nachbagauer, Gruber and Gerstmayr, J. Comput. Nonlinear Dyn. 8
    (2013) 021004, whose planar version is ref. 117 of Shabana (2023))::

        x2
        |   A (xi = 0)          C (xi = 1/2)         B (xi = 1)
        +---o===================o====================o---> x1 (length l)
           [r, r_x2, r_x3]      [r, r_x2, r_x3]     [r, r_x2, r_x3]

    The nine scalar shape functions are quadratic Lagrange polynomials in
    xi = x1 / l times (1, x2, x3), x2 and x3 the physical section
    coordinates: s = [N_A, N_A x2, N_A x3, N_B, N_B x2, N_B x3, N_C, N_C x2,
    N_C x3] (:func:`lagrange_quadratic`). The axial gradient r_x1 is not a
    coordinate: it follows from the three nodal positions and is only C0
    between elements. It is a shear-deformable quadratic beam: with the full
    Gauss rule its transverse shear locks on coarse meshes of slender beams
    (L/h = 50, small tip load: 6 % short with 2 elements, 0.3 % with 8), and
    then its tip converges at O(h^4) (observed orders 3.4, 3.8 from 16 to 64
    elements), to the same continuum beam as the 3243.
    """

    nodal_dofs = 3
    interior_dofs = 3
    maxdeg = 2
    dofnames = ["u", "u_x2", "u_x3"] * 2
    doflocs = np.array([[0.0]] * 3 + [[1.0]] * 3 + [[0.5]] * 3)
    n_shape_functions = 9
    #: Names of the nodal vectors, in DOF order.
    nodal_vectors = ("r", "r_x2", "r_x3")
    #: Smallest (n_axial, n_section) Gauss rule without zero-energy modes besides rigid motion.
    minimum_rule = (2, 2)
    #: The three nodes with the Lobatto (Simpson) weights: exact for cubics in xi.
    nodal_rule = (np.array([0.0, 0.5, 1.0]), np.array([1.0, 4.0, 1.0]) / 6)
    #: Power p_i of the element length l in s_i: none of the Lagrange functions carries l.
    length_powers = (0,) * 9

    def shape_function(self, i, X, lengths):
        """Value of s_{i+1} and its derivatives with respect to (xi, x2, x3).

        Shapes as :meth:`ElementBeamANCF3243.shape_function
        <ancf_fem.elements.ElementBeamANCF3243.shape_function>`: value
        (n_elements, n_points), derivatives (3, n_elements, n_points).
        """
        X = local_points(X)
        shape = (len(lengths), X.shape[-1])
        xi, x2, x3 = (np.broadcast_to(X[k], shape) for k in range(3))
        node, kind = divmod(i, 3)
        values, first = lagrange_quadratic(xi)
        factor = (np.ones(shape), x2, x3)[kind]
        value = values[node] * factor
        dvalue = (first[node] * factor,
                  values[node] if kind == 1 else np.zeros(shape),
                  values[node] if kind == 2 else np.zeros(shape))
        return value, np.array(dvalue)
