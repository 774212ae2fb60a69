"""Exceptions shared by the models and the solvers.

Solvers catch :class:`InadmissibleStateError` from a model's callbacks and
treat the state as a failed attempt; the other errors are raised to the user.
"""


class InadmissibleStateError(ValueError):
    """A state that is not a deformation: det F <= 0 at a quadrature point (inverted material)."""


class UnconstrainedModesError(ValueError):
    """The free coordinates leave modes without stiffness (rigid-body motions, mechanisms).

    ``modes`` (N, k) holds an orthonormal basis of those modes in the global
    coordinates (zero on the fixed ones).
    """

    def __init__(self, message, modes):
        super().__init__(message)
        self.modes = modes


class ConvergenceError(RuntimeError):
    """Load stepping stalled: Newton failed and the step fell below ``min_step``.

    Attributes
    ----------
    load_level : float
        Last converged (accepted) load factor.
    failed_step : float
        Load step of the last failed Newton attempt.
    residual_norm : float
        Residual norm ``||R_free||_2`` at the end of that attempt
        (may be inf or nan).
    reason : str
        Why that attempt failed, e.g. ``"iteration limit reached"`` or
        ``"inadmissible state"``.
    accepted_steps, rejected_steps, total_iterations : int
        The cost of the run up to the failure: load steps accepted and
        rejected, Newton iterations of all attempts.
    """

    def __init__(self, message, *, load_level, failed_step, residual_norm, reason,
                 accepted_steps=0, rejected_steps=0, total_iterations=0):
        super().__init__(message)
        self.load_level = load_level
        self.failed_step = failed_step
        self.residual_norm = residual_norm
        self.reason = reason
        self.accepted_steps = accepted_steps
        self.rejected_steps = rejected_steps
        self.total_iterations = total_iterations


class UnstableEquilibriumError(RuntimeError):
    """A converged equilibrium whose free tangent has negative or zero eigenvalues.

    ``result`` is the converged :class:`~ancf_fem.solvers.static.StaticResult`, with
    its ``stability`` (the inertia of the free tangent).
    """

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result


class PoissonLockingWarning(UserWarning):
    """A beam model that is known to lock in bending for nu > 0 (a law without a locking remedy)."""
