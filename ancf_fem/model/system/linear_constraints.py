"""Linear constraints A e = b(t) and their elimination e = T q + g(t) (Shabana (2023), sec. 5.10, 6.3, Shabana (2023), eq. 9).

ANCF joints between nodes (spherical, revolute, rigid connections at a
discontinuity) and prescribed nodal motions are linear in the absolute
coordinates, so they can be eliminated before the run: the dependent
coordinates follow from the independent ones q by a constant sparse map T
and a known function of time g(t) (with g', g'' for the velocities and
accelerations). The reaction of an eliminated constraint follows afterwards
from the equations of the eliminated coordinates.
"""

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.sparse as sp
from scipy.linalg import qr, solve_triangular

#: Relative size below which a pivot of the constraint matrix counts as zero.
RANK_TOL = 1e-10


class Constant:
    """b(t) for a constant right-hand side: (b, 0, 0); the compiled loop recognizes it."""

    def __init__(self, b):
        self.b = np.asarray(b, dtype=float)
        self._zero = np.zeros_like(self.b)

    def __call__(self, t):
        return self.b, self._zero, self._zero


@dataclass
class LinearConstraint:
    """Rows ``A e = b(t)`` of one named constraint.

    ``A`` is sparse (k, N) in the system coordinates; ``rhs(t)`` returns the
    right-hand side and its first two time derivatives, three arrays (k,).
    ``eliminate`` chooses elimination (default) or Lagrange multipliers.
    """

    name: str
    kind: str
    A: sp.csr_matrix
    rhs: Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]
    eliminate: bool = True

    @property
    def n_equations(self):
        return self.A.shape[0]


@dataclass
class Elimination:
    """e = T q + g(t): the independent coordinates q and the particular motion g.

    ``dependent`` are the eliminated coordinates; ``particular(t)`` returns
    (g, g', g'') (N,). ``constraints`` are the eliminated ones, in the order
    of their rows in ``A``.
    """

    T: sp.csr_matrix
    dependent: np.ndarray
    independent: np.ndarray
    constraints: list
    A: sp.csr_matrix
    _coefficients: np.ndarray = field(repr=False)  # maps b to the dependent coordinates
    _rhs: list = field(repr=False)
    _steady_values: tuple | None = field(default=None, init=False, repr=False)

    @property
    def steady(self):
        """Whether g does not depend on time (every right-hand side is a :class:`Constant`)."""
        return all(isinstance(rhs, Constant) for rhs in self._rhs)

    def particular(self, t):
        """(g, g', g'') at time ``t``: zero on the independent coordinates.

        A :attr:`steady` elimination computes them once and returns the same
        read-only arrays at every t (the stored states' energies call this
        twice per state).
        """
        if not self.steady:
            return self._particular(t)
        if self._steady_values is None:
            self._steady_values = self._particular(t)
            for g in self._steady_values:
                g.flags.writeable = False
        return self._steady_values

    def _particular(self, t):
        values = [rhs(t) for rhs in self._rhs]
        out = []
        for k in range(3):  # value, first and second derivative
            g = np.zeros(self.T.shape[0])
            if values:
                g[self.dependent] = self._coefficients @ np.concatenate([v[k] for v in values])
            out.append(g)
        return tuple(out)

    def reactions(self, residual):
        """Multipliers of the eliminated constraints from the full-coordinate residual.

        ``residual`` = -(M e'' + f_int - f_ext) (N,), which the constraint
        forces balance: residual = A^T lambda. Returns {name: lambda} (least
        squares on all rows; exact when the equations of the independent
        coordinates hold).
        """
        lam = np.linalg.lstsq(self.A.T.toarray(), residual, rcond=None)[0]
        out, start = {}, 0
        for constraint in self.constraints:
            out[constraint.name] = lam[start:start + constraint.n_equations]
            start += constraint.n_equations
        return out


def _names(constraints, rows):
    """Names of the constraints that own the given rows."""
    owners, start = [], 0
    for constraint in constraints:
        stop = start + constraint.n_equations
        if np.any((rows >= start) & (rows < stop)):
            owners.append(constraint.name)
        start = stop
    return owners


def eliminate(constraints, n_coordinates, t0=0.0):
    """Build the :class:`Elimination` of the ``constraints`` (all with ``eliminate=True``).

    The dependent coordinates are the pivot columns of a QR factorization
    with column pivoting of A restricted to the coordinates it involves.
    Rows that are linear combinations of others raise ValueError naming the
    constraints involved: redundant ones (consistent right-hand side at
    ``t0``) as well as contradictory ones (0 = c, c != 0).
    """
    N = n_coordinates
    if not constraints:
        identity = sp.identity(N, format="csr")
        empty = np.zeros(0, dtype=np.intp)
        return Elimination(identity, empty, np.arange(N), [], sp.csr_matrix((0, N)),
                           np.zeros((0, 0)), [])
    A = sp.vstack([c.A for c in constraints]).tocsr()
    involved = np.unique(A.indices)
    dense = A[:, involved].toarray()
    Q, R, pivots = qr(dense, mode="full", pivoting=True)
    diagonal = np.abs(np.diag(R))
    rank = int(np.count_nonzero(diagonal > RANK_TOL * max(diagonal.max(initial=0.0), 1e-300)))
    if rank < A.shape[0]:
        null = Q[:, rank:]  # null^T A = 0: combinations of rows that vanish
        rows = np.flatnonzero(np.abs(null).max(axis=1) > 1e-8)
        b0 = np.concatenate([c.rhs(t0)[0] for c in constraints])
        scale = max(np.abs(b0).max(initial=0.0), 1.0)
        names = ", ".join(_names(constraints, rows))
        if not np.abs(null.T @ b0).max() <= 1e-10 * scale:  # NaN-safe
            raise ValueError(f"constraints: expected compatible linear constraints, got "
                             f"contradictory ones (0 = c, c != 0): {names}")
        raise ValueError(f"constraints: expected independent linear constraints, got redundant "
                         f"ones (rows that are combinations of others): {names}")
    dependent = involved[pivots[:rank]]
    free_involved = involved[pivots[rank:]]
    R11, R12 = R[:rank, :rank], R[:rank, rank:]
    # e_d = R11^-1 (Q^T b - R12 e_f): A P = Q R with the pivoted columns P.
    G = -solve_triangular(R11, R12)
    coefficients = solve_triangular(R11, Q[:, :rank].T)
    independent = np.setdiff1d(np.arange(N), dependent)
    column = np.full(N, -1)
    column[independent] = np.arange(independent.size)
    rows = [independent, np.repeat(dependent, free_involved.size)]
    cols = [column[independent], np.tile(column[free_involved], dependent.size)]
    data = [np.ones(independent.size), G.ravel()]
    T = sp.csr_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(N, independent.size))
    T.eliminate_zeros()
    return Elimination(T, dependent, independent, list(constraints), A, coefficients,
                       [c.rhs for c in constraints])
