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
"""

import numpy as np
import scipy.sparse as sp

__all__ = ["ConstraintBlocks"]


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
