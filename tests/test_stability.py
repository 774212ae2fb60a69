"""Inertia (eigenvalue sign counts) of symmetric matrices, dense and sparse methods."""

import numpy as np
import pytest
import scipy.sparse as sp

from ancf_fem.stability import inertia, zero_modes


def known_spectrum(n, n_negative, n_zero, seed=0):
    """Q diag(lambda) Q^T stored as a sparse matrix: a symmetric matrix of known spectrum.

    Q is a product of Givens rotations between neighbours; the eigenvalues span
    1e-6 .. 1e3 in magnitude, with exact zeros.
    """
    rng = np.random.default_rng(seed)
    magnitudes = 10 ** rng.uniform(-6, 3, n)
    signs = np.r_[-np.ones(n_negative), np.zeros(n_zero), np.ones(n - n_negative - n_zero)]
    A = np.diag(rng.permutation(signs * magnitudes))
    for k in range(n - 1):
        c, s = np.cos(rng.uniform(0, np.pi)), np.sin(rng.uniform(0, np.pi))
        G = np.eye(n)
        G[k:k + 2, k:k + 2] = [[c, -s], [s, c]]
        A = G @ A @ G.T
    A[np.abs(A) < 1e-300] = 0.0
    return sp.csr_matrix(A)


@pytest.mark.parametrize("method", ["dense", "sparse"])
@pytest.mark.parametrize("n_negative, n_zero", [(0, 0), (3, 0), (5, 2), (0, 6)])
def test_counts_match_the_constructed_spectrum(method, n_negative, n_zero):
    K = known_spectrum(60, n_negative, n_zero)
    counts = inertia(K, method=method)
    assert (counts.negative, counts.zero, counts.positive) == (n_negative, n_zero, 60 - n_negative - n_zero)
    assert counts.method == method and counts.seconds >= 0
    assert counts.stable == (n_negative == 0 and n_zero == 0)


def test_counts_are_invariant_under_congruent_scaling():
    """Sylvester: D K D has the inertia of K for any non-singular diagonal D (units)."""
    K = known_spectrum(40, 4, 1, seed=3)
    D = sp.diags(10.0 ** np.random.default_rng(4).uniform(-4, 4, 40))
    for method in ("dense", "sparse"):
        a, b = inertia(K, method=method), inertia(D @ K @ D, method=method)
        assert (a.negative, a.zero) == (b.negative, b.zero) == (4, 1)


def test_zero_modes_span_the_null_space():
    K = known_spectrum(50, 2, 3, seed=5)
    for method in ("dense", "sparse"):
        Z = zero_modes(K, 3, method=method)
        assert Z.shape == (50, 3)
        np.testing.assert_allclose(Z.T @ Z, np.eye(3), atol=1e-12)
        # An exact null space: K Z is round-off relative to |K| (largest eigenvalue 1e3).
        assert np.abs(K @ Z).max() < 1e-9 * abs(K).max()


def test_unknown_method_is_named():
    with pytest.raises(ValueError, match=r"^method: expected one of"):
        inertia(sp.identity(3), method="lapack")


@pytest.mark.parametrize("smallest, zero", [(1e-15, 1), (1e-11, 0), (-1e-15, 1), (1e-3, 0)])
def test_dense_cholesky_certificate_keeps_the_zero_threshold(smallest, zero):
    """Cholesky of S - t I decides only eigenvalues above t: near-zero ones still count as zero.

    Eigenvalues 1 .. 2 and one ``smallest``, rotated so the scaling does not separate them;
    t = 1e-13 ||S||_inf. The counts are those of the eigenvalues (the sparse Sturm counts).
    """
    rng = np.random.default_rng(7)
    Q = np.linalg.qr(rng.normal(size=(20, 20)))[0]
    K = (Q * np.r_[smallest, rng.uniform(1.0, 2.0, 19)]) @ Q.T
    dense, sparse = inertia(K, method="dense"), inertia(sp.csr_matrix(K), method="sparse")
    assert (dense.negative, dense.zero, dense.positive) == (0, zero, 20 - zero)
    assert (sparse.negative, sparse.zero) == (dense.negative, dense.zero)
    assert dense.method == "dense"
