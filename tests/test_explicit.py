"""Tests of the explicit integrators in Cholesky coordinates (ancf_fem/solvers/explicit.py).

Tolerances. The solvers keep the local error of each step below rtol (relative,
in their weighted norm; atol defaults to rtol times the scales of y and y').
Along a flow without dissipation the local errors add up, so the global error
is at most about n_steps * rtol * amplitude; DOP853 (whose error estimate is
of a lower order than the solution) stays far below that, at about rtol per
period of the fastest component. The numbers each test rests on were measured
and are quoted next to its bound.
"""

from functools import lru_cache

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from ancf_fem.errors import InadmissibleStateError
from ancf_fem.solvers.explicit import integrate_explicit
from ancf_fem.studies.scenes import pendulum
from dynamics_problems import Oscillator, Pendulum, Wall


class CoupledDuffing:
    """Two masses with a full SPD mass matrix, linear springs and a quartic coupling.

    V(q) = q^T K q / 2 + beta (q_1 - q_2)^4 / 4, R = dV/dq (conservative, no
    damping). It has ``residual``, the optional protocol method of the
    explicit integrators.
    """

    n_coordinates, n_constraints = 2, 0
    M = np.array([[2.0, 0.6], [0.6, 1.0]])
    K = np.array([[4.0, -1.0], [-1.0, 3.0]])
    beta = 1.0
    q0, v0 = np.array([1.0, -0.5]), np.array([0.0, 0.3])
    #: 2 pi / omega of the fastest linearized mode at q0 (omega = 4.79 rad/s)
    period = 1.3123

    def mass_matrix(self):
        return sp.csr_matrix(self.M)

    def residual(self, q, v, t):
        return self.K @ q + self.beta * (q[0] - q[1]) ** 3 * np.array([1.0, -1.0])

    def forces(self, q, v, t):
        coupling = 3 * self.beta * (q[0] - q[1]) ** 2 * np.array([[1.0, -1.0], [-1.0, 1.0]])
        return self.residual(q, v, t), sp.csr_matrix(self.K + coupling), None

    def energies(self, q, v, t):
        return {"kinetic": 0.5 * v @ self.M @ v,
                "strain": 0.5 * q @ self.K @ q + 0.25 * self.beta * (q[0] - q[1]) ** 4}


DUFFING = CoupledDuffing()
DUFFING_END = 5.0  # 3.8 periods of the fast mode


@lru_cache
def duffing_reference():
    """(q, v) of M q'' = -R(q) in the original coordinates: DOP853 with a dense solve, 1e-13."""
    def rhs(t, z):
        R = DUFFING.residual(z[:2], z[2:], t)
        return np.concatenate([z[2:], -np.linalg.solve(DUFFING.M, R)])
    return solve_ivp(rhs, (0.0, DUFFING_END), np.concatenate([DUFFING.q0, DUFFING.v0]),
                     method="DOP853", rtol=1e-13, atol=1e-13, dense_output=True).sol


@lru_cache
def duffing_run(method, rtol):
    return integrate_explicit(DUFFING, DUFFING.q0, DUFFING.v0, DUFFING_END, method=method,
                              rtol=rtol, progress=False)


def duffing_error(method, rtol):
    """max |q - q_ref| over the stored states."""
    result = duffing_run(method, rtol)
    return np.abs(result.q - duffing_reference()(result.t)[:2].T).max()


def energy_drift(result):
    """max_t |E(t) - E(0)| / |E(0)| of the total energy."""
    energy = sum(result.energies.values())
    return np.abs(energy - energy[0]).max() / abs(energy[0])


# The transformation and the accuracy ------------------------------------------------------

def test_cholesky_coordinates_match_the_original_equations():
    """A full mass matrix: y = L^T q integrated with the identity mass matrix (Shabana (2023), eq. 12)
    gives the motion of M q'' = -R(q) integrated directly. DOP853's error is about rtol per
    fast period (measured 4.4e-8 = 1.2 rtol per period at rtol 1e-8 over 3.8 periods); a
    wrong transform (L instead of L^T, or M dropped) is off by O(0.1)."""
    rtol = 1e-8
    result = duffing_run("DOP853", rtol)
    assert result.success and result.t[-1] == DUFFING_END
    assert duffing_error("DOP853", rtol) < 3 * rtol * DUFFING_END / DUFFING.period
    # velocities: measured 1.9e-7 = 0.6 rtol max|v| per period (max|v| = 3.2)
    v_error = np.abs(result.v - duffing_reference()(result.t)[2:].T).max()
    assert v_error < 3 * rtol * DUFFING_END / DUFFING.period * 3.2


def test_linear_oscillator_matches_the_exact_solution():
    """Two uncoupled oscillators (1 and 3.3 Hz) over 10 s, 33 periods of the fast one.
    DOP853: measured 3.3e-7 at rtol 1e-8 (1.0 rtol per fast period, the same ratio from
    rtol 1e-4 to 1e-12); adams: 4.9e-6 with 1747 steps, 0.28 of n_steps rtol max|q0|."""
    oscillator = Oscillator([2 * np.pi, 2 * np.pi * 3.3])
    q0, v0, t_end, rtol = np.array([1.0, 0.5]), np.array([0.0, 1.0]), 10.0, 1e-8
    for method in ("DOP853", "adams"):
        result = integrate_explicit(oscillator, q0, v0, t_end, method=method, rtol=rtol,
                                    progress=False)
        error = np.abs(result.q - oscillator.exact(q0, v0, result.t)).max()
        bound = (2 * rtol * 3.3 * t_end if method == "DOP853"
                 else result.n_steps * rtol * np.abs(q0).max())
        assert error < bound, (method, error, bound)


@pytest.mark.parametrize("method", ["DOP853", "adams"])
def test_errors_fall_with_rtol(method):
    """Global errors proportional to rtol: 1e4 times smaller for 1e4 times smaller rtol.
    Measured ratios between rtol 1e-6 and 1e-10: 2.2e4 (DOP853, 8.0e-6 to 3.6e-10) and
    1.1e4 (adams, 7.1e-5 to 6.7e-9). The adams error per rtol is not constant (30 to 71
    here; 490 and 4600 on the oscillator of the test above at rtol 1e-8 and 1e-10), so 1e3
    is asserted."""
    assert duffing_error(method, 1e-6) > 1e3 * duffing_error(method, 1e-10)


@pytest.mark.parametrize("method", ["DOP853", "adams"])
@pytest.mark.parametrize("rtol", [1e-6, 1e-10])
def test_energy_of_a_conservative_problem_is_kept_to_the_tolerance(method, rtol):
    """The energy error is accumulated local error: at most n_steps rtol E(0). Measured
    |dE| / E(0) = 7.8e-6 (24 steps) and 2.5e-10 (74 steps) for DOP853, 5.7e-5 (170 steps)
    and 5.3e-9 (385 steps) for adams: 0.03 to 0.34 of the bound."""
    result = duffing_run(method, rtol)
    assert energy_drift(result) < result.n_steps * rtol


def test_adams_keeps_the_amplitude_of_a_high_frequency_component():
    """Seed 6.9: oscillations excited by the initial conditions must not die out. A fast
    component (omega = 50, amplitude 0.01) beside a slow one (omega = 1) over one slow period
    (50 fast periods). Its amplitude sqrt(q^2 + (v / omega)^2) is an invariant of the exact
    flow; VODE's Adams changes it only by its accumulated error, which falls with the
    tolerance (measured relative changes -8.9e-3, -1.0e-4 and +1.3e-6 at rtol 1e-6, 1e-8
    and 1e-10), unlike the fixed damping of a dissipative scheme at a given step."""
    omega, amplitude = 50.0, 0.01
    oscillator = Oscillator([1.0, omega])
    changes = []
    for rtol in (1e-6, 1e-8):
        result = integrate_explicit(oscillator, [1.0, amplitude], [0.0, 0.0], 2 * np.pi,
                                    method="adams", rtol=rtol, progress=False)
        fast = np.hypot(result.q[:, 1], result.v[:, 1] / omega) / amplitude
        changes.append(np.abs(fast - 1).max())
    assert changes[1] < 2e-4
    assert changes[0] > 30 * changes[1]


# A real model -----------------------------------------------------------------------------

def test_flexible_pendulum_dop853_and_adams_agree():
    """The pendulum scene on 2 elements (33 coordinates, the pin eliminated)
    over 0.05 s at rtol 1e-8. The thickness modes (7.5e3 rad/s) limit DOP853's step (74
    steps, 26 rejected); stages of its first attempts reach det F <= 0 (2 refused states),
    which only shortens them. Measured: max |q_DOP853 - q_adams| = 5.2e-7 to 9.3e-7 max|q|
    (0.08-0.17 of n_steps rtol max|q| with adams' 546-742 steps: the step counts change with
    the round-off of the forces), tip positions within 4.9e-11 to 2.0e-10 L, energy errors
    4.6e-13 (DOP853) and 1.6e-11 to 2.1e-11 (adams) m g L / 2. The tip is the free node's
    position, coordinates of q, so the bound on q covers it; no tighter bound follows from the
    tolerances, so the tips' agreement is reported here, not asserted."""
    beam, reduced = pendulum.build(2)
    q0, v0 = reduced.initial_state()
    rtol, runs = 1e-8, {}
    for method in ("DOP853", "adams"):
        result = integrate_explicit(reduced, q0, v0, 0.05, method=method, rtol=rtol,
                                    progress=False)
        assert result.success, result.message
        assert result.tangent_evaluations == 0  # the model's residual, without tangents
        assert pendulum.energy_error(result) < 1e-10
        runs[method] = result
    dop853, adams = runs["DOP853"], runs["adams"]
    scale = np.abs(dop853.q[-1]).max()
    assert np.abs(dop853.q[-1] - adams.q[-1]).max() < adams.n_steps * rtol * scale
    tip = pendulum.tip_positions(beam, reduced, dop853)[-1]
    assert tip[1] < -0.01  # it fell: measured -0.013 m (a rigid rod: -3 g t^2 / 4 = -0.018 m)


# Failures and bad input -------------------------------------------------------------------

class CountingWall(Wall):
    """The wall problem counting the states it refuses."""

    def __init__(self, k):
        super().__init__(k)
        self.refusals = 0

    def forces(self, q, v, t):
        try:
            return super().forces(q, v, t)
        except InadmissibleStateError:
            self.refusals += 1
            raise


@pytest.mark.parametrize("method", ["DOP853", "RK45", "adams"])
def test_a_motion_into_an_inadmissible_state_ends_the_run(method):
    """Without the wall's force (k = 0) the particle flies through q = 1 at t = 1: the
    step shrinks against the refused states until it is too small; the states up to there
    are kept (measured: the last one at 1 - 2.4e-15 with DOP853)."""
    result = integrate_explicit(Wall(k=0.0), [0.0], [1.0], 2.0, method=method, progress=False)
    assert not result.success
    assert "beyond the wall" in result.message and "refused" in result.message
    assert 1 - 1e-9 < result.t[-1] < 1 and np.all(result.q < 1)
    assert result.q.shape == result.v.shape == (result.t.size, 1)
    np.testing.assert_allclose(result.q[:, 0], result.t, atol=1e-12)


def test_refused_trial_states_only_shorten_the_step():
    """Thrown at the wall with v0 = 10, DOP853 tries steps that cross it (measured: 2
    refused states) and still follows the bounce; the energy error stays below
    n_steps rtol (measured 1.4e-8 with 63 steps)."""
    wall = CountingWall(k=1e-3)
    result = integrate_explicit(wall, [0.0], [10.0], 0.3, method="DOP853", progress=False)
    assert result.success and wall.refusals > 0
    assert result.v[-1, 0] < -9.9 and result.q.max() < 1
    assert energy_drift(result) < result.n_steps * 1e-8


class MassOnly:
    """A problem with a given mass matrix and no forces."""

    n_constraints = 0

    def __init__(self, M):
        self.M = sp.csr_matrix(M)
        self.n_coordinates = self.M.shape[0]

    def mass_matrix(self):
        return self.M

    def forces(self, q, v, t):
        return np.zeros(self.n_coordinates), sp.csr_matrix(self.M.shape), None

    def energies(self, q, v, t):
        return {"kinetic": 0.5 * v @ (self.M @ v)}


@pytest.mark.parametrize("M, match", [
    ([[1.0, 0.0], [0.0, -1.0]], "positive definite"),
    ([[1.0, 0.0], [0.0, 0.0]], "positive definite"),
    ([[1.0, 0.5], [0.0, 1.0]], "symmetric"),
])
def test_a_mass_matrix_that_is_not_spd_is_refused(M, match):
    with pytest.raises(ValueError, match=f"problem.mass_matrix: expected a {match}"):
        integrate_explicit(MassOnly(M), [0.0, 0.0], [1.0, 0.0], 1.0, progress=False)


def test_constraints_kept_with_multipliers_are_refused():
    q0, v0 = Pendulum().state(0.3, 0.0)
    with pytest.raises(ValueError, match="problem: expected every constraint eliminated .* "
                                         "got 1 rows kept with multipliers; .*implicit"):
        integrate_explicit(Pendulum(), q0, v0, 1.0, progress=False)


def test_an_inadmissible_q0_is_refused():
    with pytest.raises(ValueError, match="q0: expected an admissible state, got one the "
                                         "problem refuses: q = 1.5 is beyond the wall"):
        integrate_explicit(Wall(), [1.5], [0.0], 1.0, progress=False)


OSCILLATOR = Oscillator([1.0, 3.0])


@pytest.mark.parametrize("kwargs, error, match", [
    ({"method": "LSODA"}, ValueError, r"method: expected one of \('DOP853', 'RK45', 'adams'\)"),
    ({"method": "bdf"}, ValueError, "method: expected one of"),
    ({"rtol": 0.0}, ValueError, "rtol: expected a finite number in"),
    ({"rtol": 1e-16}, ValueError, "rtol: expected a finite number in"),
    ({"rtol": 2.0}, ValueError, "rtol: expected a finite number in"),
    ({"rtol": "1e-8"}, TypeError, "rtol: expected a real number"),
    ({"atol": -1.0}, ValueError, "atol: expected a finite number in"),
    ({"atol": [1e-8, 1e-8]}, ValueError, r"atol: expected shape \(4,\)"),
    ({"atol": [1e-8, 1e-8, 0.0, 1e-8]}, ValueError, "atol: expected positive entries"),
    ({"max_step": 0.0}, ValueError, "max_step: expected a finite number"),
    ({"store_every": 0}, ValueError, "store_every: expected an integer >= 1"),
    ({"callback": 3}, TypeError, "callback: expected a callable"),
    ({"progress": "yes"}, TypeError, "progress: expected True or False"),
    ({"t0": 2.0}, ValueError, "t_end: expected a finite number > t0"),
    ({"q0": [1.0]}, ValueError, r"q0: expected shape \(2,\)"),
    ({"v0": [np.nan, 0.0]}, ValueError, "v0: expected finite entries"),
])
def test_bad_arguments_are_named(kwargs, error, match):
    arguments = {"q0": [1.0, 0.0], "v0": [0.0, 1.0], "progress": False} | kwargs
    with pytest.raises(error, match=match):
        integrate_explicit(OSCILLATOR, t_end=1.0, **arguments)


def test_a_problem_without_the_protocol_is_refused():
    with pytest.raises(TypeError, match="problem: expected a DynamicProblem, got object"):
        integrate_explicit(object(), [0.0], [0.0], 1.0, progress=False)


# The result -------------------------------------------------------------------------------

@pytest.mark.parametrize("method, stages", [("DOP853", 12), ("RK45", 6)])
def test_result_fields_and_counts(method, stages):
    """store_every = 3 from t0 = 0.5: the first state, every third step and the last one."""
    seen = []

    def callback(t, q, v):
        seen.append((t, q.copy(), v.copy()))
        q[:] = np.nan  # a copy: the result keeps its own

    result = integrate_explicit(DUFFING, DUFFING.q0, DUFFING.v0, 3.0, t0=0.5, method=method,
                                store_every=3, callback=callback, progress=False)
    n, stored = result.n_steps, result.t.size
    assert result.success and result.message == "the run reached t_end"
    assert result.t[0] == 0.5 and result.t[-1] == 3.0 and np.all(np.diff(result.t) > 0)
    assert stored == 1 + n // 3 + (n % 3 != 0)
    assert result.q.shape == result.v.shape == result.a.shape == (stored, 2)
    assert result.multipliers.shape == (stored, 0)
    assert np.all(result.constraint_residual == 0) and result.constraint_residual.shape == (stored,)
    assert np.all(result.velocity_residual == 0) and result.velocity_residual.shape == (stored,)
    assert set(result.energies) == {"kinetic", "strain"}
    assert all(values.shape == (stored,) for values in result.energies.values())
    np.testing.assert_array_equal(result.q[0], DUFFING.q0)
    # a = q'' = -M^{-1} R at the stored states
    R = np.array([DUFFING.residual(q, v, t) for t, q, v in zip(result.t, result.q, result.v)])
    np.testing.assert_allclose(result.a, -np.linalg.solve(DUFFING.M, R.T).T, rtol=1e-12,
                               atol=1e-12)
    # one call for the check of q0, two for scipy's start (f0 and the first step's choice),
    # `stages` per attempt, one per stored state (its accelerations)
    assert result.rejected_steps > 0  # measured 9 (DOP853) and 5 (RK45)
    assert result.force_evaluations == 3 + stages * (n + result.rejected_steps) + stored
    assert result.tangent_evaluations == 0  # the problem has residual()
    assert (result.newton_iterations, result.factorizations) == (0, 1)
    assert result.seconds > 0
    assert [t for t, _, _ in seen] == list(result.t)
    np.testing.assert_array_equal(np.array([q for _, q, _ in seen]), result.q)
    np.testing.assert_array_equal(np.array([v for _, _, v in seen]), result.v)


def test_adams_stores_every_step_and_ends_at_t_end():
    """VODE's last step passes t_end; the state there is interpolated within that step."""
    result = integrate_explicit(OSCILLATOR, [1.0, 0.5], [0.0, 1.0], 3.0, method="adams",
                                max_step=0.05, progress=True)
    assert result.success and result.t[-1] == 3.0
    assert result.t.size == result.n_steps + 1
    assert np.diff(result.t).max() <= 0.05 * (1 + 1e-12)
    # the oscillator has no residual(): its forces() computes the tangents too
    assert result.tangent_evaluations == result.force_evaluations
    # measured 7.7e-7 with 105 steps: 0.73 of n_steps rtol max|q0|
    exact = OSCILLATOR.exact(np.array([1.0, 0.5]), np.array([0.0, 1.0]), result.t)
    assert np.abs(result.q - exact).max() < 2 * result.n_steps * 1e-8


def test_max_step_and_a_given_atol():
    """A scalar atol applies to every Cholesky component, as an array of it does."""
    runs = [integrate_explicit(OSCILLATOR, [1.0, 0.5], [0.0, 1.0], 3.0, max_step=0.1, atol=atol,
                               progress=False) for atol in (1e-10, np.full(4, 1e-10))]
    assert runs[0].success and runs[0].n_steps >= 30
    assert np.diff(runs[0].t).max() <= 0.1 * (1 + 1e-12)
    np.testing.assert_array_equal(runs[0].q, runs[1].q)
