"""What the implicit integrators share: the checked problem callbacks and Newton's method on a step.

A scheme describes one step by a :class:`StepEquations` object: the unknowns
are the new coordinates q and the multipliers lambda; the scheme's other
variables (v, accelerations) are linear in q. Each variable is updated by
its own multiple of the Newton increment dq, as a sum of increments: neither
the accelerations (q - q_n)/h^2 of a tiny step nor the coordinates of a far-off
predictor lose digits to cancellation. :func:`newton` solves the equations with the
convergence tests of :func:`ancf_fem.solvers.implicit.integrate` (Notes there),
with the LU factorization of the iteration matrix that a :class:`Factorization`
keeps across iterations and steps (modified Newton) or renews at every
iteration (full Newton).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp

from ..errors import InadmissibleStateError
from ..validation import positive_int
from .scheme import SaddleMatrix
from .banded_lu import LINEAR_SOLVERS, linear_solver
from .static import MAX_BACKTRACKS

#: A Newton attempt fails as diverging when its normalized residual exceeds this
#: factor times max(1, its value at the predictor).
DIVERGENCE_FACTOR = 1e6
#: Modified Newton renews the factorization when an iteration reduced the normalized
#: residual by less than this factor while the residual tests still fail.
CONTRACTION = 0.1
#: ... and when an attempt has made this many solves with a factorization of an earlier one.
KEPT_SOLVES = 3
#: Newton modes of :func:`newton` (``integrate(newton=...)``).
NEWTON_MODES = ("modified", "full")


@dataclass(frozen=True)
class State:
    """Integrator state after an accepted step: algorithmic accelerations a and physical q''."""

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    qdd: np.ndarray
    lam: np.ndarray


@dataclass(frozen=True)
class Scales:
    """Scales of the convergence tests, fixed at the start (see ``integrate``, Notes)."""

    force: float
    length: float
    constraint: float


@dataclass
class Counts:
    force_evaluations: int = 0
    tangent_evaluations: int = 0
    newton_iterations: int = 0
    factorizations: int = 0


def next_step(t: float, step: float, t_end: float) -> tuple[float, float]:
    """(h, t_new) of the next step attempt from ``t``: the step, or the rest to t_end where it
    is at most ``(1 + 1e-8)`` times the step (the compiled loop decides alike)."""
    rest = t_end - t
    return (rest, t_end) if rest <= step * (1 + 1e-8) else (step, t + step)


def norm(x) -> float:
    """Max norm (0 for an empty vector) that returns inf instead of warning on overflow."""
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.max(np.abs(x), initial=0.0))


def matrix_norm(A) -> float:
    """Infinity norm (largest absolute row sum) of a sparse matrix; 0 if empty."""
    return norm(np.asarray(abs(A).sum(axis=1)))


def abs_product(A, x) -> np.ndarray:
    """|A| |x| for a sparse matrix A (elementwise absolute values), without forming |A|."""
    A = A.tocsr()
    rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    return np.bincount(rows, weights=np.abs(A.data) * np.abs(x)[A.indices], minlength=A.shape[0])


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
    if value.format == "csr" and value.dtype == float:
        return value
    return sp.csr_matrix(value, dtype=float)


class Calls:
    """The problem's callbacks with checked outputs; counts the force evaluations.

    Without constraints kept with multipliers (m = 0) ``constraints`` returns
    the empty residual and Jacobian without calling the problem. ``residual``
    uses the problem's optional ``residual`` (forces without tangents) if it
    has one (``has_residual``), else ``forces``.
    """

    def __init__(self, problem, counts: Counts):
        self.problem, self.counts = problem, counts
        self.require(("mass_matrix", "forces", "constraints", "constraint_hessian",
                      "constraint_rates", "energies"))
        self.n = positive_int("problem.n_coordinates", getattr(problem, "n_coordinates", None))
        self.m = positive_int("problem.n_constraints", getattr(problem, "n_constraints", None), 0)
        self._no_constraints = (np.zeros(0), sp.csr_matrix((0, self.n)))
        self.has_residual = callable(getattr(problem, "residual", None))
        #: K of the last call of :meth:`forces` (None before the first)
        self.last_tangent = None

    def require(self, methods, what="a DynamicProblem"):
        """Raise TypeError unless the problem has every one of ``methods``."""
        for method in methods:
            if not callable(getattr(self.problem, method, None)):
                raise TypeError(f"problem: expected {what}, got {type(self.problem).__name__} "
                                f"without a method {method!r}")

    def mass_matrix(self) -> sp.csr_matrix:
        return _matrix("problem.mass_matrix: M", self.problem.mass_matrix(), (self.n, self.n))

    def residual(self, q, v, t):
        if not self.has_residual:
            return self.forces(q, v, t)[0]
        self.counts.force_evaluations += 1
        return _array("problem.residual: R", self.problem.residual(q, v, t), (self.n,))

    def forces(self, q, v, t):
        self.counts.force_evaluations += 1
        self.counts.tangent_evaluations += 1
        R, K, D = self.problem.forces(q, v, t)
        square = (self.n, self.n)
        self.last_tangent = _matrix("problem.forces: K", K, square)
        return (_array("problem.forces: R", R, (self.n,)), self.last_tangent,
                None if D is None else _matrix("problem.forces: D", D, square))

    def discrete_gradient_forces(self, q_previous, q, t_previous, t):
        self.counts.force_evaluations += 1
        self.counts.tangent_evaluations += 1
        R, K = self.problem.discrete_gradient_forces(q_previous, q, t_previous, t)
        return (_array("problem.discrete_gradient_forces: R", R, (self.n,)),
                _matrix("problem.discrete_gradient_forces: K", K, (self.n, self.n)))

    def constraints(self, q, t):
        if not self.m:  # nothing to evaluate: the empty residual and Jacobian, built once
            return self._no_constraints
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


class StepEquations(Protocol):
    """The equations of one step in the unknowns (q, lambda) of the new state.

    The dynamic rows are multiplied by ``scale`` and the matrix acts on the
    unknowns (q, scale lambda), so that it stays bounded as h -> 0. The
    variables X = (q, v, ...) of the scheme start at ``start`` and change
    by ``rates[i] dq`` when q changes by dq (``rates[0]`` = 1).
    """

    scale: float
    start: tuple[np.ndarray, ...]
    rates: tuple[float, ...]
    lam_p: np.ndarray

    def evaluate(self, X, lam, tangent: bool) -> tuple[np.ndarray, np.ndarray]:
        """(r, C): the dynamic residual and the constraints at (X, lambda).

        ``tangent`` asks for the tangents with them (the matrix will be
        needed); without it a scheme may leave them to :meth:`floor` and
        :meth:`matrix`, which evaluate them at this iterate if they must.
        Raises InadmissibleStateError for a state the forces refuse.
        """

    def floor(self, X, lam) -> float:
        """The round-off floor of r at the last evaluated iterate (X, lambda)."""

    def matrix(self, X, lam, saddle: SaddleMatrix) -> sp.csc_matrix:
        """Scaled Newton matrix at the last evaluated iterate, assembled by ``saddle``.

        It depends on the step only through ``h`` (the attribute).
        """

    def state(self, X, lam) -> State:
        """The new state of the converged unknowns."""


class Factorization:
    """The LU factorization of the iteration matrix, kept across Newton iterations and steps.

    With ``mode="full"`` :meth:`solve` factorizes the matrix at every
    iteration (Newton's method). With ``mode="modified"`` it keeps the last
    factorization and renews it, at the current iterate, when asked to
    (``refresh``: :func:`newton` asks after an iteration with a poor
    contraction) and when it is :meth:`stale`: none yet or after
    :meth:`discard` (a failed step), another step size, or ``KEPT_SOLVES``
    solves in the current attempt with a factorization of an earlier one.
    ``reused`` tells whether the current attempt (since :meth:`begin`)
    solved with a factorization made at an earlier iterate. ``matrix`` is the
    factorized matrix and ``h`` its step size (None before the first one): a
    checkpoint keeps them, so that a restarted run renews the same
    factorization. ``linear_solver`` (:data:`~ancf_fem.solvers.banded_lu.LINEAR_SOLVERS`)
    chooses the factorization at the first matrix
    (:func:`~ancf_fem.solvers.banded_lu.linear_solver`); ``symmetric``: the
    matrices are symmetric by construction (the band tries Cholesky first).
    """

    def __init__(self, mode: str, counts: Counts, linear_solver: str = "auto",
                 symmetric: bool = False):
        if mode not in NEWTON_MODES:
            raise ValueError(f"newton: expected one of {NEWTON_MODES}, got {mode!r}")
        if linear_solver not in LINEAR_SOLVERS:
            raise ValueError(f"linear_solver: expected one of {LINEAR_SOLVERS}, got "
                             f"{linear_solver!r}")
        self.mode, self.counts = mode, counts
        self.linear_solver, self.symmetric = linear_solver, symmetric
        self.saddle, self._factorizer = SaddleMatrix(), None  # chosen at the first matrix
        self.matrix = self.h = self._lu = None
        self.reused, self._kept_solves = False, 0

    def begin(self) -> None:
        """Start a step attempt."""
        self.reused, self._kept_solves = False, 0

    def discard(self) -> None:
        """Forget the factorization: the next solve factorizes."""
        self.matrix = self.h = self._lu = None

    def restore(self, matrix, h: float) -> None:
        """Factorize a kept ``matrix`` of the step size ``h`` (from a checkpoint)."""
        self.discard()
        self._factorize(sp.csc_matrix(matrix), h)

    def stale(self, equations: StepEquations) -> bool:
        """Whether the next solve factorizes whatever the contraction (see the class)."""
        return (self.mode == "full" or self._lu is None or self.h != equations.h
                or self._kept_solves >= KEPT_SOLVES)

    def solve(self, equations: StepEquations, X, lam, rhs, refresh: bool) -> np.ndarray:
        """The solution of the iteration matrix (renewed at X, lambda as described above) and rhs.

        Raises RuntimeError for an exactly singular matrix (and forgets it).
        """
        if refresh or self.stale(equations):
            self.discard()
            self._factorize(equations.matrix(X, lam, self.saddle), equations.h)
            self._kept_solves = -np.inf  # renewed in this attempt: no limit
        else:
            self.reused = True
            self._kept_solves += 1
        return self._lu.solve(rhs)

    def _factorize(self, matrix, h):
        self.counts.factorizations += 1
        if self._factorizer is None:
            self._factorizer = linear_solver(self.linear_solver, matrix, self.symmetric)
        self._lu = self._factorizer.factor(matrix)  # RuntimeError: "Factor is exactly singular"
        self.matrix, self.h = matrix, h


def newton(equations: StepEquations, calls: Calls, scales: Scales, max_iterations: int,
           tol: float, factorization: Factorization, full: bool = False
           ) -> tuple[State | None, str]:
    """Solve a step: (new state, "") or (None, reason) (see ``integrate``, Notes).

    The linear solves use ``factorization``; ``full`` renews it at every
    iteration whatever its mode. In the modified mode it is renewed after
    an iteration that reduced the normalized residual max(|r|/F, |C|/G) by
    less than the factor CONTRACTION while the residual tests still fail.
    The tangents are asked for only where a matrix will be factorized and
    the increment test does not already accept the iterate (where it does,
    the residual test rarely fails; if it fails, the matrix evaluates them
    then). The round-off floor of the residual test, needed only where
    max|r| > tol F, takes |K| of the last tangent evaluated
    (``StepEquations.floor``).
    The convergence tests do not depend on the factorization: a kept one
    changes the path to the solution, not the tolerance it is solved to.
    """
    X, lam = equations.start, equations.lam_p
    dq_norm, start = np.inf, None  # inf: no convergence before the first solve
    last, backtracks = None, 0  # unknowns before the last increment, and that increment
    previous = None  # normalized residual before the last solve
    factorization.begin()
    for iteration in range(max_iterations + 1):
        # the tangents only where a matrix will be factorized, and not at an iterate that the
        # increment test already accepts (the residual test then rarely fails)
        tangent = (full or factorization.stale(equations)) and not (
            dq_norm <= tol * max(norm(X[0]), scales.length))
        try:
            r, C = equations.evaluate(X, lam, tangent)
        except InadmissibleStateError as error:
            # The last iterate was admissible and det F is continuous: halve the increment
            # (at most MAX_BACKTRACKS times), as the static solver does. An inadmissible
            # predictor fails the step (the adaptive step control halves it).
            if last is None or backtracks == MAX_BACKTRACKS:
                return None, f"inadmissible state: {error}"
            backtracks += 1
            last = (last[0], last[1] / 2)
            X, lam = _advance(*last, equations)
            dq_norm = np.inf  # a shortened increment never counts as converged
            continue
        size = max(norm(r) / scales.force, norm(C) / scales.constraint)
        if not np.isfinite(size):
            return None, "non-finite residual"
        residual_converged = norm(C) <= tol * scales.constraint and (
            norm(r) <= tol * scales.force or norm(r) <= equations.floor(X, lam))
        if residual_converged and dq_norm <= tol * max(norm(X[0]), scales.length):
            return equations.state(X, lam), ""
        if iteration == max_iterations:
            break
        start = size if start is None else start
        if size > DIVERGENCE_FACTOR * max(start, 1.0):
            return None, "diverging residual"
        refresh = full or (previous is not None and not residual_converged
                           and size > CONTRACTION * previous)
        try:
            x = factorization.solve(equations, X, lam, -np.concatenate([equations.scale * r, C]),
                                    refresh)
        except RuntimeError:  # splu: "Factor is exactly singular"
            return None, "singular iteration matrix"
        calls.counts.newton_iterations += 1
        if not np.all(np.isfinite(x)):
            return None, "non-finite Newton increment"
        previous = size
        dq_norm = norm(x[:calls.n])
        last = ((X, lam), x)
        X, lam = _advance(*last, equations)
    return None, f"no convergence in max_iterations={max_iterations} iterations"


def _advance(unknowns, x, equations):
    """(X, lambda) after the scaled Newton increment x = (dq, scale dlambda)."""
    X, lam = unknowns
    n = X[0].size
    return (tuple(y + rate * x[:n] for y, rate in zip(X, equations.rates)),
            lam + x[n:] / equations.scale)
