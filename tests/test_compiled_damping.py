"""The compiled step loop with Kelvin-Voigt damping against the Python loop.

The damping force f_d(e, e') enters the residual, its position Jacobian the tangent (not
symmetric: band LU in both loops) and T^T C T the iteration matrix as gamma h D (the
energy-conserving scheme: f_d at the midpoint with the mean velocity, K_d / 2 + C / h in its
tangent). As in tests/test_compiled_loop.py the states agree to round-off, the counts exactly.
"""

import numpy as np
import pytest

from ancf_fem.model.loads.damping import KelvinVoigt
from ancf_fem.solvers import EnergyConserving, integrate

from test_compiled_loop import assert_same_run, beam_pendulum, both_loops, cable_pendulum, spun_beam
from test_compiled_multipliers import assert_same_multipliers, kept_pin_cable

ALPHA = 1e-3  # s: a damping ratio alpha omega / 2 of 0.5 at omega = 1e3 rad/s


def damped(reduced):
    """``reduced`` with Kelvin-Voigt damping of its first body."""
    reduced.system.add_damping(KelvinVoigt(reduced.system.bodies[0], ALPHA))
    return reduced


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_damped_cable_pendulum_same_in_both_loops(newton):
    reduced = damped(cable_pendulum())
    model, why = reduced.compiled_model()
    assert why == "" and model.damping and not model.symmetric
    compiled, python = both_loops(reduced, t_end=0.06, h=2e-3, newton=newton)
    assert_same_run(compiled, python)
    undamped = integrate(cable_pendulum(), *cable_pendulum().initial_state(), 0.06, 2e-3,
                         newton=newton, progress=False)
    assert np.abs(compiled.q[-1] - undamped.q[-1]).max() > 1e-6  # the damping acted


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_damped_beam_energy_conserving_same_in_both_loops(newton):
    compiled, python = both_loops(damped(beam_pendulum()), t_end=0.02, h=2e-3,
                                  scheme=EnergyConserving(), newton=newton)
    assert_same_run(compiled, python)


def test_damped_spun_beam_takes_the_prescribed_velocity():
    """e' = T q' + g'(t): the drive's velocity enters the damping force."""
    compiled, python = both_loops(damped(spun_beam()), t_end=0.04, h=2e-3)
    assert_same_run(compiled, python)


def test_damping_with_multipliers_same_in_both_loops():
    reduced = damped(kept_pin_cable())
    compiled, python = both_loops(reduced, t_end=0.04, h=2e-3, newton="modified")
    assert_same_run(compiled, python)
    assert_same_multipliers(reduced, compiled, python)


def test_a_damping_component_of_the_users_own_runs_in_python():
    class Viscous(KelvinVoigt):
        """A subclass could redefine the force: not trusted to be the compiled one."""

    reduced = cable_pendulum()
    reduced.system.add_damping(Viscous(reduced.system.bodies[0], ALPHA))
    model, why = reduced.compiled_model()
    assert model is None and "Viscous has no compiled kernel" in why
    result = integrate(reduced, *reduced.initial_state(), 4e-3, 2e-3, progress=False)
    assert result.loop == "python" and result.success


def test_damping_added_after_a_run_is_taken():
    reduced = cable_pendulum()
    q0, v0 = reduced.initial_state()
    undamped = integrate(reduced, q0, v0, 0.02, 2e-3, progress=False)
    damped(reduced)  # the compiled model is built again
    compiled, python = both_loops(reduced, t_end=0.02, h=2e-3)
    assert_same_run(compiled, python)
    assert np.abs(compiled.q[-1] - undamped.q[-1]).max() > 1e-8
