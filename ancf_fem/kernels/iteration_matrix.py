"""The factorization of Newton's iteration matrix in band form: Cholesky where it succeeds, else LU.

The matrix arrives as the values of a fixed CSR pattern. :func:`band_solver`
(once per pattern, numpy) orders the unknowns by reverse Cuthill-McKee where
that narrows the band, and maps every stored entry to its place in the band
storage of each factorization of :mod:`ancf_fem.kernels.banded`. Then
:func:`factorize` scatters the values and factorizes: by banded Cholesky if
the matrix is symmetric by construction (``symmetric``) and that succeeds
(positive pivots), else by banded LU with partial pivoting; :func:`solve`
solves in place with whichever factor it made. Both are compiled, for the
compiled time loop (:mod:`ancf_fem.kernels.time_loop`), and called from
Python by the Python loop, so that the two loops factorize alike.

The solver tuple: (permutation, Cholesky positions, LU positions, kl, ku,
Cholesky band, LU band, pivots, kind (1,) (:data:`CHOLESKY`, :data:`LU` or
0 before a success), symmetric, a scratch vector).
"""

import numpy as np
from numba import njit
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import reverse_cuthill_mckee

from .banded import (GENERAL, SYMMETRIC, band_positions, band_shape, cholesky_banded_factor,
                     cholesky_banded_solve, lu_banded_factor, lu_banded_solve, scatter_band)

CHOLESKY, LU = 1, 2
#: The largest half-bandwidth for which :func:`banded_pays` chooses the band. Measured (one
#: thread, a fresh process per solver): random bands (benchmarks/bench_banded.py) factorize
#: 17-77 times faster than by SuperLU up to kd = 150; the iteration matrices of Hex2
#: cantilevers (RCM order), refactorized with the pattern kept, 8 times faster at 20 x 1 x 1
#: bricks (n = 1080, kd = 80: 0.6 against 4.8 ms), 1.4 times at 40 x 2 x 2 (6000, 272: 28
#: against 38 ms), and 1.8 times slower at 60 x 3 x 3 (17640, 584: 411 against 226 ms).
MAX_BANDWIDTH = 300


def _ordered(indptr, indices):
    """(permutation, rows, columns) of the entries in the order that narrows the band most."""
    n = indptr.size - 1
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))
    cols = np.asarray(indices, dtype=np.int64)
    natural = np.abs(rows - cols).max(initial=0)
    pattern = csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
    permutation = reverse_cuthill_mckee(pattern, symmetric_mode=True).astype(np.int64)
    inverse = np.empty(n, dtype=np.int64)
    inverse[permutation] = np.arange(n)
    if np.abs(inverse[rows] - inverse[cols]).max(initial=0) < natural:
        return permutation, inverse[rows], inverse[cols]
    return np.arange(n, dtype=np.int64), rows, cols


def banded_pays(indptr, indices) -> bool:
    """Whether the band of the pattern (in its best order) is narrow enough (:data:`MAX_BANDWIDTH`)."""
    _, rows, cols = _ordered(indptr, indices)
    return int(np.abs(rows - cols).max(initial=0)) <= MAX_BANDWIDTH


def _positions(permutation, indptr, indices, kind, kl, ku):
    """The band positions (:func:`~ancf_fem.kernels.banded.band_positions`) of the entries of the
    pattern, in its order, after the symmetric permutation of the unknowns."""
    n = indptr.size - 1
    inverse = np.empty(n, dtype=np.int64)
    inverse[permutation] = np.arange(n)
    rows = inverse[np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))]
    cols = inverse[np.asarray(indices, dtype=np.int64)]
    order = np.lexsort((cols, rows))  # the permuted entries as a CSR pattern
    positions = np.empty(rows.size, dtype=np.int64)
    positions[order] = band_positions(np.searchsorted(rows[order], np.arange(n + 1)),
                                      cols[order], kind, kl, ku)
    return positions


def band_solver(indptr, indices, symmetric):
    """The solver tuple (module docstring) of the n x n CSR pattern (indptr, indices)."""
    n = indptr.size - 1
    permutation, rows, cols = _ordered(indptr, indices)
    kl = int(max((rows - cols).max(initial=0), 0))
    ku = int(max((cols - rows).max(initial=0), 0))
    kd = max(kl, ku)
    return (permutation, _positions(permutation, indptr, indices, SYMMETRIC, kd, 0),
            _positions(permutation, indptr, indices, GENERAL, kl, ku), kl, ku,
            np.zeros(band_shape(n, SYMMETRIC, kd)), np.zeros(band_shape(n, GENERAL, kl, ku)),
            np.zeros(n, dtype=np.int64), np.zeros(1, dtype=np.int64), bool(symmetric),
            np.zeros(n))


@njit(cache=True, error_model="numpy")
def _scatter(values, positions, band):
    """The band of the pattern's ``values`` (zeroed first)."""
    flat = band.reshape(-1)
    flat[:] = 0.0
    scatter_band(values, positions, flat)


@njit(cache=True, error_model="numpy")
def factorize(solver, values):
    """Factorize the matrix of the pattern's ``values``; False if it is exactly singular."""
    _, cholesky_positions, lu_positions, kl, ku, chol, lu, pivots, kind, symmetric, _ = solver
    kind[0] = 0
    if symmetric:
        _scatter(values, cholesky_positions, chol)
        if cholesky_banded_factor(chol) == 0:
            kind[0] = CHOLESKY
            return True
    _scatter(values, lu_positions, lu)
    if lu_banded_factor(lu, kl, ku, pivots) == 0:
        kind[0] = LU
        return True
    return False


@njit(cache=True, error_model="numpy")
def solve(solver, x):
    """x <- A^-1 x with the factor of the last successful :func:`factorize`."""
    permutation, _, _, kl, ku, chol, lu, pivots, kind, _, y = solver
    for i in range(x.size):
        y[i] = x[permutation[i]]
    if kind[0] == CHOLESKY:
        cholesky_banded_solve(chol, y)
    else:
        lu_banded_solve(lu, kl, ku, pivots, y)
    for i in range(x.size):
        x[permutation[i]] = y[i]
