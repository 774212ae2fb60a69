"""Static Newton-Raphson solver with adaptive load stepping.

The solver finds equilibrium states of

    R(e, lam) = f_int(e) - lam * f_ext = 0   (free DOFs only)

for a load factor ``lam`` increasing from 0 to 1 (dead loads). It is
element-agnostic: the system is seen only through a callback
``assemble(e) -> (f_int, K)`` returning the internal force vector and its
Jacobian ``K = d f_int / d e`` as a scipy sparse matrix. The load step
adapts to the Newton iteration counts (see :func:`solve_static`, Notes).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np
import scipy.sparse as sp

from ..errors import (ConvergenceError, InadmissibleStateError, UnconstrainedModesError,
                     UnstableEquilibriumError)
from ..stability import Inertia, inertia, zero_modes
from ..threads import with_blas_thread_policy
from ..validation import flag, index_array, number_in, optional_callable, positive_int, vector
from .sparse_lu import OrderedLU
from .timing import Stopwatch

__all__ = ["ConvergenceError", "StaticResult", "UnconstrainedModesError",
           "UnstableEquilibriumError", "solve_static"]

Assemble = Callable[[np.ndarray], tuple[np.ndarray, sp.spmatrix]]

#: Halvings of a Newton increment that lands in an inadmissible state before the attempt fails.
MAX_BACKTRACKS = 10
#: Free coordinates up to which the Newton equations are dense (LAPACK LU) instead of sparse
#: (SuperLU). Measured on the planar cable cantilever (k = 3, 8 iterations): dense 2.0 against
#: 3.2 ms at 32 free coordinates, 4.4 against 5.7 ms at 128, 8.2 against 7.5 ms at 192.
DENSE_LIMIT = 128
#: The choices of ``solve_static(loop=...)``.
LOOPS = ("auto", "compiled", "python")


@dataclass
class StaticResult:
    """Converged outcome of :func:`solve_static`.

    Attributes
    ----------
    e : ndarray, shape (N,)
        Equilibrium coordinates at ``lam = 1``.
    load_levels : list of float
        Accepted load factors in increasing order; the last one is 1.0.
    iterations : list of int
        Newton iterations (linear solves) of each accepted step.
    total_iterations : int
        Completed Newton iterations of all attempts, rejected ones included.
    rejected_steps : int
        Number of rejected (halved) load steps.
    history : list of ndarray or None
        With ``keep_history=True``, a copy of the converged coordinates of
        every accepted step (aligned with ``load_levels``); otherwise None.
    stability : Inertia
        Eigenvalue sign counts of the free tangent ``K_ff`` at ``e``
        (:func:`ancf_fem.stability.inertia`): ``stability.negative > 0``
        means an unstable equilibrium (for example the straight branch above
        a buckling load), ``stability.zero > 0`` a critical one.
    seconds : dict of str to float or None
        Wall-clock seconds (``time.perf_counter``) of the solve: ``"assembly"``
        (every call of ``assemble`` and ``state_load``), ``"linear_solve"``
        (the LU factorizations and solves of the Newton equations) and
        ``"total"`` (the whole call of :func:`solve_static`); the rest of
        ``"total"`` is input checks, the free blocks ``K_ff``, the
        convergence tests and the two stability checks. The compiled loop
        reports ``"total"`` only (:mod:`ancf_fem.solvers.compiled_static`).
    loop : str
        Where the load steps ran: ``"compiled"`` (the compiled static
        Newton, :mod:`ancf_fem.solvers.compiled_static`) or ``"python"``.
    """

    e: np.ndarray
    load_levels: list[float]
    iterations: list[int]
    total_iterations: int
    rejected_steps: int
    history: list[np.ndarray] | None = None
    stability: Inertia | None = None
    seconds: dict[str, float] | None = None
    loop: str = "python"
    q: np.ndarray | None = None
    body_result: Callable | None = field(default=None, repr=False, compare=False)

    def body(self, body):
        """What the result says of ``body``: a :class:`~ancf_fem.model.output.body_result.BodyResult`
        (positions, strains, stresses, energies at its points), for a result of
        ``solve_static(model, ...)``."""
        if self.body_result is None:
            raise TypeError("body: a result of solve_static(assemble, ...) does not know its "
                            "bodies; solve the model itself (solve_static(beam, free=..., "
                            "f_ext=...) or solve_static(system))")
        return self.body_result(body, self.e)


@dataclass
class _Attempt:
    """Outcome of one Newton solve at a fixed load factor."""

    e: np.ndarray
    f_int: np.ndarray
    K: sp.csr_matrix
    iterations: int
    residual_norm: float
    failure: str | None  # None when converged
    detail: str = ""  # the last inadmissible state met, if any


def _assemble_checked(assemble: Assemble, e: np.ndarray,
                      name: str = "assemble") -> tuple[np.ndarray, sp.csr_matrix]:
    """Call ``assemble(e)`` (or the state load ``name``) and check the shapes and types it returns."""
    n = e.size
    f_int, K = assemble(e)
    f_int = np.asarray(f_int, dtype=float)
    what = "f_int" if name == "assemble" else "Q"
    if f_int.shape != (n,):
        raise ValueError(f"{name}: expected {what} of shape ({n},), "
                         f"got shape {f_int.shape}")
    if not sp.issparse(K):
        raise TypeError(f"{name}: expected its Jacobian as a scipy.sparse matrix, "
                        f"got {type(K).__name__}")
    if K.shape != (n, n):
        raise ValueError(f"{name}: expected its Jacobian of shape ({n}, {n}), "
                         f"got shape {K.shape}")
    return f_int, K.tocsr()


class _FreeBlock:
    """The free block K[free][:, free] of sparse matrices through an index map.

    The map from the stored entries of K to the block is computed once per
    sparsity pattern (the compiled kernels keep theirs fixed), so a call costs one
    gather and one ``bincount`` (which sums duplicate entries) instead of two
    sparse slicings. The block is a dense array when ``dense``, otherwise CSC
    (what SuperLU factorizes).
    """

    def __init__(self, free: np.ndarray, n: int, dense: bool):
        self.dense, self.n_free = dense, free.size
        self._lu = OrderedLU()
        self._where = np.full(n, -1, dtype=np.intp)
        self._where[free] = np.arange(free.size)
        self._pattern = None  # copies of (indptr, indices) of the mapped K

    def _map(self, K: sp.csr_matrix) -> None:
        """Index map of K's pattern: stored entries ``_take`` to block positions ``_position``."""
        self._pattern = (K.indptr.copy(), K.indices.copy())
        rows = self._where[np.repeat(np.arange(K.shape[0]), np.diff(K.indptr))]
        cols = self._where[K.indices]
        self._take = np.flatnonzero((rows >= 0) & (cols >= 0))
        rows, cols, m = rows[self._take], cols[self._take], self.n_free
        if self.dense:
            self._position, self._size = rows * m + cols, m * m
            return
        keys, self._position = np.unique(cols * m + rows, return_inverse=True)  # column-major
        self._size = keys.size
        self._indices = keys % m
        self._indptr = np.searchsorted(keys // m, np.arange(m + 1))

    def __call__(self, K: sp.csr_matrix):
        """K[free][:, free] of the CSR matrix K: an (n_free, n_free) array, or CSC."""
        if (self._pattern is None or not np.array_equal(K.indptr, self._pattern[0])
                or not np.array_equal(K.indices, self._pattern[1])):
            self._map(K)
        values = np.bincount(self._position, weights=K.data[self._take], minlength=self._size)
        if self.dense:
            return values.reshape(self.n_free, self.n_free)
        return sp.csc_matrix((values, self._indices, self._indptr),
                             shape=(self.n_free, self.n_free))

    def solve_linear(self, K_ff, b: np.ndarray) -> np.ndarray | None:
        """K_ff^-1 b by LU with partial pivoting; None if a pivot is exactly zero.

        The sparse path keeps SuperLU's column ordering while the block's
        pattern is fixed (:class:`~ancf_fem.solvers.sparse_lu.OrderedLU`).
        """
        try:
            if self.dense:
                return np.linalg.solve(K_ff, b)
            return self._lu.factor(K_ff).solve(b)
        except (np.linalg.LinAlgError, RuntimeError):  # "Singular matrix", "exactly singular"
            return None


@dataclass(frozen=True)
class _Newton:
    """Newton-Raphson iteration on the free DOFs for a fixed load factor."""

    assemble: Assemble
    free: np.ndarray
    f_ext_free: np.ndarray
    state_load: Assemble | None
    residual_abs_tol: float
    increment_tol: float
    force_scale: float
    divergence_factor: float
    max_iterations: int
    verbose: bool
    block: _FreeBlock
    load_block: _FreeBlock
    linear_solve: Callable  # block.solve_linear, timed

    def solve(self, e: np.ndarray, f_int: np.ndarray, K: sp.csr_matrix,
              lam: float, step: float) -> _Attempt:
        """Iterate from the converged state ``(e, f_int, K)`` to load ``lam``.

        ``e`` is never modified; every iterate is a new array, so states
        handed to ``assemble`` are not mutated afterwards.
        """
        residual, K_ff = self.equations(e, f_int, K, lam)
        r_norm = _norm(residual)
        r_limit = self.divergence_factor * max(r_norm, self.force_scale)
        detail = ""  # message of the last inadmissible trial in this attempt
        for it in range(1, self.max_iterations + 1):
            de = self.linear_solve(K_ff, -residual)
            if de is None:
                return _Attempt(e, f_int, K, it - 1, r_norm, "singular stiffness matrix")
            if not np.all(np.isfinite(de)):
                return _Attempt(e, f_int, K, it - 1, r_norm, "non-finite increment")
            trial, length, error = self._admissible_iterate(e, de)
            if trial is None:
                return _Attempt(e, f_int, K, it, np.inf, "inadmissible state", error)
            detail = error or detail
            e, (f_int, K) = trial
            residual, K_ff = self.equations(e, f_int, K, lam)
            r_norm = _norm(residual)
            de_norm = length * _norm(de)
            if self.verbose:
                print(f"  load {lam:.6g} step {step:.3g} iter {it:2d} "
                      f"|R| {r_norm:.3e} |de| {de_norm:.3e}"
                      + (f" (step length {length:g})" if length < 1 else ""))
            if not np.isfinite(r_norm):
                return _Attempt(e, f_int, K, it, r_norm, "non-finite residual", detail)
            e_scale = max(_norm(e[self.free]), np.finfo(float).tiny)
            r_tol = max(self.residual_abs_tol, _round_off_floor(K_ff, e[self.free]))
            if length == 1 and r_norm <= r_tol and de_norm <= self.increment_tol * e_scale:
                return _Attempt(e, f_int, K, it, r_norm, None)
            if r_norm > r_limit:
                return _Attempt(e, f_int, K, it, r_norm, "diverging residual", detail)
        return _Attempt(e, f_int, K, self.max_iterations, r_norm, "iteration limit reached", detail)

    def equations(self, e, f_int, K, lam):
        """Free residual R = f_int - lam (f_ext + Q(e)) and its Jacobian K - lam dQ/de."""
        if self.state_load is None:
            return f_int[self.free] - lam * self.f_ext_free, self.block(K)
        Q, K_Q = _assemble_checked(self.state_load, e, "state_load")
        residual = f_int[self.free] - lam * (self.f_ext_free + Q[self.free])
        return residual, self.block(K) - lam * self.load_block(K_Q)

    def _admissible_iterate(self, e, de):
        """Newton iterate e + t de, halving t from 1 while ``assemble`` finds it inadmissible.

        The previous iterate ``e`` is admissible and det F is continuous in
        the coordinates, so a short enough step is admissible too. Returns ``((e_new, (f_int, K)), t,
        message)`` with the message of the last refusal ("" if none), or
        ``(None, t, message)`` after :data:`MAX_BACKTRACKS` halvings.
        """
        length, message = 1.0, ""
        for _ in range(MAX_BACKTRACKS + 1):
            trial = e.copy()
            trial[self.free] += length * de
            try:
                return (trial, _assemble_checked(self.assemble, trial)), length, message
            except InadmissibleStateError as error:
                message = str(error)
                length /= 2
        return None, length, message


def _round_off_floor(K_ff, e_free: np.ndarray) -> float:
    """eps || |K_ff| |e_free| ||_2: the residual change from rounding e to floating point."""
    return float(np.finfo(float).eps * np.linalg.norm(abs(K_ff) @ np.abs(e_free)))


def _norm(v: np.ndarray) -> float:
    """2-norm that returns inf instead of warning when a diverging vector overflows."""
    with np.errstate(over="ignore"):
        return float(np.linalg.norm(v))


def _growth(iterations: int, desired_iterations: int, max_growth: float) -> float:
    """Growth factor ``clip(desired_iterations / iterations, 1, max_growth)`` of an accepted step."""
    return min(max(desired_iterations / iterations, 1.0), max_growth)


@with_blas_thread_policy
def solve_static(assemble: Assemble, e_start=None, free=None, f_ext=None, *,
                 state_load: Assemble | None = None, t: float | None = None,
                 initial_step: float = 1.0, min_step: float = 1e-4,
                 max_step: float = 1.0, max_iterations: int = 25,
                 residual_tol: float = 1e-8, increment_tol: float = 1e-10,
                 desired_iterations: int | None = None, max_growth: float = 2.0,
                 divergence_factor: float = 1e6, keep_history: bool = False,
                 describe_modes: Callable[[np.ndarray], str] | None = None,
                 require_stable: bool = False, verbose: bool = False,
                 loop: str = "auto") -> StaticResult:
    """Solve ``f_int(e) = lam * f_ext`` on the free DOFs for ``lam`` from 0 to 1.

    The one entry point of statics, for a body, a system and any function:

    - ``solve_static(beam, free=free_coordinates(beam, clamp(beam, 0)), f_ext=f)``:
      a body (beam, cable, planar beam, solid) on its own coordinates;
    - ``solve_static(system)`` (or a reduced system): the independent
      coordinates of its reduced system, with its constraints eliminated and
      its gravity and loads at ``t``; constraints kept with multipliers are
      refused (ValueError);
    - ``solve_static(assemble, e_start, free, f_ext)``: any function.

    A model gives its problem through ``model.static_problem(e_start, free,
    f_ext, state_load, t)``
    (:mod:`ancf_fem.model.system.static_problem`); the solve is the same and
    the result's ``e`` holds the model's absolute coordinates, ``q`` those
    that were solved for, and ``result.body(beam)`` the body's view.

    Parameters
    ----------
    assemble : callable or model
        ``assemble(e) -> (f_int, K)`` with ``f_int`` of shape (N,) and
        ``K = d f_int / d e`` a scipy sparse (N, N) matrix (CSR preferred).
        Arrays passed to it are never modified afterwards. Or a model with
        ``static_problem`` (above).
    e_start : array_like, shape (N,)
        Initial coordinates; fixed DOFs keep these values exactly (default
        for a model: its e0; a system's must satisfy its constraints).
    free : array_like of int
        Indices of the free DOFs (non-empty, unique, in [0, N)); None for a
        system (its supports are its constraints).
    f_ext : array_like, shape (N,)
        External (dead) load at ``lam = 1``; only free entries are used
        (default for a body: none; None for a system, whose loads are its own).
    t : float, optional
        The time of a system's loads and prescribed motions (default its t0).
    state_load : callable, optional
        ``state_load(e) -> (Q, dQ/de)``: a load at ``lam = 1`` that depends on
        the state (e.g. the generalized moment G(e)^T M of Shabana (2023), eq. 19,
        :func:`ancf_fem.model.loads.moments.nodal_moment`), scaled by ``lam`` like
        ``f_ext``: the residual is ``f_int(e) - lam (f_ext + Q(e))`` and the
        Newton matrix ``K - lam dQ/de`` (not necessarily symmetric; the
        stability of the result is that of its symmetric part).
    initial_step : float in (0, 1]
        First load-factor increment. The default tries the whole load at
        once: the Newton iterations per step grow only slowly with the step
        (see Notes), so a full step that converges is the cheapest (the k = 3
        cantilever of ``demos/cantilever.py``, 16 elements: 16 iterations,
        against 34 in three steps from 0.25), and a failed first attempt
        costs only the iterations until its residual diverges (2 more on each
        hard case of ``benchmarks/bench_load_stepping.py``).
    min_step : float in (0, initial_step]
        A failed step is halved; if the halved step is below ``min_step``,
        :class:`ConvergenceError` is raised.
    max_step : float in [initial_step, 1]
        Upper bound for every step. Under load control a large step may
        converge to a neighbouring equilibrium where several lie close
        together; ``max_step`` bounds how far one step can reach.
    max_iterations : int >= 1
        Newton iterations (linear solves) allowed per step.
    residual_tol, increment_tol : float > 0
        Relative tolerances of the two convergence tests (see Notes).
    desired_iterations : int in [1, max_iterations], optional
        Newton iterations per step the step control aims at; default
        ``max(1, max_iterations // 2)`` (12 for the default 25).
    max_growth : float >= 1
        Largest factor by which the step grows after an accepted step.
    divergence_factor : float > 1
        A step fails as diverging when ``||R_free||`` exceeds
        ``divergence_factor * max(||R_free|| at the step start, F)``.
    keep_history : bool
        Store a copy of the converged coordinates of every accepted step.
    describe_modes : callable, optional
        ``describe_modes(modes) -> str`` puts zero-stiffness modes (N, k) into
        words for the error message, e.g. :meth:`ancf_fem.Beam.describe_modes`
        (rigid-body translations and rotations, the nodes a mode moves);
        without it the message names the largest coordinates.
    require_stable : bool
        Raise :class:`UnstableEquilibriumError` if the converged free tangent
        has a negative or zero eigenvalue (see ``StaticResult.stability``).
    verbose : bool
        Print (with ``print``, to stdout) one line per Newton iteration
        (load level, step, iteration, residual norm, increment norm and,
        when an inadmissible iterate was cut back, the step length), one
        line per accepted or rejected step and a last line with the
        stability of the result.
    loop : {"auto", "compiled", "python"}
        ``"compiled"`` runs the load steps and Newton iterations in compiled
        code (``assemble`` the ``internal_force_and_tangent`` of a body with
        compiled kernels, no ``state_load``, not ``verbose``, a narrow band:
        :mod:`ancf_fem.solvers.compiled_static`) and raises ValueError where
        they cannot run there; ``"python"`` runs the Python loop, and so does
        ``"auto"`` (the default) for now: building the compiled model costs
        more than it saves on small models (the module's measurements).
        Both make the same steps and iterations
        and raise the same errors; the states agree to round-off (the linear
        solves differ: band Cholesky or LU against dense LU or SuperLU).
        ``StaticResult.loop`` says which ran.

    Returns
    -------
    StaticResult
        Always a converged state; failures raise instead.

    Raises
    ------
    UnconstrainedModesError
        Before iterating, if the free tangent at ``e_start`` has zero
        eigenvalues: the supports leave rigid-body motions or mechanisms.
    ConvergenceError
        If the load step has to be halved below ``min_step``; when the last
        attempts ended in inadmissible states (``assemble`` raised
        :class:`~ancf_fem.errors.InadmissibleStateError`), the message says
        that no admissible state was found beyond the load level reached.
        A failure at load level 0 from an ``e_start`` out of equilibrium
        (f_int(e_start) != 0 on the free coordinates: a temperature change
        or another cause that the load factor does not scale) says so, and
        that the cause must be applied in parts.
    UnstableEquilibriumError
        With ``require_stable``, for an unstable or critical equilibrium.
    ValueError, TypeError
        For invalid inputs, an inadmissible ``e_start`` (for example a
        displacement vector where absolute coordinates are expected), or if
        ``assemble`` returns wrong shapes or types.

    Notes
    -----
    A Newton iterate ``e_k = e_{k-1} + de_k`` (with ``K_ff de_k = -R_free(e_{k-1})``)
    is converged when BOTH hold:

    * residual test: ``||R_free(e_k)||_2 <= residual_tol * F`` with the
      fixed force scale ``F = max(||f_ext_free||_2, ||f_int(e_start)_free||_2,
      ||Q(e_start)_free||_2)``,
      or ``F = 1`` if both are zero (then the test is absolute). ``F`` is
      the full-load magnitude (or the initial imbalance, e.g. from
      prescribed fixed DOFs), so the absolute residual tolerance is the same
      at every load level. The default 1e-8 sits above the round-off floor
      of f_int, about eps times the stress resultants, which in slender
      structures exceed the load by orders of magnitude (a beam with
      L/h = 100 carries EA = 1.2e5 EI/L^2: a floor near 1e-9 F). On fine
      meshes the floor of absolute coordinates, eps || |K_ff| |e_free| ||_2
      (the residual change when e is rounded to floating point), can exceed
      it; the test then uses that floor instead, and the increment test
      decides;
    * increment test: ``||de_k||_2 <= increment_tol * max(||e_k,free||_2, tiny)``
      with ``tiny`` the smallest positive normal float.

    At least one iteration is therefore done per step, and typically two
    even for a linear problem. ``increment_tol`` must stay above the
    round-off floor of the linear solve, roughly ``cond(K_ff) * eps``.

    A Newton attempt fails on: singular ``K_ff`` (an exactly zero pivot of its LU
    factorization), non-finite increment or residual, an inadmissible iterate
    (det F <= 0 somewhere, reported by ``assemble``), diverging residual (see
    ``divergence_factor``), or ``max_iterations`` reached. The last converged
    state is then restored and the step halved. Each step starts from the
    last converged state (whose first Newton correction is the tangent
    predictor).

    Linear algebra: the free block ``K_ff`` is gathered from ``K`` through an
    index map computed once per sparsity pattern (:class:`_FreeBlock`); with at
    most :data:`DENSE_LIMIT` free coordinates it is a dense array factorized by
    LAPACK (``numpy.linalg.solve``), otherwise a sparse matrix factorized by
    SuperLU (``splu``). Both give the same iterates to round-off, and the
    support and stability checks the same counts
    (:func:`ancf_fem.stability.inertia`, whose dense method first tries a
    Cholesky certificate of positive definiteness).

    Step control: a step ``d`` accepted after ``I`` Newton iterations sets
    the next step to

        ``h = min(d * clip(desired_iterations / I, 1, max_growth), max_step)``,

    except right after a rejected attempt, when ``h = d`` (the size that
    just failed is not tried again at once). The step grows in proportion
    to how much faster than desired the last one converged, is kept when
    that took ``desired_iterations`` or more, and shrinks only by halving
    after a failure. The step tried from ``lam`` is ``h``, except that the
    rest ``1 - lam`` is taken at once when it is at most
    ``min(1.5 h, max_step)``: no step leaves a remainder below ``h / 2``,
    and ``lam`` ends at exactly 1.

    Rationale: in absolute-coordinate beams the iterations per step grow
    only slowly with the step (about as ``d**0.35`` to ``d**0.6`` in the
    hard cases, which need 5 or more iterations even for tiny steps), so
    the iterations per unit load fall as the step grows and a step that
    converged is not worth giving up. For ``I ~ d**g`` the factor
    ``(desired_iterations / I)**(1/g)`` would hit the target in one step;
    the exponent 1 (Crisfield's rule uses 1/2) under-relaxes it for
    ``g < 1``: the distance to the target shrinks every step without
    overshooting, and the noise of a few iterations in the counts is not
    amplified. Aiming at half of ``max_iterations`` leaves room for that
    noise before an attempt fails, and a failed attempt costs up to
    ``max_iterations`` iterations.
    """
    if not callable(assemble):
        # A model: the same solve on its problem; every other argument passes unchanged.
        options = {name: value for name, value in locals().items()
                   if name not in ("assemble", "e_start", "free", "f_ext", "state_load", "t")}
        return _solve_model(assemble, e_start, free, f_ext, state_load, t, options)
    if t is not None:
        raise TypeError(f"t: expected None with a function assemble (t is a system's time), "
                        f"got {t!r}")
    stopwatch = Stopwatch()
    if loop not in LOOPS:
        raise ValueError(f"loop: expected one of {LOOPS}, got {loop!r}")
    body_method, assemble = assemble, stopwatch.wrap("assembly", assemble)
    e0 = vector("e_start", e_start)
    n = e0.size
    if np.size(f_ext) != n:
        raise ValueError(f"e_start, f_ext: expected vectors of one size N (the coordinates "
                         f"assemble takes), got {n} and {np.size(f_ext)}")
    free_idx = index_array("free", free, n)
    f_ext_free = vector("f_ext", f_ext, n)[free_idx]
    initial_step = number_in("initial_step", initial_step, 0.0, 1.0)
    min_step = number_in("min_step", min_step, 0.0, initial_step)
    max_step = number_in("max_step", max_step, initial_step, 1.0, closed_low=True,
                         low_name="initial_step")
    residual_tol = number_in("residual_tol", residual_tol, 0.0)
    increment_tol = number_in("increment_tol", increment_tol, 0.0)
    max_growth = number_in("max_growth", max_growth, 1.0, closed_low=True)
    divergence_factor = number_in("divergence_factor", divergence_factor, 1.0)
    max_iterations = positive_int("max_iterations", max_iterations, 1)
    optional_callable("state_load", state_load)
    keep_history, require_stable, verbose = (flag(name, value) for name, value in (
        ("keep_history", keep_history), ("require_stable", require_stable), ("verbose", verbose)))
    if desired_iterations is None:
        desired_iterations = max(1, max_iterations // 2)
    desired_iterations = positive_int("desired_iterations", desired_iterations, 1)
    if desired_iterations > max_iterations:
        raise ValueError("desired_iterations: expected an integer <= max_iterations = "
                         f"{max_iterations}, got {desired_iterations!r}")

    if loop != "python":
        from .compiled_static import solve_compiled, static_model
        try:
            model = static_model(loop, body_method, e0, free_idx, state_load, verbose)
        except InadmissibleStateError as error:
            _inadmissible_start(error)
        if model is not None:
            return solve_compiled(
                model, body_method, e0, free_idx, f_ext_free, initial_step=initial_step,
                min_step=min_step, max_step=max_step, max_iterations=max_iterations,
                residual_tol=residual_tol, increment_tol=increment_tol,
                desired_iterations=desired_iterations, max_growth=max_growth,
                divergence_factor=divergence_factor, keep_history=keep_history,
                describe_modes=describe_modes, require_stable=require_stable,
                stopwatch=stopwatch)

    e = e0.copy()
    try:
        f_int, K = _assemble_checked(assemble, e)
    except InadmissibleStateError as error:
        _inadmissible_start(error)
    if not np.all(np.isfinite(f_int)):
        raise ValueError("assemble: expected a finite f_int at e_start, got non-finite entries")
    dense = free_idx.size <= DENSE_LIMIT
    block = _FreeBlock(free_idx, n, dense)
    _check_supports(block(K), free_idx, n, describe_modes)
    if state_load is not None:
        state_load = stopwatch.wrap("assembly", state_load)
    force_scale = max(_norm(f_ext_free), _norm(f_int[free_idx]),
                      _norm(_assemble_checked(state_load, e, "state_load")[0][free_idx])
                      if state_load is not None else 0.0) or 1.0
    newton = _Newton(assemble, free_idx, f_ext_free, state_load, residual_tol * force_scale,
                     increment_tol, force_scale, divergence_factor, max_iterations,
                     bool(verbose), block, _FreeBlock(free_idx, n, dense),
                     stopwatch.wrap("linear_solve", block.solve_linear))

    result = StaticResult(e, [], [], 0, 0, [] if keep_history else None)
    start = (_norm(f_int[free_idx]), _norm(f_ext_free), residual_tol * force_scale)
    lam, step = 0.0, initial_step  # step <= max_step
    after_rejection = False
    inadmissible = ""  # the last inadmissible state met since the last accepted step
    while lam < 1.0:
        rest = 1.0 - lam
        if rest <= min(1.5 * step, max_step):
            step = rest
        target = 1.0 if step == rest else lam + step
        attempt = newton.solve(e, f_int, K, target, step)
        result.total_iterations += attempt.iterations
        if attempt.failure is None:
            lam, e, f_int, K = target, attempt.e, attempt.f_int, attempt.K
            inadmissible = ""
            result.load_levels.append(lam)
            result.iterations.append(attempt.iterations)
            if keep_history:
                result.history.append(e.copy())
            if verbose:
                print(f"accepted load {lam:.6g} (step {step:.3g}, "
                      f"{attempt.iterations} iterations)")
            if not after_rejection:
                step = min(step * _growth(attempt.iterations, desired_iterations, max_growth),
                           max_step)
            after_rejection = False
            continue
        result.rejected_steps += 1
        inadmissible = attempt.detail or inadmissible
        if verbose:
            print(f"rejected load {target:.6g} (step {step:.3g}): {attempt.failure}")
        if step / 2 < min_step:
            raise _stalled(result, lam, step, attempt.failure, attempt.residual_norm, min_step,
                           inadmissible, start)
        step /= 2
        after_rejection = True
    result.e = e
    K_ff = newton.equations(e, f_int, K, 1.0)[1]
    result.stability = inertia(0.5 * (K_ff + K_ff.T) if state_load is not None else K_ff)
    if verbose:
        counts = result.stability
        print(f"stability: {counts.negative} negative and {counts.zero} zero eigenvalue(s) of the "
              f"free tangent ({counts.method}, {counts.seconds:.3g} s)")
    result.seconds = stopwatch.seconds()
    if require_stable:
        _check_stable(result)
    return result


def _solve_model(model, e_start, free, f_ext, state_load, t, options):
    """:func:`solve_static` of ``model.static_problem(...)``, its result in the model's coordinates."""
    if not callable(getattr(model, "static_problem", None)):
        raise TypeError(f"assemble: expected a function assemble(e) -> (f_int, K) or a model "
                        f"with static_problem (a body or a System), got "
                        f"{type(model).__name__}")
    problem = model.static_problem(e_start, free, f_ext, state_load, t)
    if options["describe_modes"] is None:
        options["describe_modes"] = problem.describe_modes
    result = solve_static(problem.assemble, problem.start, problem.free, problem.f_ext,
                          state_load=problem.state_load, **options)
    return replace(result, e=problem.coordinates(result.e), q=result.e,
                   history=None if result.history is None else
                   [problem.coordinates(x) for x in result.history],
                   body_result=problem.body_result)


def _inadmissible_start(error):
    """Raise the ValueError of an ``e_start`` that assemble refuses with ``error``."""
    raise ValueError("e_start: expected absolute coordinates of an admissible state (such as "
                     "the reference coordinates e0; a displacement u enters as e0 + u), got "
                     f"a state that assemble refuses: {error}") from None


def _stalled(result, lam, step, failure, residual_norm, min_step, inadmissible, start):
    """The ConvergenceError of a failed ``step`` from ``lam`` whose half is below ``min_step``.

    ``start`` is (||f_int(e_start)||, ||f_ext||, the residual tolerance) on the free
    coordinates: a failure at load level 0 from a start out of equilibrium is named as
    a cause the load factor does not ramp.
    """
    summary = (f"no admissible state was found beyond load level {lam:.6g}"
               if failure == "inadmissible state" else
               f"load stepping stalled at load level {lam:.6g}")
    start_force, load, tolerance = start
    unramped = (
        f"; e_start is not in equilibrium at load level 0 (||f_int(e_start)|| = "
        f"{start_force:.3g} on the free coordinates, ||f_ext|| = {load:.3g}): a cause that "
        "the load factor does not scale, such as a temperature change, strains it at once; "
        "apply that cause in parts (a temperature change dT as dT / n, 2 dT / n, ..., each "
        "solved from the last solution)") if lam == 0 and start_force > tolerance else ""
    return ConvergenceError(
        f"{summary}: step {step:.3g} failed ({failure}, residual norm "
        f"{residual_norm:.3e}) and its half is below min_step={min_step:.3g}" + unramped
        + (f"; the attempts beyond it met inadmissible states: {inadmissible}"
           if inadmissible else ""),
        load_level=lam, failed_step=step,
        residual_norm=residual_norm, reason=failure,
        accepted_steps=len(result.load_levels), rejected_steps=result.rejected_steps,
        total_iterations=result.total_iterations)


def _check_stable(result):
    """Raise UnstableEquilibriumError if ``result.stability`` is not stable."""
    if result.stability.stable:
        return
    counts = result.stability
    raise UnstableEquilibriumError(
        f"the equilibrium at load level 1 is {'unstable' if counts.negative else 'critical'}: "
        f"the free tangent has {counts.negative} negative and {counts.zero} zero eigenvalue(s) "
        f"({counts.method} inertia, {counts.seconds:.3g} s)", result)


def _check_supports(K_ff, free, n, describe_modes):
    """Raise UnconstrainedModesError if K_ff (at e_start) has zero-stiffness modes."""
    counts = inertia(K_ff)
    if counts.zero == 0:
        return
    modes = np.zeros((n, counts.zero))
    modes[free] = zero_modes(K_ff, counts.zero)
    if describe_modes is not None:
        words = describe_modes(modes)
    else:
        largest = sorted({int(np.argmax(np.abs(mode))) for mode in modes.T})
        words = f"largest at coordinates {largest}"
    raise UnconstrainedModesError(
        f"free: expected supports that leave no mode without stiffness, got free coordinates "
        f"that leave {counts.zero} ({words}); fix them with supports (clamp, clamp_position) "
        "or constraints", modes)
