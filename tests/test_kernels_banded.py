"""The banded factorizations of ``ancf_fem.kernels.banded`` against dense numpy and LAPACK.

Tolerances are the rounding-error bounds of Higham, *Accuracy and Stability
of Numerical Algorithms* (2nd ed.), with gamma_k = k u / (1 - k u),
u = 2^-53, and n replaced by the number of terms of the longest inner
product a band allows (the bounds hold for any summation order):

* Cholesky (Thm 10.3, 10.4): the computed factor satisfies
  L L^T = A + dA, |dA| <= gamma_(kd+2) |L| |L^T| (an entry of L sums at most
  kd products and A's entry, and is divided by L[j, j]); the computed x
  solves (A + dA) x = b with |dA| <= gamma_(3 kd + 4) |L| |L^T|. The kernel
  multiplies by 1 / L[j, j] instead of dividing: one more rounding per entry
  of L, so kd + 3 and 3 kd + 5 here.
* LU with partial pivoting (Thm 9.3, 9.4), P A = L U in getrf's form (the
  later swaps applied to the earlier columns of L): L U = P A + dA with
  |dA| <= gamma_(kv+2) |L| |U|, kv = kl + ku (column j of U has at most
  kv + 1 entries, so every inner product at most kv terms; the multipliers
  scaled by a reciprocal), and for the solve |dA| <= gamma_k P^T |L| |U|
  with k = (kv + 2) + l + (kv + 1), the sum of the factorization's, the
  forward substitution's (l: the most off-diagonal entries of a row of L,
  counted; the swaps can carry a row's multipliers past kl) and the back
  substitution's.

These are worst-case bounds, not estimates, so c = 1: a margin would only
hide errors. The products L L^T and L U are formed in double and add the
bound of their own evaluation (gamma_(kd+1) resp. gamma_(kv+1)); the bounds
themselves, products of non-negative terms formed in double, may come out
low by a factor 1 - gamma_2n at most, which they are divided by; residuals
b - A x are formed in long double (64-bit mantissa on x86-64), whose error
is added explicitly.

The comparison with numpy.linalg.solve is by the condition number: a
solution with normwise backward error eta (Rigal-Gaches) has the relative
forward error <= 2 kappa eta / (1 - kappa eta) (Thm 7.2, kappa =
cond_inf(A)), ours and numpy's; their difference is bounded by the sum,
times c = 2 for the error of the computed kappa (from a computed inverse,
relative error about kappa u <= 1e-4 here).
"""

import numpy as np
import pytest
import scipy.sparse as sp
from numba import njit
from scipy.linalg.lapack import dgbtrf, dpbtrf
from scipy.sparse.linalg import spsolve

from ancf_fem.kernels.banded import (GENERAL, SYMMETRIC, band_positions, band_shape, bandwidths,
                                     cholesky_banded_factor, cholesky_banded_solve,
                                     lu_banded_factor, lu_banded_solve, scatter_band)

U = np.finfo(float).eps / 2  # unit roundoff of double
U_LONG = np.finfo(np.longdouble).eps / 2

#: (n, kd): n from 1 to 200, kd from 0 to 15, kd >= n - 1 (a full band) among them.
SPD_CASES = [(1, 0), (1, 3), (2, 1), (3, 2), (3, 7), (5, 4), (8, 0), (8, 3), (17, 16), (17, 15),
             (40, 1), (64, 7), (64, 15), (120, 11), (200, 5), (200, 15)]
#: (n, kl, ku): unsymmetric bands, either side empty or wider than the matrix among them.
LU_CASES = [(1, 0, 0), (2, 1, 1), (3, 2, 0), (3, 0, 2), (4, 5, 1), (6, 2, 7), (9, 1, 1), (16, 3, 5),
            (33, 7, 2), (64, 7, 7), (100, 15, 4), (200, 15, 15), (200, 5, 12)]


def gamma(k, u=U):
    return k * u / (1 - k * u)


def random_band(n, kl, ku, rng):
    """A dense n x n matrix, uniform(-1, 1) entries A[i, j] on the band -ku <= i - j <= kl."""
    offsets = np.subtract.outer(np.arange(n), np.arange(n))  # i - j
    inside = (offsets <= kl) & (offsets >= -ku)
    return np.where(inside, rng.uniform(-1.0, 1.0, (n, n)), 0.0)


def random_spd(n, kd, rng, scaled):
    """Symmetric, strictly diagonally dominant banded A; ``scaled``: D A D, D = 10^U(-3, 3)
    (cond up to about 1e12)."""
    lower = np.tril(random_band(n, kd, 0, rng), -1)
    A = lower + lower.T
    A += np.diag(np.abs(A).sum(axis=1) + rng.uniform(0.1, 1.0, n))
    if scaled:
        D = 10.0 ** rng.uniform(-3.0, 3.0, n)
        A = D[:, None] * A * D[None, :]
    return A


def symmetric_band(A, kd):
    """Our Cholesky layout ab[j, i - j] = A[i, j]; the entries past the matrix's end are NaN (never
    read)."""
    n = A.shape[0]
    ab = np.full((n, kd + 1), np.nan)
    for j in range(n):
        m = min(kd, n - 1 - j)
        ab[j, :m + 1] = A[j:j + m + 1, j]
    return ab


def general_band(A, kl, ku):
    """Our LU layout ab[j, kl + ku + i - j] = A[i, j]; the fill-in room and the entries outside the
    matrix are NaN (the factorization zeroes the first, never reads the others)."""
    n, kv = A.shape[0], kl + ku
    ab = np.full((n, 2 * kl + ku + 1), np.nan)
    for j in range(n):
        for i in range(max(0, j - ku), min(n, j + kl + 1)):
            ab[j, kv + i - j] = A[i, j]
    return ab


def lower_factor(ab):
    """Dense L from our Cholesky layout."""
    n, kd = ab.shape[0], ab.shape[1] - 1
    L = np.zeros((n, n))
    for j in range(n):
        m = min(kd, n - 1 - j)
        L[j:j + m + 1, j] = ab[j, :m + 1]
    return L


def lu_factors(ab, kl, ku, pivots):
    """Dense P, L, U, P A = L U, from the band factors (later swaps applied to L, as in getrf)."""
    n, kv = ab.shape[0], kl + ku
    order, lower, upper = np.arange(n), np.eye(n), np.zeros((n, n))
    for j in range(n):
        p = pivots[j]
        order[[j, p]] = order[[p, j]]
        lower[[j, p], :j] = lower[[p, j], :j]
        m = min(kl, n - 1 - j)
        lower[j + 1:j + m + 1, j] = ab[j, kv + 1:kv + m + 1]
        first = max(0, j - kv)
        upper[first:j + 1, j] = ab[j, kv + first - j:kv + 1]
    return np.eye(n)[order], lower, upper


def residual(A, x, b):
    """b - A x in long double (the conversions are exact)."""
    return b.astype(np.longdouble) - A.astype(np.longdouble) @ x.astype(np.longdouble)


def slack(n):
    """1 / (1 - gamma_2n): by so much may a bound formed in double of non-negative terms be low."""
    return 1 / (1 - gamma(2 * n))


def assert_residual_within(A, x, b, bound_matrix, k):
    """|b - A x| <= gamma_k bound_matrix |x|, plus the long double evaluation's own error."""
    n = A.shape[0]
    evaluation = gamma(n + 1, U_LONG) * (np.abs(A) @ np.abs(x) + np.abs(b))
    bound = (gamma(k) * (bound_matrix @ np.abs(x)) + evaluation) * slack(n) ** 2
    assert np.all(np.abs(residual(A, x, b)) <= bound)


def assert_close_to_numpy(A, x, b):
    """||x - numpy's x||_inf within the forward-error bounds of both (module docstring)."""
    x_numpy = np.linalg.solve(A, b)
    kappa = np.linalg.cond(A, np.inf)
    norm_A, norm_b = np.linalg.norm(A, np.inf), np.linalg.norm(b, np.inf)

    def forward(y):
        eta = float(np.max(np.abs(residual(A, y, b)))) / (norm_A * np.max(np.abs(y)) + norm_b)
        assert kappa * eta < 0.5
        return 2 * kappa * eta / (1 - kappa * eta)

    ours, theirs = forward(x), forward(x_numpy)
    bound = 2 * (ours + theirs) / (1 - theirs) * np.max(np.abs(x_numpy))
    assert np.max(np.abs(x - x_numpy)) <= bound


@pytest.mark.parametrize("scaled", [False, True], ids=["unscaled", "scaled"])
@pytest.mark.parametrize("n, kd", SPD_CASES)
def test_cholesky_factor_and_solve_within_the_rounding_bounds(n, kd, scaled):
    rng = np.random.default_rng(1000 * n + kd + scaled)
    A = random_spd(n, kd, rng, scaled)
    ab = symmetric_band(A, kd)
    assert cholesky_banded_factor(ab) == 0
    L = lower_factor(ab)
    LL = np.abs(L) @ np.abs(L.T)
    assert np.all(np.abs(L @ L.T - A) <= (gamma(kd + 3) + gamma(kd + 1)) * LL * slack(n))
    b = rng.standard_normal(n) * np.abs(A).max()
    x = b.copy()
    cholesky_banded_solve(ab, x)
    assert_residual_within(A, x, b, LL, 3 * kd + 5)
    assert_close_to_numpy(A, x, b)


@pytest.mark.parametrize("n, kd, k", [(1, 0, 0), (6, 2, 0), (6, 2, 3), (6, 9, 5), (50, 7, 23),
                                      (200, 15, 199)])
@pytest.mark.parametrize("pivot", [-0.5, -1e-3])
def test_cholesky_reports_the_first_pivot_that_is_not_positive(n, kd, k, pivot):
    """A[k, k] chosen so that the k-th pivot (A[k, k] less the Schur term of the leading block) is
    ``pivot`` (its rounding error is ~1e-14); the leading k x k block stays positive definite,
    so k + 1 is the answer, numpy refuses the matrix and LAPACK's dpbtrf reports the same."""
    rng = np.random.default_rng(n + k)
    A = random_spd(n, kd, rng, False)
    schur = A[k, :k] @ np.linalg.solve(A[:k, :k], A[:k, k]) if k else 0.0
    A[k, k] = schur + pivot
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.cholesky(A)
    lapack_ab = np.nan_to_num(symmetric_band(A, kd)).T.copy()
    assert cholesky_banded_factor(symmetric_band(A, kd)) == k + 1 == dpbtrf(lapack_ab, lower=1)[1]


def test_cholesky_reports_an_exactly_zero_pivot():
    A = random_spd(5, 2, np.random.default_rng(5), False)
    A[0, 0] = 0.0
    assert cholesky_banded_factor(symmetric_band(A, 2)) == 1


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_cholesky_reports_entries_that_are_not_finite(value):
    """A NaN or inf entry in row i reaches the pivot of row i (NaN, or -inf from inf^2), and the
    earlier pivots depend on the leading rows only."""
    rng = np.random.default_rng(7)
    for i, j in [(0, 0), (9, 9), (9, 4), (19, 16)]:
        A = random_spd(20, 5, rng, False)
        A[i, j] = A[j, i] = value
        assert cholesky_banded_factor(symmetric_band(A, 5)) == i + 1


@pytest.mark.parametrize("n, kl, ku", LU_CASES)
def test_lu_factor_and_solve_with_pivoting_within_the_rounding_bounds(n, kl, ku):
    """A small diagonal (1e-3 of the other entries) makes the pivots leave it; the pivots are
    LAPACK's (dgbtrf: the first of the largest |entries|)."""
    rng = np.random.default_rng(100 * n + 10 * kl + ku)
    A = random_band(n, kl, ku, rng)
    A[np.diag_indices(n)] *= 1e-3
    ab = general_band(A, kl, ku)
    pivots = np.full(n, -1, dtype=np.int64)
    assert lu_banded_factor(ab, kl, ku, pivots) == 0
    lapack_ab = np.nan_to_num(general_band(A, kl, ku)).T.copy()
    assert np.array_equal(pivots, dgbtrf(lapack_ab, kl, ku)[1])
    if kl > 0 and n > 1:
        assert np.any(pivots != np.arange(n))
    P, L, Uf = lu_factors(ab, kl, ku, pivots)
    LU, kv = np.abs(L) @ np.abs(Uf), kl + ku
    assert np.all(np.abs(L @ Uf - P @ A) <= (gamma(kv + 2) + gamma(kv + 1)) * LU * slack(n))
    b = rng.standard_normal(n)
    x = b.copy()
    lu_banded_solve(ab, kl, ku, pivots, x)
    row_terms = int(np.count_nonzero(np.tril(L, -1), axis=1).max())
    assert_residual_within(A, x, b, P.T @ LU, (kv + 2) + row_terms + (kv + 1))
    assert_close_to_numpy(A, x, b)


@pytest.mark.parametrize("seed", range(4))
def test_lu_pivot_ties_go_to_the_first_row_as_in_lapack(seed):
    """Entries +-1: the elimination stays exact (sums of small multiples of powers of 2, in any
    order, with or without fused multiply-adds), so the ties are real and LAPACK's choice (the
    first of the largest) is the one to match, up to a zero pivot if the matrix is singular."""
    n, kl, ku = 12, 3, 2
    rng = np.random.default_rng(seed)
    A = np.sign(random_band(n, kl, ku, rng))
    pivots = np.zeros(n, dtype=np.int64)
    info = lu_banded_factor(general_band(A, kl, ku), kl, ku, pivots)
    _, lapack_pivots, lapack_info = dgbtrf(np.nan_to_num(general_band(A, kl, ku)).T.copy(), kl, ku)
    assert info == lapack_info
    done = n if info == 0 else info
    assert np.array_equal(pivots[:done], lapack_pivots[:done])


@pytest.mark.parametrize("n, kl, ku, zero", [(1, 0, 0, "column 0"), (5, 1, 1, "column 0"),
                                             (8, 2, 3, "column 5"), (8, 2, 3, "column 7"),
                                             (30, 4, 2, "row 11"), (30, 0, 3, "row 29"),
                                             (30, 3, 0, "row 0")])
def test_lu_reports_an_exactly_zero_pivot(n, kl, ku, zero):
    """A zero column j stays zero through the elimination (its updates are products with its own
    zeros): pivot j is zero. A zero row stays zero (zero multipliers) and is a pivot row only
    when its column is zero: some pivot is zero. The index is LAPACK's."""
    rng = np.random.default_rng(n + kl + ku)
    A = random_band(n, kl, ku, rng)
    kind, index = zero.split()
    if kind == "column":
        A[:, int(index)] = 0.0
    else:
        A[int(index)] = 0.0
    pivots = np.zeros(n, dtype=np.int64)
    info = lu_banded_factor(general_band(A, kl, ku), kl, ku, pivots)
    assert info == dgbtrf(np.nan_to_num(general_band(A, kl, ku)).T.copy(), kl, ku)[2]
    assert info == int(index) + 1 if kind == "column" else 1 <= info <= n


def random_csr(n, kl, ku, rng, symmetric):
    """A random CSR matrix inside the band: duplicate entries (one of them zero), in no order."""
    A = random_band(n, kl, ku, rng) * (rng.uniform(size=(n, n)) < 0.6)
    if symmetric:
        A = np.tril(A) + np.tril(A, -1).T
    A[np.diag_indices(n)] += 1.0
    coo = sp.coo_matrix(A)
    keep = rng.uniform(size=coo.nnz) < 0.9  # drop some stored entries...
    rows, columns, data = coo.row[keep], coo.col[keep], coo.data[keep]
    rows = np.concatenate([rows, [n - 1, 0]])  # ... add two duplicates (one zero)...
    columns = np.concatenate([columns, [n - 1, 0]])
    data = np.concatenate([data, [0.0, 0.25]])
    shuffle = rng.permutation(rows.size)  # ... in no order within the rows
    rows, columns, data = rows[shuffle], columns[shuffle], data[shuffle]
    order = np.argsort(rows, kind="stable")
    indptr = np.searchsorted(rows[order], np.arange(n + 1))
    return sp.csr_matrix((data[order], columns[order], indptr), shape=(n, n))


@pytest.mark.parametrize("n, kl, ku", [(1, 0, 0), (7, 1, 3), (40, 6, 6), (90, 13, 2)])
@pytest.mark.parametrize("kind", [SYMMETRIC, GENERAL])
def test_scatter_reproduces_the_csr_matrix(n, kl, ku, kind):
    rng = np.random.default_rng(n + kl + 2 * ku)
    K = random_csr(n, kl, kl if kind == SYMMETRIC else ku, rng, kind == SYMMETRIC)
    assert not K.has_canonical_format
    dense = K.toarray()  # duplicates summed
    offsets = np.subtract.outer(np.arange(n), np.arange(n))
    true_kl = max(int(offsets[dense != 0].max()), 0)
    true_ku = max(int(-offsets[dense != 0].min()), 0)
    assert bandwidths(K.indptr, K.indices) == (true_kl, true_ku)
    kl, ku = bandwidths(K.indptr, K.indices)
    positions = band_positions(K.indptr, K.indices, kind, kl, ku)
    ab = np.full(band_shape(n, kind, kl, ku), np.nan)
    ab[:] = 0.0  # the caller zeroes the band
    scatter_band(K.data, positions, ab.reshape(-1))
    if kind == SYMMETRIC:
        rows = np.repeat(np.arange(n), np.diff(K.indptr))
        assert np.array_equal(positions < 0, K.indices > rows)
        assert np.array_equal(lower_factor(ab), np.tril(dense))
    else:
        assert np.array_equal(np.nan_to_num(general_band(dense, kl, ku)), ab)
    ab_twice = ab.copy()
    scatter_band(K.data, positions, ab_twice.reshape(-1))  # adds, zeroes nothing
    assert np.array_equal(ab_twice, 2 * ab)


def test_band_positions_refuse_entries_outside_the_band():
    K = sp.csr_matrix(np.array([[1.0, 0.0, 2.0], [0.0, 1.0, 0.0], [3.0, 0.0, 1.0]]))
    assert bandwidths(K.indptr, K.indices) == (2, 2)
    with pytest.raises(ValueError, match=r"\(2, 0\)"):
        band_positions(K.indptr, K.indices, SYMMETRIC, 1)
    with pytest.raises(ValueError, match=r"\(0, 2\)"):
        band_positions(K.indptr, K.indices, GENERAL, 2, 1)
    assert np.array_equal(band_positions(K.indptr, K.indices, SYMMETRIC, 2, 0),
                          [0, -1, 3, 2, 6])
    with pytest.raises(ValueError, match="kind"):
        band_positions(K.indptr, K.indices, "banded", 2, 2)


@njit(cache=False)
def _newton_matrix_solve(data, positions, ab, kl, ku, pivots, b, times):
    """What a compiled time loop does: refill the band from the CSR values, factor (Cholesky, else
    LU in the general band), solve; ``times`` times. Returns the last factorization's status."""
    status = 0
    for _ in range(times):
        ab[:] = 0.0
        scatter_band(data, positions, ab.reshape(-1))
        if ku < 0:
            status = cholesky_banded_factor(ab)
            if status == 0:
                cholesky_banded_solve(ab, b)
        else:
            status = lu_banded_factor(ab, kl, ku, pivots)
            if status == 0:
                lu_banded_solve(ab, kl, ku, pivots, b)
    return status


@njit(cache=False)
def _allocating(times):
    """The counter's positive control: one new array per pass."""
    total = 0.0
    for k in range(times):
        total += np.full(3, k).sum()
    return total


def test_the_kernels_run_inside_compiled_code_and_allocate_nothing():
    """Called from an njit function: the same solution as scipy's sparse solver, and numba's
    allocation counter moves by as much for 1 as for 50 calls (the array arguments'
    unboxing only), while it counts an allocation per pass in the control."""
    _nrt_python = pytest.importorskip("numba.core.runtime._nrt_python")  # the counter's switch
    from numba.core.runtime import rtsys
    rng = np.random.default_rng(3)
    n, kd = 60, 7
    K = sp.csr_matrix(random_spd(n, kd, rng, False))
    b = rng.standard_normal(n)
    expected = spsolve(K.tocsc(), b)
    cases = {"cholesky": (SYMMETRIC, kd, -1), "lu": (GENERAL, kd, kd)}
    enabled = _nrt_python.memsys_stats_enabled()
    _nrt_python.memsys_enable_stats()
    try:
        _allocating(1)
        before = rtsys.get_allocation_stats().alloc
        _allocating(50)
        assert rtsys.get_allocation_stats().alloc - before >= 50
        for kind, kl, ku in cases.values():
            positions = band_positions(K.indptr, K.indices, kind, kl, max(ku, 0))
            ab = np.empty(band_shape(n, kind, kl, max(ku, 0)))
            pivots = np.empty(n, dtype=np.int64)
            allocations = []
            for times in (1, 1, 50):
                x = b.copy()
                before = rtsys.get_allocation_stats().alloc
                assert _newton_matrix_solve(K.data, positions, ab, kl, ku, pivots, x, times) == 0
                allocations.append(rtsys.get_allocation_stats().alloc - before)
                if times == 1:
                    np.testing.assert_allclose(x, expected, rtol=1e-12, atol=1e-12 * abs(x).max())
            assert allocations[1] == allocations[2]
    finally:
        if not enabled:
            _nrt_python.memsys_disable_stats()


def test_shapes_are_checked():
    with pytest.raises(ValueError):
        lu_banded_factor(np.zeros((4, 6)), 2, 2, np.zeros(4, dtype=np.int64))
    with pytest.raises(ValueError):
        lu_banded_solve(np.zeros((4, 7)), 2, 2, np.zeros(4, dtype=np.int64), np.zeros(3))
    with pytest.raises(ValueError):
        cholesky_banded_solve(np.ones((4, 2)), np.zeros(5))
    assert cholesky_banded_factor(np.zeros((0, 3))) == 0
