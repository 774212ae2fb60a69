"""A moment per unit length along a plate's edge: Shabana (2023), eq. 19 at every point of the edge."""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem import Material, Plate, flat_coordinates
from ancf_fem.model.loads.surface_loads import edge_moment
from ancf_fem.solvers.static import solve_static
from ancf_fem.studies import plate_strip as strips

from conftest import central_differences, rigidly_moved, rotation

MATERIAL = Material(E=1e7, nu=0.3, rho=1000.0)
KINDS = ("dead", "follower")
#: The two edges of the test plate (one along each parameter) and their lengths b.
EDGES = (({"x1": 1.5}, 0.8), ({"x2": 0.0}, 1.5))
M = np.array([0.4, -1.0, 0.7])
R = rotation(np.array([0.7, 0.2, -0.5, 0.4]))
#: Sums of some hundred products of O(1) numbers (the rule's points times the functions).
ROUND_OFF = 1e-13


def plate(e0_motion=None):
    """A 2 x 2 plate on [0, 1.5] x [0, 0.8] (unequal elements across), flat, optionally moved."""
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.5, 3), np.array([0.0, 0.3, 0.8]))
    body = Plate(mesh, flat_coordinates(mesh), 0.02, MATERIAL, n_points=3, n_thickness=2)
    if e0_motion is None:
        return body
    return Plate(mesh, rigidly_moved(body, *e0_motion), 0.02, MATERIAL, n_points=3,
                 n_thickness=2)


def deformed(body, seed=3, size=0.05):
    return body.e0 + size * np.random.default_rng(seed).standard_normal(body.n_dofs)


def rotation_rate(e, omega):
    """delta e of the infinitesimal rigid rotation omega: omega x every nodal vector."""
    return np.cross(omega, e.reshape(-1, 3)).ravel()


# 1. the tangent ----------------------------------------------------------------------------------

@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("edge", [edge for edge, _ in EDGES], ids=["x1", "x2"])
def test_tangent_matches_central_differences(kind, edge):
    """On a turned and shifted reference (so that the follower's section frame T(J0) is not the identity) at a
    random state 5 % away from it."""
    body = plate((R, np.array([0.3, -1.0, 2.0])))
    load = edge_moment(body, M, kind=kind, **edge)
    e = deformed(body)
    K = load(e)[1].toarray()
    # Q is rational in e (J^-1; the follower's frame adds square roots): with h = 1e-6 the
    # truncation h^2 |Q'''| / 6 is ~1e-12 and the round-off eps |Q| / h ~1e-10 of max |K|
    # (measured 4.6e-11 to 3.0e-10); 1e-8 as for the nodal moments (tests/test_moments.py).
    np.testing.assert_allclose(central_differences(lambda x: load(x)[0], e), K,
                               rtol=0, atol=1e-8 * np.abs(K).max())
    assert np.abs(K - K.T).max() > 0.1 * np.abs(K).max()  # no potential: not symmetric


# 2. the work of a rigid rotation -----------------------------------------------------------------

@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("edge, b", EDGES, ids=["x1", "x2"])
def test_rigid_rotation_rate_does_the_work_b_m_dot_omega(kind, edge, b):
    """At the plate turned by R, the rate omega x (every nodal vector) does the work
    int m . omega ds0 = b m . omega: G(J) (omega x J) = omega for every regular J (Shabana
    (2023), eq. 18), and ds0 sums to b on the flat edge, so the rule is exact; the follower's
    m has turned with the plate to R m. The dead moment's identity holds in any state."""
    body = plate()
    load = edge_moment(body, M, kind=kind, **edge)
    omega = np.array([0.3, -0.8, 0.5])
    e = rigidly_moved(body, R, np.array([0.3, -1.0, 2.0]))
    work = b * (R @ M if kind == "follower" else M) @ omega
    # measured: 0 to 2.2e-16 relative
    assert load(e)[0] @ rotation_rate(e, omega) == pytest.approx(work, rel=ROUND_OFF)
    if kind == "dead":
        e = deformed(body)
        assert load(e)[0] @ rotation_rate(e, omega) == pytest.approx(work, rel=ROUND_OFF)


# 3. the clamped strip ----------------------------------------------------------------------------

L = strips.ROLL_UP["length"]


def solve_strip(n_elements, moment, kind, **options):
    """The clamped strip under the end moment (0, -moment, 0) (bending towards +z):
    ``kind`` "lumped" (plate_strip.end_moments) or an edge_moment kind of moment / b, solved by
    solve_static with ``options``. Returns the tip's director angle (both edge nodes), the tip
    displacement, the nodes' largest |r_x2 - e_y| and the result."""
    system, body = strips.strip(n_elements, L)
    if kind == "lumped":
        state_load = strips.end_moments(body, L, (0.0, -moment, 0.0))
    else:
        state_load = [(body, edge_moment(body, (0.0, -moment / strips.WIDTH, 0.0), x1=L,
                                         kind=kind))]
    result = solve_static(system, state_load=state_load, **options)
    nodal = result.body(body).e[0].reshape(-1, 4, 3)
    director = nodal[strips.edge_nodes(body, 0, L), 3]
    tip = result.body(body).position((L, strips.WIDTH / 2)) - (L, strips.WIDTH / 2, 0.0)
    curl = np.abs(nodal[:, 2] - (0.0, 1.0, 0.0)).max()
    return np.arctan2(-director[:, 0], director[:, 2]), tip, curl, result


def test_small_edge_moment_turns_the_tip_by_M_L_over_EI_as_the_lumped_moments():
    """M = 1e-3 EI / L on 4 x 1 elements. Pure bending: the elastica is a circular arc, so the
    section turns by M L / EI = 1e-3 exactly, the nonlinear terms included; the tip director of
    the strip converges to it at O(l^2) (measured relative errors 6.9e-8, 1.7e-8, 4.0e-9 on 2,
    4, 8 elements; the lumped moments' within 4e-10 of these). The deflection differs from
    M L^2 / (2 EI) (1 - phi^2 / 12) by the end effect of the half of the moment that eq. 19
    puts on r_x1 (a local shear of the last element, growing as it shrinks, as for the beams),
    which the lumped moments (nodal r_x1) and the distributed one (r_x1 along the edge, which
    the 3443 interpolates from the neighbour nodes too) spread differently: measured 6.5e-6
    (lumped) and 1.25e-5 (distributed) relative. Newton converges in one step of 3 iterations
    to residual 1e-8 of the load, far below these."""
    EI = strips.EI
    moment = 1e-3 * EI / L
    exact = moment * L / EI
    runs = {kind: solve_strip(4, moment, kind) for kind in ("lumped", "dead", "follower")}
    for kind, (angle, tip, _, result) in runs.items():
        assert len(result.load_levels) == 1
        np.testing.assert_allclose(angle, exact, rtol=5e-8)  # measured 1.65e-8
        np.testing.assert_allclose(tip[2], moment * L**2 / (2 * EI), rtol=3e-5)
        assert abs(tip[1]) < 1e-12  # no twist, no spread: nu = 0, symmetric loads
    for kind in KINDS:  # measured 1.1e-10 and 1.2e-10
        np.testing.assert_allclose(runs[kind][0], runs["lumped"][0], rtol=1e-9)
    # dead = follower: the sections turn about y = m's axis (measured 2e-14 of the tip)
    np.testing.assert_allclose(runs["follower"][1], runs["dead"][1], rtol=0, atol=1e-12)


def arc(body, radius):
    """The strip bent exactly into the cylinder of ``radius`` about y (towards +z): the nodal
    r, r_x1, r_x2 = e_y and the unit normal r_x3 of the circle."""
    x1, x2 = body.mesh.p
    c, s = np.cos(x1 / radius), np.sin(x1 / radius)
    zero, one = np.zeros_like(x1), np.ones_like(x1)
    return np.stack([np.stack([radius * s, x2, radius * (1 - c)], axis=1),
                     np.stack([c, zero, s], axis=1), np.stack([zero, one, zero], axis=1),
                     np.stack([-s, zero, c], axis=1)], axis=1).ravel()


def test_on_a_cylinder_dead_and_follower_are_one_and_do_the_lumped_work():
    """At an exact cylindrical state (the strip bent into a circle, r_x2 = e_y) J turns about y
    at every edge point, so the follower's m = T(J) T(J0)^T m = m for m along y (T the section
    frame): the same Q to round-off (measured 1e-35). On every cylindrical virtual motion (delta r, delta r_x1, delta r_x3 the same at
    both nodes of a cross-section, delta r_x2 = 0) the distributed moment does the work of the
    lumped nodal ones, since the 3443 interpolates such fields exactly: J is constant along the
    edge and both integrate Q_c(J) . delta r_xc over it. They differ on the other motions: the
    distributed one acts on r_x1 along the edge, which the 3443 interpolates from the
    neighbour nodes' r_x2 too (it is not conforming), the lumped one on the nodal r_x1."""
    _, body = strips.strip(3, L)
    e = arc(body, L / 3.0)
    m = (0.0, -2.0, 0.0)
    dead, follower = (edge_moment(body, m, x1=L, kind=kind)(e)[0] for kind in KINDS)
    np.testing.assert_allclose(follower, dead, rtol=0, atol=ROUND_OFF * np.abs(dead).max())
    lumped = sum(load(e)[0] for _, load in strips.end_moments(body, L, m))
    rng = np.random.default_rng(5)
    sections = body.mesh.p[0]  # nodes of a cross-section share x1
    for _ in range(3):
        per_x1 = {x: rng.standard_normal((4, 3)) for x in np.unique(sections)}
        delta = np.array([per_x1[x] for x in sections])
        delta[:, 2] = 0.0  # r_x2 stays e_y
        delta = delta.ravel()
        assert dead @ delta == pytest.approx(lumped @ delta, rel=ROUND_OFF)
    assert np.abs(dead - lumped).max() > 1e-2 * np.abs(dead).max()  # measured 4.2e-2


def test_roll_up_by_the_edge_moment_matches_the_lumped_moments():
    """M = 2 pi EI / L on 4 x 1 elements, from the flat state in solve_static's adaptive steps
    from a quarter of the load (4 levels, 63 Newton iterations; the default full first step
    ends at the same state after 2 rejected steps and 113 iterations). The mesh is coarse (an
    element would span a quarter of the circle): the tip gets only half way round (tip
    displacement (-11.3, 0, 7.9) against (-12, 0, 0)), so the test compares the loads, not the
    circle. They agree far below that error but not to solver tolerance (residual 1e-8 of the
    load): the discrete strip does not stay cylindrical at large rotations, its r_x2 tilting by
    up to 8e-3 to 1e-2 (measured, under every load) as the cross-section curls, and on such
    motions the loads differ (previous test). Measured: dead against lumped 2.4e-5 L at the tip,
    follower (whose edge turns about an axis off y by about that tilt) against dead 3.6e-6 L;
    on 2 elements 7.7e-6 L and 3.4e-7 L, on 16 2.0e-5 L and 5.4e-7 L. The tolerances are about
    twice these."""
    EI = strips.EI
    moment = 2 * np.pi * EI / L
    runs = {kind: solve_strip(4, moment, kind, initial_step=0.25)
            for kind in ("lumped", "dead", "follower")}
    for kind, (_, tip, curl, result) in runs.items():
        assert len(result.load_levels) == 4 and result.rejected_steps == 0, kind
        assert 1e-3 < curl < 2e-2, kind  # not cylindrical
        assert tip[0] < -0.9 * L and tip[2] > 0.5 * L, kind  # well past a quarter turn
    np.testing.assert_allclose(runs["dead"][1], runs["lumped"][1], rtol=0, atol=5e-5 * L)
    np.testing.assert_allclose(runs["follower"][1], runs["dead"][1], rtol=0, atol=8e-6 * L)


# 4. follower against dead ------------------------------------------------------------------------

@pytest.mark.parametrize("axis, same", [((1.0, 0.0, 0.0), False), ((0.0, 1.0, 0.0), True),
                                        ((1.0, -2.0, 0.5), False)])
def test_follower_turns_with_the_edge_and_the_dead_moment_does_not(axis, same):
    """The plate turned by a quarter turn about ``axis``, m along y: the follower is the dead
    moment R m (to round-off), which is m itself only for a turn about m."""
    body = plate()
    m = np.array([0.0, 1.0, 0.0])
    axis = np.asarray(axis) / np.linalg.norm(axis)
    turn = rotation(np.r_[np.cos(np.pi / 4), np.sin(np.pi / 4) * axis])
    e = rigidly_moved(body, turn, np.array([0.1, 0.2, 0.3]))
    follower = edge_moment(body, m, x1=1.5, kind="follower")(e)
    dead = edge_moment(body, m, x1=1.5)(e)
    scale = np.abs(follower[0]).max()
    turned = edge_moment(body, turn @ m, x1=1.5)(e)
    np.testing.assert_allclose(follower[0], turned[0], rtol=0, atol=ROUND_OFF * scale)
    difference = np.abs(follower[0] - dead[0]).max()
    assert difference < ROUND_OFF * scale if same else difference > 0.5 * scale
    # at the reference state both kinds are the same load
    np.testing.assert_allclose(edge_moment(body, m, x1=1.5, kind="follower")(body.e0)[0],
                               edge_moment(body, m, x1=1.5)(body.e0)[0], rtol=0,
                               atol=ROUND_OFF * scale)


# 5. input ----------------------------------------------------------------------------------------

def test_bad_input_is_named():
    body = plate()
    with pytest.raises(TypeError, match="^plate: expected a Plate or ThinPlate, got str"):
        edge_moment("plate", M, x1=1.5)
    with pytest.raises(TypeError, match=r"^x1, x2: expected exactly one edge coordinate, got "
                                        r"x1=1.5, x2=0.0"):
        edge_moment(body, M, x1=1.5, x2=0.0)
    with pytest.raises(TypeError, match="^x1, x2: expected exactly one edge coordinate, got "
                                        "x1=None, x2=None"):
        edge_moment(body, M)
    with pytest.raises(ValueError, match="^x1: expected the coordinate of a boundary edge of "
                                         "the mesh, got 0.75, a line between elements"):
        edge_moment(body, M, x1=0.75)
    with pytest.raises(ValueError, match="^x2: expected the coordinate of a boundary edge of "
                                         "the mesh, got 2.0, no edge"):
        edge_moment(body, M, x2=2.0)
    with pytest.raises(TypeError, match="^x2: expected a real number, got str"):
        edge_moment(body, M, x2="top")
    with pytest.raises(ValueError, match=r"^m: expected shape \(3,\), got shape \(2,\)"):
        edge_moment(body, (1.0, 2.0), x1=1.5)
    with pytest.raises(ValueError, match="^m: expected finite entries"):
        edge_moment(body, (1.0, np.nan, 0.0), x1=1.5)
    with pytest.raises(ValueError, match=r"^kind: expected one of \('dead', 'follower'\), got "
                                         r"'fixed'"):
        edge_moment(body, M, x1=1.5, kind="fixed")
    with pytest.raises(ValueError, match="^n_points: expected an integer >= 1, got 0"):
        edge_moment(body, M, x1=1.5, n_points=0)
