"""Where the compiled static Newton runs, and its Python side.

:func:`~ancf_fem.solvers.static.solve_static` runs its load steps and Newton
iterations in compiled code (:mod:`ancf_fem.kernels.static_newton`) with
``loop="compiled"``; ``loop="auto"`` (the default) runs the Python loop for
now, because building the compiled model costs more than the compiled loop
saves on the small models where the static solver's own cost shows.
Measured on the k = 3 planar cable cantilever (a fresh body per solve, one
BLAS thread, the machine shared; ``python benchmarks/bench_cantilever.py
--quick``): to 1e-3 L the compiled loop takes 1.25 ms with the model built in
the call (0.37 ms without it, medians of 15), the Python loop 0.77-0.96 ms;
building the model (:func:`~ancf_fem.model.assembly.compiled_model.compiled_body`)
costs 0.56 ms at 4 elements, mostly the scipy.sparse maps of the reduced
tangent (the typed lists of the kernels' arguments are one compiled call;
one dispatch per entry took 0.34 ms). It runs when
(:func:`static_model`)

* ``assemble`` is the bound method ``internal_force_and_tangent`` of a body
  whose class has a method ``compiled_static_model(e, free)`` (an
  :class:`~ancf_fem.model.bodies.ancf_body.ANCFBody`: cables, beams, planar beams;
  a :class:`~ancf_fem.model.bodies.solid.SolidBody`) that returns a model of arrays
  (:func:`~ancf_fem.model.assembly.compiled_model.compiled_body`) and not the reason it
  cannot; a subclass that overrides ``internal_force_and_tangent`` but not
  ``compiled_static_model`` runs in Python (the model would miss its change);
* ``state_load`` is None (its Newton matrix ``K - lam dQ/de`` is Python's);
* ``verbose`` is False (the lines per iteration are printed by the Python loop);
* the tangent's band is narrow enough for the compiled band factorization
  (:func:`ancf_fem.kernels.iteration_matrix.banded_pays`).

Every other option runs compiled: ``keep_history`` (the compiled loop
returns after every accepted step to copy it), ``describe_modes`` (used by
the support check in Python, below), ``require_stable``. Otherwise the
Python loop runs on the same kernels; ``solve_static(loop="compiled")``
raises ValueError with the reason instead and ``loop="python"`` always runs
the Python loop.

Same answers: the compiled loop makes the Python loop's load steps, Newton
iterations, convergence tests, backtracking and step control, raises the same
errors with the same messages (an inadmissible state is put into words by
calling ``assemble`` on it, the one Python call, made only for the message of
a :class:`~ancf_fem.errors.ConvergenceError`); what differs is the linear
solve: the band Cholesky (LU where a pivot is not positive) of
:mod:`ancf_fem.kernels.iteration_matrix` instead of LAPACK's dense LU or
SuperLU, so the iterates agree to round-off (tests/test_compiled_static.py).

The support and stability checks: the Python loop counts the eigenvalue
signs of K_ff by :func:`ancf_fem.stability.inertia`, which counts an
eigenvalue of the Jacobi-scaled S = D K_ff D as zero when |lambda| <= zero_tol
||S||_inf and first tries a Cholesky factor of S - zero_tol ||S||_inf I,
which proves (0, 0, n). The compiled loop makes that same test with the
band Cholesky (:func:`~ancf_fem.kernels.static_newton.positive_beyond_threshold`);
where it succeeds the counts are (0, 0, n) (``Inertia.method`` ``"band"``),
where it fails the Python ``inertia`` counts them on the same K_ff (so a
state with zero or negative eigenvalues, and an unsupported model, is
decided and reported as in the Python loop, by the dense or sparse method).
Both decide alike unless an eigenvalue of S lies within round-off of the
threshold, as the dense and sparse methods of ``inertia`` do.

Seconds: ``StaticResult.seconds`` holds ``"total"`` only (the whole call,
the building of the compiled model included): the assembly and the linear
solves run inside one compiled call, which has no clock, so they are not
split (the study harness reports a phase that is not there as NaN).
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp

from ..errors import InadmissibleStateError
from ..kernels import iteration_matrix, static_newton
from ..stability import ZERO_TOL, Inertia, inertia

__all__ = ["CAPACITY", "static_model", "solve_compiled"]

#: Accepted load levels the compiled loop records before it returns to hand them over.
CAPACITY = 64


def static_model(loop, assemble, e, free, state_load, verbose):
    """The compiled model of ``assemble`` on ``free`` (others held at ``e``), or None.

    None where ``loop`` is ``"python"`` or the compiled loop cannot run
    (module docstring); ``loop="compiled"`` then raises ValueError with the
    reason. An ``e`` that the body refuses raises its InadmissibleStateError.
    """
    if loop != "compiled":  # "auto" runs the Python loop for now (module docstring)
        return None
    model, reason = _model(assemble, e, free, state_load, verbose)
    if model is None and loop == "compiled":
        raise ValueError(f"loop: expected 'auto' or 'python' for this solve, got 'compiled': "
                         f"{reason}")
    return model


def _model(assemble, e, free, state_load, verbose):
    """(model, "") or (None, why the compiled loop cannot run)."""
    if state_load is not None:
        return None, "a state_load is given (its Newton matrix is assembled in Python)"
    if verbose:
        return None, "verbose=True prints every Newton iteration (from the Python loop)"
    owner, function = getattr(assemble, "__self__", None), getattr(assemble, "__func__", None)
    build = getattr(owner, "compiled_static_model", None)
    if owner is None or function is None or not callable(build):
        return None, ("assemble is not a bound method of a body with a method "
                      "compiled_static_model")
    home = next(cls for cls in type(owner).__mro__ if "compiled_static_model" in vars(cls))
    if function is not getattr(home, "internal_force_and_tangent", None):
        return None, (f"assemble is {type(owner).__name__}.{function.__name__}, not the "
                      f"internal_force_and_tangent that {home.__name__}.compiled_static_model "
                      "compiles")
    model, reason = build(e, free)
    if model is None:
        return None, reason
    if _layout(model.indptr, model.indices) is None:
        return None, (f"the tangent's band is wider than {iteration_matrix.MAX_BANDWIDTH} "
                      "(the compiled loop factorizes by the band)")
    return model, ""


#: (indptr bytes, indices bytes) -> (solver, pattern) or None (a band too wide), the last few.
_LAYOUTS = {}
LAYOUTS_KEPT = 8


def _layout(indptr, indices):
    """(solver, pattern) of the tangent's CSR pattern, or None where the band does not pay.

    The solver's ordering and band positions
    (:func:`~ancf_fem.kernels.iteration_matrix.band_solver`, 150-200 us with
    the band check for a small model, more than its whole compiled solve) depend on the pattern alone, so they are kept for the
    last :data:`LAYOUTS_KEPT` patterns; every call gets its own band arrays.
    """
    key = (np.asarray(indptr).tobytes(), np.asarray(indices).tobytes())
    if key not in _LAYOUTS:
        if len(_LAYOUTS) >= LAYOUTS_KEPT:
            _LAYOUTS.pop(next(iter(_LAYOUTS)))
        _LAYOUTS[key] = ((iteration_matrix.band_solver(indptr, indices, symmetric=True),
                          _pattern(indptr, indices, indptr.size - 1))
                         if iteration_matrix.banded_pays(indptr, indices) else None)
    layout = _LAYOUTS[key]
    if layout is None:
        return None
    solver, pattern = layout
    fresh = tuple(np.zeros_like(part) if isinstance(part, np.ndarray) and k >= 5 else part
                  for k, part in enumerate(solver))  # its own bands, pivots, kind and scratch
    return fresh, pattern


def _pattern(indptr, indices, n):
    """(rows, transpose, diagonal) of the CSR pattern; diagonal all -1 if it is not symmetric."""
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))
    columns = np.asarray(indices, dtype=np.int64)
    keys = rows * n + columns
    transposed = columns * n + rows
    transpose = np.minimum(np.searchsorted(keys, transposed), keys.size - 1)
    diagonal = np.full(n, -1, dtype=np.int64)
    if np.all(np.diff(keys) > 0) and np.array_equal(keys[transpose], transposed):
        on = np.flatnonzero(rows == columns)
        diagonal[rows[on]] = on
    else:  # no certificate: every count by inertia()
        transpose = np.arange(keys.size, dtype=np.int64)
    return rows, transpose.astype(np.int64), diagonal


class _Run:
    """The arrays of one compiled solve."""

    def __init__(self, model, e0, free, f_ext_free):
        self.model, self.e0, self.free = model, e0, free
        n, nnz = model.n, model.indices.size
        problem = model.problem()
        self.lists, self.arrays = problem[:3], problem[3:]
        self.solver, self.pattern = _layout(model.indptr, model.indices)
        self.work = model.work()
        self.state = (e0[free].copy(), np.zeros(n), np.zeros(nnz), np.zeros(n), np.zeros(n),
                      np.zeros(nnz), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
                      np.zeros(n), np.zeros(n), np.ascontiguousarray(f_ext_free, dtype=float),
                      np.zeros(nnz))

    def full(self, q):
        """The full coordinates with the free ones ``q``."""
        e = self.e0.copy()
        e[self.free] = q
        return e

    def tangent(self):
        """K_ff of the converged state as a CSR matrix (a copy)."""
        n = self.model.n
        return sp.csr_matrix((self.state[2].copy(), self.model.indices, self.model.indptr),
                             shape=(n, n))

    def counts(self):
        """Inertia of K_ff of the converged state: the band certificate, else ``inertia``."""
        start = time.perf_counter()
        if static_newton.positive_beyond_threshold(self.solver, self.pattern, self.state[2],
                                                   ZERO_TOL, self.state[13], self.state[9]):
            n = self.model.n
            return Inertia(0, 0, n, "band", time.perf_counter() - start)
        return inertia(self.tangent())


def solve_compiled(model, assemble, e0, free, f_ext_free, *, initial_step, min_step, max_step,
                   max_iterations, residual_tol, increment_tol, desired_iterations, max_growth,
                   divergence_factor, keep_history, describe_modes, require_stable, stopwatch):
    """:func:`~ancf_fem.solvers.static.solve_static` on the compiled ``model`` (validated inputs).

    ``assemble`` (the body's method) is called only to word an inadmissible
    state in an error message.
    """
    from .static import (MAX_BACKTRACKS, StaticResult, _check_stable, _check_supports,
                         _inadmissible_start, _norm, _stalled)

    run = _Run(model, e0, free, f_ext_free)
    lists, arrays, state, work = run.lists, run.arrays, run.state, run.work
    code = static_newton.start_state(*lists, arrays, run.solver, run.pattern, ZERO_TOL, state,
                                     work)
    if code == static_newton.START_INADMISSIBLE:  # compiled_body assembled e0 already
        _inadmissible_start(_refusal(assemble, e0, model, work))
    if code == static_newton.START_NONFINITE:
        raise ValueError("assemble: expected a finite f_int at e_start, got non-finite entries")
    if code == static_newton.START_UNCERTIFIED:
        _check_supports(run.tangent(), free, e0.size, describe_modes)
    force_scale = max(_norm(f_ext_free), _norm(state[1])) or 1.0
    start = (_norm(state[1]), _norm(f_ext_free), residual_tol * force_scale)
    settings = np.array([min_step, max_step, residual_tol * force_scale, increment_tol,
                         force_scale, divergence_factor, max_iterations, desired_iterations,
                         max_growth, 1.0 if keep_history else 0.0, MAX_BACKTRACKS])
    clock = np.array([0.0, initial_step, np.nan, np.nan])
    control = np.zeros(6, dtype=np.int64)
    levels, counts = np.zeros(CAPACITY), np.zeros(CAPACITY, dtype=np.int64)
    result = StaticResult(e0, [], [], 0, 0, [] if keep_history else None, loop="compiled")
    while True:
        code = static_newton.load_steps(*lists, arrays, run.solver, settings, clock, control,
                                        levels, counts, state, work)
        accepted = int(control[0])
        result.load_levels.extend(levels[:accepted].tolist())
        result.iterations.extend(counts[:accepted].tolist())
        if keep_history and accepted:
            result.history.append(run.full(state[0]))
        result.total_iterations, result.rejected_steps = int(control[1]), int(control[2])
        if code == static_newton.STOP:
            continue
        if code == static_newton.NONFINITE_TRIAL:
            assemble(run.full(state[6]))  # raises as the Python loop's call does
            raise ValueError("e: expected finite coordinates, got a Newton trial state with "
                             "non-finite entries")
        break
    if code == static_newton.FAILED:
        reason = static_newton.REASONS[int(control[4])]
        inadmissible = (_refusal(assemble, run.full(state[11]), model, work)
                        if control[5] else "")
        raise _stalled(result, float(clock[0]), float(clock[3]), reason, float(clock[2]),
                       min_step, inadmissible, start)
    result.e = run.full(state[0])
    result.stability = run.counts()
    result.seconds = {"total": stopwatch.seconds()["total"]}
    if require_stable:
        _check_stable(result)
    return result


def _refusal(assemble, e, model, work):
    """The message of the InadmissibleStateError that ``assemble(e)`` raises (the Python loop's)."""
    try:
        assemble(e)
    except InadmissibleStateError as error:
        return str(error)
    return f"e: not an admissible state: {model.describe(work[3])}"  # not expected
