"""Sparse LU factorizations that keep the fill-reducing ordering of a fixed sparsity pattern.

scipy's ``splu`` computes its column ordering (COLAMD) at every call and
cannot reuse a symbolic factorization. COLAMD depends on the pattern only, so
for a sequence of matrices with one pattern (the tangents of a Newton
iteration) :class:`OrderedLU` takes the ordering ``perm_c`` from the first
factorization, gathers the stored values of every later matrix straight
into the column-permuted matrix A Pc, and factorizes that with the natural
ordering. The factors and solutions are those ``splu`` computes, bit for bit
(the row pivoting is the same), without the ordering's cost: 5-20 % of a
factorization (``python benchmarks/bench_ordering.py``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

__all__ = ["OrderedLU"]


class OrderedLU:
    """``factor(A)`` of square CSC matrices, reusing the column ordering while the pattern is fixed.

    A change of pattern (``indptr`` or ``indices``) is detected at every call
    and computes a new ordering. ``factor`` raises ``RuntimeError`` for an
    exactly singular matrix, as ``splu`` does.
    """

    def __init__(self):
        self._pattern = None  # (indptr, indices) of the ordered pattern
        self._gather = None  # (take, indptr, indices) of A Pc, and perm_c

    def factor(self, A: sp.csc_matrix) -> _Factor:
        """The LU factorization of ``A`` (CSC with sorted indices) as an object with ``solve(b)``."""
        if (self._pattern is None or not np.array_equal(A.indptr, self._pattern[0])
                or not np.array_equal(A.indices, self._pattern[1])):
            lu = splu(A)
            self._pattern = (A.indptr.copy(), A.indices.copy())
            self._gather = _column_gather(A, lu.perm_c), lu.perm_c
            return _Factor(lu, None)
        (take, indptr, indices), perm_c = self._gather
        permuted = sp.csc_matrix((A.data[take], indices, indptr), shape=A.shape)
        return _Factor(splu(permuted, permc_spec="NATURAL"), perm_c)


class _Factor:
    """An LU factorization of A, or of A Pc with the solution mapped back (x = Pc y)."""

    def __init__(self, lu, perm_c):
        self._lu, self._perm_c = lu, perm_c

    def solve(self, b: np.ndarray) -> np.ndarray:
        y = self._lu.solve(b)
        return y if self._perm_c is None else y[self._perm_c]


def _column_gather(A: sp.csc_matrix, perm_c: np.ndarray):
    """(take, indptr, indices) with A Pc = csc((A.data[take], indices, indptr)).

    SuperLU factorizes Pr A Pc = L U with Pc[i, perm_c[i]] = 1: column j of
    A Pc is column ``inverse[j]`` of A, where ``inverse[perm_c] = arange``.
    """
    inverse = np.empty_like(perm_c)
    inverse[perm_c] = np.arange(perm_c.size)
    starts, counts = A.indptr[inverse], np.diff(A.indptr)[inverse]
    indptr = np.concatenate([[0], np.cumsum(counts)])
    # Stored positions of the permuted columns, in order: starts[j] + 0 .. counts[j] - 1.
    take = np.repeat(starts - indptr[:-1], counts) + np.arange(indptr[-1])
    return take, indptr, A.indices[take]
