"""Implicit time integration of constrained mechanical systems: generalized-alpha and energy-conserving.

The system is seen only through a :class:`~ancf_fem.solvers.problem.DynamicProblem`:

    M q'' + R(q, v, t) + C_q^T lambda = 0,        C(q, t) = 0,

M constant. :func:`integrate` runs the step control, storage, checkpoints and
the checks of the start; the scheme defines one step (its equations in the
unknowns q_{n+1}, lambda): :class:`~ancf_fem.solvers.scheme.Scheme` for the
generalized-alpha family (:mod:`ancf_fem.solvers.generalized_alpha`) and
:class:`~ancf_fem.solvers.energy_conserving.EnergyConserving` for the
energy-conserving scheme without numerical damping.
"""

from __future__ import annotations

import hashlib
import os
import time
from dataclasses import asdict, astuple
from typing import Callable

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, onenormest, splu
from tqdm import tqdm

from ..errors import InadmissibleStateError
from ..kernels.iteration_matrix import banded_pays
from ..threads import with_blas_thread_policy
from ..validation import (flag, instance, number_in, optional_callable, positive, positive_int,
                          real, vector)
from .compiled_loop import LOOPS, CompiledSteps, compiled_problem
from .dynamics_result import Checkpoint, DynamicsResult
from .energy_conserving import EnergyConserving
from .problem import DynamicProblem
from .python_loop import STEPS, PythonSteps, Run, Settings
from .scheme import Scheme, saddle_matrix
from .step import Calls, Counts, Factorization, Scales, State, matrix_norm, norm

__all__ = ["EnergyConserving", "Scheme", "integrate"]

#: Relative tolerance of the consistency checks of q0 and v0 (see :func:`integrate`, Notes).
CONSISTENCY_TOL = 1e-8
#: A restored state must satisfy the constraints to this factor of the run's constraint scale
#: (its steps were accepted with max|C| <= tol G, tol <= 1e-6 in any sensible run).
RESTART_TOL = 1e-6
#: A start matrix [[M, C_q^T], [C_q, 0]] with a larger (equilibrated, 1-norm) condition
#: number is singular: rounding of a rank-deficient C_q leaves pivots near eps, which
#: gives condition numbers of 1e15 and more; well-posed models stay far below.
SINGULAR_CONDITION = 1e12
#: The scheme type of each checkpoint name.
SCHEMES = {scheme.name: scheme for scheme in STEPS}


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
        condition = norm(np.asarray(abs(A).sum(axis=0))) * onenormest(inverse)
    except RuntimeError:  # splu: "Factor is exactly singular"
        condition = np.inf
    if not condition <= SINGULAR_CONDITION:
        raise ValueError(
            "problem: expected a nonsingular start matrix [[M, C_q^T], [C_q, 0]], got one with "
            f"condition number {condition:.3g}: the constraint Jacobian C_q is rank deficient "
            "(redundant constraints) or M is not positive definite")
    return d * lu.solve(d * rhs)


def _start(calls: Calls, M, q0, v0, t0: float, span: float) -> tuple[State, Scales]:
    """Check the consistency of (q0, v0) and solve for the initial q'' and lambda."""
    try:
        R, _, _ = calls.forces(q0, v0, t0)
    except InadmissibleStateError as error:
        raise ValueError(f"q0: expected an admissible state, got one the problem refuses: "
                         f"{error}") from None
    C, C_q = calls.constraints(q0, t0)
    C_t, gamma = calls.rates(q0, v0, t0)
    length = norm(q0) or span * norm(v0) or 1.0
    jacobian = matrix_norm(C_q)
    if not norm(C) <= CONSISTENCY_TOL * jacobian * length:  # NaN-safe
        raise ValueError(f"q0: expected coordinates that satisfy the constraints, got max |C| = "
                         f"{norm(C):.3e} > {CONSISTENCY_TOL:g} ||C_q|| L = "
                         f"{CONSISTENCY_TOL * jacobian * length:.3e}")
    drift = norm(C_q @ v0 + C_t)
    if drift > CONSISTENCY_TOL * jacobian * length / span:
        raise ValueError(f"v0: expected velocities with C_q v0 + C_t = 0, got max |C_q v0 + C_t| "
                         f"= {drift:.3e} > {CONSISTENCY_TOL:g} ||C_q|| L / (t_end - t0) = "
                         f"{CONSISTENCY_TOL * jacobian * length / span:.3e}")
    x = _solve_start(M, C_q, np.concatenate([-R, gamma]))
    calls.counts.factorizations += 1
    qdd, lam = x[:calls.n], x[calls.n:]
    force = max(norm(R), norm(M @ qdd), matrix_norm(M) * length / span**2)
    scales = Scales(force, length, jacobian * length if calls.m else 1.0)
    return State(t0, q0, v0, qdd, qdd, lam), scales


def problem_fingerprint(calls: Calls) -> str:
    """A hash of what a checkpoint's state belongs to: the sizes, the mass matrix and, where the
    problem describes itself (``fingerprint()``: a reduced system's e0, T, g(t0) and
    constraints), that description."""
    digest = hashlib.sha256()
    M = calls.mass_matrix()
    for part in (np.array([calls.n, calls.m]), M.indptr, M.indices, M.data):
        digest.update(np.ascontiguousarray(part).tobytes())
    describe = getattr(calls.problem, "fingerprint", None)
    if callable(describe):
        digest.update(describe().encode())
    return digest.hexdigest()


def _from_checkpoint(calls: Calls, restart, scheme, t0):
    """Load and check a checkpoint for the problem; return it and its scheme."""
    if isinstance(restart, (str, os.PathLike)):
        restart = Checkpoint.load(restart)
    instance("restart", restart, Checkpoint, "a path or a Checkpoint")
    shapes = {name: np.shape(getattr(restart, name)) for name in ("q", "v", "a", "qdd")}
    if set(shapes.values()) != {(calls.n,)} or np.shape(restart.multipliers) != (calls.m,):
        raise ValueError(f"restart: expected a checkpoint of a problem with {calls.n} coordinates "
                         f"and {calls.m} constraints, got shapes {shapes} and multipliers "
                         f"{np.shape(restart.multipliers)}")
    if restart.problem != problem_fingerprint(calls):
        raise ValueError("restart: expected a checkpoint of this problem, got one of another "
                         "with the same sizes (its fingerprint differs: the mass matrix, e0, the "
                         "elimination T and g(t0) or the constraints)")
    C, _ = calls.constraints(restart.q, restart.t)
    if not norm(C) <= RESTART_TOL * restart.scales[2]:
        raise ValueError(f"restart: expected a state that satisfies the constraints, got "
                         f"max|C| = {norm(C):.3g} (more than {RESTART_TOL:g} times the "
                         f"constraint scale {restart.scales[2]:.3g})")
    saved = SCHEMES[restart.method](*restart.scheme)
    if scheme is None:
        scheme = saved
    elif scheme != saved:
        raise ValueError(f"scheme: expected the scheme of the checkpoint {saved} (or None), "
                         f"got {scheme}")
    if t0 is not None and real("t0", t0) != restart.t:
        raise ValueError(f"t0: expected None or the checkpoint time {restart.t!r} with restart, "
                         f"got {t0!r}")
    return restart, scheme


def _stepper(loop, compiled, scheme, calls, M, scales, factorization, settings):
    """:class:`~ancf_fem.solvers.compiled_loop.CompiledSteps` where ``loop``, the ``compiled``
    model (model or None, why) and the linear solver allow them, else :class:`~ancf_fem.solvers.python_loop.PythonSteps`."""
    model, why = compiled
    if model is not None and factorization.linear_solver == "sparse":
        model, why = None, "linear_solver='sparse' factorizes in Python"
    elif model is not None and factorization.linear_solver == "auto" and not banded_pays(
            model.indptr, model.indices):
        model, why = None, ("the iteration matrix is not banded enough for the compiled band "
                            "factorization (the Python loop factorizes it by sparse LU)")
    if model is None or loop == "python":
        if loop == "compiled":
            raise ValueError(f"loop: expected 'auto' or 'python' for this run, got 'compiled': "
                             f"{why}")
        return PythonSteps(scheme, calls, M, scales, factorization, settings)
    return CompiledSteps(model, scheme, calls.counts, scales, factorization.mode, settings)


class _Recorder:
    """Stored states with their diagnostics; calls the callback at each one."""

    def __init__(self, calls: Calls, callback):
        self.calls, self.callback = calls, callback
        self.rows = {name: [] for name in ("t", "q", "v", "a", "multipliers",
                                           "constraint_residual", "velocity_residual")}
        self.energies: dict[str, list[float]] = {}
        self.last_t = None

    def store(self, s: State) -> None:
        C, C_q = self.calls.constraints(s.q, s.t)
        C_t, _ = self.calls.rates(s.q, s.v, s.t)
        for name, value in (("t", s.t), ("q", s.q), ("v", s.v), ("a", s.qdd),
                            ("multipliers", s.lam), ("constraint_residual", norm(C)),
                            ("velocity_residual", norm(C_q @ s.v + C_t))):
            self.rows[name].append(value)
        for name, value in self.calls.problem.energies(s.q, s.v, s.t).items():
            self.energies.setdefault(name, []).append(float(value))
        self.last_t = s.t
        if self.callback is not None:
            self.callback(s.t, s.q.copy(), s.v.copy())

    def result(self, **outcome) -> DynamicsResult:
        arrays = {name: np.array(rows) for name, rows in self.rows.items()}  # one row per state
        return DynamicsResult(**arrays, energies={k: np.array(v) for k, v in self.energies.items()},
                              problem=self.calls.problem, **outcome)


@with_blas_thread_policy
def integrate(problem: DynamicProblem, q0, v0, t_end: float, h: float, *,
              t0: float | None = None, scheme: Scheme | EnergyConserving | None = None,
              adaptive: bool = False, newton: str = "full", loop: str = "auto",
              linear_solver: str = "auto",
              min_step: float | None = None, max_iterations: int = 20, tol: float = 1e-10,
              store_every: int = 1, callback: Callable | None = None,
              checkpoint=None, checkpoint_every: int | None = None, restart=None,
              progress: bool = True) -> DynamicsResult:
    """Integrate ``M q'' + R + C_q^T lambda = 0, C = 0`` from t0 to t_end by an implicit scheme.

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
    scheme : Scheme or EnergyConserving, optional
        Default ``Scheme.generalized_alpha(0.8)``; with ``restart``, None or
        the checkpoint's scheme. ``EnergyConserving()`` needs the problem
        method ``discrete_gradient_forces``; its multipliers and accelerations
        belong to the middle of each step (see
        :mod:`ancf_fem.solvers.energy_conserving`).
    adaptive : bool
        Retry a failed step with half its size (see Notes). Without it the
        first failed step ends the run.
    newton : {"modified", "full"}
        Full Newton (default) factorizes the iteration matrix at every
        iteration; modified Newton keeps the LU factorization across
        iterations and steps and renews it only when the residual contracts
        poorly, the step size changes or a step fails (see Notes). Both solve
        each step to the same tests. The modified one needs about 1.5 times
        the iterations, but its kept iterations evaluate no tangents (the
        round-off floor takes the last one): on the planar cable pendulum
        (16-64 elements, h = 4e-3 ... 5e-4, compiled loop) it takes 0.5-0.8
        of the full Newton's time (``python -m ancf_fem.studies.peers
        --series``); on the 3243 pendulum (16 elements, h = 1e-3) 0.96, the
        continuum kernel's force costing a third of force and tangent; on a
        Hex2 cantilever of 60 x 3 x 3 bricks (17640 unknowns, 20 steps of
        1e-3 s under 100 g, the Python loop with SuperLU: its band is too
        wide), where a factorization costs more than an evaluation, 12.2 s
        (20 factorizations) against 23.4 s (67) (the rows of ``python
        benchmarks/bench_dynamics.py --newton``).
    loop : {"auto", "compiled", "python"}
        Where the steps run. ``"auto"`` (default) runs them in compiled code
        where the scheme and the problem allow it (the generalized-alpha
        family or the energy-conserving scheme on a problem with a compiled
        model and a banded iteration matrix,
        :mod:`ancf_fem.solvers.compiled_loop`), else in Python;
        ``"compiled"`` raises ValueError with the reason where it cannot.
        Both take the same steps, iterations and factorizations; the result's
        ``loop`` says which ran. Callbacks, checkpoints, storage and the
        progress bar are served between chunks of compiled steps.
    linear_solver : {"auto", "banded", "sparse"}
        The factorization of the iteration matrix: the compiled banded
        Cholesky (LU where it fails or the matrix is not symmetric by
        construction), or the sparse LU (SuperLU, its ordering kept);
        ``"auto"`` takes the band where its half-bandwidth (in the
        reverse Cuthill-McKee order where that is narrower) is at most
        ``MAX_BANDWIDTH`` of :mod:`ancf_fem.kernels.iteration_matrix`. The
        compiled loop factorizes by the band only.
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
        steps and at the end of the run, atomically: also a failed run, and a
        run that an exception stops (a callback's, Ctrl-C), whose last accepted
        state it keeps before the exception propagates (with the run so far
        as its ``partial_result``).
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

    Newton starts from the scheme's predictor (generalized-alpha: q''_{n+1} = q''_n,
    lambda_{n+1} = lambda_n). An iterate is converged, after at least one solve,
    when all of

    * ``max|r| <= max(tol F, eps max(|K||q| + |M||q''| + |C_q^T||lambda|))`` for
      the dynamic residual r of the scheme (generalized-alpha: M q'' + R + C_q^T lambda
      at t_{n+1}), the second term being the round-off floor of the forces
      (in slender ANCF beams the internal forces exceed F by orders of magnitude),
      with K the last tangent evaluated (at this iterate, or at an earlier one
      where it evaluated none: the floor is a magnitude);
    * ``max|C(q, t)| <= tol G`` (so ``|C| <= 1e-10 G`` after every accepted
      step with the default tol);
    * ``max|dq| <= tol max(max|q|, L)`` for the last increment dq.

    hold. The iteration matrix is the exact Jacobian of the step equations
    at the iterate where it was last factorized. With ``newton="modified"``
    that factorization is kept, from iteration to iteration and from step to
    step, until an iteration reduces the normalized residual
    ``max(|r|/F, |C|/G)`` by less than the factor ``CONTRACTION`` (0.1) while
    the residual tests still fail, an attempt has made ``KEPT_SOLVES`` (3)
    solves with a factorization of an earlier attempt, the step size
    changes, or an attempt fails: it is then renewed at the current iterate.
    Iterations that keep it evaluate the forces without tangents where the
    problem has ``residual``; so does an iterate that the increment test
    already accepts (in either mode). An attempt that fails
    after solving with a kept factorization is repeated, from the predictor,
    by full Newton before the step counts as failed. ``newton="full"``
    renews it at every iteration. A checkpoint keeps the factorized matrix,
    so that a restart continues on the same path.

    An attempt fails on: ``forces`` raising InadmissibleStateError,
    a non-finite residual or increment, an exactly singular matrix, a
    normalized residual ``max(|r|/F, |C|/G)`` above ``DIVERGENCE_FACTOR``
    times max(1, its value at the predictor), or ``max_iterations``.

    Step control with ``adaptive``: a failed step d is retried from the same
    state with d/2; when d/2 < ``min_step`` the run ends with success=False.
    After ``GROWTH_STEPS`` (:mod:`ancf_fem.solvers.python_loop`) accepted
    steps at a size below h the step doubles (at most to h). A step is shortened to end at t_end when the rest is at
    most ``(1 + 1e-8)`` times the step.
    """
    if scheme is not None:
        instance("scheme", scheme, tuple(STEPS), "a Scheme or EnergyConserving")
    counts = Counts()
    calls = Calls(problem, counts)
    n = calls.n
    h = positive("h", h)
    t_end = real("t_end", t_end)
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
    calls.require(scheme.requires, f"a problem for the {scheme.name} scheme")
    if not (np.isfinite(t_end) and t_end > t0):
        raise ValueError(f"t_end: expected a finite number > t0 = {t0!r}, got {t_end!r}")
    adaptive, progress = flag("adaptive", adaptive), flag("progress", progress)
    if loop not in LOOPS:
        raise ValueError(f"loop: expected one of {LOOPS}, got {loop!r}")
    model, why = compiled_problem(problem, scheme)
    # a compiled model's generalized-alpha matrices are symmetric and definite by construction
    # without multipliers and damping; the energy-conserving tangent is not symmetric
    factorization = Factorization(newton, counts, linear_solver, symmetric=model is not None
                                  and model.symmetric and isinstance(scheme, Scheme))
    min_step = h / 1024 if min_step is None else number_in("min_step", min_step, 0.0, h)
    max_iterations = positive_int("max_iterations", max_iterations)
    tol = positive("tol", tol)
    store_every = positive_int("store_every", store_every)
    optional_callable("callback", callback)
    if checkpoint is not None:
        instance("checkpoint", checkpoint, (str, os.PathLike), "a path")
        folder = os.path.dirname(os.path.abspath(checkpoint))
        if not os.path.isdir(folder):
            raise ValueError("checkpoint: expected a path in an existing folder, "
                             f"got {checkpoint!s}")
        if os.path.isdir(checkpoint) or not os.access(folder, os.W_OK):
            raise ValueError("checkpoint: expected a file path in a folder this process can "
                             f"write to, got {checkpoint!s}" + (
                                 " (a folder)" if os.path.isdir(checkpoint) else ""))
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
        state = State(saved.t, *(np.array(x, dtype=float) for x in (
            saved.q, saved.v, saved.a, saved.qdd, saved.multipliers)))
        scales = Scales(*saved.scales)
        step, streak = (saved.step, saved.streak) if saved.h == h else (h, 0)
        index = saved.index
    run = Run(state, step, streak, index)
    stepper = _stepper(loop, (model, why), scheme, calls, M, scales, factorization,
                       Settings(t_end, h, min_step, tol, max_iterations, adaptive, store_every,
                                checkpoint_every or 0))
    if restart is not None:
        kept = saved.matrix is not None and newton == "modified"
        stepper.restore(saved.matrix if kept else None, saved.matrix_h, saved.tangent)
    recorder = _Recorder(calls, callback)
    recorder.store(state)
    fingerprint = problem_fingerprint(calls) if checkpoint is not None else ""

    def save():
        matrix, matrix_h = stepper.kept_matrix()
        Checkpoint(run.state.t, h, run.step, run.streak, run.index, run.state.q, run.state.v,
                   run.state.a, run.state.qdd, run.state.lam, scheme.name, astuple(scheme),
                   astuple(scales), fingerprint, matrix, matrix_h,
                   stepper.kept_tangent()).save(checkpoint)

    def finish(success, message):
        """The result of the run so far."""
        return recorder.result(
            success=success, message=message, n_steps=run.n_steps, rejected_steps=run.rejected,
            newton_iterations=counts.newton_iterations,
            force_evaluations=counts.force_evaluations,
            tangent_evaluations=counts.tangent_evaluations,
            factorizations=counts.factorizations, seconds=time.perf_counter() - clock,
            scales=asdict(scales), loop=stepper.name)

    success, message = True, "the run reached t_end"
    try:
        with tqdm(total=t_end - t0, disable=None if progress else True, desc=scheme.name,
                  bar_format="{l_bar}{bar}| t - t0 = {n:.4g} of {total:.4g} "
                             "[{elapsed}<{remaining}]") as bar:
            while run.state.t < t_end:
                before = run.state.t
                failure = stepper.advance(run)
                bar.update(run.state.t - before)
                if failure is not None:
                    reason, d = failure
                    success = False
                    message = (f"the step from t = {run.state.t:.6g} with h = {d:.6g} failed "
                               f"({reason})" + (f" and its half is below min_step = "
                                                f"{min_step:.6g}" if adaptive else
                                                "; adaptive=True retries failed steps with "
                                                "smaller ones"))
                    break
                if run.index % store_every == 0 or run.state.t == t_end:
                    recorder.store(run.state)
                if checkpoint_every and run.index % checkpoint_every == 0:
                    save()
    except BaseException as error:  # a callback's exception, Ctrl-C: keep what the run has
        if checkpoint is not None:
            save()
        error.partial_result = finish(False, f"the run was stopped at t = {run.state.t:.6g} by "
                                             f"{type(error).__name__}: {error}")
        raise
    state = run.state
    if recorder.last_t != state.t:
        recorder.store(state)
    if checkpoint is not None:
        save()
    return finish(success, message)
