"""Kelvin-Voigt damping S_d = alpha D dE/dt: Chrono's values, forms, compiled kernels, integrators.

The damping force f_d = int (F alpha D sym(F^T dF/dt)) : grad v is linear in
the velocities and quadratic in the positions (F appears twice, once inside
dE/dt), so central differences of it in either are exact up to round-off
eps |f| / h: the finite-difference checks use h = 1e-2 (coordinates of order
1 m) and tolerances of a few hundred eps relative. A rigid velocity field
gives dE/dt = 0 exactly, at any deformed state.
"""

import numpy as np
import pytest
from skfem import MeshHex, MeshLine1, asm

from ancf_fem import (Beam, Cable, Material, PlanarBeam, RectangularSection, RigidBody, SolidBody,
                      System, curved_planar_beam, forms, straight_beam, timoshenko_shear_factor)
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.loads.damping import KelvinVoigt, assemble_damping_forms
from ancf_fem.model.system.rigid_modes import skew
from ancf_fem.solvers import EnergyConserving, Scheme, integrate, integrate_explicit

from conftest import DATA, ELEMENTS, MODELS, central_differences, curved, deformed, straight

EPS = np.finfo(float).eps
ALPHA = 0.01  # Chrono's Kelvin-Voigt coefficient (tests/data/README.md)


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


# Project Chrono's single-element reference values ----------------------------------------

#: element code -> (element, local index of the perturbed node's z coordinate)
CHRONO = {"3243": (None, 12 + 2), "3333": (ELEMENTS["3333"], 18 + 2)}


def chrono_beam(element):
    """Chrono's unit-test element: steel, L = 1, 0.1 x 0.1, ECM, Cowper shear factors, full rule,
    the element's own torsion."""
    mesh = MeshLine1()
    k = timoshenko_shear_factor(0.3)
    return Beam(mesh, straight_beam(mesh, element=element), RectangularSection(0.1, 0.1),
                Material(E=210e9, nu=0.3, rho=7850.0), elasticity="ecm", shear_factors=(k, k),
                transverse="gauss", torsion="element", element=element)


@pytest.fixture(scope="module", params=sorted(CHRONO))
def chrono_case(request):
    element, dof = CHRONO[request.param]
    beam = chrono_beam(element)
    return request.param, beam, KelvinVoigt(beam, ALPHA), dof


def damping(beam, damper, path, e, edot):
    """(f_d, K_d, C) of the compiled kernels or of the stock form assembly."""
    if path == "fast":
        f, K, C = damper.forces(e, edot)
        return f, K.toarray(), C.toarray()
    f, K, C = assemble_damping_forms(beam.terms, ALPHA, e, edot)
    return f, K.toarray(), C.toarray()


@pytest.mark.parametrize("path", ["fast", "forms"])
def test_damping_force_and_jacobians_match_chrono(chrono_case, path):
    # Chrono: Q = -(f_int + f_d), its Jacobians K = -dQ/de (elastic plus damping) stacked over
    # R = -dQ/de' = C. The rules integrate the polynomial integrands exactly: measured at
    # most 1.3e-15 (3243) and 3.7e-15 (3333), compiled kernels and forms alike, against 1e-6 asked.
    code, beam, damper, dof = chrono_case
    chrono = lambda name: np.loadtxt(DATA / f"UT_ANCFBeam_{code}_{name}.txt")  # noqa: E731
    n = beam.n_dofs
    velocity = np.zeros(n)
    velocity[dof] = 0.001  # the perturbed node moves at 1 mm/s in z
    f, _, _ = damping(beam, damper, path, beam.e0, velocity)
    assert relative_error(-f, chrono("IntFrcNoDispSmallVel")) < 1e-6
    displaced = beam.e0.copy()
    displaced[dof] += 0.001
    for name, e, edot in (("JacNoDispNoVelWithDamping", beam.e0, np.zeros(n)),
                          ("JacNoDispSmallVelWithDamping", beam.e0, velocity),
                          ("JacSmallDispNoVelWithDamping", displaced, np.zeros(n))):
        reference = chrono(name)
        _, K_d, C = damping(beam, damper, path, e, edot)
        K = beam.internal_force_and_tangent(e)[1].toarray() + K_d
        assert relative_error(K, reference[:n]) < 1e-6, name
        assert relative_error(C, reference[n:]) < 1e-6, name
    # The files tell the Jacobians apart: the position Jacobian of the damping force is
    # 1.3e-5 (3243) and 1e-5 (3333) of K at the small velocity, C moves by 1.3e-3 and 1e-3
    # between the displaced and the reference state.
    K_elastic = beam.internal_force_and_tangent(beam.e0)[1].toarray()
    assert relative_error(K_elastic, chrono("JacNoDispSmallVelWithDamping")[:n]) > 1e-6


# The battery on every continuum body ------------------------------------------------------

SECTION = RectangularSection(height=0.05, width=0.03)
STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)


def planar_arc():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, np.pi / 2, 4))
    phi = mesh.p[0]
    e0 = curved_planar_beam(mesh, np.column_stack([np.sin(phi), 1 - np.cos(phi)]),
                            np.column_stack([np.cos(phi), np.sin(phi)]))
    return PlanarBeam(mesh, e0, SECTION, STEEL)


def solid():
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    return SolidBody(mesh, Material(E=1e7, nu=0.3, rho=1000.0))


BODIES = {"3243-straight-ecm-nodal": lambda: straight(**MODELS["ecm-nodal"]),
          "3243-curved-svk": lambda: curved(**MODELS["svk"]),
          "3243-curved-torsion": lambda: curved(torsion="saint-venant"),
          "3333-curved-ecm-nodal": lambda: curved(**MODELS["ecm-nodal"], element=ELEMENTS["3333"]),
          "2232-curved-ecm-nodal": planar_arc,
          "solid-hex2": solid}


@pytest.fixture(scope="module", params=sorted(BODIES))
def body(request):
    return BODIES[request.param]()


def form_terms(body):
    return [(body.law, body.basis, None)] if isinstance(body, SolidBody) else body.terms


def vectors(body, e):
    """The coordinates as d-vectors per node: [r, gradients...] of a beam, a position of a solid."""
    count = len(getattr(body, "nodal_vectors", ("r",)))
    return e.reshape(-1, count, body.assembler.dim)


def deformed_state(body, seed=0):
    """A large non-rigid state and a generic velocity of unit size."""
    rng = np.random.default_rng(seed)
    if isinstance(body, Beam):
        e = deformed(body, seed=seed)
    else:
        e = body.e0 + 0.005 * rng.standard_normal(body.n_dofs)
    return e, rng.standard_normal(body.n_dofs)


def rigid_velocity(body, e, omega, c):
    """e' of the rigid motion r' = W r + c at the state e: positions W r + c, gradients W r_x."""
    dim = body.assembler.dim
    W = skew(omega) if dim == 3 else np.array([[0.0, -omega], [omega, 0.0]])
    velocity = vectors(body, e) @ W.T
    velocity[:, 0] += c
    return velocity.ravel()


def test_fast_path_reproduces_the_forms(body):
    e, edot = deformed_state(body)
    f, K, C = KelvinVoigt(body, ALPHA).forces(e, edot)
    f_forms, K_forms, C_forms = assemble_damping_forms(form_terms(body), ALPHA, e, edot)
    # Same sums in another order: measured at most 2.1e-15 relative.
    assert relative_error(f, f_forms) < 1e-13
    assert relative_error(K.toarray(), K_forms.toarray()) < 1e-13
    assert relative_error(C.toarray(), C_forms.toarray()) < 1e-13


def test_jacobians_match_central_differences(body):
    damper = KelvinVoigt(body, ALPHA)
    e, edot = deformed_state(body, seed=1)
    _, K, C = damper.forces(e, edot)
    C_fd = central_differences(lambda x: damper.force(e, x), edot, h=1e-2)
    K_fd = central_differences(lambda x: damper.force(x, edot), e, h=1e-2)
    # Exact differences (linear in e', quadratic in e): round-off eps / h = 2e-14 only,
    # measured at most 8.5e-14 (C) and 6.7e-15 (K).
    assert relative_error(C.toarray(), C_fd) < 2e-12
    assert relative_error(K.toarray(), K_fd) < 2e-12
    C = C.toarray()
    assert np.abs(C - C.T).max() <= 1e-13 * np.abs(C).max()


def test_rigid_velocity_fields_are_not_damped_at_any_deformed_state(body):
    damper = KelvinVoigt(body, ALPHA)
    rng = np.random.default_rng(2)
    e, edot = deformed_state(body, seed=2)
    scale = np.abs(damper.force(e, edot)).max()  # a generic velocity of the same size
    dim = body.assembler.dim
    for _ in range(3):
        omega = rng.standard_normal(3) if dim == 3 else rng.standard_normal()
        rigid = rigid_velocity(body, e, omega, rng.standard_normal(dim))
        rigid *= np.abs(edot).max() / np.abs(rigid).max()
        f = damper.force(e, rigid)
        # dE/dt = sym(F^T W F) = 0 to round-off: measured at most 4.6e-16 of the scale.
        assert np.abs(f).max() <= 1e-13 * scale
        assert abs(float(rigid @ f)) <= 1e-13 * scale * np.abs(rigid).sum()


def test_dissipation_is_the_power_of_the_damping_force(body):
    e, edot = deformed_state(body, seed=3)
    power = sum(asm(forms.dissipation(law, ALPHA), basis, position=basis.interpolate(e),
                    velocity=basis.interpolate(edot), **({} if frame is None else {"frame": frame}))
                for law, basis, frame in form_terms(body))
    assert power > 0
    assert power == pytest.approx(edot @ KelvinVoigt(body, ALPHA).force(e, edot), rel=1e-12)


def test_damping_matrix_is_stiffness_proportional_at_the_reference():
    beam = curved(**MODELS["ecm-nodal"])
    C = KelvinVoigt(beam, ALPHA).forces(beam.e0, np.zeros(beam.n_dofs))[2]
    K = beam.internal_force_and_tangent(beam.e0)[1]
    assert abs(C - ALPHA * K).max() <= 1e-14 * abs(K).max()  # measured 4e-18


# The system and its integrators ----------------------------------------------------------

def damped_cantilever():
    beam = straight(n_elements=2, **MODELS["ecm-nodal"])
    system = System(gravity=(0.0, 0.0, -9.81))
    system.add(beam)
    system.clamp(beam, 0)
    system.add_damping(KelvinVoigt(beam, ALPHA))
    return beam, system, system.reduce()


def test_reduced_forces_include_damping_and_its_jacobians():
    beam, system, reduced = damped_cantilever()
    rng = np.random.default_rng(4)
    q = reduced.q0 + 0.01 * rng.standard_normal(reduced.n_coordinates)
    v = rng.standard_normal(reduced.n_coordinates)
    R, K, D = reduced.forces(q, v, 0.0)
    assert np.allclose(reduced.residual(q, v, 0.0), R, rtol=0, atol=1e-14 * np.abs(R).max())
    D_fd = central_differences(lambda x: reduced.forces(q, x, 0.0)[0], v, h=1e-2)
    assert relative_error(D.toarray(), D_fd) < 2e-12  # linear in v: round-off only, 3.8e-14
    K_fd = central_differences(lambda x: reduced.forces(x, v, 0.0)[0], q, h=1e-6)
    # The elastic force is cubic in q: truncation h^2 |f'''| / 6 and round-off eps |f| / h,
    # measured 1.9e-11.
    assert relative_error(K.toarray(), K_fd) < 1e-7
    e, edot = reduced.coordinates(q, 0.0), reduced.velocities(v, 0.0)
    assert reduced.dissipation(q, v, 0.0) == pytest.approx(
        edot @ system.damping_force(e, edot), rel=1e-14)
    undamped = System(gravity=(0.0, 0.0, -9.81))
    undamped.add(beam)
    undamped.clamp(beam, 0)
    assert undamped.reduce().forces(q, v, 0.0)[2] is None


def free_beam(material, omega, c, alpha=ALPHA, n_elements=4):
    """A free 3243 beam from the origin along x, stress-free at the start of the rigid motion."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.05, 0.05), material)
    system = System()
    system.add(beam)
    if alpha is not None:
        system.add_damping(KelvinVoigt(beam, alpha))
    reduced = system.reduce()
    velocity = vectors(beam, beam.e0) @ skew(omega).T
    velocity[:, 0] += c
    return reduced, reduced.initial_state(edot=velocity.ravel())


def total_energy(result):
    return result.energies["kinetic"] + result.energies["strain"]


def step_work(reduced, result):
    """h v_m . f_d(q_m, v_m) of every step, the damping work of the energy-conserving scheme."""
    h = np.diff(result.t)
    q_m, v_m = 0.5 * (result.q[1:] + result.q[:-1]), np.diff(result.q, axis=0) / h[:, None]
    return np.array([h[k] * reduced.dissipation(q_m[k], v_m[k], result.t[k] + h[k] / 2)
                     for k in range(h.size)])


class StiffnessProportional:
    """The naive damping f = alpha K(e0) e' (a constant matrix), for contrast: damps rotations."""

    def __init__(self, body, alpha):
        self.body = body
        self.C = alpha * body.internal_force_and_tangent(body.e0)[1]

    def force(self, e, edot):
        return self.C @ edot

    def forces(self, e, edot):
        return self.C @ edot, 0 * self.C, self.C


def test_free_body_in_rigid_motion_loses_no_energy():
    # Steel, 1 m: a rigid motion at 2 rad/s stretches the beam by the centrifugal strain
    # rho omega^2 L^2 / E = 1.5e-7, and the damping can take at most the energy of that
    # vibration, O(1.5e-7) of the kinetic energy: the energy-conserving scheme measures the
    # loss to the Newton tolerance (energy changes by exactly the damping work, below).
    omega, c, tol = (0.3, 0.2, 2.0), (1.0, 0.5, -0.2), 1e-10
    results = {}
    for name, alpha in (("translation", ALPHA), ("rotation", ALPHA), ("naive", None)):
        reduced, (q0, v0) = free_beam(STEEL, (0.0, 0.0, 0.0) if name == "translation" else omega,
                                      c, alpha)
        if name == "naive":
            reduced.system.add_damping(StiffnessProportional(reduced.system.bodies[0], ALPHA))
        result = integrate(reduced, q0, v0, 0.05, 1e-3, scheme=EnergyConserving(), tol=tol,
                           progress=False)
        assert result.success
        energy = total_energy(result)
        results[name] = (energy[0] - energy[-1]) / energy[0]
    # Translation keeps the beam rigid: f_d = 0, the energy is kept to round-off (1.4e-16).
    assert abs(results["translation"]) < 1e-14
    # Measured 1.4e-9: far below the centrifugal strain bound, and 1.6e-8 of what the
    # constant matrix alpha K(e0), blind to the rotation of the body, takes (8.6e-2 of the
    # energy in 0.05 s).
    assert 0 <= results["rotation"] < 1.5e-7
    assert results["naive"] > 1e4 * results["rotation"]


def spin(alpha):
    """A soft beam spun at 10 rad/s about z through one end for 0.2 s: its centrifugal
    stretching (rho omega^2 L^2 / E = 0.1) vibrates."""
    reduced, (q0, v0) = free_beam(Material(E=1e6, nu=0.3, rho=1000.0), (0.0, 0.0, 10.0),
                                  (0.0, 0.0, 0.0), alpha)
    return reduced, integrate(reduced, q0, v0, 0.2, 2e-3, scheme=EnergyConserving(), tol=1e-10,
                              progress=False)


def test_spinning_beam_dissipates_exactly_the_damping_work():
    reduced, result = spin(ALPHA)
    _, undamped = spin(None)
    assert result.success and undamped.success
    energy, reference = total_energy(result), total_energy(undamped)
    # Per step the energy changes by -(damping work) + (q - q_n) . r with the residual
    # |r| <= tol F of the converged step (tests/test_energy_conserving.py): measured
    # 2.6e-14 J against bounds of 4e-10 J, for steps that dissipate 1.3e-8 J or more.
    bound = np.abs(np.diff(result.q, axis=0)).sum(axis=1) * 1e-10 * result.scales["force"]
    work = step_work(reduced, result)
    assert np.all(work >= 0)
    assert np.all(np.abs(np.diff(energy) + work) <= bound)
    assert np.abs(reference - reference[0]).max() <= 1e-12 * reference[0]
    # The damped beam loses energy through its stretching: measured 2.4e-3 of it in 0.2 s,
    # the undamped one keeps it to 1e-15.
    assert energy[-1] < (1 - 1e-3) * reference[-1]


def test_implicit_schemes_converge_to_the_explicit_damped_motion():
    # The damped spinning beam (2 elements, 5 ms): DOP853 at rtol 1e-8 sees only the residual,
    # the implicit schemes also the Jacobians K and D (generalized-alpha) or the midpoint
    # damping of the discrete gradient (energy-conserving).
    reduced, (q0, v0) = free_beam(Material(E=1e6, nu=0.3, rho=1000.0), (0.0, 0.0, 10.0),
                                  (0.0, 0.0, 0.0), n_elements=2)
    reference = integrate_explicit(reduced, q0, v0, 5e-3, method="DOP853", rtol=1e-8,
                                   progress=False)
    assert reference.success
    scale = np.abs(reference.q[-1] - q0).max()
    loss = 1 - total_energy(reference)[-1] / total_energy(reference)[0]
    for scheme in (EnergyConserving(), Scheme.generalized_alpha(1.0)):
        errors = []
        for h in (5e-4, 2.5e-4):
            result = integrate(reduced, q0, v0, 5e-3, h, scheme=scheme, tol=1e-10,
                               progress=False)
            assert result.success
            errors.append(np.abs(result.q[-1] - reference.q[-1]).max() / scale)
        # Measured errors 2.4e-5 and 6.0e-6 (order 2.00) for both schemes, and energy losses
        # within 0.2 % of DOP853's 1.39e-4.
        assert abs(np.log2(errors[0] / errors[1]) - 2) < 0.1, errors
        assert 1 - total_energy(result)[-1] / total_energy(result)[0] == pytest.approx(loss,
                                                                                        rel=1e-2)


def test_reactions_need_the_velocities_of_a_damped_system():
    _, _, reduced = damped_cantilever()
    zeros = np.zeros(reduced.n_coordinates)
    with pytest.raises(ValueError, match="^v: "):
        reduced.reactions(reduced.q0, zeros, np.zeros(0), 0.0)
    # At rest the damping force vanishes: the reaction is the static one either way.
    with_v = reduced.reactions(reduced.q0, zeros, np.zeros(0), 0.0, v=zeros)
    assert set(with_v) == {"clamp 0"}


# Bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize("alpha", [-0.01, np.nan, np.inf, True, "0.01", None])
def test_bad_alpha(alpha):
    beam = straight()
    with pytest.raises(ValueError, match="^alpha: "):
        KelvinVoigt(beam, alpha)
    with pytest.raises(ValueError, match="^alpha: "):
        forms.damping_force(beam.terms[0][0], alpha)


def test_bad_input():
    beam = straight()
    with pytest.raises(ValueError, match="^law: "):
        forms.damping_matrix("svk", ALPHA)
    with pytest.raises(TypeError, match="^body: "):
        KelvinVoigt(RigidBody(1.0, np.eye(3)), ALPHA)
    damper = KelvinVoigt(beam, ALPHA)
    with pytest.raises(ValueError, match="^edot: "):
        damper.force(beam.e0, np.zeros(3))
    with pytest.raises(ValueError, match="^e: "):
        damper.force(np.full(beam.n_dofs, np.nan), np.zeros(beam.n_dofs))
    system = System()
    with pytest.raises(ValueError, match="^body: "):
        system.add_damping(damper)  # its beam is not in the system
    system.add(beam)
    system.add_damping(damper)
    with pytest.raises(ValueError, match="^damping: "):
        system.add_damping(damper)
    with pytest.raises(TypeError, match="^damping: "):
        system.add_damping(beam)


def test_a_neo_hookean_body_is_refused():
    """Kelvin-Voigt here is alpha D dE/dt with the constant D of a linear law."""
    import warnings
    from ancf_fem.errors import PoissonLockingWarning
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PoissonLockingWarning)
        body = straight(elasticity="neo-hookean", transverse="gauss")
    with pytest.raises(ValueError, match="body: Kelvin-Voigt damping alpha D dE/dt needs the constant"):
        KelvinVoigt(body, 0.01)


def planar_cable(n_elements=4):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    d = np.array([0.6, 0.8])
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    return Cable(mesh, e0, RectangularSection(0.02, 0.02), Material(E=1e7, nu=0.3, rho=1e3))


def test_planar_cable_damping_jacobians_and_rigid_motion():
    """f_d = alpha B^T (EA eps' d eps + EI kappa' d kappa): linear in the velocities, smooth in
    the positions; a planar rigid velocity field leaves eps and kappa unchanged."""
    cable = planar_cable()
    damping = KelvinVoigt(cable, 0.02)
    rng = np.random.default_rng(3)
    e = cable.e0 + 0.05 * rng.standard_normal(cable.n_dofs)
    edot = rng.standard_normal(cable.n_dofs)
    f, K, C = (np.asarray(m.toarray() if hasattr(m, "toarray") else m)
               for m in damping.forces(e, edot))
    np.testing.assert_allclose(central_differences(lambda v: damping.force(e, v), edot), C,
                               atol=1e-9 * np.abs(C).max())
    # f is rational in e: truncation h^2 f''' ~ 1e-12 |K|, round-off eps |f| / h ~ 1e-10 |K|.
    np.testing.assert_allclose(central_differences(lambda x: damping.force(x, edot), e), K,
                               atol=1e-7 * np.abs(K).max())
    np.testing.assert_allclose(C, C.T, atol=1e-14 * np.abs(C).max())
    nodal = e.reshape(-1, 2)
    omega, velocity = 1.7, np.array([0.3, -2.0])
    rigid = np.column_stack([-nodal[:, 1], nodal[:, 0]]) * omega  # omega e3 x v of every vector
    rigid[0::2] += velocity  # translation of the positions only
    assert np.abs(damping.force(e, rigid.ravel())).max() < 1e-12 * np.abs(f).max()


def test_a_3d_cable_is_refused():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    d = np.eye(3)[0]
    cable = Cable(mesh, cable_coordinates(mesh, lambda x: (np.outer(d, x),
                                                            np.outer(d, np.ones_like(x)))),
                  RectangularSection(0.02, 0.02), Material(E=1e7, nu=0.3, rho=1e3))
    with pytest.raises(ValueError, match="body: Kelvin-Voigt damping of a 3D cable"):
        KelvinVoigt(cable, 0.01)


def test_damped_planar_cable_pendulum_dissipates():
    """A soft planar cable released horizontally on a pin: with rho_inf = 1 (no numerical
    dissipation beyond O(h^2)) the damped run ends with less energy than the undamped one."""
    from ancf_fem.model.system.system import System
    energies = {}
    for alpha in (0.0, 0.05):
        cable = planar_cable(4)
        system = System(gravity=(0.0, -9.81, 0.0))
        system.add(cable)
        system.spherical((cable, 0), (0.0, 0.0), name="pin")
        if alpha:
            system.add_damping(KelvinVoigt(cable, alpha))
        reduced = system.reduce()
        q0, v0 = reduced.initial_state()
        result = integrate(reduced, q0, v0, 0.2, 2e-3, scheme=Scheme.generalized_alpha(1.0),
                           progress=False)
        assert result.success
        energy = sum(result.energies.values())
        energies[alpha] = energy[-1] - energy[0]
    # Measured: undamped -1.5e-5 J (the trapezoidal rule's O(h^2) energy error), damped -1.2e-2 J
    # of a kinetic energy up to 0.29 J.
    assert energies[0.05] < 0 and abs(energies[0.0]) < 0.01 * abs(energies[0.05])


def test_planar_cable_damping_force_reproduces_the_forms():
    from ancf_fem.forms.cable import axial_damping_force, bending_damping_force
    cable = planar_cable()
    rng = np.random.default_rng(5)
    e = cable.e0 + 0.05 * rng.standard_normal(cable.n_dofs)
    edot = rng.standard_normal(cable.n_dofs)
    EA, EI = cable.material.E * cable.section.area, cable.material.E * cable.section.second_moments[1]
    (axial, _, _), (bending, _, _) = cable.form_assembler.terms
    reference = sum(asm(form, basis, position=basis.interpolate(e), velocity=basis.interpolate(edot))
                    for form, basis in ((axial_damping_force(EA, 0.02), axial),
                                        (bending_damping_force(EI, 0.02), bending)))
    np.testing.assert_allclose(KelvinVoigt(cable, 0.02).force(e, edot), reference,
                               atol=1e-13 * np.abs(reference).max())
