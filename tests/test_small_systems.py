"""The dense path of solve_static for small systems against its sparse path.

Up to ``DENSE_LIMIT`` free coordinates the Newton equations are dense (free
block through an index map, LAPACK LU) and the stability checks take a
Cholesky certificate; beyond it they are sparse (SuperLU). Both must give the
same states, iteration counts, inertia and errors.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import MeshLine1

from ancf_fem import Material, RectangularSection
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.system.supports import free_coordinates
from ancf_fem.solvers import static
from ancf_fem.solvers.static import ConvergenceError, UnconstrainedModesError, solve_static

from test_static import chain_problem, hardening

PATHS = {"dense": 10**9, "sparse": 0}  # DENSE_LIMIT of each path


def solve_both(monkeypatch, *args, **kwargs):
    """{path: result or raised error} of solve_static(*args, **kwargs) on each path."""
    out = {}
    for path, limit in PATHS.items():
        monkeypatch.setattr(static, "DENSE_LIMIT", limit)
        try:
            out[path] = solve_static(*args, **kwargs)
        except (ConvergenceError, UnconstrainedModesError) as error:
            out[path] = error
    return out


def counts(result):
    return result.stability.negative, result.stability.zero, result.stability.positive


@pytest.mark.parametrize("dense", [True, False])
def test_free_block_is_the_sliced_block(dense):
    rng = np.random.default_rng(0)
    A = sp.random(12, 12, density=0.4, random_state=1, format="csr")
    free = np.array([7, 2, 11, 0, 5])  # unsorted
    block = static._FreeBlock(free, 12, dense)
    # New patterns on the third and fourth calls, the last with duplicate entries.
    duplicated = sp.csr_matrix((rng.normal(size=40), (rng.integers(0, 12, 40),
                                                      rng.integers(0, 12, 40))), shape=(12, 12))
    rows = [slice(A.indptr[i], A.indptr[i + 1]) for i in range(12)]
    doubled = sp.csr_matrix((np.concatenate([np.tile(A.data[r], 2) for r in rows]),
                             np.concatenate([np.tile(A.indices[r], 2) for r in rows]),
                             2 * A.indptr), shape=(12, 12))  # every entry stored twice
    for K, dense_K in ((A, A), (2.5 * A, 2.5 * A), (duplicated, duplicated), (doubled, 2 * A)):
        expected = dense_K.toarray()[np.ix_(free, free)]
        K_ff = block(K)
        assert isinstance(K_ff, np.ndarray) == dense
        np.testing.assert_allclose(K_ff if dense else K_ff.toarray(), expected, rtol=1e-15,
                                   atol=1e-15)


def planar_cantilever(n_elements=4):
    """(cable, free, load): the k = 3 planar cable cantilever of benchmarks/bench_cantilever.py."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    d = np.array([1.0, 0.0])
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    cable = Cable(mesh, e0, RectangularSection(0.01, 0.01), Material(E=2.1e11, nu=0.0, rho=7850.0))
    load = cable.point_force(1.0, (0.0, -3 * cable.material.E * 0.01**4 / 12))
    return cable, free_coordinates(cable, np.arange(cable.node_size)), load


def test_cable_cantilever_is_the_same_on_both_paths(monkeypatch):
    cable, free, load = planar_cantilever()
    results = solve_both(monkeypatch, cable.internal_force_and_tangent, cable.e0, free, load)
    dense, sparse = results["dense"], results["sparse"]
    assert dense.iterations == sparse.iterations and dense.total_iterations == 8
    np.testing.assert_allclose(dense.e, sparse.e, rtol=0, atol=1e-12)
    assert counts(dense) == counts(sparse) == (0, 0, free.size)
    assert dense.stability.method == sparse.stability.method == "dense"


def test_indefinite_equilibrium_has_the_same_inertia_on_both_paths(monkeypatch):
    # A spring of negative stiffness carries the load at d = -P: one negative eigenvalue.
    problem = chain_problem([hardening(-1.0, 0.0), hardening(3.0, 0.0), hardening(2.0, 0.5)], 1.0)
    results = solve_both(monkeypatch, *problem)
    np.testing.assert_allclose(results["dense"].e, results["sparse"].e, rtol=0, atol=1e-14)
    assert counts(results["dense"]) == counts(results["sparse"]) == (1, 0, 2)


def test_state_load_gives_the_same_state_on_both_paths(monkeypatch):
    # A follower-type load Q(e) = -0.1 (x_m - x_0) on the last coordinate, with its Jacobian.
    assemble, e_start, free, f_ext = chain_problem([hardening(1.0, 2.0)] * 2, 1.0)

    def state_load(e):
        Q = np.zeros_like(e)
        Q[-1] = -0.1 * (e[-1] - e[0])
        return Q, sp.csr_matrix(([-0.1, 0.1], ([2, 2], [2, 0])), shape=(3, 3))

    results = solve_both(monkeypatch, assemble, e_start, free, f_ext, state_load=state_load)
    assert results["dense"].iterations == results["sparse"].iterations
    np.testing.assert_allclose(results["dense"].e, results["sparse"].e, rtol=0, atol=1e-14)
    assert counts(results["dense"]) == counts(results["sparse"]) == (0, 0, 2)


def test_unsupported_mode_is_reported_alike_on_both_paths(monkeypatch):
    # The middle spring has no stiffness at the start: x_2 and x_3 move freely together.
    problem = chain_problem([hardening(1.0, 0.0), hardening(0.0, 1.0), hardening(1.0, 0.0)], 1.0)
    errors = solve_both(monkeypatch, *problem)
    assert all(isinstance(error, UnconstrainedModesError) for error in errors.values())
    assert str(errors["dense"]) == str(errors["sparse"])
    np.testing.assert_allclose(np.abs(errors["dense"].modes), np.abs(errors["sparse"].modes),
                               atol=1e-12)


def test_exactly_singular_newton_matrix_fails_alike_on_both_paths(monkeypatch, capsys):
    # f = x - x^2 / 2 peaks at 1/2 with zero stiffness at x = 1, where the first iterate of
    # the full load 1 lands exactly: "singular stiffness matrix", then no equilibrium beyond 1/2.
    def assemble(x):
        return x - x**2 / 2, sp.csr_matrix(1.0 - x[:, None])

    errors = solve_both(monkeypatch, assemble, np.zeros(1), [0], np.ones(1), min_step=0.01,
                        verbose=True)
    assert capsys.readouterr().out.count("rejected load 1 (step 1): singular stiffness matrix") == 2
    assert all(isinstance(error, ConvergenceError) for error in errors.values())
    assert str(errors["dense"]) == str(errors["sparse"])
    assert errors["dense"].load_level == errors["sparse"].load_level < 0.5
