"""OrderedLU: factorizations with the column ordering of a fixed pattern kept, as splu's."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ancf_fem.solvers.sparse_lu import OrderedLU


def _matrices(pattern_seed, n=300, count=4):
    """``count`` nonsymmetric matrices of one random pattern, diagonally weighted to be regular."""
    rng = np.random.default_rng(pattern_seed)
    A = sp.random(n, n, density=0.02, random_state=rng, format="csc") + sp.eye(n, format="csc")
    A.sort_indices()
    for _ in range(count):
        values = rng.standard_normal(A.nnz)
        values[A.indices == np.repeat(np.arange(n), np.diff(A.indptr))] += 10.0  # the diagonal
        yield sp.csc_matrix((values, A.indices, A.indptr), shape=A.shape)


def test_same_solutions_as_splu_for_a_sequence_of_one_pattern():
    ordered, rhs = OrderedLU(), np.random.default_rng(7).standard_normal(300)
    for A in _matrices(0):
        # The kept ordering is the one splu computes from the pattern: same pivots, same result.
        np.testing.assert_array_equal(ordered.factor(A).solve(rhs), splu(A).solve(rhs))


def test_a_new_pattern_gets_a_new_ordering():
    ordered, rhs = OrderedLU(), np.ones(300)
    first, second = next(_matrices(0)), next(_matrices(1))
    ordered.factor(first)
    x = ordered.factor(second).solve(rhs)
    np.testing.assert_allclose(second @ x, rhs, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(x, splu(second).solve(rhs))


def test_the_kept_ordering_is_used_from_the_second_factorization():
    ordered, A = OrderedLU(), next(_matrices(2))
    assert ordered.factor(A)._perm_c is None  # splu with COLAMD
    assert ordered.factor(A)._perm_c is not None  # natural ordering of A Pc


def test_singular_matrix_raises_like_splu():
    A = sp.csc_matrix(np.array([[1.0, 2.0], [2.0, 4.0]]))
    ordered = OrderedLU()
    with pytest.raises(RuntimeError):
        ordered.factor(A)
    regular = sp.csc_matrix(np.array([[1.0, 2.0], [2.0, 5.0]]))
    ordered.factor(regular)
    with pytest.raises(RuntimeError):
        ordered.factor(A)  # same pattern, kept ordering
