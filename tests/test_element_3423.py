"""The shell 3423: nodal interpolation, the span {1, xi1, xi2, xi1 xi2} x {1, x3}, the local
derivatives, conformity across a shared edge and the errors of the shared corner-element base."""

import numpy as np
import pytest

from ancf_fem.elements import ElementShellANCF3423

SHELL = ElementShellANCF3423()
UNIT = np.ones((1, 2))


def functions(X):
    """Values (8, q) and local derivatives (8, 3, q) at the points X (3, q) of a unit element."""
    values, derivatives = zip(*(SHELL.shape_function(i, X, UNIT) for i in range(8)))
    return np.array(values)[:, 0], np.array(derivatives)[:, :, 0]


def test_each_function_interpolates_its_nodal_vector():
    corners = np.array(SHELL.nodes, dtype=float).T
    values, derivatives = functions(np.vstack([corners, np.zeros(4)]))
    np.testing.assert_array_equal(values[::2], np.eye(4))  # s_r: 1 at its own node
    np.testing.assert_array_equal(values[1::2], 0.0)  # s_x3 = x3 L_k vanishes on the mid-surface
    np.testing.assert_array_equal(derivatives[1::2, 2], np.eye(4))  # d s_x3 / d x3 = L_k


def test_span_and_derivatives():
    """sum_k (c_k + x3 d_k) s = any f in {1, xi1, xi2, xi1 xi2} x {1, x3}, with its derivatives."""
    rng = np.random.default_rng(0)
    X = np.vstack([rng.uniform(0, 1, (2, 9)), rng.uniform(-0.1, 0.1, (1, 9))])
    values, derivatives = functions(X)
    for p, q, r in np.ndindex(2, 2, 2):
        nodal = np.array([xi1**p * xi2**q for xi1, xi2 in SHELL.nodes], dtype=float)
        coefficients = np.zeros(8)
        coefficients[r::2] = nodal  # r = 0: the positions carry f, r = 1: the directors
        f = X[0]**p * X[1]**q * X[2]**r
        grad = [p * X[0]**max(p - 1, 0) * X[1]**q * X[2]**r,
                q * X[0]**p * X[1]**max(q - 1, 0) * X[2]**r, r * X[0]**p * X[1]**q]
        np.testing.assert_allclose(coefficients @ values, f, atol=1e-15)
        np.testing.assert_allclose(np.einsum("k,kiq->iq", coefficients, derivatives), grad,
                                   atol=1e-15)


def test_edge_functions_depend_on_the_edge_nodes_only():
    """On xi2 = 0 the functions of C and D vanish with their derivatives along the edge: r and
    r_x3 are continuous across a shared edge (C0)."""
    t = np.linspace(0, 1, 7)
    values, derivatives = functions(np.vstack([t, np.zeros(7), 0.05 * np.ones(7)]))
    np.testing.assert_array_equal(values[4:], 0.0)
    np.testing.assert_array_equal(derivatives[4:, [0, 2]], 0.0)


def test_bad_input_names_the_argument():
    with pytest.raises(IndexError, match="i: expected a shape function index in \\[0, 8\\)"):
        SHELL.shape_function(8, np.zeros((3, 1)), UNIT)
    with pytest.raises(ValueError, match="sizes: expected the element extents"):
        SHELL.shape_function(0, np.zeros((3, 1)), np.ones(2))
    with pytest.raises(ValueError, match="X: expected local points"):
        SHELL.shape_function(0, np.zeros((4, 1)), UNIT)
