"""Time integration of systems: rigid bodies, joints eliminated or with multipliers, solids."""

import numpy as np
import pytest
from skfem import MeshHex

from ancf_fem import Material
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.model.bodies.solid import SolidBody
from ancf_fem.model.system.system import System
from ancf_fem.solvers import Scheme, integrate

G = 9.81
MASS, LENGTH, WIDTH = 2.0, 1.0, 0.1
#: A slender box (length along x) with its reference point at one end.
BOX_INERTIA = MASS / 12 * np.diag([2 * WIDTH**2, LENGTH**2 + WIDTH**2, LENGTH**2 + WIDTH**2])


def rigid_pendulum(eliminate):
    """The box pinned at its reference point (the origin), released horizontally."""
    body = RigidBody(MASS, BOX_INERTIA, centre_of_mass=(LENGTH / 2, 0.0, 0.0))
    system = System(gravity=(0.0, -G, 0.0))
    system.add(body)
    system.spherical((body, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), name="pin", eliminate=eliminate)
    return body, system.reduce()


def run(reduced, t_end, h, rho_inf=0.8, **options):
    q0, v0 = reduced.initial_state()
    return integrate(reduced, q0, v0, t_end, h, scheme=Scheme.generalized_alpha(rho_inf),
                     progress=False, **options)


def pivot_force(theta, omega):
    """Force of the pin on a compound pendulum (centre at distance c, moment of inertia J_O).

    theta is the angle below the horizontal; the centre moves on a circle: the pin
    force is m (a_centre - g), with a_centre = c (alpha t_perp - omega^2 r_hat).
    """
    c, J_O = LENGTH / 2, BOX_INERTIA[2, 2] + MASS * (LENGTH / 2) ** 2
    alpha = MASS * G * c * np.cos(theta) / J_O
    r_hat = np.array([np.cos(theta), -np.sin(theta), 0.0])
    t_perp = np.array([-np.sin(theta), -np.cos(theta), 0.0])
    return MASS * (c * (alpha * t_perp - omega**2 * r_hat) - np.array([0.0, -G, 0.0]))


@pytest.fixture(scope="module")
def pendulum_runs():
    return {eliminate: run(rigid_pendulum(eliminate)[1], 0.5, 2e-3, store_every=25)
            for eliminate in (True, False)}


def test_rigid_pendulum_multiplier_is_the_pin_force(pendulum_runs):
    body, reduced = rigid_pendulum(eliminate=False)
    result = pendulum_runs[False]
    assert result.success
    # Constraints hold at position level after every stored step (Newton tolerance).
    assert result.constraint_residual.max() < 1e-10
    for k in range(1, len(result.t)):
        e, edot = reduced.coordinates(result.q[k], result.t[k]), reduced.velocities(result.v[k], 0)
        A = body.orientation(e)
        theta = -np.arctan2(A[1, 0], A[0, 0])
        omega = -(body.orientation(edot) @ np.array([1.0, 0, 0]))[1] / np.cos(theta)
        # M q'' + ... + C_q^T lambda = 0 with C = r: the pin pushes with -lambda.
        pin = -reduced.reactions(result.q[k], result.a[k], result.multipliers[k], result.t[k])["pin"]
        # Integration error O(h^2) of the multipliers against the analytic force of the
        # computed (theta, omega): measured 2.3e-5 m g at h = 2e-3.
        np.testing.assert_allclose(pin, pivot_force(theta, omega), atol=1e-4 * MASS * G)
    # Index-3 generalized-alpha leaves a velocity-level drift (measured 1.0e-4 m/s).
    assert 0 < result.velocity_residual.max() < 1e-3


def test_eliminated_pin_reports_the_same_reaction_and_motion(pendulum_runs):
    _, kept = rigid_pendulum(eliminate=False)
    _, eliminated = rigid_pendulum(eliminate=True)
    a, b = pendulum_runs[False], pendulum_runs[True]
    assert eliminated.report["independent_coordinates"] == 9 and kept.n_constraints == 9
    np.testing.assert_array_equal(a.t, b.t)
    for k in range(len(a.t)):
        ea, eb = kept.coordinates(a.q[k], a.t[k]), eliminated.coordinates(b.q[k], b.t[k])
        # The same equations in different coordinates, each solved to the Newton tolerance
        # 1e-10 (measured differences 1.6e-15 in e, 2e-10 m g in the reaction).
        np.testing.assert_allclose(ea, eb, atol=1e-10)
        pin_a = kept.reactions(a.q[k], a.a[k], a.multipliers[k], a.t[k])["pin"]
        pin_b = eliminated.reactions(b.q[k], b.a[k], b.multipliers[k], b.t[k])["pin"]
        np.testing.assert_allclose(pin_a, pin_b, atol=1e-8 * MASS * G)


def spinning_top(h, t_end=1.0):
    """A free rigid body spinning about an axis near its middle principal axis: no gravity."""
    body = RigidBody(1.0, np.diag([0.2, 0.3, 0.4]))
    system = System()
    system.add(body)
    reduced = system.reduce()
    omega = np.array([0.1, 2.0, 0.2])
    edot = np.r_[np.zeros(3), np.cross(omega, np.eye(3)).ravel()]  # a_i' = omega x e_i (A0 = I)
    q0, v0 = reduced.initial_state(edot=edot)
    result = integrate(reduced, q0, v0, t_end, h, scheme=Scheme.generalized_alpha(0.9),
                       progress=False, store_every=10**6)
    return body, reduced, result


def test_multiplier_rows_locate_a_kept_constraint():
    _, kept = rigid_pendulum(eliminate=False)
    # Linear constraints kept with multipliers come first, then the nonlinear ones.
    positions, rows = kept.multiplier_rows("pin")
    np.testing.assert_array_equal(positions, [0, 1, 2])
    np.testing.assert_array_equal(rows, [0, 1, 2])
    np.testing.assert_array_equal(kept.multiplier_rows("orthonormality of body 0")[0],
                                  range(3, 9))
    with pytest.raises(ValueError, match=r"^name: expected a constraint kept with multipliers, "
                                         r"one of \['pin', 'orthonormality of body 0'\], got 'hinge'"):
        kept.multiplier_rows("hinge")


def test_free_spinning_body_keeps_orthonormality_energy_and_momentum():
    errors = []
    for h in (0.02, 0.01, 0.005):
        body, reduced, result = spinning_top(h)
        assert result.success and result.constraint_residual.max() < 1e-10
        e = [reduced.coordinates(q, 0.0) for q in result.q]  # no elimination: e = q
        A = body.orientation(e[-1])
        np.testing.assert_allclose(A.T @ A, np.eye(3), atol=1e-10)
        energy = result.energies["kinetic"]
        L0 = body.angular_momentum(e[0], result.v[0])
        np.testing.assert_allclose(L0, [0.02, 0.6, 0.08], atol=1e-15)  # I_C omega
        L1 = body.angular_momentum(e[-1], result.v[-1])
        errors.append((abs(energy[-1] - energy[0]) / energy[0],
                       np.linalg.norm(L1 - L0) / np.linalg.norm(L0)))
    errors = np.array(errors)
    orders = np.log2(errors[:-1] / errors[1:])
    # Second-order scheme: both drifts fall like h^2 (measured orders 2.00 to 2.06; at
    # h = 0.005 energy 2.8e-7 and angular momentum 1.2e-6 relative).
    assert np.all(np.abs(orders - 2) < 0.2), orders
    assert errors[-1].max() < 5e-6


def test_solid_falls_like_a_rigid_body():
    """Unconstrained under gravity the Hex2 body translates: e(t) = e0 + g t^2 / 2 for every node,
    which the Newmark-type update integrates exactly (constant acceleration)."""
    mesh = MeshHex.init_tensor(np.linspace(0, 2, 3), np.linspace(0, 1, 2), np.linspace(0, 0.5, 2))
    solid = SolidBody(mesh, Material(1e3, 0.3, 2.0))
    system = System(gravity=(0.0, 0.0, -G))
    system.add(solid)
    reduced = system.reduce()
    result = run(reduced, 0.5, 0.05)
    assert result.success
    expected = solid.e0.reshape(-1, 3) + np.array([0.0, 0.0, -G / 2 * 0.5**2])
    # Zero strain along the motion: only round-off (the residual of e0's projection).
    np.testing.assert_allclose(result.q[-1].reshape(-1, 3), expected, atol=1e-10)


def test_distance_constraint_keeps_a_spherical_pendulum_on_its_sphere():
    """A small solid ball on a massless string of length 1 from the origin, kept with a
    multiplier on |r|^2 = 1, started with a velocity normal to the string."""
    ball = RigidBody(1.0, 0.4 * 0.05**2 * np.eye(3), position=(1.0, 0.0, 0.0))
    system = System(gravity=(0.0, -G, 0.0))
    system.add(ball)
    string = system.distance((ball, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), name="string")
    reduced = system.reduce()
    x, h = reduced.q0 + 0.1, 1e-6
    # The squared distance is quadratic: its Jacobian and multiplier term are exact.
    J = string.jacobian(x[string.indices], 0.0)
    fd = np.array([(string.residual(x[string.indices] + h * d, 0.0)
                    - string.residual(x[string.indices] - h * d, 0.0)) / (2 * h)
                   for d in np.eye(len(string.indices))]).T
    np.testing.assert_allclose(J, fd, atol=1e-8)
    edot = np.zeros(12)
    edot[2] = 1.0  # the ball moves along z, normal to the string
    q0, v0 = reduced.initial_state(edot=edot)
    result = integrate(reduced, q0, v0, 1.0, 5e-3, scheme=Scheme.generalized_alpha(0.8),
                       progress=False, store_every=20)
    assert result.success
    for q in result.q:
        assert abs(np.linalg.norm(reduced.coordinates(q, 0.0)[:3]) - 1.0) < 1e-10
    energy = result.energies["kinetic"] + result.energies["gravitational"]
    # rho_inf = 0.8 dissipates little at h = 5e-3 (measured 2.1e-4 of m g L).
    assert np.abs(energy - energy[0]).max() < 1e-3 * G


def test_series_writer_leaves_a_complete_index_after_every_state(tmp_path):
    """A killed run leaves every file readable: the .pvd is rewritten after each state."""
    import xml.etree.ElementTree as ElementTree

    import meshio
    from skfem import MeshLine1

    from ancf_fem import Beam, RectangularSection, straight_beam
    from ancf_fem.model.output.vtu import beam_volume_mesh
    from ancf_fem.model.output.series import SeriesWriter
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.01, 0.01), Material(1e7, 0.0, 1e3))
    box = RigidBody(MASS, BOX_INERTIA)
    system = System(gravity=(0.0, -G, 0.0))
    system.add(beam), system.add(box)
    system.clamp_position(beam, 0)
    reduced = system.reduce()
    assert reduced.report["kinds"]["partial clamp"] == {"eliminated": 3, "multipliers": 0, "dropped": 0}
    seen = []

    def writer(t, q, v):
        series(t, q, v)
        index = ElementTree.parse(tmp_path / "state.pvd").getroot()  # complete XML every time
        seen.append([d.get("file") for d in index.iter("DataSet")])
    series = SeriesWriter(reduced, tmp_path)
    result = run(reduced, 0.02, 0.005, callback=writer)
    assert len(seen) == len(result.t) == 5
    # One VTU per stored state for the beam (part 0); the rigid body has no drawing.
    assert seen[-1] == [f"state_{k:06d}_body0.vtu" for k in range(5)]
    last = meshio.read(tmp_path / seen[-1][-1])
    e = reduced.coordinates(result.q[-1], result.t[-1])
    np.testing.assert_allclose(last.point_data["displacement"],
                               last.points - meshio.read(tmp_path / seen[0][0]).points, atol=1e-12)
    np.testing.assert_allclose(last.points, beam_volume_mesh(beam, e[:beam.n_dofs])[0], atol=1e-14)


def test_solvers_see_models_only_through_the_protocol():
    """The layering of DESIGN.md: nothing in ancf_fem.solvers imports the model or elements."""
    import ast
    from pathlib import Path

    import ancf_fem.solvers
    for path in Path(ancf_fem.solvers.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                module = "." * node.level + (node.module or "")
                assert not any(part in ("model", "elements") for part in module.split(".")), \
                    (path.name, module)


def test_rheonomic_drive_with_multipliers_converges_to_the_eliminated_drive():
    """A hub rotation prescribed on a clamped beam node, kept with multipliers
    (C = A e - b(t), whose rate -b' and gamma = b'' enter the start) or eliminated (g, g',
    g'' in e = T q + g). Eliminated, the prescribed inertia M g'' is exact; kept, the
    prescribed coordinates move with the scheme's accelerations. So the two motions agree
    to the integration error: O(h^2) (measured 8.2e-7, 2.2e-7, 5.7e-8 at t = 0.3)."""
    from skfem import MeshLine1

    from ancf_fem import Beam, RectangularSection, straight_beam
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.01, 0.01), Material(1e7, 0.0, 1e3))

    def angle(t):
        return t**3, 3 * t**2, 6 * t  # starts from rest, with a growing acceleration

    differences = []
    for h in (0.02, 0.01, 0.005):
        final = {}
        for eliminate in (True, False):
            system = System()
            system.add(beam)
            system.prescribed_rotation(beam, 0, angle, name="hub", eliminate=eliminate)
            reduced = system.reduce()
            result = run(reduced, 0.3, h, store_every=10**6)
            assert result.success and result.constraint_residual.max() < 1e-10
            assert reduced.n_constraints == (0 if eliminate else 12)
            final[eliminate] = reduced.coordinates(result.q[-1], 0.3)
        # Both hold the hub node on the prescribed rotation (0.027 rad at t = 0.3).
        for e in final.values():
            np.testing.assert_allclose(e[3:6], [np.cos(0.027), np.sin(0.027), 0.0], atol=1e-10)
        differences.append(np.abs(final[True] - final[False]).max())
    orders = np.log2(np.array(differences[:-1]) / differences[1:])
    assert np.all(np.abs(orders - 2) < 0.2) and differences[-1] < 1e-7, (differences, orders)


def test_a_reduced_system_follows_gravity_and_refuses_a_changed_structure():
    """Gravity assigned after reduce() is seen by the reduced system (forces, energies, the
    compiled model); a joint added after it makes the reduced system refuse to run."""
    body, reduced = rigid_pendulum(eliminate=True)
    q0, v0 = reduced.initial_state()
    first = run(reduced, 0.02, 2e-3)
    reduced.system.gravity = (0.0, -2 * G, 0.0)
    second = run(reduced, 0.02, 2e-3)
    assert first.loop == second.loop == "compiled"
    # from rest, the pendulum's angle grows as g t^2 at first: twice the gravity, twice the drop
    drop = [reduced.coordinates(r.q[-1], 0.02)[4] for r in (first, second)]
    assert drop[1] == pytest.approx(2 * drop[0], rel=0.02)
    # m g y_c: twice the gravity times twice the drop (the energies take the new gravity too)
    assert second.energies["gravitational"][-1] == pytest.approx(
        4 * first.energies["gravitational"][-1], rel=0.04)
    with pytest.raises(ValueError, match="gravity: expected shape"):
        reduced.system.gravity = (0.0, 1.0)
    with pytest.raises(ValueError, match="read-only"):
        reduced.system.gravity[1] = 0.0
    reduced.system.fix(body, [0], name="late")
    with pytest.raises(RuntimeError, match=r"added to or removed from the system after "
                                           r"reduce\(\).*call system.reduce\(\) again"):
        run(reduced, 0.02, 2e-3)
