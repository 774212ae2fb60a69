"""Dynamics of the thin plate 3433 (issue 22, item 4): generalized-alpha against the explicit
DOP853 reference, free fall, and the energy-conserving scheme's refusal."""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem import Material, System, ThinPlate, flat_coordinates, thin_plate_coordinates
from ancf_fem.solvers import EnergyConserving, Scheme, integrate, integrate_explicit, modal_analysis

SOFT = Material(E=1e7, nu=0.3, rho=1000.0)


def thin_plate():
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, 0.4, 2))
    return ThinPlate(mesh, thin_plate_coordinates(flat_coordinates(mesh)), 0.02, SOFT)


def test_a_free_thin_plate_falls_as_g_t2_over_2():
    """Generalized-alpha is exact for a constant acceleration: every point falls by g t^2 / 2 to
    the Newton tolerance, with no strain."""
    system = System(gravity=(0.0, 0.0, -9.81))
    body = system.add(thin_plate())
    reduced = system.reduce()
    result = integrate(reduced, *reduced.initial_state(), 0.1, 0.01, progress=False)
    drop = result.body(body).position((0.3, 0.3))
    np.testing.assert_allclose(drop[:, 2] - drop[0, 2], -9.81 * result.t**2 / 2, atol=1e-12)
    np.testing.assert_allclose(drop[:, :2] - drop[0, :2], 0.0, atol=1e-12)
    assert np.abs(result.energies["strain"]).max() < 1e-12


def test_generalized_alpha_is_second_order_against_the_explicit_reference():
    """A cantilever set moving along its first mode (tip at 0.05 m/s, omega_1 = 2.08 rad/s, the
    tip moves 2.3 % of the length), over a fifth of its period: generalized-alpha (rho_inf =
    0.8) at h and h/2 against DOP853 at rtol 1e-9 (its energy drift measured 4e-13 relative;
    the bound its tolerance). Tip errors 1.48e-5 and 3.68e-6 m (order 2.005, measured); the
    tolerance 0.15 is far from order 1."""
    system = System()
    body = system.add(thin_plate())
    for node in np.flatnonzero(body.mesh.p[0] == 0.0):
        system.clamp(body, int(node))
    reduced = system.reduce()
    phi = modal_analysis(reduced, reduced.q0, 1).mode_shapes[:, 0]
    tip = (1.0, 0.4)
    v0 = 0.05 / body.position(reduced.velocities(phi, 0.0), tip)[2] * phi
    span = 0.2 * 2 * np.pi / modal_analysis(reduced, reduced.q0, 1).angular_frequencies[0]
    reference = integrate_explicit(reduced, reduced.q0, v0, span, rtol=1e-9, progress=False)
    assert reference.success
    energy = sum(reference.energies[k] for k in ("kinetic", "strain"))
    assert np.abs(energy - energy[0]).max() < 1e-9 * energy[0]
    exact = reference.body(body).position(tip)[-1]
    errors = []
    for step in (span / 10, span / 20):
        result = integrate(reduced, reduced.q0, v0, span, step,
                           scheme=Scheme.generalized_alpha(0.8), progress=False)
        assert result.success
        errors.append(np.linalg.norm(result.body(body).position(tip)[-1] - exact))
    assert abs(np.log2(errors[0] / errors[1]) - 2) < 0.15, errors


def test_the_energy_conserving_scheme_refuses_the_thin_plate():
    system = System()
    system.add(thin_plate())
    reduced = system.reduce()
    with pytest.raises(ValueError, match="the thin plate's has none"):
        integrate(reduced, *reduced.initial_state(), 0.01, 0.005, scheme=EnergyConserving(),
                  progress=False)
