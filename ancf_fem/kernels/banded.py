"""Compiled factorizations of banded matrices: Cholesky, LU with partial pivoting, CSR scatter.

For the Newton iteration matrices of the time integrators (n = 60 ... 20000
unknowns, half-bandwidth 5 ... 300). The factor and solve functions work in
place on the caller's preallocated arrays and allocate nothing, so that the
compiled time loop can call them as well as Python.

Layouts
-------
Both bands store column j of A as row j of a C-ordered array (the transpose
of LAPACK's band layout, i.e. LAPACK's Fortran memory order), so that a column
of the factors, along which the updates run, is contiguous:

* symmetric, half-bandwidth kd: ``ab`` (n, kd + 1), ``ab[j, i - j] = A[i, j]``
  for j <= i <= j + kd (the lower triangle; ``ab = scipy_ab.T`` for the
  ``(kd + 1, n)`` array of ``scipy.linalg.cholesky_banded(lower=True)``).
  The factor L overwrites it in the same layout.
* general, kl sub- and ku superdiagonals: ``ab`` (n, 2 kl + ku + 1),
  ``ab[j, kl + ku + i - j] = A[i, j]`` for j - ku <= i <= j + kl
  (``ab = lapack_ab.T`` for LAPACK's / ``scipy.linalg.lapack.dgbtrf``'s
  ``(2 kl + ku + 1, n)`` array). The first kl entries of each row are room
  for the fill-in of U; the factorization zeroes them itself. U (kl + ku
  superdiagonals) and the multipliers of L overwrite the band as in dgbtrf.

The transpose of either array is LAPACK's Fortran-ordered one, so LAPACK can
work on the same memory (``scipy.linalg.lapack.dpbtrf(ab.T, lower=1,
overwrite_ab=1)``, ``dgbtrf(ab.T, kl, ku, overwrite_ab=1)``; scipy's pivots
are 0-based too).

Choices, measured (AMD EPYC Zen 5 with AVX-512, one thread, a compiled loop
of factorizations, medians; benchmarks/bench_banded.py has the comparison
with scipy): the right-looking Cholesky (scale column j, subtract it from
the triangle ahead) took 1.3 / 38 / 150 us at (n, kd) = (66, 7), (2000, 7),
(2000, 23), the left-looking one (gather the earlier columns into column j)
2.4 / 73 / 227 us; the same right-looking code on scipy's (kd + 1, n) layout
(a column strided) 2.0 and 2.8 times slower at kd = 23 and 150. Blocking the
update by four columns (one load and store of the target per four products)
was 2-2.4 times slower for kd <= 23 (the bookkeeping of short columns) and no
faster at kd = 150. For wide bands LAPACK's blocked codes (matrix-matrix
products) are faster: n = 17640, kd = 150, about 32 against 22 ms (dpbtrf)
and 75 against 34 ms (dgbtrf).

numba wraps a negative signed index around, a select that stops the
vectorization of a loop unless the index is provably non-negative (range
variables and sums of them). The LU's column offsets (kl + ku + i - j) are
not, so its inner loops index with ``uint64`` (no wraparound): 2.5 times
faster at kd = 23. Row views instead cost 8 % at kd = 7 (reference counting).
"""

import math

import numpy as np
from numba import njit, uint64

#: The ``kind`` of :func:`band_positions` and :func:`band_shape`: the Cholesky (lower) layout.
SYMMETRIC = "symmetric"
#: The ``kind`` of :func:`band_positions` and :func:`band_shape`: the LU layout with fill-in room.
GENERAL = "general"


def band_shape(n, kind, kl, ku=0):
    """The band's shape for an n x n matrix: (n, kl + 1) symmetric, (n, 2 kl + ku + 1) general."""
    if kind == SYMMETRIC:
        return (n, kl + 1)
    if kind == GENERAL:
        return (n, 2 * kl + ku + 1)
    raise ValueError(f"kind: expected {SYMMETRIC!r} or {GENERAL!r}, got {kind!r}")


@njit(cache=True, error_model="numpy")
def cholesky_banded_factor(ab):
    """A = L L^T in place on the lower band ``ab`` (n, kd + 1), ``ab[j, i - j] = A[i, j]``.

    Right-looking: column j is scaled by 1 / L[j, j], then subtracted from
    the (kd x kd) triangle ahead of it. Returns 0, or k + 1 when the k-th
    pivot (0-based) is not positive or not finite (``ab`` is then partly
    overwritten: refill it before factoring otherwise). A NaN or inf
    anywhere in the band reaches a later pivot, so a 0 return means a
    finite factor.
    """
    n, kd = ab.shape[0], ab.shape[1] - 1
    if kd < 0:
        raise ValueError("cholesky_banded_factor: expected ab (n, kd + 1), kd >= 0")
    for j in range(n):
        pivot = ab[j, 0]
        if not (pivot > 0.0 and pivot < np.inf):
            return j + 1
        diagonal = math.sqrt(pivot)
        ab[j, 0] = diagonal
        scale = 1.0 / diagonal
        m = min(kd, n - 1 - j)
        for r in range(1, m + 1):
            ab[j, r] *= scale
        for c in range(1, m + 1):
            factor = ab[j, c]
            for r in range(m - c + 1):
                ab[j + c, r] -= factor * ab[j, r + c]
    return 0


@njit(cache=True, error_model="numpy")
def cholesky_banded_solve(ab, b):
    """Solve A x = b in place (``b`` (n,) becomes x) with L from :func:`cholesky_banded_factor`."""
    n, kd = ab.shape[0], ab.shape[1] - 1
    if kd < 0 or b.shape[0] != n:
        raise ValueError("cholesky_banded_solve: expected ab (n, kd + 1), kd >= 0, and b (n,)")
    for j in range(n):  # L y = b, by columns
        y = b[j] / ab[j, 0]
        b[j] = y
        for r in range(1, min(kd, n - 1 - j) + 1):
            b[j + r] -= y * ab[j, r]
    for j in range(n - 1, -1, -1):  # L^T x = y, by rows of L^T (columns of L)
        s = b[j]
        for r in range(1, min(kd, n - 1 - j) + 1):
            s -= ab[j, r] * b[j + r]
        b[j] = s / ab[j, 0]


@njit(cache=True, error_model="numpy")
def lu_banded_factor(ab, kl, ku, pivots):
    """P A = L U with partial pivoting in place on ``ab`` (n, 2 kl + ku + 1), as LAPACK's dgbtf2.

    ``ab[j, kl + ku + i - j] = A[i, j]``; the first kl entries of each row
    need not be set (zeroed here). At step j the largest |entry| of column j
    on or below the diagonal is the pivot, its row ``pivots[j]`` (0-based,
    int64 (n,)) swapped with row j (across the columns the step reaches),
    the multipliers stored below the diagonal, then the rank-1 update.
    Returns 0, or k + 1 at the first exactly zero pivot U[k, k] (0-based k;
    the whole column then is zero), where it stops (LAPACK goes on). NaN are
    not detected (they reach the solution).
    """
    n, kv = ab.shape[0], kl + ku
    if kl < 0 or ku < 0 or ab.shape[1] != 2 * kl + ku + 1 or pivots.shape[0] != n:
        raise ValueError("lu_banded_factor: expected ab (n, 2 kl + ku + 1) and pivots (n,)")
    for j in range(ku + 1, min(kv, n)):  # fill-in room of the first columns that have any
        for i in range(kv - j, kl):
            ab[j, i] = 0.0
    last = 0  # the last column that the steps so far reach (U's fill-in)
    for j in range(n):
        if j + kv < n:  # room for the fill-in of column j + kv, reached from now on
            for i in range(kl):
                ab[j + kv, i] = 0.0
        m = min(kl, n - 1 - j)
        p, largest = 0, abs(ab[j, kv])
        for i in range(1, m + 1):
            size = abs(ab[j, uint64(kv + i)])
            if size > largest:
                p, largest = i, size
        pivots[j] = j + p
        if ab[j, kv + p] == 0.0:
            return j + 1
        last = max(last, min(j + ku + p, n - 1))
        if p != 0:  # swap rows j and j + p in columns j ... last
            for c in range(j, last + 1):
                row = kv + j - c
                ab[c, row], ab[c, row + p] = ab[c, row + p], ab[c, row]
        if m == 0:
            continue
        scale = 1.0 / ab[j, kv]
        for i in range(1, m + 1):
            ab[j, uint64(kv + i)] *= scale
        for c in range(j + 1, last + 1):
            row = kv + j - c
            u = ab[c, row]
            if u != 0.0:
                for i in range(1, m + 1):
                    ab[c, uint64(row + i)] -= u * ab[j, uint64(kv + i)]
    return 0


@njit(cache=True, error_model="numpy")
def lu_banded_solve(ab, kl, ku, pivots, b):
    """Solve A x = b in place (``b`` (n,) becomes x) with the factors from lu_banded_factor."""
    n, kv = ab.shape[0], kl + ku
    if kl < 0 or ku < 0 or ab.shape[1] != 2 * kl + ku + 1 or b.shape[0] != n:
        raise ValueError("lu_banded_solve: expected ab (n, 2 kl + ku + 1) and b (n,)")
    for j in range(n - 1):  # L y = P b, by columns, the swaps as they came
        p = pivots[j]
        if p != j:
            b[j], b[p] = b[p], b[j]
        y = b[j]
        for i in range(1, min(kl, n - 1 - j) + 1):
            b[j + i] -= y * ab[j, uint64(kv + i)]
    for j in range(n - 1, -1, -1):  # U x = y, by columns
        x = b[j] / ab[j, kv]
        b[j] = x
        first = max(0, j - kv)
        row = kv + first - j
        for r in range(j - first):
            b[first + r] -= x * ab[j, uint64(row + r)]


@njit(cache=True, error_model="numpy")
def scatter_band(data, positions, band_flat):
    """Add ``data[k]`` into ``band_flat[positions[k]]`` for every k with ``positions[k] >= 0``.

    ``band_flat`` is the band array seen flat (``ab.reshape(-1)``, a view of
    the C-ordered band), ``positions`` from :func:`band_positions`. Zeroes
    nothing: the caller zeroes the band first (``ab[:] = 0.0``). Duplicate
    CSR entries add up, as in scipy.
    """
    for k in range(data.shape[0]):
        position = positions[k]
        if position >= 0:
            band_flat[position] += data[k]


def bandwidths(indptr, indices):
    """(kl, ku) of a CSR pattern: the largest i - j and j - i of its stored entries (0 if none)."""
    indptr, indices = np.asarray(indptr), np.asarray(indices)
    rows = np.repeat(np.arange(indptr.shape[0] - 1), np.diff(indptr))
    offsets = rows - indices[:indptr[-1]]
    if offsets.size == 0:
        return 0, 0
    return max(int(offsets.max()), 0), max(int(-offsets.min()), 0)


def band_positions(indptr, indices, kind, kl, ku=0):
    """The flat index in the band array (``ab.reshape(-1)``) of every stored entry of a CSR pattern.

    ``kind`` :data:`SYMMETRIC`: the Cholesky layout ``ab[j, i - j]``, width
    kd + 1 with kd = ``kl`` (``ku`` unused); the entries of the strict upper
    triangle get -1 (:func:`scatter_band` skips them: the factorization reads
    the lower triangle only). :data:`GENERAL`: the LU layout
    ``ab[j, kl + ku + i - j]``, width 2 kl + ku + 1. Entry (i, j) = stored
    entry k of row i, ``j = indices[k]``. int64 (nnz,).

    Raises
    ------
    ValueError
        An entry lies outside the band, or ``kind`` is unknown.
    """
    indptr, indices = np.asarray(indptr), np.asarray(indices)
    n = indptr.shape[0] - 1
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))
    columns = indices[:indptr[-1]].astype(np.int64)
    offsets = rows - columns
    width = band_shape(n, kind, kl, ku)[1]
    if kind == SYMMETRIC:
        outside = offsets > kl
        positions = np.where(offsets >= 0, columns * width + offsets, -1)
    else:
        outside = (offsets > kl) | (offsets < -ku)
        positions = columns * width + kl + ku + offsets
    if outside.any():
        k = int(np.flatnonzero(outside)[0])
        raise ValueError(f"entry ({rows[k]}, {columns[k]}) lies outside the band "
                         f"(kind {kind!r}, kl = {kl}, ku = {ku})")
    return positions.astype(np.int64)
