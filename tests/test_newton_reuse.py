"""Modified Newton (a kept LU factorization) and the fixed-pattern matrices of the Newton loop."""

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import MeshLine1

import ancf_fem.solvers.banded_lu as banded_lu
import ancf_fem.solvers.sparse_lu as sparse_lu
from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.system.congruence import Congruence
from ancf_fem.solvers import EnergyConserving, Scheme, integrate
from ancf_fem.solvers.scheme import SaddleMatrix
from dynamics_problems import Pendulum

SECTION = RectangularSection(height=0.02, width=0.01)
MATERIAL = Material(E=1e7, nu=0.0, rho=2000.0)


def cable_pendulum(n_elements=4):
    """A planar cable pinned at node 0 (an eliminated spherical joint), released horizontally."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    body = Cable(mesh, cable_coordinates(mesh, lambda x: (
        np.vstack([x, np.zeros_like(x)]), np.vstack([np.ones_like(x), np.zeros_like(x)]))),
        SECTION, MATERIAL)
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(body)
    system.spherical((body, 0), np.zeros(2), name="pin")
    return system.reduce()


def beams(joint):
    """Two 3243 beams: the first clamped (or spun by a prescribed rotation), the second joined
    to its tip by a spherical joint; all eliminated."""
    system = System(gravity=(0.0, -9.81, 0.0))
    bodies = []
    for start in (0.0, 1.0):
        mesh = MeshLine1.init_tensor(np.linspace(start, start + 1.0, 3))
        bodies.append(system.add(Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)),
                                      SECTION, MATERIAL)))
    if joint == "clamp":
        system.clamp(bodies[0], 0)
    else:
        system.prescribed_rotation(bodies[0], 0, lambda t: (0.3 * t**2, 0.6 * t, 0.6))
    system.spherical((bodies[0], -1), (bodies[1], 0))
    return system.reduce()


@pytest.mark.parametrize("model", ["pin", "clamp", "prescribed rotation"])
def test_reduced_tangent_equals_the_triple_product(model):
    reduced = cable_pendulum() if model == "pin" else beams(
        "clamp" if model == "clamp" else "rotation")
    rng = np.random.default_rng(1)
    q = reduced.q0 + 1e-2 * rng.standard_normal(reduced.n_coordinates)
    for t in (0.0, 0.7):  # twice: the second call uses the map built by the first
        _, K, _ = reduced.forces(q, np.zeros_like(q), t)
        _, K_full = reduced.system.internal_force_and_tangent(reduced.coordinates(q, t))
        expected = (reduced.T.T @ K_full @ reduced.T).toarray()
        scale = np.abs(expected).max()
        np.testing.assert_allclose(K.toarray(), expected, rtol=0, atol=1e-13 * scale)


def test_congruence_detects_a_pattern_change():
    rng = np.random.default_rng(2)
    T = sp.random(9, 5, density=0.5, random_state=3, format="csr") + sp.eye(9, 5)
    reduce = Congruence(T)
    for density in (0.3, 0.6, 0.3):  # a new pattern, then the first one again
        A = sp.random(9, 9, density=density, random_state=int(10 * density), format="csr")
        A.data = rng.standard_normal(A.nnz)
        np.testing.assert_allclose(reduce(A).toarray(), (T.T @ A @ T).toarray(),
                                   rtol=0, atol=1e-14)


def test_saddle_matrix_detects_a_pattern_change():
    saddle = SaddleMatrix()
    S1 = sp.csr_matrix(np.array([[2.0, 1.0, 0.0], [1.0, 3.0, 0.0], [0.0, 0.0, 4.0]]))
    G = sp.csr_matrix(np.array([[1.0, 0.0, 2.0]]))
    for S in (S1, sp.csr_matrix(np.ones((3, 3))), S1):
        A = saddle([(0.5, S), (2.0, sp.identity(3, format="csr"))], G)
        expected = sp.bmat([[0.5 * S + 2.0 * sp.identity(3), G.T], [G, None]]).toarray()
        np.testing.assert_array_equal(A.toarray(), expected)
    np.testing.assert_array_equal(saddle([(1.0, S1)], sp.csr_matrix((0, 3))).toarray(),
                                  S1.toarray())  # no constraints: the upper-left block alone


@pytest.mark.parametrize("scheme", [Scheme.generalized_alpha(0.8), EnergyConserving()])
def test_modified_and_full_newton_give_the_same_states(scheme):
    problem = Pendulum()  # one constraint kept with a multiplier
    q0, v0 = problem.state(1.0, 0.0)
    runs = [integrate(problem, q0, v0, 1.0, 0.01, scheme=scheme, newton=mode, progress=False)
            for mode in ("modified", "full")]
    assert all(run.success for run in runs)
    assert runs[0].factorizations < runs[1].factorizations
    np.testing.assert_allclose(runs[0].q, runs[1].q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(runs[0].multipliers, runs[1].multipliers, rtol=1e-7, atol=1e-9)


def test_modified_and_full_newton_agree_on_a_cable():
    reduced = cable_pendulum()
    q0, v0 = reduced.initial_state()
    runs = [integrate(reduced, q0, v0, 0.05, 1e-3, newton=mode, progress=False)
            for mode in ("modified", "full")]
    # the increment test: |dq| <= 1e-10 max(|q|, L) at convergence, L = 1
    np.testing.assert_allclose(runs[0].q, runs[1].q, rtol=0, atol=1e-9)
    assert runs[0].factorizations < runs[1].factorizations
    # the kept factorizations' iterations use the residual without tangents
    assert runs[0].tangent_evaluations < runs[0].force_evaluations
    # full Newton evaluates a tangent for each factorization (the start's included) and none at
    # the iterate of each step that the increment test accepts, which the residual test passes
    assert runs[1].tangent_evaluations == runs[1].factorizations
    assert runs[1].force_evaluations == runs[1].tangent_evaluations + runs[1].n_steps


@pytest.mark.parametrize("mode", ["modified", "full"])
def test_factorization_counts_are_the_lu_factorizations(mode, monkeypatch):
    calls = []

    def counting_splu(A, **options):
        calls.append(A.shape)
        return splu(A, **options)
    splu = sparse_lu.splu
    monkeypatch.setattr(sparse_lu, "splu", counting_splu)
    problem = Pendulum()
    q0, v0 = problem.state(1.0, 0.0)
    result = integrate(problem, q0, v0, 0.5, 0.01, newton=mode, linear_solver="sparse",
                       progress=False)
    assert result.factorizations == len(calls) + 1  # + the start matrix (its own splu)
    if mode == "full":
        assert len(calls) == result.newton_iterations


@pytest.mark.parametrize("mode", ["modified", "full"])
def test_factorization_counts_are_the_band_factorizations(mode, monkeypatch):
    calls = []

    def counting_factorize(solver, values):
        calls.append(values.size)
        return factorize(solver, values)
    factorize = banded_lu.iteration_matrix.factorize
    monkeypatch.setattr(banded_lu.iteration_matrix, "factorize", counting_factorize)
    problem = Pendulum()
    q0, v0 = problem.state(1.0, 0.0)
    result = integrate(problem, q0, v0, 0.5, 0.01, newton=mode, progress=False)
    assert result.loop == "python"  # a DynamicProblem written in Python: the band chosen there
    assert result.factorizations == len(calls) + 1  # + the start matrix (its own splu)
    if mode == "full":
        assert len(calls) == result.newton_iterations


def test_newton_mode_is_validated():
    problem = Pendulum()
    q0, v0 = problem.state(1.0, 0.0)
    with pytest.raises(ValueError, match="^newton: expected one of"):
        integrate(problem, q0, v0, 0.1, 0.01, newton="quasi", progress=False)
