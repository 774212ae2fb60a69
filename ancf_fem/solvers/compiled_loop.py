"""Where the compiled step loop runs, and its Python side (:class:`CompiledSteps`).

:func:`~ancf_fem.solvers.integrate` runs the steps of the generalized-alpha
family in compiled code (:mod:`ancf_fem.kernels.time_loop`) when

* the scheme is a :class:`~ancf_fem.solvers.scheme.Scheme` (generalized-alpha,
  HHT, Newmark), or the energy-conserving scheme on continuum bodies with
  laws linear in E (the discrete gradient; not with prescribed motions or
  time-dependent loads, which run in Python);
* the problem has a method ``compiled_model()`` that returns a model of
  arrays (:class:`~ancf_fem.model.assembly.compiled_model.CompiledModel`; a
  :class:`~ancf_fem.model.system.reduced_system.ReducedSystem` of compiled bodies
  and built-in constraints, with Kelvin-Voigt damping or none) and not the
  reason it cannot;
* the iteration matrix is banded enough for the compiled banded
  factorization (:func:`ancf_fem.kernels.iteration_matrix.banded_pays`).

Otherwise the Python loop runs, on the same compiled force kernels.
``integrate(loop="compiled")`` raises with the reason instead, and
``loop="python"`` always runs the Python loop. Both loops take the same
steps with the same iterations and the same factorization (see
:mod:`ancf_fem.solvers.step`), so they agree to round-off
(tests/test_compiled_loop.py).

The driver calls :meth:`CompiledSteps.advance` once per chunk of steps: up to
the next state that it stores (``store_every``), checkpoints, or the end. A
model with prescribed motions or loads given as functions of time takes one
step attempt per compiled call: Python evaluates g, g'' and the loads once
per attempt, at its time (not tabulated: the adaptive step control makes the
times), and the compiled step uses them.
"""

from __future__ import annotations

from dataclasses import astuple

import numpy as np
import scipy.sparse as sp

from ..kernels import iteration_matrix, time_loop
from .energy_conserving import EnergyConserving
from .scheme import Scheme
from . import step
from .step import State, next_step

__all__ = ["LOOPS", "CompiledSteps", "compiled_problem"]

#: The choices of ``integrate(loop=...)``.
LOOPS = ("auto", "compiled", "python")


def compiled_problem(problem, scheme):
    """(the problem's compiled model, "") or (None, why the compiled loop cannot run it).

    The band of the iteration matrix is checked by the caller (``integrate``),
    which knows the linear solver asked for.
    """
    if not isinstance(scheme, (Scheme, EnergyConserving)):
        return None, f"the {scheme.name} scheme has no compiled loop"
    build = getattr(problem, "compiled_model", None)
    if not callable(build):
        return None, f"a {type(problem).__name__} has no compiled model (no method compiled_model)"
    model, why = build()
    if model is not None and isinstance(scheme, EnergyConserving) and model.no_discrete_gradient:
        return None, model.no_discrete_gradient
    return model, why


class CompiledSteps:
    """The compiled steps of one run of ``integrate`` (the stepper interface of its Python loop)."""

    name = "compiled"

    def __init__(self, model, scheme, counts, scales, mode, settings):
        self.model, self.counts, self.settings = model, counts, settings
        energy_conserving = isinstance(scheme, EnergyConserving)
        self.problem, self.work = model.problem(), model.work(energy_conserving)
        # the energy-conserving tangent is not symmetric, nor are the damping Jacobians, and a
        # saddle matrix is not definite: band LU
        self.solver = iteration_matrix.band_solver(
            model.indptr, model.indices, symmetric=not energy_conserving and model.symmetric)
        self.scheme = np.array(astuple(scheme) or (0.0,) * 4, dtype=float)
        self.values = np.array([settings.t_end, settings.h, settings.min_step, settings.tol,
                                settings.max_iterations, mode == "modified", settings.adaptive,
                                scales.force, scales.length, step.DIVERGENCE_FACTOR,
                                step.CONTRACTION, step.KEPT_SOLVES, step.MAX_BACKTRACKS,
                                settings.growth_steps, model.rheonomic is not None,
                                energy_conserving, scales.constraint], dtype=float)
        self.stops = np.array([settings.store_every, settings.checkpoint_every], dtype=np.int64)
        self.state, self.multipliers = np.zeros((4, model.n)), np.zeros(model.m)
        #: t, step, the last failed step, the step size of the kept factorization (NaN: none)
        self.clock = np.full(4, np.nan)
        self.control = np.zeros(5, dtype=np.int64)
        self.factor = np.zeros(3, dtype=np.int64)

    def advance(self, run):
        """Steps until a state to store (None) or a step that failed for good ((reason, h)).

        A rheonomic model takes one step attempt per compiled call, its g and
        loads set at the attempt's time (:func:`next_step`) before it.
        """
        if self.model.rheonomic is None:
            return self._call(run)
        while run.state.t < self.settings.t_end:
            self.model.at(next_step(run.state.t, run.step, self.settings.t_end)[1])
            index = run.index
            failure = self._call(run)
            if failure is not None or (run.index > index and self.settings.stop(
                    run.index, run.state.t)):
                return failure
        return None

    def _call(self, run):
        """One call of the compiled loop from the ``run``'s state (see :meth:`advance`)."""
        s = run.state
        for row, value in zip(self.state, (s.q, s.v, s.a, s.qdd)):
            row[:] = value
        self.multipliers[:] = s.lam
        self.clock[0], self.clock[1] = s.t, run.step
        self.control[:] = (run.streak, run.index, 0, 0, 0)
        counts = np.zeros(4, dtype=np.int64)
        code = time_loop.advance(*self.problem[:3], *self.model.damped, self.problem[3:],
                                 self.solver, self.scheme, self.values, self.stops, self.state,
                                 self.multipliers, self.clock, self.control, counts, self.factor,
                                 self.work)
        run.state = State(float(self.clock[0]), *(row.copy() for row in self.state),
                          self.multipliers.copy())
        run.step, run.streak, run.index = float(self.clock[1]), int(self.control[0]), int(
            self.control[1])
        run.n_steps += int(self.control[2])
        run.rejected += int(self.control[3])
        for name, count in zip(("force_evaluations", "tangent_evaluations", "newton_iterations",
                                "factorizations"), counts):
            setattr(self.counts, name, getattr(self.counts, name) + int(count))
        if code != time_loop.FAILED:
            return None
        return self._reason(int(self.control[4])), float(self.clock[2])

    def _reason(self, code):
        """The words of the Python loop for a failure ``code`` of :mod:`ancf_fem.kernels.time_loop`."""
        if code == time_loop.INADMISSIBLE:
            return f"inadmissible state: e: not an admissible state: {self.model.describe(self.work[3])}"
        if code == time_loop.NO_CONVERGENCE:
            return f"no convergence in max_iterations={self.settings.max_iterations} iterations"
        return time_loop.REASONS[code]

    def kept_matrix(self):
        """(the factorized matrix, its step size) for a checkpoint; (None, None) if none."""
        if np.isnan(self.clock[3]):
            return None, None
        size, S = self.model.n + self.model.m, self.work[10]
        return sp.csc_matrix(sp.csr_matrix((S.copy(), self.model.indices, self.model.indptr),
                                           shape=(size, size))), float(self.clock[3])

    def kept_tangent(self):
        """The last tangent evaluated (the round-off floor's) for a checkpoint; None if none."""
        if not self.factor[2]:
            return None
        n, size = self.model.n, self.model.n + self.model.m
        return sp.csr_matrix((self.work[7].copy(), self.model.indices, self.model.indptr),
                             shape=(size, size))[:n, :n]

    def restore(self, matrix, h, tangent):
        """Take a checkpoint's kept ``matrix`` (factorized, of the step ``h``; or None) and
        last ``tangent`` (or None)."""
        if tangent is not None:
            self.work[7][:] = self._values(tangent, "tangent")
            self.factor[2] = 1
        if matrix is not None:
            S = self.work[10]
            S[:] = self._values(matrix, "matrix")
            self.counts.factorizations += 1
            if iteration_matrix.factorize(self.solver, S):
                self.clock[3] = h

    def _values(self, A, name):
        """The values of the sparse matrix A in the iteration pattern (zero where A has none)."""
        A = sp.csr_matrix(A)
        A.sum_duplicates()
        size = self.model.n + self.model.m
        keys = np.repeat(np.arange(size, dtype=np.int64), np.diff(self.model.indptr)) * size + \
            self.model.indices
        A_keys = np.repeat(np.arange(A.shape[0], dtype=np.int64), np.diff(A.indptr)) * size + \
            A.indices
        where = np.minimum(np.searchsorted(keys, A_keys), keys.size - 1)
        if np.any(keys[where] != A_keys):
            raise ValueError(f"restart: expected a kept {name} with the pattern of the iteration "
                             f"matrix, got one with entries outside it")
        values = np.zeros(keys.size)
        values[where] = A.data
        return values
