"""Explicit reference integration in Cholesky coordinates (Shabana (2023), sec. 6.2, Shabana (2023), eq. 12, and sec. 6.9).

For a system whose constraints were all eliminated, M q'' + R(q, q', t) = 0
with M constant. With M = L L^T (Cholesky, once) and the Cholesky coordinates
y = L^T q, premultiplying by L^{-1} gives (Shabana (2023), eq. 12)

    y'' = -L^{-1} R(L^{-T} y, L^{-T} y', t),

an identity mass matrix: each right-hand side costs three triangular solves
(for q, v and L^{-1} R) and no factorization. The first-order system in
(y, y') is integrated by an explicit method with the solver's own error
control and step (and order) selection: Dormand-Prince 8(5,3) ("DOP853") or
5(4) ("RK45") of :mod:`scipy.integrate`, or the variable-order Adams
predictor-corrector of VODE ("adams"). Their numerical damping is part of
their local error and vanishes with the tolerance, so oscillations excited by
the initial conditions persist (seed 6.9): over 50 periods of a fast
component, Adams changed its amplitude by -8.9e-3, -1.0e-4 and +1.3e-6 at
rtol 1e-6, 1e-8 and 1e-10, DOP853 by -1.9e-4, -2.1e-6 and -1.3e-8
(tests/test_explicit.py). That makes them reference solutions for the
implicit integrators of :mod:`ancf_fem.solvers.generalized_alpha`, whose
damping is set by the step instead. They are not meant for stiff systems:
the step follows the highest frequency of the mesh.

Optional protocol method: a :class:`~ancf_fem.solvers.problem.DynamicProblem`
may have ``residual(q, v, t)`` returning only R of ``forces(q, v, t)``
(shape (n_coordinates,)); explicit methods need no tangents, so they call it
when it exists and ``forces(q, v, t)[0]`` otherwise.
"""

from __future__ import annotations

import time
import warnings
from typing import Callable

import numpy as np
import scipy.sparse as sp
from scipy.integrate import DOP853, RK45, ode
from scipy.linalg import LinAlgError, cholesky, solve_triangular
from tqdm import tqdm

from ..errors import InadmissibleStateError
from ..threads import with_blas_thread_policy
from ..validation import (flag, number_in, optional_callable, positive, positive_int, real,
                          vector)
from .dynamics_result import DynamicsResult
from .problem import DynamicProblem

__all__ = ["METHODS", "integrate_explicit"]

#: The explicit methods of :func:`integrate_explicit`.
METHODS = ("DOP853", "RK45", "adams")
#: Smallest relative tolerance: the Runge-Kutta solvers of scipy raise smaller ones to it.
MIN_RTOL = 100 * np.finfo(float).eps
#: Relative asymmetry max|M - M^T| / max|M| above which M is refused.
SYMMETRY_TOL = 1e-10


class _Rhs:
    """(y, y') -> (y', y'') in Cholesky coordinates (Shabana (2023), eq. 12); counts the force calls.

    A state the problem refuses (InadmissibleStateError) gives NaN derivatives,
    and so do the later stages of that attempt: its error estimate is NaN,
    which the solvers reject like a too large error and retry with a smaller
    step. ``refused`` keeps the last refusal for the message of a failed run.
    """

    def __init__(self, problem, L: np.ndarray):
        self.problem, self.L, self.n = problem, L, L.shape[0]
        self.uses_residual = callable(getattr(problem, "residual", None))
        self.calls, self.refused = 0, None

    def physical(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) = L^{-T} (y, y')."""
        # two vector solves: a solve with two right-hand sides goes through a threaded
        # OpenBLAS kernel, measured up to 300 times slower (n = 2) on a loaded machine
        return self.back(z[:self.n]), self.back(z[self.n:])

    def back(self, y: np.ndarray) -> np.ndarray:
        """L^{-T} y."""
        return solve_triangular(self.L, y, lower=True, trans="T", check_finite=False)

    def residual(self, t: float, z: np.ndarray) -> np.ndarray:
        """R at the state z = (y, y'); raises InadmissibleStateError as the problem does."""
        q, v = self.physical(z)
        self.calls += 1
        R = (self.problem.residual(q, v, t) if self.uses_residual
             else self.problem.forces(q, v, t)[0])
        R = np.asarray(R, dtype=float)
        if R.shape != (self.n,):
            name = "problem.residual" if self.uses_residual else "problem.forces: R"
            raise ValueError(f"{name}: expected shape {(self.n,)}, got shape {R.shape}")
        return R

    def __call__(self, t: float, z: np.ndarray) -> np.ndarray:
        if not np.all(np.isfinite(z)):  # a stage after a refused state
            return np.full_like(z, np.nan)
        try:
            R = self.residual(t, z)
        except InadmissibleStateError as error:
            self.refused = error
            return np.full_like(z, np.nan)
        return self.derivative(z, R)

    def derivative(self, z: np.ndarray, R: np.ndarray) -> np.ndarray:
        """(y', y'') with y'' = -L^{-1} R."""
        return np.concatenate([z[self.n:], -solve_triangular(self.L, R, lower=True,
                                                             check_finite=False)])


def _cholesky(M, n: int) -> np.ndarray:
    """Dense lower factor L of M = L L^T; ValueError if M is not symmetric positive definite."""
    M = np.asarray(M.toarray() if sp.issparse(M) else M, dtype=float)
    if M.shape != (n, n):
        raise ValueError(f"problem.mass_matrix: expected shape {(n, n)}, got shape {M.shape}")
    scale = np.abs(M).max()
    if not np.abs(M - M.T).max() <= SYMMETRY_TOL * scale:
        raise ValueError(f"problem.mass_matrix: expected a symmetric M, got max|M - M^T| = "
                         f"{np.abs(M - M.T).max():.3e} with max|M| = {scale:.3e}")
    try:
        return cholesky(M, lower=True)
    except (LinAlgError, ValueError) as error:
        raise ValueError(f"problem.mass_matrix: expected a positive definite M, got one whose "
                         f"Cholesky factorization fails ({error})") from None


def _default_atol(z0: np.ndarray, f0: np.ndarray, span: float, rtol: float) -> np.ndarray:
    """rtol times the scales Y of y and V of y' (integrate_explicit, Notes); f0 = (y'0, y''0)."""
    n = z0.size // 2
    y, dy, ddy = (np.abs(x).max() for x in (z0[:n], z0[n:], f0[n:]))
    Y = y or span * dy or span**2 * ddy or 1.0
    V = max(dy, np.sqrt(Y * ddy)) or Y / span
    return rtol * np.repeat([Y, V], n)


def _atol(atol, n: int) -> float | np.ndarray:
    if np.ndim(atol) == 0:
        return positive("atol", atol)
    atol = vector("atol", atol, 2 * n)
    if not np.all(atol > 0):
        raise ValueError(f"atol: expected positive entries, got min {atol.min()!r}")
    return atol


class _RungeKutta:
    """Accepted steps of scipy's DOP853 or RK45; counts the rejected ones."""

    def __init__(self, method, rhs, t0, z0, t_end, rtol, atol, max_step):
        self.rejected = 0
        self.solver = {"DOP853": DOP853, "RK45": RK45}[method](
            rhs, t0, z0, t_end, max_step=max_step, rtol=rtol, atol=atol)

    def step(self) -> tuple[float, np.ndarray | None, str]:
        """(t, z, "") after one accepted step, or (t, None, the solver's message)."""
        calls = self.solver.nfev
        message = self.solver.step()
        # every attempt, accepted or rejected, evaluates n_stages stages (the last one,
        # at the new state, is the first one of the next step)
        attempts = (self.solver.nfev - calls) // self.solver.n_stages
        if self.solver.status == "failed":
            self.rejected += attempts
            return self.solver.t, None, message
        self.rejected += attempts - 1
        return self.solver.t, self.solver.y, ""


class _Adams:
    """Accepted steps of VODE's variable-order Adams method with functional iteration."""

    def __init__(self, rhs, t0, z0, t_end, rtol, atol, max_step):
        self.rhs, self.t_end, self.error = rhs, t_end, None
        self.solver = ode(self._f).set_integrator(
            "vode", method="adams", rtol=rtol, atol=atol,
            max_step=0.0 if np.isinf(max_step) else max_step)  # 0: no limit
        self.solver.set_initial_value(z0, t0)

    def _f(self, t, z):
        try:
            return self.rhs(t, z)
        except Exception as error:  # VODE turns it into ValueError("... must not return a tuple")
            self.error = error
            raise

    @property
    def rejected(self) -> int:
        # DVODE's IWORK(21) and IWORK(22), corrector convergence and error test failures
        # (scipy keeps the work arrays on ode._integrator)
        return int(self.solver._integrator.iwork[20] + self.solver._integrator.iwork[21])

    def step(self) -> tuple[float, np.ndarray | None, str]:
        """(t, z, "") after one accepted step, or (t, None, VODE's message)."""
        t = self.solver.t
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                z = self.solver.integrate(self.t_end, step=True)
                # VODE only warns when t + h == t and goes on: stop at the limit of scipy's
                # Runge-Kutta solvers, 10 spacings of the numbers at t
                stalled = self.solver.t - t < 10 * (np.nextafter(t, np.inf) - t)
                if self.solver.successful() and self.solver.t > self.t_end:
                    z = self.solver.integrate(self.t_end)  # interpolates back within the step
            except Exception:
                if self.error is None:
                    raise
                raise self.error from None
        if not self.solver.successful():
            reason = str(caught[-1].message) if caught else ""
            return t, None, f"vode returned {self.solver.get_return_code()}: {reason}"
        if stalled:
            return t, None, "the step size fell below 10 spacings of the numbers at t"
        return self.solver.t, z.copy(), ""


class _Recorder:
    """Stored states in physical coordinates with their energies; calls the callback."""

    def __init__(self, problem, rhs: _Rhs, callback):
        self.problem, self.rhs, self.callback = problem, rhs, callback
        self.rows = {name: [] for name in ("t", "q", "v", "a")}
        self.energies: dict[str, list[float]] = {}
        self.last_t = None

    def store(self, t: float, z: np.ndarray) -> None:
        q, v = self.rhs.physical(z)
        a = self.rhs.back(self.rhs(t, z)[self.rhs.n:])  # q'' = L^{-T} y''
        for name, value in (("t", t), ("q", q), ("v", v), ("a", a)):
            self.rows[name].append(value)
        for name, value in self.problem.energies(q, v, t).items():
            self.energies.setdefault(name, []).append(float(value))
        self.last_t = t
        if self.callback is not None:
            self.callback(t, q.copy(), v.copy())

    def result(self, **outcome) -> DynamicsResult:
        arrays = {name: np.array(rows) for name, rows in self.rows.items()}
        stored = arrays["t"].size
        return DynamicsResult(**arrays, multipliers=np.zeros((stored, 0)),
                              energies={k: np.array(v) for k, v in self.energies.items()},
                              constraint_residual=np.zeros(stored),
                              velocity_residual=np.zeros(stored), problem=self.problem,
                              **outcome)


def _check_problem(problem) -> int:
    """n_coordinates of an unconstrained DynamicProblem; TypeError or ValueError otherwise."""
    for method in ("mass_matrix", "forces", "energies"):
        if not callable(getattr(problem, method, None)):
            raise TypeError(f"problem: expected a DynamicProblem, got {type(problem).__name__} "
                            f"without a method {method!r}")
    n = positive_int("problem.n_coordinates", getattr(problem, "n_coordinates", None))
    m = positive_int("problem.n_constraints", getattr(problem, "n_constraints", None), 0)
    if m:
        raise ValueError(f"problem: expected every constraint eliminated for the explicit "
                         f"integrators, got {m} rows kept with multipliers; integrate them "
                         f"with the implicit integrators (ancf_fem.solvers.integrate)")
    return n


@with_blas_thread_policy
def integrate_explicit(problem: DynamicProblem, q0, v0, t_end: float, *,
                       method: str = "DOP853", rtol: float = 1e-8, atol=None,
                       t0: float | None = None, max_step: float | None = None,
                       store_every: int = 1, callback: Callable | None = None,
                       progress: bool = True) -> DynamicsResult:
    """Integrate ``M q'' + R(q, q', t) = 0`` from t0 to t_end explicitly, in Cholesky coordinates.

    Parameters
    ----------
    problem : DynamicProblem
        A system without constraints kept with multipliers
        (``n_constraints == 0``: every constraint eliminated). Its
        ``residual(q, v, t)`` is used if it has one (see the module
        docstring), else ``forces(q, v, t)[0]``.
    q0, v0 : array_like, shape (n_coordinates,)
        Initial coordinates and velocities.
    t_end : float
        End time (> t0); the last state is at t_end exactly.
    method : {"DOP853", "RK45", "adams"}
        Dormand-Prince 8(5,3) or 5(4) (the solvers of ``scipy.integrate.solve_ivp``,
        without dense output), or VODE's variable-order (1 to 12) Adams
        predictor-corrector with functional iteration
        (``scipy.integrate.ode("vode", method="adams")``), the explicit Adams
        family of Shabana (2023), sec. 6.9. Not LSODA: it switches to BDF, which damps.
    rtol : float in [MIN_RTOL, 1]
        Relative tolerance of the solver's local error control.
    atol : float > 0 or array_like of shape (2 n_coordinates,), optional
        Absolute tolerance of the Cholesky state (y, y'), as in ``solve_ivp``;
        default: rtol times the scales of y and y' (see Notes).
    t0 : float, optional
        Start time, default 0.
    max_step : float > 0, optional
        Largest step; default unbounded.
    store_every : int >= 1
        Store every ``store_every``-th accepted step, and always the first and
        the last state.
    callback : callable, optional
        ``callback(t, q, v)`` at every stored state, the first one included.
        It gets copies.
    progress : bool
        Show a tqdm progress bar over the time span on stderr (tqdm switches
        it off when stderr is not a terminal).

    Returns
    -------
    DynamicsResult
        ``multipliers`` has shape (n_stored, 0); ``constraint_residual`` and
        ``velocity_residual`` are zeros. ``n_steps`` counts the accepted
        steps, ``rejected_steps`` the rejected attempts (for "adams" VODE's
        error test and corrector convergence failures; for the Runge-Kutta
        methods counted from the evaluations, n_stages per attempt).
        ``force_evaluations`` counts the calls of ``residual`` (or
        ``forces``), including one for the check of q0 and one per stored
        state for its accelerations; ``tangent_evaluations`` is 0 with
        ``residual`` and equal to it otherwise (``forces`` computes the
        tangents). ``newton_iterations`` is 0 and ``factorizations`` 1 (the
        Cholesky factorization of M). With ``success=False`` and the solver's
        message when a step fails (see Notes); the states up to the last
        accepted step are kept, as in ``solve_ivp``.

    Raises
    ------
    TypeError, ValueError
        For invalid arguments, before any state is stored or handed to
        ``callback``: wrong types or shapes, non-finite q0 or v0, an
        inadmissible q0, a problem with constraints kept with multipliers, or
        a mass matrix that is not symmetric positive definite.

    Notes
    -----
    M is factored as a dense matrix (``scipy.linalg.cholesky``): memory n^2
    and O(n^2) work per force evaluation, fine up to a few thousand
    coordinates.

    The default atol is rtol times ``Y`` on y and ``V`` on y', with
    ``Y = max|y0|``, or ``(t_end - t0) max|y'0|`` if y0 = 0, or
    ``(t_end - t0)^2 max|y''0|`` if also y'0 = 0, or 1; and
    ``V = max(max|y'0|, sqrt(Y max|y''0|))``, or ``Y / (t_end - t0)`` if that
    is 0. ``sqrt(Y |y''|)`` is the speed of an oscillation of amplitude Y and
    acceleration amplitude |y''| (and of a fall from rest over Y), so the
    absolute tolerance matters only where a component passes through zero.
    Components faster than V / Y (the thickness modes of a beam) can carry
    velocity errors up to omega rtol Y: on the flexible pendulum (2 elements,
    0.05 s) adams at rtol 1e-8 differs from DOP853 at 1e-10 by 1.1e-5 in the
    kinetic-energy norm of v and by 8.5e-7 max|q| in q. Pass atol to tighten.

    A state the problem refuses (``InadmissibleStateError``, det F <= 0) fails
    the step attempt in which a stage reaches it, like a too large error: the
    solver retries with a smaller step (a too large first step of DOP853 does
    that on the flexible pendulum). The run ends with ``success=False`` and a
    message naming the last refused state when the step falls below 10
    spacings of the numbers at t.
    """
    n = _check_problem(problem)
    q0, v0 = vector("q0", q0, n), vector("v0", v0, n)
    t0 = 0.0 if t0 is None else number_in("t0", t0, -np.inf)
    t_end = real("t_end", t_end)
    if not (np.isfinite(t_end) and t_end > t0):
        raise ValueError(f"t_end: expected a finite number > t0 = {t0!r}, got {t_end!r}")
    if method not in METHODS:
        raise ValueError(f"method: expected one of {METHODS}, got {method!r}")
    rtol = number_in("rtol", rtol, MIN_RTOL, 1.0, closed_low=True)
    if atol is not None:
        atol = _atol(atol, n)
    max_step = np.inf if max_step is None else positive("max_step", max_step)
    store_every = positive_int("store_every", store_every)
    optional_callable("callback", callback)
    progress = flag("progress", progress)

    clock = time.perf_counter()
    L = _cholesky(problem.mass_matrix(), n)
    rhs = _Rhs(problem, L)
    z = np.concatenate([L.T @ q0, L.T @ v0])  # (y, y') = L^T (q, v)
    try:
        R0 = rhs.residual(t0, z)  # the check of q0, as at the start of the implicit integrators
    except InadmissibleStateError as error:
        raise ValueError(f"q0: expected an admissible state, got one the problem refuses: "
                         f"{error}") from None
    if atol is None:
        atol = _default_atol(z, rhs.derivative(z, R0), t_end - t0, rtol)
    if method == "adams":
        stepper = _Adams(rhs, t0, z, t_end, rtol, atol, max_step)
    else:
        stepper = _RungeKutta(method, rhs, t0, z, t_end, rtol, atol, max_step)
    recorder = _Recorder(problem, rhs, callback)
    recorder.store(t0, z)

    t, n_steps = t0, 0
    success, message = True, "the run reached t_end"
    with tqdm(total=t_end - t0, disable=None if progress else True, desc=method,
              bar_format="{l_bar}{bar}| t - t0 = {n:.4g} of {total:.4g} [{elapsed}<{remaining}]"
              ) as bar:
        while t < t_end:
            t_new, z_new, reason = stepper.step()
            if z_new is None:
                success = False
                message = f"{method} failed after t = {t:.6g}: {reason.rstrip('.')}"
                if rhs.refused is not None:
                    message += f"; the last state refused by the problem: {rhs.refused}"
                break
            rhs.refused = None  # refusals before an accepted step only shortened it
            n_steps += 1
            bar.update(t_new - t)
            t, z = t_new, z_new
            if n_steps % store_every == 0 or t == t_end:
                recorder.store(t, z)
    if recorder.last_t != t:
        recorder.store(t, z)
    return recorder.result(
        success=success, message=message, n_steps=n_steps, rejected_steps=stepper.rejected,
        newton_iterations=0, force_evaluations=rhs.calls,
        tangent_evaluations=0 if rhs.uses_residual else rhs.calls, factorizations=1,
        seconds=time.perf_counter() - clock)
