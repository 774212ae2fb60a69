"""Tests of the generalized-alpha integrator on hand-written problems (tests/dynamics_problems.py).

Pendulum multiplier: with lambda defined by M q'' + R + C_q^T lambda = 0 and
C = x^2 + y^2 - L^2 (C_q^T = 2 q), the radial component of m q'' = -R - 2 lambda q
along e_r = q / L reads -m v^2 / L = m g cos(theta) - 2 lambda L (gravity R = (0, m g),
q . e_r = L, theta from the downward vertical), so lambda = m (v^2 / L + g cos theta) / (2 L).
"""

import os
from functools import lru_cache

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from ancf_fem.errors import InadmissibleStateError
from ancf_fem.solvers import Checkpoint, Scheme, integrate
from ancf_fem.solvers.scheme import iteration_matrix
from dynamics_problems import Oscillator, Pendulum, Shaker, Wall

PENDULUM = Pendulum(m=1.0, L=1.0, g=9.81)
THETA0, OMEGA0 = np.pi / 3, 2.0  # a swinging start: q''' != 0, so lambda has an O(h) transient


def orders(errors):
    """Observed orders log2(e_k / e_{k+1}) for step sizes halved each time."""
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


@lru_cache
def pendulum_reference(t_end):
    """theta(t), omega(t) of the pendulum ODE by DOP853 at rtol = atol = 1e-13 (dense)."""
    g_over_L = PENDULUM.g / PENDULUM.L
    return solve_ivp(lambda t, y: [y[1], -g_over_L * np.sin(y[0])], (0.0, t_end),
                     [THETA0, OMEGA0], method="DOP853", rtol=1e-13, atol=1e-13,
                     dense_output=True).sol


@lru_cache
def pendulum_run(rho_inf, n_steps, t_end=2.0):
    q0, v0 = PENDULUM.state(THETA0, OMEGA0)
    return integrate(PENDULUM, q0, v0, t_end, t_end / n_steps,
                     scheme=Scheme.generalized_alpha(rho_inf), progress=False)


def pendulum_errors(result, t_end=2.0):
    """(max position error, multiplier errors at the stored states) against the reference."""
    theta, omega = pendulum_reference(t_end)(result.t)
    exact_q = PENDULUM.L * np.c_[np.sin(theta), -np.cos(theta)]
    exact_lam = PENDULUM.rod_multiplier(theta, omega)
    return np.abs(result.q - exact_q).max(), np.abs(result.multipliers[:, 0] - exact_lam)


def amplification(scheme, h, omega):
    """One-step map of (q, v, a) for q'' + omega^2 q = 0, the step solved in closed form."""
    am, af, beta, gamma = scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma
    columns = []
    for q, v, a in np.eye(3):
        qdd = -omega**2 * q
        c = h * h * beta * (1 - af) / (1 - am)  # dq_{n+1} / dq''_{n+1}
        q1 = (q + h * v + h * h * ((0.5 - beta) * a + beta * (af * qdd - am * a) / (1 - am))
              ) / (1 + c * omega**2)
        a1 = ((1 - af) * (-omega**2 * q1) + af * qdd - am * a) / (1 - am)
        columns.append([q1, v + h * ((1 - gamma) * a + gamma * a1), a1])
    return np.array(columns).T


# --- schemes ------------------------------------------------------------------------------

def test_scheme_parameters():
    assert Scheme.newmark() == Scheme(0.0, 0.0, 0.25, 0.5)
    hht = Scheme.hht(0.1)
    assert (hht.alpha_m, hht.alpha_f) == (0.0, 0.1)
    assert hht.gamma == pytest.approx(0.6) and hht.beta == pytest.approx(1.1**2 / 4)
    # rho_inf = 1 is the trapezoidal rule (a_m = a_f = 1/2), rho_inf = 0.5 the textbook values
    assert Scheme.generalized_alpha(1.0) == Scheme(0.5, 0.5, 0.25, 0.5)
    ga = Scheme.generalized_alpha(0.5)
    assert ga.alpha_m == pytest.approx(0.0) and ga.alpha_f == pytest.approx(1 / 3)
    assert ga.gamma == pytest.approx(5 / 6) and ga.beta == pytest.approx(4 / 9)


@pytest.mark.parametrize("make, rho", [
    (lambda: Scheme.generalized_alpha(0.0), 0.0), (lambda: Scheme.generalized_alpha(0.5), 0.5),
    (lambda: Scheme.generalized_alpha(0.8), 0.8), (lambda: Scheme.generalized_alpha(1.0), 1.0),
    (lambda: Scheme.hht(0.1), 0.9 / 1.1), (lambda: Scheme.hht(1 / 3), 0.5),
    (lambda: Scheme.newmark(), 1.0)])
def test_spectral_radius_at_infinite_frequency(make, rho):
    # at h omega = 1e6 the eigenvalues sit within O(1 / (h omega)) of their limit (-rho_inf)
    radius = max(abs(np.linalg.eigvals(amplification(make(), 1.0, 1e6))))
    assert radius == pytest.approx(rho, abs=1e-3)


@pytest.mark.parametrize("call, kind, name", [
    (lambda: Scheme.generalized_alpha(1.5), ValueError, "rho_inf"),
    (lambda: Scheme.generalized_alpha("0.8"), TypeError, "rho_inf"),
    (lambda: Scheme.hht(0.5), ValueError, "alpha"),
    (lambda: Scheme.newmark(gamma=0.4), ValueError, "gamma"),
    (lambda: Scheme.newmark(beta=1 / 6), ValueError, "beta"),  # conditionally stable
    (lambda: Scheme(1.0, 0.5, 0.25, 0.5), ValueError, "alpha_m"),
    (lambda: Scheme(0.5, 0.5, 0.0, 0.5), ValueError, "beta")])
def test_scheme_rejects_bad_parameters(call, kind, name):
    with pytest.raises(kind, match=f"^{name}: expected"):
        call()


def test_newmark_average_acceleration_equals_rho_one_step_by_step():
    q0, v0 = PENDULUM.state(np.pi / 2, 0.0)
    runs = [integrate(PENDULUM, q0, v0, 0.5, 0.01, scheme=scheme, progress=False)
            for scheme in (Scheme.newmark(), Scheme.generalized_alpha(1.0))]
    # same equations; only the rounding of a = (q'' - a_m a) / (1 - a_m) with a_m = 1/2 differs
    for name in ("q", "v", "a", "multipliers"):
        np.testing.assert_allclose(getattr(runs[0], name), getattr(runs[1], name),
                                   rtol=1e-12, atol=1e-12)


def test_iteration_matrix_is_scaled_and_bounded():
    q, v = PENDULUM.state(THETA0, OMEGA0)
    M = PENDULUM.mass_matrix()
    _, K, D = PENDULUM.forces(q, v, 0.0)
    _, C_q = PENDULUM.constraints(q, 0.0)
    K = K + PENDULUM.constraint_hessian(q, np.array([3.0]), 0.0)
    scheme = Scheme.generalized_alpha(0.8)
    am, af, beta = scheme.alpha_m, scheme.alpha_f, scheme.beta
    scaled, unscaled = [], []
    for h in (1e-1, 1e-2, 1e-3):
        b_prime = (1 - am) / (beta * h * h * (1 - af))
        U = sp.bmat([[b_prime * M + K, C_q.T], [C_q, None]]).toarray()  # D = 0 here
        S = iteration_matrix(scheme, h, M, K, D, C_q).toarray()
        # dynamic rows times beta h^2; unknowns (dq, beta h^2 dlambda): lambda column / beta h^2
        left, right = np.diag([beta * h * h] * 2 + [1.0]), np.diag([1.0] * 2 + [1 / (beta * h * h)])
        np.testing.assert_allclose(S, left @ U @ right, rtol=1e-13, atol=1e-13)
        scaled.append(np.linalg.cond(S))
        unscaled.append(np.linalg.cond(U))
    # measured: scaled 2.22, 2.24, 2.24; unscaled 3.9e4, 3.8e8, 3.8e12 (h^-4)
    assert max(scaled) < 1.1 * min(scaled)
    np.testing.assert_allclose(np.log10(np.array(unscaled[1:]) / unscaled[:-1]), 4.0, atol=0.05)


# --- linear oscillator ---------------------------------------------------------------------

@pytest.mark.parametrize("rho", [1.0, 0.8, 0.5])
def test_oscillator_positions_converge_at_second_order(rho):
    osc, q0, v0 = Oscillator([2 * np.pi]), np.array([1.0]), np.array([0.5])
    errors = []
    for n_steps in (20, 40, 80, 160):
        result = integrate(osc, q0, v0, 1.0, 1.0 / n_steps,
                           scheme=Scheme.generalized_alpha(rho), progress=False)
        errors.append(np.abs(result.q - osc.exact(q0, v0, result.t)).max())
    # measured orders 1.975 ... 1.998 (h omega = 0.31 ... 0.04, the asymptotic range)
    np.testing.assert_allclose(orders(errors), 2.0, atol=0.1)


# full: one LU per iteration; modified: the first step's, the last step's (its size is the
# rest 1 - t, which differs from 0.05 by rounding) and the start matrix
@pytest.mark.parametrize("newton, factorizations", [("full", 40 + 1), ("modified", 3)])
def test_oscillator_counts_are_honest(newton, factorizations):
    result = integrate(Oscillator([2 * np.pi]), [1.0], [0.0], 1.0, 0.05, newton=newton,
                       progress=False)
    # linear: the first Newton solve is exact, the second one confirms it (increment test)
    assert result.success and result.n_steps == 20 and result.rejected_steps == 0
    assert result.newton_iterations == 40
    assert result.force_evaluations == result.tangent_evaluations == 3 * 20 + 1  # + the start
    assert result.factorizations == factorizations


def test_rho_one_conserves_the_energy_of_a_linear_system():
    osc = Oscillator([2 * np.pi, 3.0])
    result = integrate(osc, [1.0, -0.5], [0.5, 2.0], 10.0, 0.02,
                       scheme=Scheme.generalized_alpha(1.0), progress=False)
    energy = result.energies["kinetic"] + result.energies["strain"]
    # the trapezoidal rule conserves a quadratic energy exactly; 500 steps of round-off
    # leave about 1e-14 (measured 1.6e-15 relative)
    assert result.n_steps == 500
    assert np.abs(energy / energy[0] - 1).max() < 1e-12
    damped = integrate(osc, [1.0, -0.5], [0.5, 2.0], 10.0, 0.02, progress=False)
    damped_energy = damped.energies["kinetic"] + damped.energies["strain"]
    # rho_inf = 0.8 dissipates, little at h omega <= 0.13: measured loss 1.5e-4
    assert damped_energy[-1] < (1 - 1e-5) * energy[0]


@pytest.mark.parametrize("rho", [0.8, 0.5])
def test_high_frequency_amplitude_decays_by_rho_inf_per_step(rho):
    omega, h = 1e4, 1.0  # h omega = 1e4
    scheme = Scheme.generalized_alpha(rho)
    result = integrate(Oscillator([omega]), [1.0], [0.0], 400.0, h, scheme=scheme,
                       progress=False)
    amplitude = np.sqrt(2 * (result.energies["kinetic"] + result.energies["strain"]))
    ratio = (amplitude[400] / amplitude[200]) ** (1 / 200)
    radius = max(abs(np.linalg.eigvals(amplification(scheme, h, omega))))
    # the three eigenvalues nearly coincide at -rho_inf, so the amplitude carries a slowly
    # varying polynomial factor (2^(2/200) = 1.007 for a triple root): measured ratios
    # 0.8021 (radius 0.8017) and 0.4989 (radius 0.5017)
    assert ratio == pytest.approx(radius, rel=0.01)
    assert radius == pytest.approx(rho, rel=0.005)
    undamped = integrate(Oscillator([omega]), [1.0], [0.0], 20.0, h,
                         scheme=Scheme.generalized_alpha(1.0), progress=False)
    amplitude = np.sqrt(2 * (undamped.energies["kinetic"] + undamped.energies["strain"]))
    np.testing.assert_allclose(amplitude, amplitude[0], rtol=1e-12)


# --- pendulum ------------------------------------------------------------------------------

PENDULUM_STEPS = (100, 200, 400)


def test_pendulum_constraint_holds_after_every_step():
    for n_steps in PENDULUM_STEPS:
        result = pendulum_run(0.8, n_steps)
        assert result.success and result.t.size == n_steps + 1
        # Newton stops at |C| <= 1e-10 ||C_q|| L and converges quadratically: measured 3e-16
        assert result.constraint_residual.max() < 1e-10 * PENDULUM.L**2
        # the velocity constraint is not enforced (index 3): its drift is O(h^2), measured
        # 6.7e-3, 1.7e-3, 4.3e-4 (speeds up to 3.4)
        assert 0 < result.velocity_residual.max() < 1e-2 * (100 / n_steps) ** 2


def test_pendulum_positions_converge_at_second_order():
    errors = [pendulum_errors(pendulum_run(0.8, n))[0] for n in PENDULUM_STEPS]
    # measured 6.7e-3, 1.7e-3, 4.2e-4: orders 1.998, 1.999 (DOP853 reference, error ~1e-12)
    np.testing.assert_allclose(orders(errors), 2.0, atol=0.1)


def test_pendulum_multipliers_converge_after_the_transient():
    first, late = [], []
    for n_steps in PENDULUM_STEPS:
        result = pendulum_run(0.8, n_steps)
        errors = pendulum_errors(result)[1]
        first.append(errors[1])
        late.append(errors[result.t >= 1.0].max())  # after 50+ steps: 0.8^50 = 1e-5
    # a_0 = q''_0 gives an O(h) error in the first multipliers (measured 0.17, 0.087,
    # 0.044: orders 0.95, 0.98)
    np.testing.assert_allclose(orders(first), 1.0, atol=0.1)
    # ... which decays like rho_inf^n, leaving the O(h^2) error (measured 4.5e-2, 1.1e-2,
    # 2.8e-3 on t >= 1: orders 1.997, 1.999)
    np.testing.assert_allclose(orders(late), 2.0, atol=0.1)


def test_pendulum_multiplier_is_the_rod_force_of_the_state():
    result = pendulum_run(0.8, 400)
    x, y = result.q.T
    speed2 = np.sum(result.v**2, axis=1)
    rod = PENDULUM.m * (speed2 / PENDULUM.L + PENDULUM.g * (-y / PENDULUM.L)) / (2 * PENDULUM.L)
    late = result.t >= 1.0
    # both sides are O(h^2) accurate after the transient: measured max difference 9.1e-4
    # against lambda up to 11.8 (h = 0.005)
    np.testing.assert_allclose(result.multipliers[late, 0], rod[late], atol=5e-3)


def test_pendulum_energy_with_rho_one():
    q0, v0 = PENDULUM.state(np.pi / 2, 0.0)  # from rest: the multiplier error starts O(h^2)
    drift = []
    for h in (0.02, 0.01):
        result = integrate(PENDULUM, q0, v0, 2.0, h, scheme=Scheme.generalized_alpha(1.0),
                           progress=False)
        energy = result.energies["kinetic"] + result.energies["gravity"]
        drift.append(np.abs(energy - energy[0]).max() / (PENDULUM.m * PENDULUM.g * PENDULUM.L))
    # over most of a period (2.37 s): the trapezoidal rule keeps the energy of this
    # nonlinear constrained system to O(h^2): measured 3.1e-3 and 7.5e-4 of m g L (order 2.07).
    # Not longer: the undamped multiplier mode of rho_inf = 1 (next test) grows until, after
    # about a period, it ruins the motion (at h = 0.02, t = 7: energy error 2e5 m g L)
    assert drift[1] < 1e-3
    assert orders(drift)[0] == pytest.approx(2.0, abs=0.2)


def test_rho_one_leaves_the_multiplier_error_undamped():
    # index 3 with rho_inf = 1: the multiplier error has a double root at -1 and grows
    # linearly with the step count (e_n ~ n e_1), whereas rho_inf = 0.8 damps it
    errors = {rho: pendulum_errors(pendulum_run(rho, 200, 1.0), 1.0)[1] for rho in (1.0, 0.8)}
    growth = errors[1.0][[10, 20, 40]] / errors[1.0][1]
    np.testing.assert_allclose(growth, [10, 20, 40], rtol=0.1)  # measured 10.2, 20.4, 41.0
    assert errors[0.8][100:].max() < errors[0.8][1] / 10  # measured 0.0017 vs 0.044


def test_rheonomic_constraint_converges_at_second_order():
    shaker = Shaker(k=4.0, A=0.1, W=3.0)
    q0, v0 = shaker.start(0.2, -0.1)
    position, multiplier = [], []
    for n_steps in (50, 100, 200, 400):
        result = integrate(shaker, q0, v0, 5.0, 5.0 / n_steps, progress=False)
        exact_q, exact_lam = shaker.exact(0.2, -0.1, result.t)
        assert result.constraint_residual.max() < 1e-10 * shaker.A
        position.append(np.abs(result.q - exact_q).max())
        late = result.t >= 2.5  # after the O(h) start-up transient of lambda
        multiplier.append(np.abs(result.multipliers[late, 0] - exact_lam[late]).max())
    # the forces and C hold at t_{n+1} (a time lag would give first order): measured
    # position errors 1.2e-2 ... 1.8e-4, orders 1.980, 1.997, 1.999; multiplier errors
    # 5.7e-2 ... 8.7e-4, orders 2.03, 1.998, 1.999 (with 50 steps the start-up transient
    # is still visible at t = 2.5, 25 steps: left out)
    np.testing.assert_allclose(orders(position), 2.0, atol=0.1)
    np.testing.assert_allclose(orders(multiplier[1:]), 2.0, atol=0.1)


# --- step control --------------------------------------------------------------------------

def test_adaptive_steps_recover_from_inadmissible_states():
    wall = Wall(k=0.01)
    result = integrate(wall, [0.0], [2.0], 1.0, 0.1, adaptive=True, progress=False)
    assert result.success and result.t[-1] == 1.0
    assert result.rejected_steps > 0 and result.n_steps > 10
    assert np.diff(result.t).min() < 0.1 / 4 and result.q.max() < 1.0
    assert result.v[-1, 0] < 0  # it bounced off the wall


def test_failed_step_without_adaptive_ends_cleanly():
    result = integrate(Wall(k=0.01), [0.0], [2.0], 1.0, 0.1, progress=False)
    assert not result.success and result.rejected_steps == 1
    assert "inadmissible state" in result.message and "adaptive" in result.message
    assert result.t[-1] < 1.0 and result.t.size == result.n_steps + 1


def test_min_step_stops_the_halving():
    result = integrate(Wall(k=0.01), [0.0], [2.0], 1.0, 0.1, adaptive=True, min_step=0.05,
                       progress=False)
    assert not result.success and "min_step" in result.message


def test_last_step_ends_exactly_at_t_end():
    result = integrate(Oscillator([1.0]), [1.0], [0.0], 1.0, 0.3, progress=False)
    np.testing.assert_allclose(np.diff(result.t), [0.3, 0.3, 0.3, 0.1])
    assert result.t[-1] == 1.0
    later = integrate(Oscillator([1.0]), [1.0], [0.0], 6.0, 0.3, t0=5.0, progress=False)
    assert later.t[0] == 5.0 and later.t[-1] == 6.0
    np.testing.assert_allclose(later.q, result.q, rtol=1e-12, atol=1e-14)  # autonomous


# --- storage, callback, checkpoints --------------------------------------------------------

def test_callback_sees_every_stored_state():
    seen = []
    result = integrate(Oscillator([1.0]), [1.0], [0.0], 1.0, 0.1, store_every=3,
                       callback=lambda t, q, v: seen.append((t, q, v)), progress=False)
    np.testing.assert_allclose(result.t, [0.0, 0.3, 0.6, 0.9, 1.0])
    assert [t for t, _, _ in seen] == list(result.t)
    np.testing.assert_array_equal(np.array([q for _, q, _ in seen]), result.q)
    np.testing.assert_array_equal(np.array([v for _, _, v in seen]), result.v)


def test_progress_false_prints_nothing(capsys):
    integrate(Oscillator([1.0]), [1.0], [0.0], 1.0, 0.1, progress=False)
    assert capsys.readouterr() == ("", "")


def pendulum_start():
    return PENDULUM.state(THETA0, OMEGA0)


def test_restart_gives_the_same_states(tmp_path):
    q0, v0 = pendulum_start()
    h = 1 / 64  # dyadic: t = 0.5 is reached exactly, as in the uninterrupted run
    full = integrate(PENDULUM, q0, v0, 1.0, h, progress=False)
    path = tmp_path / "run.npz"
    first = integrate(PENDULUM, q0, v0, 0.5, h, checkpoint=path, progress=False)
    assert os.listdir(tmp_path) == ["run.npz"]  # no temporary file left behind
    second = integrate(PENDULUM, None, None, 1.0, h, restart=path, progress=False)
    assert first.t[-1] == second.t[0] == 0.5
    for name in ("t", "q", "v", "a", "multipliers"):
        joined = np.concatenate([getattr(first, name), getattr(second, name)[1:]])
        np.testing.assert_array_equal(joined, getattr(full, name))
    saved = Checkpoint.load(path)
    assert saved.scheme == (Scheme.generalized_alpha(0.8).alpha_m,
                            Scheme.generalized_alpha(0.8).alpha_f,
                            Scheme.generalized_alpha(0.8).beta,
                            Scheme.generalized_alpha(0.8).gamma)
    assert saved.t == 0.5 and saved.index == 32
    np.testing.assert_array_equal(saved.qdd, first.a[-1])


def test_checkpoint_of_an_interrupted_adaptive_run(tmp_path):
    wall, path = Wall(k=0.01), tmp_path / "wall.npz"
    full = integrate(wall, [0.0], [2.0], 1.0, 0.1, adaptive=True, progress=False)

    def crash(t, q, v):
        if t > 0.6:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        integrate(wall, [0.0], [2.0], 1.0, 0.1, adaptive=True, callback=crash,
                  checkpoint=path, checkpoint_every=5, progress=False)
    saved = Checkpoint.load(path)
    # written when the interrupt propagated: the last accepted state, the one whose callback
    # raised (after step 12; the periodic checkpoint of step 10 is overwritten)
    assert saved.t > 0.6 and full.t[saved.index] == saved.t
    resumed = integrate(wall, None, None, 1.0, 0.1, adaptive=True, restart=saved,
                        progress=False)
    start = np.flatnonzero(full.t == saved.t)[0]  # the step control state was restored too
    np.testing.assert_array_equal(resumed.t, full.t[start:])
    np.testing.assert_array_equal(resumed.q, full.q[start:])


def test_restart_rejects_a_foreign_checkpoint(tmp_path):
    path = tmp_path / "osc.npz"
    integrate(Oscillator([1.0]), [1.0], [0.0], 0.2, 0.1, checkpoint=path, progress=False)
    with pytest.raises(ValueError, match="^restart: expected a checkpoint of a problem"):
        integrate(PENDULUM, None, None, 1.0, 0.1, restart=path, progress=False)
    with pytest.raises(ValueError, match="^scheme: expected the scheme of the checkpoint"):
        integrate(Oscillator([1.0]), None, None, 1.0, 0.1, restart=path,
                  scheme=Scheme.newmark(), progress=False)
    with pytest.raises(ValueError, match="^q0: expected None with restart"):
        integrate(Oscillator([1.0]), [1.0], None, 1.0, 0.1, restart=path, progress=False)
    with pytest.raises(ValueError, match="^t0: expected None or the checkpoint time"):
        integrate(Oscillator([1.0]), None, None, 1.0, 0.1, restart=path, t0=0.0, progress=False)
    np.savez(tmp_path / "other.npz", t=0.0)
    with pytest.raises(ValueError, match="^restart: expected a checkpoint file"):
        integrate(Oscillator([1.0]), None, None, 1.0, 0.1, restart=tmp_path / "other.npz",
                  progress=False)


# --- bad input -----------------------------------------------------------------------------

def test_inadmissible_start_names_q0():
    with pytest.raises(ValueError, match="^q0: expected an admissible state"):
        integrate(Wall(), [1.5], [0.0], 1.0, 0.1, progress=False)


def bad_q0():
    q0, v0 = pendulum_start()
    return {"q0": 1.01 * q0, "v0": v0}


def bad_v0():
    q0, v0 = pendulum_start()
    return {"q0": q0, "v0": v0 + 0.1 * q0}  # a radial velocity


@pytest.mark.parametrize("change, kind, match", [
    ({"h": 0.0}, ValueError, "^h: expected"),
    ({"h": "0.1"}, TypeError, "^h: expected"),
    ({"t_end": 0.0}, ValueError, "^t_end: expected"),
    ({"q0": [1.0, 0.0, 0.0]}, ValueError, r"^q0: expected shape \(2,\)"),
    ({"v0": [np.nan, 0.0]}, ValueError, "^v0: expected finite"),
    ({"scheme": "ga"}, TypeError, "^scheme: expected"),
    ({"store_every": 0}, ValueError, "^store_every: expected"),
    ({"tol": -1.0}, ValueError, "^tol: expected"),
    ({"callback": 3}, TypeError, "^callback: expected"),
    ({"checkpoint_every": 2, "checkpoint": None}, ValueError, "^checkpoint_every: expected"),
    ({"checkpoint": "/no/such/folder/c.npz"}, ValueError, "^checkpoint: expected"),
    ({"min_step": 1.0}, ValueError, "^min_step: expected"),
    (bad_q0(), ValueError, "^q0: expected coordinates that satisfy the constraints"),
    (bad_v0(), ValueError, r"^v0: expected velocities with C_q v0 \+ C_t = 0"),
    # the same constraint twice: splu finds an exactly zero pivot ...
    ({"problem": Pendulum(weights=(1.0, 1.0))}, ValueError, "^problem: .*rank deficient"),
    # ... but with the weight 1/3 the pivot is 6e-17: the condition estimate finds it
    ({"problem": Pendulum(weights=(1.0, 1 / 3))}, ValueError, "^problem: .*rank deficient"),
    ({"problem": object()}, TypeError, "^problem: expected a DynamicProblem"),
])
def test_bad_input_raises_before_any_output(tmp_path, change, kind, match):
    q0, v0 = pendulum_start()
    calls = []
    arguments = {"problem": PENDULUM, "q0": q0, "v0": v0, "t_end": 1.0, "h": 0.1,
                 "checkpoint": tmp_path / "c.npz", "callback": lambda *state: calls.append(state),
                 **change}
    problem, q0, v0, t_end, h = (arguments.pop(k) for k in ("problem", "q0", "v0", "t_end", "h"))
    with pytest.raises(kind, match=match):
        integrate(problem, q0, v0, t_end, h, progress=False, **arguments)
    assert calls == [] and os.listdir(tmp_path) == []


class CubicSpring(Oscillator):
    """q'' + q^3 = 0, a hardening spring: Newton needs several iterations per large step.

    ``band`` (low, high) of q values where forces raise InadmissibleStateError, to put a
    refused Newton iterate between admissible ones; ``seen`` records every q evaluated.
    """

    def __init__(self, band=None):
        super().__init__([1.0])
        self.band, self.seen = band, []

    def forces(self, q, v, t):
        self.seen.append(float(q[0]))
        if self.band is not None and self.band[0] < q[0] < self.band[1]:
            raise InadmissibleStateError(f"q = {q[0]:.6g} refused")
        return q**3, sp.csr_matrix([[3 * q[0] ** 2]]), None


def test_inadmissible_newton_iterate_is_cut_back():
    """A refused iterate is replaced by half the increment from the last admissible one, as
    in the static solver, and Newton still converges to the same step solution."""
    free = CubicSpring()
    reference = integrate(free, [2.0], [0.0], 0.5, 0.5, progress=False)
    # Evaluations: start, predictor, then the Newton iterates of the single step.
    first_iterate = free.seen[2]
    assert abs(first_iterate - free.seen[1]) > 1e-3  # a real Newton increment
    refused = CubicSpring(band=(first_iterate - 1e-9, first_iterate + 1e-9))
    result = integrate(refused, [2.0], [0.0], 0.5, 0.5, progress=False)
    assert result.success and result.rejected_steps == 0
    assert refused.seen[3] == pytest.approx((free.seen[1] + first_iterate) / 2, abs=1e-12)
    # Both runs solve the same step equations to the Newton tolerance 1e-10.
    np.testing.assert_allclose(result.q[-1], reference.q[-1], atol=1e-10)
