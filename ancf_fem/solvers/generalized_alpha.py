"""Generalized-alpha time integration of constrained mechanical systems (index 3).

The system is seen only through a :class:`~ancf_fem.solvers.problem.DynamicProblem`:

    M q'' + R(q, v, t) + C_q^T lambda = 0,        C(q, t) = 0,

M constant. The scheme of Arnold and Bruls (2007) carries algorithmic
accelerations a besides the physical ones q'':

    (1 - a_m) a_{n+1} + a_m a_n = (1 - a_f) q''_{n+1} + a_f q''_n
    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}

and the equations of motion and the position constraints hold at t_{n+1}.
Newton's method on (q_{n+1}, lambda_{n+1}) has the iteration matrix
[[M b' + D g' + K + H, C_q^T], [C_q, 0]] with b' = (1 - a_m) / (beta h^2 (1 - a_f)),
g' = gamma / (beta h) and H = d(C_q^T lambda)/dq; its condition number grows
like h^-4. Following Bottasso, Bauchau and Cardona (2007) the dynamic rows are
multiplied by beta h^2 and the unknowns are the scaled multipliers beta h^2 lambda,
which gives the matrix of :func:`iteration_matrix`, bounded as h -> 0.

References
----------
M. Arnold, O. Bruls, Convergence of the generalized-alpha scheme for
constrained mechanical systems, Multibody Syst. Dyn. 18 (2007) 185-202.
C. L. Bottasso, O. A. Bauchau, A. Cardona, Time-step-size-independent
conditioning and sensitivity to perturbations in the numerical solution of
index three differential algebraic equations, SIAM J. Sci. Comput. 29 (2007) 397-414.
J. Chung, G. M. Hulbert, A time integration algorithm for structural dynamics
with improved numerical dissipation: the generalized-alpha method, J. Appl.
Mech. 60 (1993) 371-375.
"""

from __future__ import annotations

import os
import time
from dataclasses import astuple, dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, onenormest, splu
from tqdm import tqdm

from ..errors import InadmissibleStateError
from ..validation import instance, number_in, positive, positive_int, real, vector
from .dynamics_result import Checkpoint, DynamicsResult
from .problem import DynamicProblem
from .scheme import Scheme, iteration_matrix, saddle_matrix
from .static import MAX_BACKTRACKS

__all__ = ["Checkpoint", "DynamicsResult", "Scheme", "integrate", "iteration_matrix"]

#: Relative tolerance of the consistency checks of q0 and v0 (see :func:`integrate`, Notes).
CONSISTENCY_TOL = 1e-8
#: A start matrix [[M, C_q^T], [C_q, 0]] with a larger (equilibrated, 1-norm) condition
#: number is singular: rounding of a rank-deficient C_q leaves pivots near eps, which
#: gives condition numbers of 1e15 and more; well-posed models stay far below.
SINGULAR_CONDITION = 1e12
#: A Newton attempt fails as diverging when its normalized residual exceeds this
#: factor times max(1, its value at the predictor).
DIVERGENCE_FACTOR = 1e6
#: Accepted steps at a reduced step size after which the step doubles (towards h).
GROWTH_STEPS = 4


@dataclass(frozen=True)
class _State:
    """Integrator state after an accepted step: algorithmic a and physical q''."""

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    qdd: np.ndarray
    lam: np.ndarray


@dataclass(frozen=True)
class _Scales:
    """Scales of the convergence tests, fixed at the start (see :func:`integrate`, Notes)."""

    force: float
    length: float
    constraint: float


@dataclass
class _Counts:
    force_evaluations: int = 0
    newton_iterations: int = 0
    factorizations: int = 0


class _Calls:
    """The problem's callbacks with checked outputs; counts the forces calls."""

    def __init__(self, problem, counts: _Counts):
        for method in ("mass_matrix", "forces", "constraints", "constraint_hessian",
                       "constraint_rates", "energies"):
            if not callable(getattr(problem, method, None)):
                raise TypeError(f"problem: expected a DynamicProblem, got {type(problem).__name__} "
                                f"without a method {method!r}")
        self.problem, self.counts = problem, counts
        self.n = positive_int("problem.n_coordinates", getattr(problem, "n_coordinates", None))
        self.m = positive_int("problem.n_constraints", getattr(problem, "n_constraints", None), 0)

    def mass_matrix(self) -> sp.csr_matrix:
        return _matrix("problem.mass_matrix: M", self.problem.mass_matrix(), (self.n, self.n))

    def forces(self, q, v, t):
        self.counts.force_evaluations += 1
        R, K, D = self.problem.forces(q, v, t)
        square = (self.n, self.n)
        return (_array("problem.forces: R", R, (self.n,)), _matrix("problem.forces: K", K, square),
                None if D is None else _matrix("problem.forces: D", D, square))

    def constraints(self, q, t):
        C, C_q = self.problem.constraints(q, t)
        return (_array("problem.constraints: C", C, (self.m,)),
                _matrix("problem.constraints: C_q", C_q, (self.m, self.n)))

    def hessian(self, q, lam, t):
        return _matrix("problem.constraint_hessian", self.problem.constraint_hessian(q, lam, t),
                       (self.n, self.n))

    def rates(self, q, v, t):
        C_t, gamma = self.problem.constraint_rates(q, v, t)
        return (_array("problem.constraint_rates: C_t", C_t, (self.m,)),
                _array("problem.constraint_rates: gamma", gamma, (self.m,)))


def _array(name, value, shape):
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got shape {array.shape}")
    return array


def _matrix(name, value, shape):
    if not sp.issparse(value):
        raise TypeError(f"{name}: expected a scipy.sparse matrix, got {type(value).__name__}")
    if value.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got shape {value.shape}")
    return sp.csr_matrix(value, dtype=float)


def _norm(x) -> float:
    """Max norm (0 for an empty vector) that returns inf instead of warning on overflow."""
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.max(np.abs(x), initial=0.0))


def _matrix_norm(A) -> float:
    """Infinity norm (largest absolute row sum) of a sparse matrix; 0 if empty."""
    return _norm(np.asarray(abs(A).sum(axis=1)))


class _Newton:
    """Newton iteration of one generalized-alpha step with the scaled matrix."""

    def __init__(self, calls: _Calls, M, scheme: Scheme, scales: _Scales,
                 max_iterations: int, tol: float):
        self.calls, self.M, self.abs_M = calls, M, abs(M)
        self.scheme, self.scales = scheme, scales
        self.max_iterations, self.tol = max_iterations, tol

    def step(self, s: _State, h: float, t: float) -> tuple[_State | None, str]:
        """Advance ``s`` to time ``t = s.t + h``; return (new state, "") or (None, reason)."""
        am, af, beta, gamma = astuple(self.scheme)
        bh2, n, counts = beta * h * h, self.calls.n, self.calls.counts
        # predictor q''_{n+1} = q''_n, lambda_{n+1} = lambda_n
        qdd, lam = s.qdd, s.lam
        a = (s.qdd - am * s.a) / (1 - am)
        q = s.q + h * s.v + h * h * ((0.5 - beta) * s.a + beta * a)
        v = s.v + h * ((1 - gamma) * s.a + gamma * a)
        b_prime, g_prime = (1 - am) / (bh2 * (1 - af)), gamma / (beta * h)

        def advance(unknowns, x):
            """Unknowns (q, v, a, q'', lambda) after the scaled Newton increment x."""
            q, v, a, qdd, lam = unknowns
            dq = x[:n]
            return q + dq, v + g_prime * dq, a + dq / bh2, qdd + b_prime * dq, lam + x[n:] / bh2
        dq_norm, start = np.inf, None  # inf: no convergence before the first solve
        last, backtracks = None, 0  # unknowns before the last increment, and that increment
        for iteration in range(self.max_iterations + 1):
            try:
                R, K, D = self.calls.forces(q, v, t)
            except InadmissibleStateError as error:
                # The last Newton iterate was admissible and det F is continuous: halve the
                # increment (at most MAX_BACKTRACKS times), as the static solver does; the
                # Newmark relations between q, v, a and q'' stay exact. An inadmissible
                # predictor fails the step (the adaptive step control halves it).
                if last is None or backtracks == MAX_BACKTRACKS:
                    return None, f"inadmissible state: {error}"
                backtracks += 1
                last = (last[0], last[1] / 2)
                q, v, a, qdd, lam = advance(*last)
                dq_norm = np.inf  # a shortened increment never counts as converged
                continue
            C, C_q = self.calls.constraints(q, t)
            r = self.M @ qdd + R + C_q.T @ lam
            size = max(_norm(r) / self.scales.force, _norm(C) / self.scales.constraint)
            if not np.isfinite(size):
                return None, "non-finite residual"
            if self._converged(r, C, K, C_q, q, qdd, lam, dq_norm):
                return _State(t, q, v, a, qdd, lam), ""
            if iteration == self.max_iterations:
                break
            start = size if start is None else start
            if size > DIVERGENCE_FACTOR * max(start, 1.0):
                return None, "diverging residual"
            if self.calls.m:
                K = K + self.calls.hessian(q, lam, t)
            counts.factorizations += 1
            try:
                lu = splu(iteration_matrix(self.scheme, h, self.M, K, D, C_q))
            except RuntimeError:  # splu: "Factor is exactly singular"
                return None, "singular iteration matrix"
            counts.newton_iterations += 1
            x = lu.solve(-np.concatenate([bh2 * r, C]))
            if not np.all(np.isfinite(x)):
                return None, "non-finite Newton increment"
            dq_norm = _norm(x[:n])
            last = ((q, v, a, qdd, lam), x)
            q, v, a, qdd, lam = advance(*last)
        return None, f"no convergence in max_iterations={self.max_iterations} iterations"

    def _converged(self, r, C, K, C_q, q, qdd, lam, dq_norm) -> bool:
        """Residual tests on r and C, increment test on the last dq (see integrate, Notes)."""
        round_off = np.finfo(float).eps * _norm(
            abs(K) @ np.abs(q) + self.abs_M @ np.abs(qdd) + abs(C_q).T @ np.abs(lam))
        return (_norm(r) <= max(self.tol * self.scales.force, round_off)
                and _norm(C) <= self.tol * self.scales.constraint
                and dq_norm <= self.tol * max(_norm(q), self.scales.length))


def _solve_start(M, C_q, rhs) -> np.ndarray:
    """Solve [[M, C_q^T], [C_q, 0]] x = rhs; raise ValueError naming ``problem`` if it is singular.

    The condition number is estimated (1-norm, ``onenormest``) after the
    symmetric equilibration D A D, D = diag(max_j |A_ij|)^(-1/2), which
    removes the units of M and C_q.
    """
    A = saddle_matrix(M, C_q)
    row_max = abs(A).max(axis=1).toarray().ravel()
    d = 1 / np.sqrt(np.where(row_max > 0, row_max, 1.0))
    A = sp.csc_matrix(sp.diags(d) @ A @ sp.diags(d))
    try:
        lu = splu(A)
        inverse = LinearOperator(A.shape, matvec=lu.solve, rmatvec=lambda x: lu.solve(x, "T"),
                                 dtype=float)
        condition = _norm(np.asarray(abs(A).sum(axis=0))) * onenormest(inverse)
    except RuntimeError:  # splu: "Factor is exactly singular"
        condition = np.inf
    if not condition <= SINGULAR_CONDITION:
        raise ValueError(
            "problem: expected a nonsingular start matrix [[M, C_q^T], [C_q, 0]], got one with "
            f"condition number {condition:.3g}: the constraint Jacobian C_q is rank deficient "
            "(redundant constraints) or M is not positive definite")
    return d * lu.solve(d * rhs)


def _start(calls: _Calls, M, q0, v0, t0: float, span: float) -> tuple[_State, _Scales]:
    """Check the consistency of (q0, v0) and solve for the initial q'' and lambda."""
    try:
        R, _, _ = calls.forces(q0, v0, t0)
    except InadmissibleStateError as error:
        raise ValueError(f"q0: expected an admissible state, got one the problem refuses: "
                         f"{error}") from None
    C, C_q = calls.constraints(q0, t0)
    C_t, gamma = calls.rates(q0, v0, t0)
    length = _norm(q0) or span * _norm(v0) or 1.0
    jacobian = _matrix_norm(C_q)
    if _norm(C) > CONSISTENCY_TOL * jacobian * length:
        raise ValueError(f"q0: expected coordinates that satisfy the constraints, got max |C| = "
                         f"{_norm(C):.3e} > {CONSISTENCY_TOL:g} ||C_q|| L = "
                         f"{CONSISTENCY_TOL * jacobian * length:.3e}")
    drift = _norm(C_q @ v0 + C_t)
    if drift > CONSISTENCY_TOL * jacobian * length / span:
        raise ValueError(f"v0: expected velocities with C_q v0 + C_t = 0, got max |C_q v0 + C_t| "
                         f"= {drift:.3e} > {CONSISTENCY_TOL:g} ||C_q|| L / (t_end - t0) = "
                         f"{CONSISTENCY_TOL * jacobian * length / span:.3e}")
    x = _solve_start(M, C_q, np.concatenate([-R, gamma]))
    calls.counts.factorizations += 1
    qdd, lam = x[:calls.n], x[calls.n:]
    force = max(_norm(R), _norm(M @ qdd), _matrix_norm(M) * length / span**2)
    scales = _Scales(force, length, jacobian * length if calls.m else 1.0)
    return _State(t0, q0, v0, qdd, qdd, lam), scales


def _from_checkpoint(calls: _Calls, restart, scheme, t0) -> tuple[Checkpoint, Scheme]:
    """Load and check a checkpoint for the problem; return it and its scheme."""
    if isinstance(restart, (str, os.PathLike)):
        restart = Checkpoint.load(restart)
    instance("restart", restart, Checkpoint, "a path or a Checkpoint")
    shapes = {name: np.shape(getattr(restart, name)) for name in ("q", "v", "a", "qdd")}
    if set(shapes.values()) != {(calls.n,)} or np.shape(restart.multipliers) != (calls.m,):
        raise ValueError(f"restart: expected a checkpoint of a problem with {calls.n} coordinates "
                         f"and {calls.m} constraints, got shapes {shapes} and multipliers "
                         f"{np.shape(restart.multipliers)}")
    if scheme is None:
        scheme = Scheme(*restart.scheme)
    elif astuple(scheme) != tuple(restart.scheme):
        raise ValueError(f"scheme: expected the scheme of the checkpoint {restart.scheme} "
                         f"(or None), got {scheme}")
    if t0 is not None and real("t0", t0) != restart.t:
        raise ValueError(f"t0: expected None or the checkpoint time {restart.t!r} with restart, "
                         f"got {t0!r}")
    return restart, scheme


class _Recorder:
    """Stored states with their diagnostics; calls the callback at each one."""

    def __init__(self, calls: _Calls, callback):
        self.calls, self.callback = calls, callback
        self.rows = {name: [] for name in ("t", "q", "v", "a", "multipliers",
                                           "constraint_residual", "velocity_residual")}
        self.energies: dict[str, list[float]] = {}
        self.last_t = None

    def store(self, s: _State) -> None:
        C, C_q = self.calls.constraints(s.q, s.t)
        C_t, _ = self.calls.rates(s.q, s.v, s.t)
        for name, value in (("t", s.t), ("q", s.q), ("v", s.v), ("a", s.qdd),
                            ("multipliers", s.lam), ("constraint_residual", _norm(C)),
                            ("velocity_residual", _norm(C_q @ s.v + C_t))):
            self.rows[name].append(value)
        for name, value in self.calls.problem.energies(s.q, s.v, s.t).items():
            self.energies.setdefault(name, []).append(float(value))
        self.last_t = s.t
        if self.callback is not None:
            self.callback(s.t, s.q.copy(), s.v.copy())

    def result(self, **outcome) -> DynamicsResult:
        arrays = {name: np.array(rows) for name, rows in self.rows.items()}  # one row per state
        return DynamicsResult(**arrays, energies={k: np.array(v) for k, v in self.energies.items()},
                              **outcome)


def integrate(problem: DynamicProblem, q0, v0, t_end: float, h: float, *,
              t0: float | None = None, scheme: Scheme | None = None, adaptive: bool = False,
              min_step: float | None = None, max_iterations: int = 20, tol: float = 1e-10,
              store_every: int = 1, callback: Callable | None = None,
              checkpoint=None, checkpoint_every: int | None = None, restart=None,
              progress: bool = True) -> DynamicsResult:
    """Integrate ``M q'' + R + C_q^T lambda = 0, C = 0`` from t0 to t_end by generalized-alpha.

    Parameters
    ----------
    problem : DynamicProblem
        The constrained system (:mod:`ancf_fem.solvers.problem`).
    q0, v0 : array_like, shape (n_coordinates,), or None with ``restart``
        Initial coordinates and velocities; they must satisfy C(q0, t0) = 0
        and C_q v0 + C_t = 0 (see Notes). The initial accelerations and
        multipliers are solved for, and the algorithmic accelerations start
        as a_0 = q''_0.
    t_end : float
        End time (> t0); the last step is shortened to end exactly there.
    h : float > 0
        Time step (the largest one with ``adaptive``).
    t0 : float, optional
        Start time, default 0; with ``restart``, None or the checkpoint time.
    scheme : Scheme, optional
        Default ``Scheme.generalized_alpha(0.8)``; with ``restart``, None or
        the checkpoint's scheme.
    adaptive : bool
        Retry a failed step with half its size (see Notes). Without it the
        first failed step ends the run.
    min_step : float in (0, h], optional
        Smallest step tried with ``adaptive``; default ``h / 1024``.
    max_iterations : int >= 1
        Newton iterations (linear solves) per step attempt.
    tol : float > 0
        Relative tolerance of the three convergence tests (see Notes).
    store_every : int >= 1
        Store every ``store_every``-th step (counted from the original start,
        across restarts), and always the first and the last state.
    callback : callable, optional
        ``callback(t, q, v)`` at every stored state, the first one included
        (e.g. to write one VTU file per stored state). It gets copies.
    checkpoint : path, optional
        File (.npz) to write a :class:`Checkpoint` to every ``checkpoint_every``
        steps and at the end of the run (also a failed one), atomically.
    checkpoint_every : int >= 1, optional
        Requires ``checkpoint``; default: only at the end.
    restart : path or Checkpoint, optional
        Continue a run from its checkpoint: the states are the same as those
        of the uninterrupted run. ``q0`` and ``v0`` must be None. The result
        starts with the checkpoint state (and calls ``callback`` on it) and
        counts only the work of the continuation. A different ``h`` than the
        checkpoint's restarts the step control at ``h``.
    progress : bool
        Show a tqdm progress bar over the time span on stderr (tqdm switches
        it off when stderr is not a terminal).

    Returns
    -------
    DynamicsResult
        With ``success=False`` and a message when a step fails (without
        ``adaptive``, or below ``min_step``); the states up to the last
        accepted step are kept, as in scipy's ``solve_ivp``.

    Raises
    ------
    TypeError, ValueError
        For invalid arguments, before any state is stored, written or handed
        to ``callback``: wrong types or shapes, non-finite q0 or v0, an
        inadmissible q0, (q0, v0) inconsistent with the constraints, or a
        singular start matrix (a rank-deficient constraint Jacobian, named as
        ``problem``). A problem callback returning wrong shapes or types
        raises too.

    Notes
    -----
    Scales, fixed at the start (and kept by checkpoints): the length
    ``L = max|q0|``, or ``(t_end - t0) max|v0|`` if q0 = 0, or 1; the force
    ``F = max(max|R(q0, v0, t0)|, max|M q''_0|, ||M|| L / (t_end - t0)^2)``;
    the constraint scale ``G = ||C_q(q0, t0)|| L`` (``||.||`` the infinity
    norm), the change of C when every coordinate moves by L (1 without constraints).

    Consistency: ``max|C(q0, t0)| <= CONSISTENCY_TOL G`` and
    ``max|C_q v0 + C_t| <= CONSISTENCY_TOL G / (t_end - t0)``, else ValueError.

    Newton: the predictor is q''_{n+1} = q''_n, lambda_{n+1} = lambda_n. An
    iterate is converged, after at least one solve, when all of

    * ``max|M q'' + R + C_q^T lambda| <= max(tol F, eps max(|K||q| + |M||q''| +
      |C_q^T||lambda|))``, the second term being the round-off floor of the forces
      (in slender ANCF beams the internal forces exceed F by orders of magnitude);
    * ``max|C(q, t)| <= tol G`` (so ``|C| <= 1e-10 G`` after every accepted
      step with the default tol);
    * ``max|dq| <= tol max(max|q|, L)`` for the last increment dq.

    hold. An attempt fails on: ``forces`` raising InadmissibleStateError,
    a non-finite residual or increment, an exactly singular matrix, a
    normalized residual ``max(|r|/F, |C|/G)`` above ``DIVERGENCE_FACTOR``
    times max(1, its value at the predictor), or ``max_iterations``.

    Step control with ``adaptive``: a failed step d is retried from the same
    state with d/2; when d/2 < ``min_step`` the run ends with success=False.
    After ``GROWTH_STEPS`` accepted steps at a size below h the step doubles
    (at most to h). A step is shortened to end at t_end when the rest is at
    most ``(1 + 1e-8)`` times the step.
    """
    counts = _Counts()
    calls = _Calls(problem, counts)
    n = calls.n
    h = positive("h", h)
    t_end = real("t_end", t_end)
    if scheme is not None:
        instance("scheme", scheme, Scheme, "a Scheme")
    if restart is not None:
        for name, value in (("q0", q0), ("v0", v0)):
            if value is not None:
                raise ValueError(f"{name}: expected None with restart (the checkpoint holds the "
                                 f"state), got {type(value).__name__}")
        saved, scheme = _from_checkpoint(calls, restart, scheme, t0)
        t0 = saved.t
    else:
        q0, v0 = vector("q0", q0, n), vector("v0", v0, n)
        t0 = 0.0 if t0 is None else number_in("t0", t0, -np.inf)
        scheme = Scheme.generalized_alpha(0.8) if scheme is None else scheme
    if not (np.isfinite(t_end) and t_end > t0):
        raise ValueError(f"t_end: expected a finite number > t0 = {t0!r}, got {t_end!r}")
    instance("adaptive", adaptive, (bool, np.bool_), "a bool")
    instance("progress", progress, (bool, np.bool_), "a bool")
    min_step = h / 1024 if min_step is None else number_in("min_step", min_step, 0.0, h)
    max_iterations = positive_int("max_iterations", max_iterations)
    tol = positive("tol", tol)
    store_every = positive_int("store_every", store_every)
    if callback is not None and not callable(callback):
        raise TypeError(f"callback: expected a callable, got {type(callback).__name__}")
    if checkpoint is not None:
        instance("checkpoint", checkpoint, (str, os.PathLike), "a path")
        folder = os.path.dirname(os.path.abspath(checkpoint))
        if not os.path.isdir(folder):
            raise ValueError("checkpoint: expected a path in an existing folder, "
                             f"got {checkpoint!s}")
    if checkpoint_every is not None:
        if checkpoint is None:
            raise ValueError("checkpoint_every: expected None without checkpoint, "
                             f"got {checkpoint_every!r}")
        checkpoint_every = positive_int("checkpoint_every", checkpoint_every)

    clock = time.perf_counter()
    M = calls.mass_matrix()
    if restart is None:
        state, scales = _start(calls, M, q0, v0, t0, t_end - t0)
        step, streak, index = h, 0, 0
    else:
        state = _State(saved.t, *(np.array(x, dtype=float) for x in (
            saved.q, saved.v, saved.a, saved.qdd, saved.multipliers)))
        scales = _Scales(*saved.scales)
        step, streak = (saved.step, saved.streak) if saved.h == h else (h, 0)
        index = saved.index
    newton = _Newton(calls, M, scheme, scales, max_iterations, tol)
    recorder = _Recorder(calls, callback)
    recorder.store(state)

    def save():
        Checkpoint(state.t, h, step, streak, index, state.q, state.v, state.a, state.qdd,
                   state.lam, astuple(scheme), astuple(scales)).save(checkpoint)

    n_steps = rejected = 0
    success, message = True, "the run reached t_end"
    with tqdm(total=t_end - t0, disable=None if progress else True, desc="generalized-alpha",
              bar_format="{l_bar}{bar}| t - t0 = {n:.4g} of {total:.4g} [{elapsed}<{remaining}]"
              ) as bar:
        while state.t < t_end:
            rest = t_end - state.t
            d, t_new = (rest, t_end) if rest <= step * (1 + 1e-8) else (step, state.t + step)
            new, reason = newton.step(state, d, t_new)
            if new is None:
                rejected += 1
                if adaptive and d / 2 >= min_step:
                    step, streak = d / 2, 0
                    continue
                success = False
                message = (f"the step from t = {state.t:.6g} with h = {d:.6g} failed ({reason})"
                           + (f" and its half is below min_step = {min_step:.6g}" if adaptive
                              else "; adaptive=True retries failed steps with smaller ones"))
                break
            bar.update(new.t - state.t)
            state, n_steps, index = new, n_steps + 1, index + 1
            if step < h:
                streak += 1
                if streak >= GROWTH_STEPS:
                    step, streak = min(2 * step, h), 0
            if index % store_every == 0 or state.t == t_end:
                recorder.store(state)
            if checkpoint_every and index % checkpoint_every == 0:
                save()
    if recorder.last_t != state.t:
        recorder.store(state)
    if checkpoint is not None:
        save()
    return recorder.result(
        success=success, message=message, n_steps=n_steps, rejected_steps=rejected,
        newton_iterations=counts.newton_iterations, force_evaluations=counts.force_evaluations,
        tangent_evaluations=counts.force_evaluations, factorizations=counts.factorizations,
        seconds=time.perf_counter() - clock)
