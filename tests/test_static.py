"""Tests of the static Newton-Raphson solver on analytic spring chains.

A chain holds positions x_0..x_m joined by springs in series (rest length 1);
x_0 is fixed and a dead load P acts on x_m, so at load factor lam every spring
carries the force lam * P and its elongation solves law(d) = lam * P.
"""

import time

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import brentq

from ancf_fem.errors import InadmissibleStateError
from ancf_fem.solvers.static import (ConvergenceError, StaticResult, UnconstrainedModesError,
                             UnstableEquilibriumError, solve_static)

X0 = 0.3  # position of the fixed end; nonzero so that "kept exactly" is meaningful


def hardening(k, c):
    """Spring law f = k d + c d^3 and its stiffness."""
    return lambda d: (k * d + c * d**3, k + 3 * c * d**2)


def locking(k, d_lock):
    """Spring that locks at d_lock: f = k d / (1 - d/d_lock); undefined (nan) beyond."""
    def law(d):
        if d >= d_lock:
            return np.nan, np.nan
        return k * d / (1 - d / d_lock), k / (1 - d / d_lock) ** 2
    return law


def softening(f_max, d_peak):
    """Cohesive-type spring f = f_max (d/d_peak) exp(1 - d/d_peak), peak f_max at d_peak.

    Far-off Newton iterates (d << 0) overflow to inf, which the solver rejects.
    """
    def law(d):
        s = d / d_peak
        with np.errstate(over="ignore", invalid="ignore"):
            return f_max * s * np.exp(1 - s), f_max / d_peak * (1 - s) * np.exp(1 - s)
    return law


def chain(laws):
    """Return ``assemble(x)`` of springs with the given laws in series."""
    def assemble(x):
        force, stiff = np.array([law(d) for law, d in zip(laws, np.diff(x) - 1.0)]).T
        f_int = np.zeros_like(x)
        f_int[:-1] -= force
        f_int[1:] += force
        main = np.r_[stiff, 0.0] + np.r_[0.0, stiff]
        return f_int, sp.diags([-stiff, main, -stiff], [-1, 0, 1], format="csr")
    return assemble


def chain_problem(laws, load):
    """(assemble, e_start, free, f_ext) for a chain at rest with x_0 fixed."""
    m = len(laws)
    e_start = X0 + np.arange(m + 1.0)
    f_ext = np.zeros(m + 1)
    f_ext[-1] = load
    return chain(laws), e_start, np.arange(1, m + 1), f_ext


def exact_chain(laws, load, d_max):
    """Exact positions of the chain carrying ``load`` (elongations bracketed by [0, d_max])."""
    d = [brentq(lambda s, law=law: law(s)[0] - load, 0.0, d_max, xtol=1e-15) for law in laws]
    return X0 + np.r_[0.0, np.cumsum(1.0 + np.array(d))]


def free_residual(assemble, e, free, f_ext, lam=1.0):
    """||f_int(e) - lam f_ext|| on the free DOFs."""
    return np.linalg.norm(assemble(e)[0][free] - lam * f_ext[free])


class Recorder:
    """Wrap an assemble callback and keep a copy of every state it is called with."""

    def __init__(self, assemble):
        self.assemble = assemble
        self.states = []

    def __call__(self, e):
        self.states.append(e.copy())
        return self.assemble(e)


K_LIN, C_CUBIC, P = 1.0, 2.0, 5.0
HARDENING = [hardening(K_LIN, C_CUBIC)] * 3


@pytest.mark.parametrize("free_order", [[1, 2, 3], [3, 1, 2]])
def test_hardening_chain_matches_exact_load_path(free_order):
    assemble, e_start, _, f_ext = chain_problem(HARDENING, P)
    tol = 1e-10
    result = solve_static(assemble, e_start, np.array(free_order), f_ext,
                          residual_tol=tol, keep_history=True)
    assert isinstance(result, StaticResult)
    assert result.load_levels[-1] == 1.0
    assert np.all(np.diff(result.load_levels) > 0)
    assert len(result.iterations) == len(result.history) == len(result.load_levels)
    assert result.total_iterations == sum(result.iterations)
    assert result.rejected_steps == 0
    np.testing.assert_array_equal(result.history[-1], result.e)
    # The residual test gives ||R|| <= tol * P (F = |f_ext| = P). Every spring is at
    # least K_LIN stiff, so K_ff >= K_LIN D^T D (D: chain difference matrix) and
    # ||x - x_exact|| <= ||(D^T D)^-1|| ||R|| / K_LIN <= (m(m+1)/2) tol P / K_LIN.
    bound = 6 * tol * P / K_LIN
    for lam, state in zip(result.load_levels, result.history):
        exact = exact_chain(HARDENING, lam * P, lam * P / K_LIN)
        assert np.linalg.norm(state - exact) <= bound
        assert state[0] == X0  # fixed DOF untouched, bit for bit


def test_fixed_dofs_keep_their_values_exactly():
    # Both ends fixed, load in the middle: the fixed end values are arbitrary floats.
    assemble = chain(HARDENING)
    e_start = np.array([0.1234567, 1.1234567, 2.1234567, 3.7654321])
    recorder = Recorder(assemble)
    result = solve_static(recorder, e_start, np.array([1, 2]), np.array([0.0, P, -P, 0.0]))
    for state in recorder.states + [result.e]:
        assert state[0] == e_start[0] and state[3] == e_start[3]
    # The pre-stretched last spring makes f_int(e_start) nonzero; the residual scale is
    # F = max(||f_ext_free||, ||f_int(e_start)_free||) and the default residual_tol 1e-10.
    scale = max(np.sqrt(2) * P, np.linalg.norm(assemble(e_start)[0][[1, 2]]))
    assert free_residual(assemble, result.e, [1, 2], np.array([0.0, P, -P, 0.0])) <= 1e-10 * scale


def test_increment_test_forces_iterations_when_residual_test_is_loose():
    assemble, e_start, free, f_ext = chain_problem(HARDENING, P)
    recorder = Recorder(assemble)
    inc_tol = 1e-10
    # residual_tol = 1 is met by the very first iterate (||R|| <= P), so only the
    # increment test can keep Newton going.
    result = solve_static(recorder, e_start, free, f_ext, initial_step=1.0,
                          residual_tol=1.0, increment_tol=inc_tol)
    assert result.iterations[0] > 1
    last, before = recorder.states[-1], recorder.states[-2]
    np.testing.assert_array_equal(last, result.e)
    assert np.linalg.norm(last[free] - before[free]) <= inc_tol * np.linalg.norm(last[free])
    # Newton converges superlinearly here, so the remaining error is below the last increment.
    exact = exact_chain(HARDENING, P, P / K_LIN)
    assert np.linalg.norm(result.e - exact) <= inc_tol * np.linalg.norm(result.e[free])


def test_residual_test_forces_iterations_when_increment_test_is_loose():
    assemble, e_start, free, f_ext = chain_problem(HARDENING, P)
    res_tol = 1e-12
    # increment_tol = 1e3 is met by every iterate, so only the residual test decides.
    result = solve_static(assemble, e_start, free, f_ext, initial_step=1.0,
                          residual_tol=res_tol, increment_tol=1e3)
    assert result.iterations[0] > 1
    assert free_residual(assemble, result.e, free, f_ext) <= res_tol * P


def test_growth_and_max_step_shape_the_load_levels():
    # Linear springs: every step takes exactly 2 iterations (the second checks the
    # increment), so the step grows by clip(desired_iterations / 2, 1, max_growth), and
    # the rest 1 - lam is taken at once when it is at most min(1.5 h, max_step).
    assemble, e_start, free, f_ext = chain_problem([hardening(1.0, 0.0)] * 2, 1.0)
    cases = [
        # default desired_iterations = 25 // 2 = 12: growth 6 clipped to max_growth = 2;
        # at 0.7 the rest 0.3 <= 1.5 * 0.8 is taken at once
        (dict(initial_step=0.1), [0.1, 0.3, 0.7, 1.0]),
        (dict(initial_step=0.1, max_step=0.25), [0.1, 0.3, 0.55, 0.8, 1.0]),
        # growth desired / 2 = 1.5: steps 0.1, 0.15, 0.225, 0.3375, then the rest
        # 0.1875 <= 1.5 * 0.50625
        (dict(initial_step=0.1, desired_iterations=3), [0.1, 0.25, 0.475, 0.8125, 1.0]),
        (dict(initial_step=0.1, desired_iterations=6, max_growth=1.5),
         [0.1, 0.25, 0.475, 0.8125, 1.0]),
        # desired <= 2 iterations: no growth; a step is never cut after converging
        (dict(initial_step=0.25, desired_iterations=2), [0.25, 0.5, 0.75, 1.0]),
        (dict(initial_step=0.25, desired_iterations=1), [0.25, 0.5, 0.75, 1.0]),
        (dict(initial_step=0.25, max_growth=1.0), [0.25, 0.5, 0.75, 1.0]),
        # the rest 0.55 <= 1.5 * 0.45 is taken at once, unless it exceeds max_step
        (dict(initial_step=0.45, max_growth=1.0), [0.45, 1.0]),
        (dict(initial_step=0.45, max_growth=1.0, max_step=0.5), [0.45, 0.9, 1.0]),
    ]
    for options, expected in cases:
        result = solve_static(assemble, e_start, free, f_ext, **options)
        assert result.iterations == [2] * len(expected), options
        np.testing.assert_allclose(result.load_levels, expected, rtol=1e-14)
        assert result.load_levels[-1] == 1.0


@pytest.mark.parametrize("options", [
    dict(initial_step=0.25), dict(initial_step=0.25, desired_iterations=8),
    dict(initial_step=0.25, desired_iterations=7, max_growth=1.25),
    dict(initial_step=0.05, desired_iterations=9), dict(initial_step=0.01, max_step=0.3),
])
def test_step_follows_the_iteration_counts_exactly(options):
    # A stiff cubic term makes the iteration counts vary from step to step; without
    # rejections every step is fixed by the previous one and its iterations.
    assemble, e_start, free, f_ext = chain_problem([hardening(1.0, 50.0)] * 3, 200.0)
    result = solve_static(assemble, e_start, free, f_ext, **options)
    assert result.rejected_steps == 0
    assert len(set(result.iterations)) > 1
    desired = options.get("desired_iterations", 12)
    growth = options.get("max_growth", 2.0)
    max_step = options.get("max_step", 1.0)
    lam, h = 0.0, options.get("initial_step", 0.25)
    for level, iterations in zip(result.load_levels, result.iterations):
        rest = 1.0 - lam
        d = rest if rest <= min(1.5 * h, max_step) else h
        assert level == (1.0 if d == rest else lam + d)
        lam, h = level, min(d * min(max(desired / iterations, 1.0), growth), max_step)
    assert lam == 1.0


def test_rejected_steps_recover_when_full_step_overshoots():
    # From rest the first Newton iterate of load q is d = q/k, past the lock when
    # q > k * d_lock: the full and half steps (q = 3, 1.5) produce nan, q = 0.75 converges.
    k, d_lock, load = 1.0, 1.0, 3.0
    laws = [locking(k, d_lock)]
    assemble, e_start, free, f_ext = chain_problem(laws, load)
    tol = 1e-10
    result = solve_static(assemble, e_start, free, f_ext, initial_step=1.0, residual_tol=tol)
    assert result.rejected_steps == 2
    assert result.load_levels[0] == 0.25
    # The step right after a rejection does not grow, although it took fewer than
    # the desired 12 iterations; the next one does.
    assert result.iterations[0] < 12 and result.load_levels[1] == 0.5
    assert result.load_levels[2] > 0.75
    assert result.load_levels[-1] == 1.0
    assert result.total_iterations >= sum(result.iterations)
    d_exact = load * d_lock / (k * d_lock + load)
    # Stiffness >= k, so the position error is at most ||R|| / k <= tol * load / k.
    assert abs(result.e[1] - (X0 + 1.0 + d_exact)) <= tol * load / k


def test_load_beyond_limit_point_raises_near_the_limit(capsys):
    f_max, min_step, tol = 1.0, 1e-4, 1e-10
    laws = [hardening(2.0, 0.0), softening(f_max, 0.5)]
    load = 1.25 * f_max  # no equilibrium exists: the softening spring carries at most f_max
    assemble, e_start, free, f_ext = chain_problem(laws, load)
    with pytest.raises(ConvergenceError) as info:
        solve_static(assemble, e_start, free, f_ext, min_step=min_step, residual_tol=tol,
                     verbose=True)
    err = info.value
    # An accepted state has |f(d) - lam P| <= tol * P, hence lam P <= f_max + tol P.
    assert 0.0 < err.load_level * load <= f_max + tol * load
    # Halving stops once a step below 2 * min_step fails; that last target lies beyond
    # the limit (Newton still converges up to it here), so lam P > f_max - 2 min_step P.
    assert err.load_level * load > f_max - 2 * min_step * load
    assert min_step <= err.failed_step < 2 * min_step
    assert isinstance(err, RuntimeError)
    # The cost up to the failure, as the verbose log counts it.
    lines = capsys.readouterr().out.splitlines()
    assert err.accepted_steps == sum(line.startswith("accepted") for line in lines) > 0
    assert err.rejected_steps == sum(line.startswith("rejected") for line in lines) > 0
    assert err.total_iterations == sum(line.lstrip().startswith("load") for line in lines)
    assert f"{err.load_level:.6g}" in str(err)
    assert err.reason in str(err)
    assert err.residual_norm > tol * load or not np.isfinite(err.residual_norm)


def test_diverging_newton_detected_from_the_start():
    # A tangent 10x too soft makes each Newton error -9x the previous one.
    def assemble(x):
        return (np.array([0.0, x[1] - x[0] - 1.0]),
                sp.csr_matrix(np.array([[0.1, -0.1], [-0.1, 0.1]])))
    with pytest.raises(ConvergenceError, match="diverging") as info:
        solve_static(assemble, X0 + np.arange(2.0), np.array([1]), np.array([0.0, 1.0]))
    assert info.value.load_level == 0.0
    assert "diverging" in info.value.reason


def test_zero_stiffness_at_the_start_is_reported_before_iterating():
    # f = d^3 has zero stiffness at rest: the free coordinate is a zero-stiffness mode.
    recorder = Recorder(chain([hardening(0.0, 1.0), hardening(1.0, 0.0)]))
    with pytest.raises(UnconstrainedModesError, match=r"^free: .* leave 1 \(largest at "
                       r"coordinates \[1\]\)") as info:
        solve_static(recorder, X0 + np.arange(3.0), np.array([1, 2]), np.array([0.0, 0.0, 1.0]))
    assert len(recorder.states) == 1  # e_start only: no Newton iteration
    # Spring 1 (x_0 fixed to x_1) has no stiffness at rest: x_1 and x_2 translate together.
    np.testing.assert_allclose(np.abs(info.value.modes[:, 0]), [0, 1, 1] / np.sqrt(2), atol=1e-12)


def test_iteration_limit():
    # One iteration can never pass the increment test on a loaded step.
    assemble, e_start, free, f_ext = chain_problem(HARDENING, P)
    with pytest.raises(ConvergenceError, match="iteration limit") as info:
        solve_static(assemble, e_start, free, f_ext, max_iterations=1)
    assert info.value.load_level == 0.0


def test_verbose_output(capsys):
    assemble, e_start, free, f_ext = chain_problem([locking(1.0, 1.0)], 3.0)
    result = solve_static(assemble, e_start, free, f_ext, initial_step=1.0, verbose=True)
    lines = capsys.readouterr().out.splitlines()
    iteration_lines = [line for line in lines if line.lstrip().startswith("load")]
    assert len(iteration_lines) == result.total_iterations
    assert sum(line.startswith("accepted") for line in lines) == len(result.load_levels)
    assert sum(line.startswith("rejected") for line in lines) == result.rejected_steps
    assert lines[-1].startswith("stability: 0 negative and 0 zero eigenvalue(s)")
    assert len(lines) == len(iteration_lines) + len(result.load_levels) + result.rejected_steps + 1
    assert "|R|" in iteration_lines[0] and "|de|" in iteration_lines[0]

    solve_static(assemble, e_start, free, f_ext, initial_step=1.0)
    assert capsys.readouterr().out == ""


def _linear_problem():
    return chain_problem([hardening(1.0, 0.0)] * 2, 1.0)


@pytest.mark.parametrize("change, error, name", [
    (dict(e_start=np.zeros((3, 1))), ValueError, "e_start"),
    (dict(e_start=np.array([0.0, np.nan, 2.0])), ValueError, "e_start"),
    (dict(f_ext=np.zeros(4)), ValueError, "e_start, f_ext"),  # which of the two is not known
    (dict(free=np.array([1, 3])), ValueError, "free"),
    (dict(free=np.array([-1, 2])), ValueError, "free"),
    (dict(free=np.array([1, 1])), ValueError, "free"),
    (dict(free=np.array([], dtype=int)), ValueError, "free"),
    (dict(free=np.array([1.0, 2.0])), TypeError, "free"),
    (dict(residual_tol=0.0), ValueError, "residual_tol"),
    (dict(residual_tol=np.nan), ValueError, "residual_tol"),
    (dict(increment_tol=-1e-10), ValueError, "increment_tol"),
    (dict(increment_tol=np.inf), ValueError, "increment_tol"),
    (dict(max_growth="2"), TypeError, "max_growth"),
    (dict(initial_step=0.0), ValueError, "initial_step"),
    (dict(initial_step=1.5), ValueError, "initial_step"),
    (dict(min_step=0.0), ValueError, "min_step"),
    (dict(min_step=1.5), ValueError, "min_step"),
    (dict(max_step=0.1), ValueError, "max_step"),
    (dict(max_step=2.0), ValueError, "max_step"),
    (dict(max_growth=0.5), ValueError, "max_growth"),
    (dict(max_growth=np.inf), ValueError, "max_growth"),
    (dict(divergence_factor=1.0), ValueError, "divergence_factor"),
    (dict(max_iterations=0), ValueError, "max_iterations"),
    (dict(max_iterations=2.5), TypeError, "max_iterations"),
    (dict(desired_iterations=0), ValueError, "desired_iterations"),
    (dict(desired_iterations=2.0), TypeError, "desired_iterations"),
    (dict(desired_iterations=26), ValueError, "desired_iterations"),
    (dict(desired_iterations=6, max_iterations=5), ValueError, "desired_iterations"),
])
def test_bad_arguments_are_named(change, error, name):
    assemble, e_start, free, f_ext = _linear_problem()
    args = dict(assemble=assemble, e_start=e_start, free=free, f_ext=f_ext) | change
    with pytest.raises(error, match=rf"^{name}: expected .*, got "):
        solve_static(**args)


@pytest.mark.parametrize("bad_assemble, error", [
    (lambda e: (np.zeros(2), sp.identity(3, format="csr")), ValueError),
    (lambda e: (np.zeros(3), np.eye(3)), TypeError),
    (lambda e: (np.zeros(3), sp.identity(2, format="csr")), ValueError),
    (lambda e: (np.full(3, np.inf), sp.identity(3, format="csr")), ValueError),
])
def test_bad_assemble_output_is_reported(bad_assemble, error):
    _, e_start, free, f_ext = _linear_problem()
    with pytest.raises(error, match=r"^assemble: expected .*, got "):
        solve_static(bad_assemble, e_start, free, f_ext)


def admissible_only(assemble, shortest):
    """Wrap a chain so that states with a spring shorter than ``shortest`` are inadmissible."""
    def wrapped(x):
        if np.min(np.diff(x)) < shortest:
            raise InadmissibleStateError(f"e: spring shorter than {shortest}")
        return assemble(x)
    return wrapped


def test_inadmissible_iterates_are_cut_back_and_newton_converges(capsys):
    # Stiffness 1 at rest, hardening 10 d^3: the first Newton iterate of the load -5 is
    # d = -5 (a spring of negative length); halved three times it is admissible, and
    # Newton converges to the root of d + 10 d^3 = -5, d = -0.7364 (length 0.26).
    laws = [hardening(1.0, 10.0)]
    assemble, e_start, free, f_ext = chain_problem(laws, -5.0)
    recorder = Recorder(admissible_only(assemble, 0.0))
    result = solve_static(recorder, e_start, free, f_ext, initial_step=1.0, residual_tol=1e-12,
                          verbose=True)
    assert result.rejected_steps == 0 and result.load_levels == [1.0]
    first = capsys.readouterr().out.splitlines()[0]
    assert " iter  1 " in first and first.endswith("(step length 0.125)")
    d = result.e[1] - result.e[0] - 1.0
    assert d + 10 * d**3 == pytest.approx(-5.0, abs=1e-10)
    lengths = [state[1] - state[0] for state in recorder.states]
    assert lengths[1] == pytest.approx(1 - 5.0)  # the full step, refused
    assert lengths[4] == pytest.approx(1 - 5.0 / 8)  # the first admissible trial


def test_load_without_admissible_equilibrium_says_so():
    # A linear spring whose admissible states end at d = -0.5: the load -0.8 has none.
    assemble, e_start, free, f_ext = chain_problem([hardening(1.0, 0.0)], -0.8)
    with pytest.raises(ConvergenceError, match=r"inadmissible states: e: spring shorter") as info:
        solve_static(admissible_only(assemble, 0.5), e_start, free, f_ext)
    assert 0.0 < info.value.load_level * 0.8 <= 0.5


def test_every_trial_inadmissible_is_reported_as_no_admissible_state():
    assemble, e_start, free, f_ext = chain_problem([hardening(1.0, 0.0)], 1.0)

    def frozen(x):  # only e_start itself is admissible
        if not np.array_equal(x, e_start):
            raise InadmissibleStateError("e: moved")
        return assemble(x)
    with pytest.raises(ConvergenceError, match=r"^no admissible state was found beyond load level 0:"
                       r" .*\(inadmissible state") as info:
        solve_static(frozen, e_start, free, f_ext)
    assert info.value.reason == "inadmissible state"


def test_inadmissible_start_is_refused():
    assemble, e_start, free, f_ext = chain_problem([hardening(1.0, 0.0)], 1.0)
    with pytest.raises(ValueError, match=r"^e_start: expected absolute coordinates of an "
                       r"admissible state .* spring shorter"):
        solve_static(admissible_only(assemble, 1.5), e_start, free, f_ext)


def test_stability_of_the_converged_state():
    # A spring of negative stiffness -1 carries the load at d = -P: a maximum of the energy.
    assemble, e_start, free, f_ext = chain_problem([hardening(-1.0, 0.0), hardening(3.0, 0.0)], 1.0)
    result = solve_static(assemble, e_start, free, f_ext)
    assert (result.stability.negative, result.stability.zero, result.stability.positive) == (1, 0, 1)
    assert result.stability.method == "dense" and not result.stability.stable
    with pytest.raises(UnstableEquilibriumError, match=r"unstable: the free tangent has 1 negative "
                       r"and 0 zero eigenvalue\(s\) \(dense inertia") as info:
        solve_static(assemble, e_start, free, f_ext, require_stable=True)
    np.testing.assert_array_equal(info.value.result.e, result.e)
    stable = solve_static(*chain_problem(HARDENING, P), require_stable=True)
    assert stable.stability.stable and stable.stability.positive == 3


def test_seconds_split_the_solve_into_assembly_and_linear_solves():
    # A callback that sleeps 2 ms per call: the assembly seconds are at least the calls' sleep.
    # Lower bounds only (sleep guarantees them); no wall-clock limit is asserted.
    assemble, e_start, free, f_ext = chain_problem(HARDENING, P)
    recorder = Recorder(lambda e: (time.sleep(2e-3), assemble(e))[1])
    result = solve_static(recorder, e_start, free, f_ext)
    seconds = result.seconds
    assert seconds.keys() == {"assembly", "linear_solve", "total"}
    assert seconds["assembly"] >= 2e-3 * len(recorder.states)
    assert seconds["linear_solve"] > 0  # total_iterations >= 1 LU solves
    assert seconds["assembly"] + seconds["linear_solve"] <= seconds["total"]
    # state_load calls count as assembly too: one for the force scale, one per Newton iterate
    # and attempt start, one for the final stability check.
    def sleepy_load(e):
        time.sleep(2e-3)
        return np.zeros_like(e), sp.csr_matrix((e.size, e.size))

    loaded = solve_static(assemble, e_start, free, f_ext, state_load=sleepy_load)
    assert loaded.seconds["assembly"] >= 2e-3 * (loaded.total_iterations + 2)
