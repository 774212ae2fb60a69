"""The energy-conserving scheme: its two-state force (the discrete gradient) and the integrator.

The force f(e_n, e) = int (F_m S_a) : grad v with F_m = (F_n + F)/2 and
S_a = D (E_n + E)/2 must satisfy U(e) - U(e_n) = f . (e - e_n) exactly, its
tangent must be the derivative with respect to e, and the compiled kernels must
reproduce the forms. The integrator must then conserve the energy to what
the Newton tolerance allows: per step the total energy changes by exactly
(q - q_n) . r - lambda . (C(q) - C(q_n)) with the residual r of the step
equations (ancf_fem.solvers.energy_conserving), so over a run

    |H_N - H_0| <= sum_n |q_n+1 - q_n|_1 max|r_n| + sum_n |lambda_n|_1 |C_n+1 - C_n|,

with max|r| <= tol F (the force scale of the run, result.scales) once the
round-off floor of the residual is below tol F, and |C| <= tol G.
"""

import numpy as np
import pytest
from skfem import MeshHex, asm

from ancf_fem import Material, RigidBody, SolidBody, System, forms
from ancf_fem.solvers import Checkpoint, EnergyConserving, Scheme, integrate
from ancf_fem.studies.scenes import pendulum

from conftest import ELEMENTS, MODELS, central_differences, curved, deformed, straight
from dynamics_problems import Oscillator, Pendulum

EPS = np.finfo(float).eps


def solid():
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    return SolidBody(mesh, Material(E=1e7, nu=0.3, rho=1000.0))


BODIES = {**{f"straight-{name}": (straight, kw) for name, kw in MODELS.items()},
          "curved-ecm-nodal": (curved, MODELS["ecm-nodal"]), "solid-hex2": (solid, {}),
          "3333-curved-ecm-nodal": (curved, {**MODELS["ecm-nodal"], "element": ELEMENTS["3333"]})}


def two_states(body):
    """Two large, different, admissible states (random smooth perturbations)."""
    if isinstance(body, SolidBody):
        rng = np.random.default_rng(3)
        return (body.e0 + 0.005 * rng.standard_normal(body.n_dofs),
                body.e0 + 0.005 * rng.standard_normal(body.n_dofs))
    return deformed(body, seed=1), deformed(body, seed=2)


@pytest.fixture(scope="module", params=sorted(BODIES))
def body(request):
    build, keywords = BODIES[request.param]
    return build(**keywords)


def test_discrete_gradient_identity(body):
    e_n, e = two_states(body)
    f, _ = body.discrete_gradient_force_and_tangent(e_n, e)
    change = body.strain_energy(e) - body.strain_energy(e_n)
    work = f @ (e - e_n)
    # Exact in exact arithmetic; the round-off of the sums is a few eps times the sizes of
    # their terms (the energies and the products f_i de_i), well below 1e-12 of them.
    scale = body.strain_energy(e) + body.strain_energy(e_n) + np.abs(f * (e - e_n)).sum()
    assert abs(change - work) < 1e-12 * scale
    assert abs(change) > 1e-3 * scale  # the states differ: the identity is not 0 = 0


def test_discrete_gradient_tangent_is_its_derivative(body):
    e_n, e = two_states(body)
    _, K = body.discrete_gradient_force_and_tangent(e_n, e)
    K = K.toarray()
    # f is cubic in e: central differences err by h^2 f'''/6 plus round-off eps |f| / h.
    differences = central_differences(
        lambda x: body.discrete_gradient_force_and_tangent(e_n, x)[0], e)
    np.testing.assert_allclose(differences, K, atol=1e-7 * np.abs(K).max())
    # Not symmetric: F_m on the test side, F on the trial side.
    assert np.abs(K - K.T).max() > 1e-6 * np.abs(K).max()


def test_discrete_gradient_at_equal_states_is_the_internal_force(body):
    e = two_states(body)[1]
    f, K = body.discrete_gradient_force_and_tangent(e, e)
    f_int, K_int = body.internal_force_and_tangent(e)
    np.testing.assert_allclose(f, f_int, atol=1e-13 * np.abs(f_int).max())
    # d f(e_n, e) / d e at e = e_n is half the tangent: F_m and S_a move at half the rate.
    np.testing.assert_allclose(K.toarray(), 0.5 * K_int.toarray(),
                               atol=1e-13 * np.abs(K_int).max())


@pytest.mark.parametrize("model", sorted(MODELS))
def test_fast_path_reproduces_the_forms(model):
    beam = curved(**MODELS[model])
    e_n, e = two_states(beam)
    f, K = beam.discrete_gradient_force_and_tangent(e_n, e)
    f_forms, K_forms = beam.assemble_forms(e, previous=e_n)
    np.testing.assert_allclose(f, f_forms, atol=1e-12 * np.abs(f_forms).max())
    np.testing.assert_allclose(K.toarray(), K_forms.toarray(), atol=1e-12 * abs(K_forms).max())


def test_fast_strain_energy_reproduces_the_forms(body):
    e = two_states(body)[1]
    if isinstance(body, SolidBody):
        terms = [(body.law, body.basis, None)]
    else:
        terms = body.terms
    reference = sum(asm(forms.strain_energy(law), basis, position=basis.interpolate(e),
                        **({} if frame is None else {"frame": frame}))
                    for law, basis, frame in terms)
    assert body.strain_energy(e) == pytest.approx(reference, rel=1e-12)


def test_rigid_body_has_zero_discrete_gradient():
    body = RigidBody(2.0, np.diag([0.2, 0.3, 0.4]))
    f, K = body.discrete_gradient_force_and_tangent(body.e0, body.e0 + 0.1)
    assert not f.any() and K.nnz == 0


# The integrator ----------------------------------------------------------------------------

def energy_bound(result, tol, multipliers=True):
    """The bound of the module docstring from the stored states (every step stored)."""
    steps = np.abs(np.diff(result.q, axis=0)).sum(axis=1)
    bound = steps.sum() * tol * result.scales["force"]
    if multipliers and result.multipliers.shape[1]:
        bound += (np.abs(result.multipliers[1:]).sum(axis=1)
                  * 2 * tol * result.scales["constraint"]).sum()
    return bound


def test_oscillator_energy_and_second_order():
    problem = Oscillator([1.0, 7.0])
    q0, v0 = np.array([1.0, 0.5]), np.array([0.0, -2.0])
    errors = []
    for h in (0.02, 0.01, 0.005):
        result = integrate(problem, q0, v0, 2.0, h, scheme=EnergyConserving(), progress=False)
        energy = result.energies["kinetic"] + result.energies["strain"]
        # Linear problem: Newton converges in one iteration to round-off, so the energy
        # is constant to round-off of its evaluation (a few eps times its size).
        assert np.abs(energy - energy[0]).max() < 100 * EPS * energy[0]
        errors.append(np.abs(result.q[-1] - problem.exact(q0, v0, [2.0])[0]).max())
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert np.all(np.abs(orders - 2) < 0.05), orders  # measured 2.00, 2.00


def test_cartesian_pendulum_energy_constraint_and_multiplier_order():
    problem = Pendulum(m=1.0, L=1.0, g=9.81)
    q0, v0 = problem.state(np.pi / 3, 2.0)
    tol, h_reference = 1e-10, 2.5e-4
    reference = integrate(problem, q0, v0, 1.0, h_reference, scheme=EnergyConserving(),
                          progress=False, tol=tol)
    # The multipliers belong to the middles of the steps: the reference's are interpolated
    # there (their own error is O(h_ref^2)).
    middles = reference.t[1:] - h_reference / 2
    errors = []
    for h in (0.008, 0.004, 0.002):
        result = integrate(problem, q0, v0, 1.0, h, scheme=EnergyConserving(), progress=False,
                           tol=tol)
        energy = result.energies["kinetic"] + result.energies["gravity"]
        assert np.abs(energy - energy[0]).max() <= energy_bound(result, tol)
        assert result.constraint_residual.max() <= tol * result.scales["constraint"]
        lam = result.multipliers[1:, 0]
        lam_reference = np.interp(result.t[1:] - h / 2, middles, reference.multipliers[1:, 0])
        # Like the trapezoidal rule on index-3 systems the scheme does not damp the
        # multipliers' parasitic root -1: lambda carries an undamped (-1)^n oscillation
        # of amplitude O(h) (measured 1.8e-2 at h = 4e-3 for lambda ~ 10). The mean of
        # two consecutive multipliers, at t_n, is free of it.
        pairs = 0.5 * (lam[1:] + lam[:-1])
        pairs_reference = np.interp(result.t[1:-1], middles, reference.multipliers[1:, 0])
        errors.append((np.abs(result.q[-1] - reference.q[-1]).max(),
                       np.abs(lam - lam_reference)[-20:].max(),
                       np.abs(pairs - pairs_reference)[-20:].max()))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # Measured orders: positions 2.00, 2.02; raw multipliers 1.04, 1.02; pairs 1.97, 2.00.
    assert np.all(np.abs(orders[:, 0] - 2) < 0.1), orders
    assert np.all(np.abs(orders[:, 1] - 1) < 0.1), orders
    assert np.all(np.abs(orders[:, 2] - 2) < 0.2), orders


def test_flexible_pendulum_keeps_its_energy_over_1000_steps():
    beam, reduced = pendulum.build(4)
    q0, v0 = reduced.initial_state()
    tol = 1e-10
    result = integrate(reduced, q0, v0, 1.0, 1e-3, scheme=EnergyConserving(), tol=tol,
                       progress=False)
    assert result.success and result.n_steps == 1000
    # The round-off floor of the residual, eps |K| |q| + eps |M| |q''|, stays below tol F
    # here (checked on a sample of states), so every accepted residual is below tol F.
    M = reduced.mass_matrix()
    for k in range(0, result.t.size, 100):
        _, K, _ = reduced.forces(result.q[k], result.v[k], result.t[k])
        floor = EPS * np.abs(abs(K) @ np.abs(result.q[k]) + abs(M) @ np.abs(result.a[k])).max()
        assert floor < tol * result.scales["force"]
    energy = pendulum.total_energy(result)
    bound = energy_bound(result, tol)
    drift = np.abs(energy - energy[0]).max()
    # Measured drift 1.8e-11 J against the bound 2e-7 J (the bound takes the worst residual
    # allowed; Newton converges quadratically far below it).
    assert drift <= bound < 1e-8 * pendulum.ENERGY_SCALE
    damped = pendulum.simulate(beam, reduced, Scheme.generalized_alpha(0.8), 1e-3, 1.0)
    loss = pendulum.total_energy(damped)
    # generalized-alpha with rho_inf = 0.8 dissipates: measured -6.6e-4 J (1e-5 m g L / 2).
    assert loss[-1] - loss[0] < -1e3 * bound


def test_free_rigid_body_keeps_energy_and_angular_momentum():
    body = RigidBody(1.0, np.diag([0.2, 0.3, 0.4]))
    system = System()
    system.add(body)
    reduced = system.reduce()
    omega = np.array([0.1, 2.0, 0.2])  # near the middle axis: an unstable, tumbling motion
    edot = np.r_[np.zeros(3), np.cross(omega, np.eye(3)).ravel()]
    q0, v0 = reduced.initial_state(edot=edot)
    tol, h = 1e-10, 0.02
    result = integrate(reduced, q0, v0, 10.0, h, scheme=EnergyConserving(), tol=tol,
                       progress=False)
    assert result.success and result.constraint_residual.max() <= tol * result.scales["constraint"]
    energy = result.energies["kinetic"]
    assert np.abs(energy - energy[0]).max() <= energy_bound(result, tol)
    # Angular momentum: L_n+1 - L_n = h sum_I e_m,I x r_I exactly (the mass matrix is
    # symmetric and the orthonormality constraints are invariant under rotations), so
    # |dL| <= h sum_I |e_m,I|_1 max|r| per step, with max|r| <= tol F.
    momentum = np.array([body.angular_momentum(q, v) for q, v in zip(result.q, result.v)])
    middles = 0.5 * (result.q[1:] + result.q[:-1])
    bound = (h * np.abs(middles).sum(axis=1) * tol * result.scales["force"]).sum()
    assert np.abs(momentum - momentum[0]).max() <= bound
    # The body tumbles (the motion is not a trivial steady spin).
    assert np.abs(result.q[:, 3:] - q0[3:]).max() > 1.0


def test_energy_conserving_restart_reproduces_the_run(tmp_path):
    problem = Pendulum()
    q0, v0 = problem.state(1.0, 0.0)
    scheme = EnergyConserving()
    h = 1 / 64  # dyadic: t = 0.25 is reached exactly, as in the uninterrupted run
    whole = integrate(problem, q0, v0, 0.5, h, scheme=scheme, progress=False)
    path = tmp_path / "run.npz"
    integrate(problem, q0, v0, 0.25, h, scheme=scheme, progress=False, checkpoint=path)
    assert Checkpoint.load(path).method == "energy-conserving"
    rest = integrate(problem, None, None, 0.5, h, restart=path, progress=False)
    np.testing.assert_array_equal(rest.q[-1], whole.q[-1])
    with pytest.raises(ValueError, match="^scheme: expected the scheme of the checkpoint"):
        integrate(problem, None, None, 0.5, 0.01, restart=path, progress=False,
                  scheme=Scheme.generalized_alpha(0.8))


def test_energy_conserving_needs_the_discrete_gradient():
    class WithoutDiscreteGradient(Oscillator):
        discrete_gradient_forces = None

    problem = WithoutDiscreteGradient([1.0])
    with pytest.raises(TypeError, match="^problem: expected a problem for the energy-conserving "
                                        "scheme, got .* without a method 'discrete_gradient_forces'"):
        integrate(problem, [1.0], [0.0], 1.0, 0.1, scheme=EnergyConserving(), progress=False)
    with pytest.raises(TypeError, match="^scheme: expected a Scheme or EnergyConserving"):
        integrate(problem, [1.0], [0.0], 1.0, 0.1, scheme="midpoint", progress=False)
