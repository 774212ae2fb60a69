"""Loads on a plate: the follower pressure and its tangent, dead surface tractions and edge loads."""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem import Material, Plate, flat_coordinates
from ancf_fem.model.loads.surface_loads import edge_load, pressure, surface_traction

from conftest import central_differences, rotation

MATERIAL = Material(E=1e7, nu=0.3, rho=1000.0)
#: Sums of a few hundred products of O(1) numbers.
ROUND_OFF = 1e-12


def plate(nx=3, ny=2, a=1.5, b=0.8):
    mesh = MeshQuad.init_tensor(np.linspace(0.0, a, nx + 1), np.linspace(0.0, b, ny + 1))
    return Plate(mesh, flat_coordinates(mesh), 0.02, MATERIAL, n_points=3, n_thickness=2)


def resultant(body, Q):
    """The sum of the generalized forces on the nodal positions (the position functions sum to 1)."""
    return Q.reshape(-1, 4, 3)[:, 0].sum(axis=0)


def test_pressure_on_a_flat_plate_is_p_times_the_area_along_the_normal():
    body = plate()
    Q, _ = pressure(body, 3.0)(body.e0)
    np.testing.assert_allclose(resultant(body, Q), [0.0, 0.0, 3.0 * 1.5 * 0.8], atol=ROUND_OFF)


def test_pressure_follows_a_rigid_rotation_and_its_jacobian_matches_central_differences():
    body = plate(2, 1)
    rng = np.random.default_rng(2)
    e = body.e0 + 0.05 * rng.standard_normal(body.n_dofs)
    load = pressure(body, 2.5)
    Q, K = load(e)
    R = rotation(np.array([0.7, 0.2, -0.5, 0.4]))
    turned = (e.reshape(-1, 3) @ R.T).ravel()  # every nodal vector turns (positions about 0)
    np.testing.assert_allclose(load(turned)[0].reshape(-1, 3), Q.reshape(-1, 3) @ R.T,
                               atol=ROUND_OFF * np.abs(Q).max())
    # Q is cubic in e: central differences have no truncation error beyond round-off eps |Q| / h
    np.testing.assert_allclose(K.toarray(), central_differences(lambda x: load(x)[0], e, 1e-4),
                               atol=1e-9 * np.abs(K.toarray()).max())
    assert np.abs(K - K.T).max() > 1e-3 * np.abs(K).max()  # not symmetric: a follower load


def test_a_dead_traction_sums_to_its_resultant_over_the_reference_area():
    body = plate()
    t = np.array([1.0, -2.0, 0.5])
    Q = surface_traction(body, t)
    np.testing.assert_allclose(resultant(body, Q), t * 1.5 * 0.8, rtol=ROUND_OFF)


def test_an_edge_load_sums_to_q_times_the_edge_length():
    body = plate()
    q = np.array([0.0, 0.0, -4.0])
    np.testing.assert_allclose(resultant(body, edge_load(body, q, x1=1.5)), q * 0.8,
                               rtol=ROUND_OFF)
    np.testing.assert_allclose(resultant(body, edge_load(body, q, x2=0.0)), q * 1.5,
                               rtol=ROUND_OFF)
    Q = edge_load(body, q, x1=1.5)
    far = body.mesh.p[0] < 1.5 - 1e-12
    assert np.all(Q.reshape(-1, 12)[far] == 0)  # only the nodes on the edge are loaded


def test_bad_input_is_named():
    body = plate()
    with pytest.raises(ValueError, match="x1: expected the coordinate of a boundary edge of the "
                                         "mesh, got 0.5, a line between elements"):
        edge_load(body, (0, 0, 1), x1=0.5)
    with pytest.raises(ValueError, match="x2: expected the coordinate of a boundary edge of the "
                                         "mesh, got 3.0, no edge"):
        edge_load(body, (0, 0, 1), x2=3.0)
    with pytest.raises(TypeError, match="x1, x2: expected exactly one edge coordinate"):
        edge_load(body, (0, 0, 1))
    with pytest.raises(TypeError, match="plate: expected a Plate or ThinPlate, got str"):
        pressure("plate", 1.0)
