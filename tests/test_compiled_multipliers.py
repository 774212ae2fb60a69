"""The compiled step loop with constraints kept with multipliers against the Python loop.

Rigid bodies (orthonormality), distances and linear joints with ``eliminate=False`` run in the
compiled loop on the saddle matrix, factorized by the same band LU in both loops (the same
fixed pattern, so the same ordering). As in tests/test_compiled_loop.py the states agree to
round-off, the counts exactly. The multipliers balance M q'' + R in the dynamic rows, so they
carry the round-off of q'' (of q times 1 / (beta h^2)): the multiplier forces C_q^T lambda are
compared to 1e-12 of max|M| times the accelerations' scale.
"""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Material, System
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.solvers import EnergyConserving, Scheme, integrate
from ancf_fem.solvers.dynamics_result import Checkpoint

from test_compiled_loop import (SCHEMES, SECTION, assert_restart_continues, assert_same_run,
                               both_loops)
from test_system_dynamics import rigid_pendulum

H = 2e-3


def assert_same_multipliers(reduced, compiled, python):
    mass = abs(reduced.mass_matrix()).sum(axis=1).max()
    h = np.diff(python.t).min()
    scale = mass * (np.abs(python.a).max() + np.abs(python.q).max() / (0.25 * h * h))
    for k, t in enumerate(python.t):
        C_q = reduced.constraints(python.q[k], t)[1]
        np.testing.assert_allclose(C_q.T @ compiled.multipliers[k], C_q.T @ python.multipliers[k],
                                   rtol=0, atol=1e-12 * scale)


def assert_same(reduced, **options):
    compiled, python = both_loops(reduced, **options)
    assert_same_run(compiled, python)
    assert_same_multipliers(reduced, compiled, python)
    return compiled


@pytest.mark.parametrize("eliminate", [True, False], ids=["pin eliminated", "pin kept"])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_rigid_pendulum_same_in_both_loops(scheme, eliminate):
    _, reduced = rigid_pendulum(eliminate)
    compiled = assert_same(reduced, t_end=0.1, h=H, scheme=SCHEMES[scheme], newton="modified")
    assert compiled.multipliers.shape[1] == (6 if eliminate else 9)
    assert compiled.constraint_residual.max() < 1e-10


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_energy_conserving_rigid_pendulum_same_in_both_loops(newton):
    """The midpoint Jacobian C_q(q_m) carries the multipliers; the matrix is not symmetric."""
    _, reduced = rigid_pendulum(eliminate=False)
    assert_same(reduced, t_end=0.1, h=H, scheme=EnergyConserving(), newton=newton)


def kept_pin_cable(n_elements=4):
    """A planar cable pinned at node 0 with multipliers, released horizontally."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    body = Cable(mesh, cable_coordinates(mesh, lambda x: (np.vstack([x, 0 * x]),
                                                         np.vstack([1 + 0 * x, 0 * x]))),
                 SECTION, Material(E=1e7, nu=0.0, rho=2000.0))
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(body)
    system.spherical((body, 0), np.zeros(2), name="pin", eliminate=False)
    return system.reduce()


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_flexible_cable_on_a_kept_pin_same_in_both_loops(newton):
    reduced = kept_pin_cable()
    assert reduced.n_constraints == 2
    assert_same(reduced, t_end=0.06, h=H, newton=newton)


def test_distance_constraint_same_in_both_loops():
    ball = RigidBody(1.0, 0.4 * 0.05**2 * np.eye(3), position=(1.0, 0.0, 0.0))
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(ball)
    system.distance((ball, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), name="string")
    reduced = system.reduce()
    edot = np.zeros(12)
    edot[2] = 1.0
    q0, v0 = reduced.initial_state(edot=edot)
    results = [integrate(reduced, q0, v0, 0.1, 5e-3, progress=False, loop=loop)
               for loop in ("compiled", "python")]
    assert [r.loop for r in results] == ["compiled", "python"]
    assert_same_run(*results)
    assert_same_multipliers(reduced, *results)


@pytest.mark.parametrize("adaptive", [False, True])
def test_a_kept_drive_takes_its_right_hand_side_at_each_attempt(adaptive):
    """A crank: a rigid body turned by a prescribed rotation with multipliers (C = A e - b(t))."""
    system = System(gravity=(0.0, -9.81, 0.0))
    crank = system.add(RigidBody(1.0, np.diag([0.1, 0.2, 0.25]), centre_of_mass=(0.3, 0, 0)))
    system.prescribed_rotation(crank, None, lambda t: (2 * t**2, 4 * t, 4.0), name="drive",
                               eliminate=False)
    reduced = system.reduce()
    assert reduced.compiled_model()[0].rheonomic is not None
    options = {"adaptive": True, "h": 4e-2, "max_iterations": 2} if adaptive else {"h": H}
    compiled = assert_same(reduced, t_end=0.4 if adaptive else 0.04, **options)
    if adaptive:
        assert compiled.rejected_steps > 0
    assert compiled.constraint_residual.max() < 1e-10


@pytest.mark.parametrize("loops", [("python", "compiled"), ("compiled", "python")])
def test_a_restart_with_multipliers_continues_across_the_loops(tmp_path, loops):
    """The checkpoint keeps lambda and the factorized saddle matrix."""
    assert_restart_continues(rigid_pendulum(eliminate=False)[1], tmp_path, loops)


def test_generalized_alpha_with_multipliers_is_the_default_loop():
    _, reduced = rigid_pendulum(eliminate=False)
    result = integrate(reduced, *reduced.initial_state(), 4 * H, H, progress=False,
                       scheme=Scheme.generalized_alpha(0.8))
    assert result.loop == "compiled" and result.success


def test_a_checkpoint_of_another_model_of_the_same_size_is_refused(tmp_path):
    """The fingerprint (M, e0, T, g(t0), the constraints) tells models of equal sizes apart, and
    a state that violates the kept constraints is refused."""
    path = tmp_path / "run.npz"
    _, reduced = rigid_pendulum(eliminate=False)
    integrate(reduced, *reduced.initial_state(), 4 * H, H, checkpoint=path, progress=False)
    _, eliminated = rigid_pendulum(eliminate=True)  # same body, pin eliminated: other sizes
    with pytest.raises(ValueError, match="expected a checkpoint of a problem with 9"):
        integrate(eliminated, None, None, 8 * H, H, restart=path, progress=False)
    ball = RigidBody(1.0, 0.4 * 0.05**2 * np.eye(3), position=(1.0, 0.0, 0.0))
    other = System(gravity=(0.0, -9.81, 0.0))
    other.add(ball)
    other.spherical((ball, (0.0, 0.0, 0.0)), (1.0, 0.0, 0.0), name="pin", eliminate=False)
    other = other.reduce()
    assert (other.n_coordinates, other.n_constraints) == (reduced.n_coordinates,
                                                          reduced.n_constraints)
    with pytest.raises(ValueError, match="expected a checkpoint of this problem"):
        integrate(other, None, None, 8 * H, H, restart=path, progress=False)
    saved = Checkpoint.load(path)
    saved.q[3] += 1e-3  # a1 is no longer a unit vector
    with pytest.raises(ValueError, match="expected a state that satisfies the constraints"):
        integrate(reduced, None, None, 8 * H, H, restart=saved, progress=False)
