"""Moments on the gradient-deficient thin plate 3433: Shabana (2023), eq. 19 with J_def of eq. 14.

J_def = [r_x1, r_x2, n], n the unit normal, a function of r_x1 and r_x2; its variation enters the
rotation delta pi = G(J_def) delta(r_x1, r_x2, n) through delta n = dn/d(r_x1, r_x2)
(ancf_fem.model.loads.surface_loads.tangent_plane_moment), for the distributed edge_moment and
the nodal node_moment alike.
"""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem import Material, Plate, flat_coordinates
from ancf_fem.model.bodies.thin_plate import ThinPlate, thin_plate_coordinates
from ancf_fem.model.loads.surface_loads import edge_moment, node_moment
from ancf_fem.studies import plate_strip as strips

from conftest import central_differences, rigidly_moved, rotation

MATERIAL = Material(E=1e7, nu=0.3, rho=1000.0)
KINDS = ("dead", "follower")
#: The two edges of the test plate (one along each parameter) and their lengths b.
EDGES = (({"x1": 1.5}, 0.8), ({"x2": 0.0}, 1.5))
M = np.array([0.4, -1.0, 0.7])
R = rotation(np.array([0.7, 0.2, -0.5, 0.4]))
SHIFT = np.array([0.3, -1.0, 2.0])
#: Sums of some hundred products of O(1) numbers (the rule's points times the functions).
ROUND_OFF = 1e-13


def plate(e0_motion=None):
    """A 2 x 2 thin plate on [0, 1.5] x [0, 0.8] (unequal elements across), flat, optionally
    moved rigidly (R, c)."""
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.5, 3), np.array([0.0, 0.3, 0.8]))
    e0 = thin_plate_coordinates(flat_coordinates(mesh))
    body = ThinPlate(mesh, e0, 0.02, MATERIAL)
    return body if e0_motion is None else ThinPlate(mesh, rigidly_moved(body, *e0_motion), 0.02,
                                                    MATERIAL)


def deformed(body, seed=3, size=0.05):
    """The reference with 5 % random perturbations of every coordinate."""
    return body.e0 + size * np.random.default_rng(seed).standard_normal(body.n_dofs)


def rotation_rate(e, omega, centre=np.zeros(3)):
    """delta e of the infinitesimal rigid rotation omega about ``centre``: omega x (r - centre)
    on the positions, omega x v on the gradients."""
    nodal = np.asarray(e).reshape(-1, 3, 3).copy()
    nodal[:, 0] -= centre
    return np.cross(omega, nodal).ravel()


def loads(body, kind):
    """(load, b): the edge moments M per length on both edges, M at node 4 (b = 1)."""
    return [(edge_moment(body, M, kind=kind, **edge), b) for edge, b in EDGES] + [
        (node_moment(body, 4, M, kind=kind), 1.0)]


# 1. the work of a rigid rotation -----------------------------------------------------------------

@pytest.mark.parametrize("kind", KINDS)
def test_rigid_rotation_does_the_work_of_the_moment(kind):
    """Every nodal vector v -> v + dpi x v (positions about any point): Q . de = b M . dpi,
    because n turns with the tangents (dn = dpi x n), so G(J_def) maps the rigid rate to dpi
    exactly (eq. 18) and the edge rule sums ds0 to b exactly. At the plate turned by R (for the
    follower M has turned with it to R M), and, for the dead moment, at a random deformed state.
    Measured 0 to 4e-16 relative."""
    omega, centre = np.array([0.3, -0.8, 0.5]), np.array([2.0, -1.0, 0.4])
    body = plate()
    states = [rigidly_moved(body, R, SHIFT)] + ([deformed(body)] if kind == "dead" else [])
    for e in states:
        moment = R @ M if kind == "follower" else M
        for load, b in loads(body, kind):
            de = rotation_rate(e, omega, centre)
            assert load(e)[0] @ de == pytest.approx(b * moment @ omega, rel=ROUND_OFF)


def test_the_normal_column_carries_the_tilt_of_the_surface():
    """At the flat reference (J = I, a_l = e_l) a moment m about x on the edge x1 = 1.5 tilts the
    surface about x. The 3443 puts m x e_2 / 2 on the column r_x2 (hence on the nodal vectors
    that r_x2 along the edge depends on) and m x e_3 / 2 on its director r_x3; the thin plate's n
    follows r_x2 (dn = e_x x dr_x2 there), so the second share reaches the column r_x2 too: the
    3443's mid-surface entries doubled. With n held fixed it would be the 3443's entries alone,
    half the moment's work."""
    body = plate()
    thick = Plate(body.mesh, flat_coordinates(body.mesh), 0.02, MATERIAL, n_points=3,
                  n_thickness=2)
    m = np.array([1.0, 0.0, 0.0])
    thin = edge_moment(body, m, x1=1.5)(body.e0)[0].reshape(-1, 3, 3)
    full = edge_moment(thick, m, x1=1.5)(thick.e0)[0].reshape(-1, 4, 3)
    np.testing.assert_allclose(thin, 2 * full[:, :3], rtol=0, atol=ROUND_OFF)
    assert np.abs(full[:, :3]).max() > 0.1  # measured 0.5 (on r of the edge's end nodes)


# 2. the load jacobian ----------------------------------------------------------------------------

@pytest.mark.parametrize("kind", KINDS)
def test_load_jacobian_matches_central_differences(kind):
    """On a turned and shifted reference (the follower's frame T(J0) is not the identity) at a
    state 5 % away from it, for both edges and a node. Q is rational in e (J_def^-1 and the unit
    normal; the follower's frame adds square roots): with h = 1e-6 the truncation
    h^2 |Q'''| / 6 is ~1e-12 and the round-off eps |Q| / h ~1e-10 of max |K| (measured 3e-11 to
    1e-10); bound 1e-8 as for the 3443 (tests/test_edge_moment.py)."""
    body = plate((R, SHIFT))
    e = deformed(body)
    for load, _ in loads(body, kind):
        K = load(e)[1].toarray()
        np.testing.assert_allclose(central_differences(lambda x: load(x)[0], e), K,
                                   rtol=0, atol=1e-8 * np.abs(K).max())
        assert np.abs(K - K.T).max() > 0.1 * np.abs(K).max()  # no potential: not symmetric


# 3. the roll-up ----------------------------------------------------------------------------------

def test_the_thin_plate_strip_rolls_up_into_a_circle():
    """Problem 3.2 (M = 2 pi EI / L, ancf_fem.studies.plate_strip) with the 3433 and the lumped
    nodal moments on J_def (end_moments). Measured tip distances / L to the closed circle
    2.80e-5, 1.365e-3, 1.469e-3 on 8, 16, 32 elements; the tip moves by 1.27e-2, 7.1e-4 between
    them (observed order 4.2): it converges to the strip's own limit, 1.47e-3 L off the circle
    (a model difference, docs/howto/plates.md), 8 elements passing near the circle on the way.
    Bounds: the measured values with 10 % margins; each in 4 load steps (2 rejected)."""
    rows, _ = strips.roll_up_series((8, 16, 32), element="3433")
    assert [row["element"] for row in rows] == ["plate 3433"] * 3
    errors = [row["error"] for row in rows]
    assert errors[0] < 3.1e-5 and 1.2e-3 < errors[1] < 1.5e-3 and 1.3e-3 < errors[2] < 1.6e-3
    tips = np.array([[row["u"], row["w"]] for row in rows])
    steps = np.linalg.norm(np.diff(tips, axis=0), axis=1)
    assert steps[1] < steps[0] / 10  # measured 17.9
    assert all(abs(row["tip"][1]) < 1e-12 for row in rows)  # nu = 0: no twist, no spread


# 4. input ----------------------------------------------------------------------------------------

def test_bad_input_is_named():
    body = plate()
    with pytest.raises(TypeError, match="^plate: expected a Plate or ThinPlate, got str"):
        edge_moment("plate", M, x1=1.5)
    with pytest.raises(ValueError, match="^x1: expected the coordinate of a boundary edge of "
                                         "the mesh, got 0.75, a line between elements"):
        edge_moment(body, M, x1=0.75)
    with pytest.raises(ValueError, match=r"^m: expected shape \(3,\), got shape \(2,\)"):
        edge_moment(body, (1.0, 2.0), x1=1.5)
    with pytest.raises(ValueError, match=r"^kind: expected one of \('dead', 'follower'\), got "
                                         r"'fixed'"):
        edge_moment(body, M, x1=1.5, kind="fixed")
    with pytest.raises(TypeError, match=r"^plate: expected a ThinPlate \(a Plate takes "
                                        r"plate.moment\(node, M\)\), got Plate"):
        node_moment(Plate(body.mesh, flat_coordinates(body.mesh), 0.02, MATERIAL), 0, M)
    with pytest.raises(ValueError, match=r"^moment: expected shape \(3,\)"):
        node_moment(body, 0, (1.0, 2.0))
    with pytest.raises(ValueError, match="^kind: expected one of"):
        node_moment(body, 0, M, kind="fixed")
    with pytest.raises((ValueError, IndexError), match="^node"):
        node_moment(body, body.n_nodes, M)
