"""The constraints kept with multipliers in the independent coordinates, in fixed sparse patterns.

A kept constraint acts on the coordinates x = e[I] of a few bodies, and
e = T q + g, so its Jacobian in q is C_x T[I, :] and its Hessian term
T[I, :]^T (d(C_x^T lambda)/dx) T[I, :]. :class:`ConstraintBlocks` takes the
rows T[I, :] of each constraint once, as a dense block T_c on the columns
that they reach, and forms both products block by block: the patterns are
those of the dense blocks (every column of T_c in each kept row of C_q, every
pair of them in the Hessian), fixed whatever the values, so that the
iteration matrix of the integrators keeps its pattern (and its ordering and
factorization layout) over a run, and the compiled loop
(:mod:`ancf_fem.kernels.constraints`) fills the same patterns.
:class:`CompiledConstraints` gives that kernel the built-in constraints
(quadratic and linear rows) as arrays on the same blocks.
"""

import numpy as np
import scipy.sparse as sp

from .linear_constraints import Constant
from .nonlinear_constraints import LinearRows

__all__ = ["CompiledConstraints", "ConstraintBlocks"]


class ConstraintBlocks:
    """Fixed-pattern C_q (m, n) and Hessian term (n, n) of the kept ``rows`` of a reduced system.

    ``rows``: (constraint, mask of its kept equations) in the order of the
    multipliers; ``T`` (N, n) the elimination map; ``nonlinear``: per
    constraint, whether it has a Hessian term (linear rows have none).
    Attributes: ``columns`` (the q columns of each block), ``T_blocks``
    (T[I, columns] dense), ``jacobian_pattern`` and ``hessian_pattern``
    ((indptr, indices) of C_q and of the Hessian term), ``hessian_positions``
    (per nonlinear block, the positions of its n_c x n_c entries in the
    Hessian pattern, row-major).
    """

    def __init__(self, rows, T, nonlinear):
        T = sp.csr_matrix(T)
        self.n = n = T.shape[1]
        self.columns, self.T_blocks, self.nonlinear = [], [], [bool(k) for k in nonlinear]
        indptr = [0]
        indices = []
        for constraint, mask in rows:
            block = T[constraint.indices]
            columns = np.unique(block.indices).astype(np.int64)
            self.columns.append(columns)
            self.T_blocks.append(block[:, columns].toarray())
            for _ in range(int(mask.sum())):
                indices.append(columns)
                indptr.append(indptr[-1] + columns.size)
        self.m = len(indptr) - 1
        self.jacobian_pattern = (np.array(indptr, dtype=np.int64),
                                 np.concatenate(indices or [np.zeros(0, np.int64)]))
        keys = [(c[:, None] * n + c[None, :]).ravel()
                for c, k in zip(self.columns, self.nonlinear) if k]
        all_keys = np.unique(np.concatenate(keys or [np.zeros(0, np.int64)]))
        self.hessian_pattern = (np.searchsorted(all_keys // n, np.arange(n + 1)).astype(np.int64),
                                all_keys % n)
        self.hessian_positions = [np.searchsorted(all_keys, k) for k in keys]

    def jacobian(self, blocks):
        """C_q from the kept rows' Jacobians C_x (rows x len(I)) of each constraint, in order."""
        data = [(J @ T_c).ravel() for J, T_c in zip(blocks, self.T_blocks)]
        indptr, indices = self.jacobian_pattern
        return sp.csr_matrix((np.concatenate(data or [np.zeros(0)]), indices, indptr),
                             shape=(self.m, self.n))

    def hessian(self, blocks):
        """The Hessian term from d(C_x^T lambda)/dx (len(I) x len(I)) of each nonlinear constraint."""
        indptr, indices = self.hessian_pattern
        data = np.zeros(indices.size)
        T_blocks = [T_c for T_c, k in zip(self.T_blocks, self.nonlinear) if k]
        for H, T_c, positions in zip(blocks, T_blocks, self.hessian_positions):
            data[positions] += (T_c.T @ H @ T_c).ravel()  # unique within a block
        return sp.csr_matrix((data, indices, indptr), shape=(self.n, self.n))


class CompiledConstraints:
    """The arrays of :mod:`ancf_fem.kernels.constraints` for the kept ``rows`` (constraint, mask)
    of a reduced system and their ``blocks`` (:class:`ConstraintBlocks`), c at ``t0``."""

    def __init__(self, rows, blocks, t0):
        self.blocks, self.m = blocks, blocks.m
        table, indices, T_blocks, H, b, c = [], [], [], [], [], []
        self._moving = []  # (first row, mask, rhs) of linear rows with a right-hand side b(t)
        sizes = np.zeros(6, dtype=np.int64)  # starts: indices, T, rows, H, b, C_q values
        hessian = 0
        for (constraint, mask), columns, T_c in zip(rows, blocks.columns, blocks.T_blocks):
            p, n_c, k = constraint.indices.size, columns.size, int(mask.sum())
            linear = isinstance(constraint, LinearRows)
            table.append((p, n_c, sizes[0], sizes[1], sizes[2], k, -1 if linear else sizes[3],
                          sizes[4], sizes[5], -1 if linear else hessian))
            indices.append(constraint.indices)
            T_blocks.append(T_c.ravel())
            if linear:
                b.append(constraint.A[mask].ravel())
                c.append(-constraint.rhs(t0)[0][mask])
                if not isinstance(constraint.rhs, Constant):
                    self._moving.append((int(sizes[2]), mask, constraint.rhs))
            else:
                H.append(constraint.H[mask].ravel())
                b.append(constraint.b[mask].ravel())
                c.append(constraint.c[mask])
                hessian += n_c * n_c
            sizes += (p, p * n_c, k, 0 if linear else k * p * p, k * p, k * n_c)
        self.rheonomic = bool(self._moving)
        scratch = max([p * p + p * n_c for p, n_c, *_ in table], default=0)
        #: the ``constraints`` tuple of :mod:`ancf_fem.kernels.constraints`
        self.arrays = (np.array(table, dtype=np.int64).reshape(-1, 10),
                       _joined(indices, np.int64), _joined(T_blocks), _joined(H), _joined(b),
                       _joined(c), np.zeros(scratch))
        #: the number of C_q values and of Hessian-term values
        self.n_values, self.n_hessian = int(sizes[5]), hessian

    def at(self, t):
        """Take c = -b(t) of the kept linear rows with a right-hand side b(t)."""
        c = self.arrays[5]
        for start, mask, rhs in self._moving:
            c[start:start + int(mask.sum())] = -rhs(t)[0][mask]


def _joined(parts, dtype=float):
    """The arrays ``parts`` end to end, as ``dtype`` (empty for none)."""
    return np.concatenate([np.asarray(part, dtype=dtype) for part in parts]
                          or [np.zeros(0, dtype=dtype)])
