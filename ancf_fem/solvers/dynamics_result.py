"""Outcome of a time integration and the checkpoint a run can be continued from.

:class:`DynamicsResult` is the record of the time integrators (:mod:`ancf_fem.solvers`)
in the style of scipy's ``solve_ivp`` result; :class:`Checkpoint` holds the
complete integrator state (including the algorithmic accelerations and the step
control), so that a run continued from it gives the same states as an
uninterrupted one.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
import scipy.sparse as sp

__all__ = ["Checkpoint", "DynamicsResult"]


@dataclass
class DynamicsResult:
    """States stored by a time integration, its cost and its diagnostics.

    Attributes
    ----------
    t : ndarray, shape (n_stored,)
        Times of the stored states: the first and the last state and every
        ``store_every``-th step in between.
    q, v, a : ndarray, shape (n_stored, n_coordinates)
        Coordinates, velocities and physical accelerations q'' (not the
        algorithmic accelerations of the scheme, which are in the checkpoint).
    multipliers : ndarray, shape (n_stored, n_constraints)
        Lagrange multipliers lambda of ``M q'' + R + C_q^T lambda = 0``.
    success : bool
        True if the run reached ``t_end``.
    message : str
        Why the run ended.
    n_steps, rejected_steps : int
        Accepted and rejected (retried or fatal) time steps of this run.
    newton_iterations : int
        Linear solves of all Newton attempts, rejected ones included (0 for
        the explicit integrators).
    force_evaluations, tangent_evaluations : int
        Force evaluations, and those that also computed the tangents: the
        implicit integrators get forces and tangents together except in the
        iterations of the modified Newton that keep the factorization, which
        use forces alone where the problem allows (its ``residual``), and so
        do the explicit ones (see :func:`~ancf_fem.solvers.explicit.integrate_explicit`).
    factorizations : int
        Matrix factorizations: for the implicit integrators the sparse LU
        factorizations (one at the start, one per renewal of the iteration
        matrix: every Newton iteration with ``newton="full"``, far fewer with
        the modified Newton), for the explicit ones the Cholesky
        factorization of M.
    energies : dict of str to ndarray, shape (n_stored,)
        ``problem.energies`` at the stored states (no total is formed: only
        the caller knows whether the energies add up to a conserved one).
    constraint_residual, velocity_residual : ndarray, shape (n_stored,)
        Drift of the stored states: ``max |C(q, t)|`` and
        ``max |C_q v + C_t|`` (zero without constraints).
    seconds : float
        Wall time of the run.
    scales : dict of str to float
        The scales of the implicit integrators' convergence tests, fixed at
        the start: ``force`` F, ``length`` L and ``constraint`` G (see
        :func:`ancf_fem.solvers.implicit.integrate`, Notes); so the dynamic
        residual of every accepted step is at most max(tol F, round-off).
    problem : DynamicProblem
        The problem that was integrated (for :meth:`body`).
    loop : str
        Where the implicit steps ran: ``"compiled"`` (the compiled step loop,
        :mod:`ancf_fem.solvers.compiled_loop`) or ``"python"``; the explicit
        integrators report ``"python"``.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    multipliers: np.ndarray
    success: bool
    message: str
    n_steps: int
    rejected_steps: int
    newton_iterations: int
    force_evaluations: int
    tangent_evaluations: int
    factorizations: int
    energies: dict[str, np.ndarray]
    constraint_residual: np.ndarray
    velocity_residual: np.ndarray
    seconds: float
    scales: dict[str, float] = field(default_factory=dict)
    loop: str = "python"
    problem: object = field(default=None, repr=False, compare=False)

    @property
    def y(self) -> np.ndarray:
        """The states as ``solve_ivp`` gives them: [q; v] stacked, shape (2 n_coordinates, n_stored)."""
        return np.hstack([self.q, self.v]).T

    def body(self, body):
        """What the run says of ``body``: ``problem.body_result(body, self)``, for a problem that
        knows its bodies (a reduced system:
        :class:`~ancf_fem.model.output.body_result.BodyResult`, positions, velocities,
        strains, stresses and energies at its points over the stored times)."""
        if not callable(getattr(self.problem, "body_result", None)):
            raise TypeError(f"body: expected a result of a problem with bodies (a reduced "
                            f"system), got one of a {type(self.problem).__name__}")
        return self.problem.body_result(body, self)


@dataclass(frozen=True)
class Checkpoint:
    """The complete state of an implicit run after an accepted step.

    Attributes
    ----------
    t : float
        Time of the state.
    h : float
        Nominal step of the run (the ``h`` argument).
    step : float
        Step the step control tries next (``h`` unless it was reduced).
    streak : int
        Accepted steps since the step was last changed (for its growth).
    index : int
        Accepted steps since the start of the original run (aligns
        ``store_every`` and ``checkpoint_every`` across restarts).
    q, v, a, qdd : ndarray, shape (n_coordinates,)
        Coordinates, velocities, algorithmic accelerations a and physical
        accelerations q''.
    multipliers : ndarray, shape (n_constraints,)
        Lagrange multipliers lambda.
    method : str
        The scheme's ``name`` ("generalized-alpha" or "energy-conserving").
    scheme : tuple of floats
        The scheme's parameters: ``(alpha_m, alpha_f, beta, gamma)``, or none.
    scales : tuple of 3 floats
        ``(force, length, constraint)`` scales of the convergence tests,
        fixed at the start of the original run.
    problem : str
        A fingerprint of the problem (:func:`~ancf_fem.solvers.implicit.problem_fingerprint`):
        a restart refuses a checkpoint of another problem.
    matrix : scipy.sparse.csc_matrix or None
        The iteration matrix whose factorization the modified Newton keeps
        (None: none yet), so that a restart continues on the same path.
    matrix_h : float or None
        The step size of ``matrix``.
    tangent : scipy.sparse.csr_matrix or None
        The last tangent K evaluated (None: none yet), whose magnitude the
        round-off floor of the residual test takes where an iteration
        evaluates no tangent (modified Newton), so that a restart tests
        convergence as the uninterrupted run does.
    """

    t: float
    h: float
    step: float
    streak: int
    index: int
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    qdd: np.ndarray
    multipliers: np.ndarray
    method: str
    scheme: tuple[float, ...]
    scales: tuple[float, float, float]
    problem: str
    matrix: sp.csc_matrix | None = None
    matrix_h: float | None = None
    tangent: sp.csr_matrix | None = None

    def save(self, path) -> None:
        """Write an .npz file atomically: a temporary file in the same folder, then os.replace.

        A reader never sees a partly written checkpoint, and an interrupted
        write leaves the previous one intact.
        """
        path = Path(path)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        try:
            with os.fdopen(handle, "wb") as file:
                np.savez(file, **{field.name: np.asarray(getattr(self, field.name))
                                  for field in fields(self)[:-3]},
                         **_sparse_arrays("matrix", self.matrix), **_sparse_arrays(
                             "tangent", self.tangent), matrix_h=(
                             np.nan if self.matrix_h is None else self.matrix_h))
            os.replace(temporary, path)
        except BaseException:
            os.unlink(temporary)
            raise

    @classmethod
    def load(cls, path) -> Checkpoint:
        """Read a checkpoint written by :meth:`save`; ValueError for a file that is not one."""
        try:
            data = np.load(path)
        except (OSError, ValueError, EOFError) as error:  # numpy: not an .npz it can read
            raise ValueError(f"restart: expected a checkpoint file written by integrate, got "
                             f"{path!s}, which numpy cannot read as one ({error})") from None
        with data:
            missing = {field.name for field in fields(cls)[:-3]} - set(data.files)
            if missing:
                raise ValueError(f"restart: expected a checkpoint file, got {path!s} "
                                 f"without {sorted(missing)}")
            matrix = _load_sparse(data, "matrix")
            return cls(t=float(data["t"]), h=float(data["h"]), step=float(data["step"]),
                       streak=int(data["streak"]), index=int(data["index"]),
                       q=data["q"], v=data["v"], a=data["a"], qdd=data["qdd"],
                       multipliers=data["multipliers"], method=str(data["method"]),
                       scheme=tuple(float(x) for x in data["scheme"]),
                       scales=tuple(float(x) for x in data["scales"]),
                       problem=str(data["problem"]), matrix=matrix,
                       matrix_h=None if matrix is None else float(data["matrix_h"]),
                       tangent=_load_sparse(data, "tangent"))


def _sparse_arrays(name, A):
    """A sparse matrix (or None) as arrays ``name_shape`` (empty for none), ``_data``, ``_indices``, ``_indptr``."""
    if A is None:
        return {f"{name}_shape": np.zeros(0, int)}
    A = sp.csc_matrix(A)
    return {f"{name}_shape": np.array(A.shape), f"{name}_data": A.data,
            f"{name}_indices": A.indices, f"{name}_indptr": A.indptr}


def _load_sparse(data, name):
    """The sparse matrix ``name`` of a file (None where it has none or was written without it)."""
    if f"{name}_shape" not in data.files or data[f"{name}_shape"].size == 0:
        return None
    return sp.csc_matrix((data[f"{name}_data"], data[f"{name}_indices"], data[f"{name}_indptr"]),
                         shape=tuple(data[f"{name}_shape"]))
