"""T^T A T of sparse matrices with a fixed pattern as a precomputed linear map of A's values.

The reduced system (:mod:`ancf_fem.model.system.reduced_system`) eliminates its
linear constraints by e = T q + g, so every tangent it hands to a solver is
T^T K T; with the fixed patterns of the compiled kernels this is one sparse
matrix-vector product per call instead of two sparse matrix products.
"""

import numpy as np
import scipy.sparse as sp

__all__ = ["Congruence"]


class Congruence:
    """T^T A T for sparse matrices A (N, N) of a fixed pattern, as a linear map of A's values.

    Every stored value A_ij contributes T_ia A_ij T_jb to the entry (a, b) of
    the result, so the stored values of T^T A T are P @ A.data with a
    constant sparse P (stored entries of the result x stored entries of A).
    P and the result's pattern (every entry the pattern of A reaches, zeros
    included, so the pattern stays fixed too) are built for the pattern
    (indptr, indices) of A and built again whenever a matrix of another
    pattern arrives: a stale map is never used.
    """

    def __init__(self, T):
        self.T = sp.csr_matrix(T)
        self._pattern = None  # (shape, indptr, indices) of A that P was built for

    def __call__(self, A):
        """T^T A T (CSR)."""
        A = sp.csr_matrix(A)
        P, indptr, indices = self.linear_map(A)
        n = self.T.shape[1]
        return sp.csr_matrix((P @ A.data, indices, indptr), shape=(n, n))

    def linear_map(self, A):
        """(P, indptr, indices) for the pattern of A: the values of T^T A T are P @ A.data."""
        if not (self._pattern is not None and A.shape == self._pattern[0]
                and np.array_equal(A.indptr, self._pattern[1])
                and np.array_equal(A.indices, self._pattern[2])):
            self._build(A)
        return self._map, self._indptr, self._indices

    def _build(self, A):
        T, n = self.T, self.T.shape[1]
        i = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))  # row and column of each A_ij
        j = A.indices
        count_i, count_j = np.diff(T.indptr)[i], np.diff(T.indptr)[j]  # stored entries of T's rows
        pairs = count_i * count_j  # the products T_ia T_jb of each A_ij
        k = np.repeat(np.arange(A.nnz), pairs)
        local = np.arange(k.size) - np.repeat(np.cumsum(pairs) - pairs, pairs)
        ia = T.indptr[i[k]] + local // count_j[k]  # positions of T_ia and T_jb in T.data
        jb = T.indptr[j[k]] + local % count_j[k]
        keys = T.indices[ia].astype(np.int64) * n + T.indices[jb]
        keys, position = np.unique(keys, return_inverse=True)
        self._map = sp.csr_matrix((T.data[ia] * T.data[jb], (position, k)),
                                  shape=(keys.size, A.nnz))
        self._indices = (keys % n).astype(np.int32)
        self._indptr = np.searchsorted(keys // n, np.arange(n + 1)).astype(np.int32)
        self._pattern = (A.shape, A.indptr.copy(), A.indices.copy())
