"""The compiled band factorization for the Python loops, and the choice between it and sparse LU.

:class:`BandedFactor` factorizes scipy sparse matrices of a fixed pattern with
the compiled banded Cholesky or LU of :mod:`ancf_fem.kernels.iteration_matrix`
(the factorization of the compiled time loop, so that both loops factorize
alike); :func:`linear_solver` returns it or the ordered sparse LU
(:class:`~ancf_fem.solvers.sparse_lu.OrderedLU`) by the rule of
:func:`~ancf_fem.kernels.iteration_matrix.banded_pays`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..kernels import iteration_matrix
from .sparse_lu import OrderedLU

__all__ = ["LINEAR_SOLVERS", "BandedFactor", "linear_solver"]

#: The choices of the linear solver: the rule, the band, sparse LU.
LINEAR_SOLVERS = ("auto", "banded", "sparse")


class BandedFactor:
    """``factor(A)`` of square sparse matrices by the compiled band factorization.

    ``symmetric``: the matrices are symmetric by construction, so Cholesky is
    tried first (LU where a pivot is not positive); otherwise LU only. The
    band layout is built for the first pattern and again for another one.
    ``factor`` raises RuntimeError for an exactly singular matrix, as
    ``splu`` does.
    """

    def __init__(self, symmetric: bool):
        self.symmetric = bool(symmetric)
        self._pattern = self._solver = None

    def factor(self, A) -> BandedFactor:
        A = sp.csr_matrix(A)
        A.sum_duplicates()
        A.sort_indices()
        if (self._pattern is None or not np.array_equal(A.indptr, self._pattern[0])
                or not np.array_equal(A.indices, self._pattern[1])):
            self._pattern = (A.indptr.copy(), A.indices.copy())
            self._solver = iteration_matrix.band_solver(A.indptr, A.indices, self.symmetric)
        if not iteration_matrix.factorize(self._solver, np.ascontiguousarray(A.data, dtype=float)):
            raise RuntimeError("Factor is exactly singular")
        return self

    def solve(self, b) -> np.ndarray:
        x = np.array(b, dtype=float)
        iteration_matrix.solve(self._solver, x)
        return x


def linear_solver(choice: str, pattern, symmetric: bool):
    """The factorizer (``factor(A)`` with ``solve``) of ``choice`` for matrices of ``pattern``.

    ``"auto"``: the band where :func:`~ancf_fem.kernels.iteration_matrix.banded_pays`
    says so for ``pattern`` (a sparse matrix), else sparse LU.
    """
    if choice not in LINEAR_SOLVERS:
        raise ValueError(f"linear_solver: expected one of {LINEAR_SOLVERS}, got {choice!r}")
    pattern = sp.csr_matrix(pattern)
    pattern.sort_indices()
    if choice == "banded" or (choice == "auto" and iteration_matrix.banded_pays(
            pattern.indptr, pattern.indices)):
        return BandedFactor(symmetric)
    return OrderedLU()
