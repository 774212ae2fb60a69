"""Inertia of symmetric tangent matrices: how many eigenvalues are negative, zero, positive.

By Sylvester's law of inertia congruent matrices have the same counts, so
they are taken on the Jacobi-scaled matrix S = D K D with D = diag(|K_ii|)^-1/2.
The scaling removes the units of mixed coordinates (positions in metres,
gradients without unit) and makes the zero threshold a relative one: an
eigenvalue counts as zero when |lambda| <= zero_tol * ||S||_inf, the largest
absolute row sum of S (an upper bound of max |lambda(S)|, and at least 1).

Round-off puts a true zero mode (an unsupported rigid-body motion) near
1e-16 ||S||; the lowest mode of a clamped 16-element cantilever scales with
(h/L)^2 and is at 5.1e-11 for L/h = 1e4 (5.1e-7 for L/h = 100, with
||S||_inf = 3.5), so the default ``zero_tol`` 1e-13 separates the two up to
L/h of about 1e5.

Two methods, both giving counts (not only the parity that the sign of a
determinant gives):

* ``"dense"`` (n <= :data:`DENSE_LIMIT`): first a Cholesky factorization of
  S - t I with t = zero_tol * ||S||_inf; when it exists every eigenvalue of S
  exceeds t, so the counts are (0, 0, n) (the common case of a stable
  equilibrium, 5 to 7 times cheaper than the eigenvalues: 3 against 14 us at
  n = 8, 17 against 104 us at n = 64); otherwise all eigenvalues of S by LAPACK
  (``scipy.linalg.eigh``), O(n^3). Both decide the same counts unless an
  eigenvalue lies within round-off (about n eps ||S||_inf) of -t or t;
* ``"sparse"``: Sturm counts, the number of negative pivots of the LDL^T
  factorization of S - sigma I (SuperLU with symmetric diagonal pivoting,
  fill-reducing ordering of S + S^T) for sigma = -+ zero_tol * ||S||_inf;
  two sparse factorizations, measured at 0.3 to 0.7 times the cost of one
  Newton iteration of a 3243 beam (``benchmarks/bench_assembly.py``).
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh
from scipy.sparse.linalg import eigsh, splu

__all__ = ["DENSE_LIMIT", "ZERO_TOL", "Inertia", "inertia", "zero_modes"]

DENSE_LIMIT = 500
ZERO_TOL = 1e-13
METHODS = ("auto", "dense", "sparse")


@dataclass(frozen=True)
class Inertia:
    """Eigenvalue sign counts of a symmetric matrix and how they were obtained.

    ``method`` is ``"dense"`` or ``"sparse"`` (see the module docstring),
    ``seconds`` the time the count took.
    """

    negative: int
    zero: int
    positive: int
    method: str
    seconds: float

    @property
    def stable(self):
        """True for a positive definite matrix: no negative and no zero eigenvalue."""
        return self.negative == 0 and self.zero == 0


def _jacobi(diagonal):
    """d = |K_ii|^-1/2, 1 where K_ii = 0."""
    diagonal = np.abs(diagonal)
    return 1.0 / np.sqrt(np.where(diagonal > 0, diagonal, 1.0))


def _scaled(K, method):
    """(S, d, method): S = D sym(K) D, dense or sparse CSC as ``method`` (resolved) says, and d."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {METHODS}, got {method!r}")
    n = K.shape[0]
    if method == "dense" or (method == "auto" and n <= DENSE_LIMIT):
        A = K.toarray() if sp.issparse(K) else np.array(K, dtype=float)
        A = 0.5 * (A + A.T)
        d = _jacobi(np.diagonal(A))
        return d[:, None] * A * d, d, "dense"
    K = sp.csr_matrix(K, dtype=float)
    K = 0.5 * (K + K.T)
    d = _jacobi(K.diagonal())
    D = sp.diags(d)
    return sp.csc_matrix(D @ K @ D), d, "sparse"


def _row_sum_norm(S):
    """||S||_inf: the largest absolute row sum, an upper bound of max |lambda(S)|."""
    return float(np.max(abs(S).sum(axis=1)))


def _exceeds(S, shift):
    """True if the dense S - shift I has a Cholesky factor: every eigenvalue of S exceeds shift."""
    try:
        np.linalg.cholesky(S - shift * np.eye(S.shape[0]))
    except np.linalg.LinAlgError:
        return False
    return True


def _count_below(S, shift):
    """Number of eigenvalues of S below ``shift``: negative pivots of LDL^T(S - shift I)."""
    A = sp.csc_matrix(S - shift * sp.identity(S.shape[0]))
    lu = splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
              options={"SymmetricMode": True})
    if not np.array_equal(lu.perm_r, lu.perm_c):
        raise RuntimeError("inertia: the sparse factorization left the diagonal (a zero pivot); "
                           "use method='dense'")
    return int(np.count_nonzero(lu.U.diagonal() < 0))


def inertia(K, zero_tol=ZERO_TOL, method="auto"):
    """Counts of negative, zero and positive eigenvalues of the symmetric part of ``K``.

    ``K`` is a square (sparse or dense) matrix; ``method`` is ``"auto"``
    (dense up to :data:`DENSE_LIMIT` unknowns), ``"dense"`` or ``"sparse"``.
    Returns an :class:`Inertia`.
    """
    start = time.perf_counter()
    S, _, method = _scaled(K, method)
    n = S.shape[0]
    threshold = zero_tol * _row_sum_norm(S)
    if method == "dense" and _exceeds(S, threshold):
        negative = zero = 0
    elif method == "dense":
        eigenvalues = eigh(S, eigvals_only=True)
        negative = int(np.count_nonzero(eigenvalues < -threshold))
        zero = int(np.count_nonzero(np.abs(eigenvalues) <= threshold))
    else:
        negative = _count_below(S, -threshold)
        zero = _count_below(S, threshold) - negative
    return Inertia(negative, zero, n - negative - zero, method, time.perf_counter() - start)


def zero_modes(K, count, method="auto"):
    """Orthonormal basis (n, count) of the ``count`` modes of ``K`` nearest zero stiffness.

    Eigenvectors of the Jacobi-scaled matrix mapped back (K D z = 0 when
    S z = 0), then orthonormalized. ``count`` is usually the zero count of
    :func:`inertia`.
    """
    S, d, method = _scaled(K, method)
    if method == "dense" or count >= S.shape[0] - 1:
        eigenvalues, vectors = eigh(S.toarray() if sp.issparse(S) else S)
        vectors = vectors[:, np.argsort(np.abs(eigenvalues))[:count]]
    else:
        shift = -1e-8 * _row_sum_norm(S)  # S - shift I is positive definite when S >= 0
        vectors = eigsh(S, k=count, sigma=shift, which="LM")[1]
    return np.linalg.qr(d[:, None] * vectors)[0]
