"""The implicit integrators' step loop in Python, and what both loops share of a run.

:func:`~ancf_fem.solvers.implicit.integrate` runs its steps in chunks through
a stepper: :class:`PythonSteps` (here: any problem, any scheme, the Newton
iteration of :mod:`ancf_fem.solvers.step`) or
:class:`~ancf_fem.solvers.compiled_loop.CompiledSteps`. A stepper's
``advance(run)`` takes steps from the :class:`Run`'s state until the next
state that :meth:`Settings.stop` stores or checkpoints, or the end, and
returns None, or (reason, h) for a step that failed for good.
"""

from __future__ import annotations

from dataclasses import dataclass

import scipy.sparse as sp

from .energy_conserving import EnergyConserving, EnergyConservingStep
from .generalized_alpha import GeneralizedAlphaStep
from .scheme import Scheme
from .step import Calls, Factorization, Scales, State, next_step
from .step import newton as newton_attempt

__all__ = ["GROWTH_STEPS", "STEPS", "PythonSteps", "Run", "Settings"]

#: Accepted steps at a reduced step size after which the step doubles (towards h).
GROWTH_STEPS = 4
#: The step equations of each scheme type.
STEPS = {Scheme: GeneralizedAlphaStep, EnergyConserving: EnergyConservingStep}


@dataclass
class Run:
    """Where a run is: the state, the step size and its growth streak, the step index, the counts."""

    state: State
    step: float
    streak: int
    index: int
    n_steps: int = 0
    rejected: int = 0


@dataclass(frozen=True)
class Settings:
    """The settings of :func:`integrate` that the steppers need."""

    t_end: float
    h: float
    min_step: float
    tol: float
    max_iterations: int
    adaptive: bool
    store_every: int
    checkpoint_every: int  # 0: none
    growth_steps: int = GROWTH_STEPS

    def stop(self, index: int, t: float) -> bool:
        """Whether the state after step ``index``, at ``t``, is stored or checkpointed."""
        return (index % self.store_every == 0 or t == self.t_end
                or (self.checkpoint_every > 0 and index % self.checkpoint_every == 0))


class PythonSteps:
    """The step loop in Python on the problem's callbacks (any problem, any scheme)."""

    name = "python"

    def __init__(self, scheme, calls: Calls, M, scales: Scales, factorization: Factorization,
                 settings: Settings):
        self.scheme, self.calls, self.M, self.scales = scheme, calls, M, scales
        self.factorization, self.settings = factorization, settings

    def advance(self, run: Run):
        """Steps until a state to store (None) or a step that failed for good ((reason, h))."""
        settings, factorization = self.settings, self.factorization
        equations = STEPS[type(self.scheme)]
        while run.state.t < settings.t_end:
            d, t_new = next_step(run.state.t, run.step, settings.t_end)
            for full in (False, True):  # a failed modified attempt is repeated by full Newton
                new, reason = newton_attempt(
                    equations(self.scheme, self.calls, self.M, run.state, d, t_new), self.calls,
                    self.scales, settings.max_iterations, settings.tol, factorization, full)
                if new is not None or not factorization.reused:
                    break
            if new is None:
                factorization.discard()
                run.rejected += 1
                if settings.adaptive and d / 2 >= settings.min_step:
                    run.step, run.streak = d / 2, 0
                    continue
                return reason, d
            run.state, run.n_steps, run.index = new, run.n_steps + 1, run.index + 1
            if run.step < settings.h:
                run.streak += 1
                if run.streak >= settings.growth_steps:
                    run.step, run.streak = min(2 * run.step, settings.h), 0
            if settings.stop(run.index, run.state.t):
                return None
        return None

    def kept_matrix(self):
        """(the factorized matrix, its step size) for a checkpoint; (None, None) if none."""
        return self.factorization.matrix, self.factorization.h

    def kept_tangent(self):
        """The last tangent evaluated (the round-off floor's) for a checkpoint; None if none."""
        return self.calls.last_tangent

    def restore(self, matrix, h, tangent):
        """Take a checkpoint's kept ``matrix`` (factorized, of the step ``h``; or None) and
        last ``tangent`` (or None)."""
        if tangent is not None:
            self.calls.last_tangent = sp.csr_matrix(tangent)
        if matrix is not None:
            self.factorization.restore(matrix, h)
