"""One static entry point for a body and a system, and the views of a result by body."""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, RigidBody, System, straight_beam
from ancf_fem.model.output.results import material_point
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers import Scheme, integrate
from ancf_fem.solvers.static import solve_static

MATERIAL = Material(E=1e7, nu=0.3, rho=1000.0)
SECTION = RectangularSection(height=0.05, width=0.05)
EI = MATERIAL.E * SECTION.second_moments[1]


def cantilever(n_elements=6):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    return Beam(mesh, straight_beam(mesh), SECTION, MATERIAL)


def clamped_system(beam, load):
    system = System()
    system.add(beam)
    system.clamp(beam, at=0.0)
    system.add_load(load)
    return system


def test_a_body_and_its_system_give_the_same_result_as_the_function_form():
    beam = cantilever()
    load = beam.point_force(1.0, (0.0, -2 * EI, 0.0))
    free = free_coordinates(beam, clamp(beam, at=0.0))
    direct = solve_static(beam.internal_force_and_tangent, beam.e0, free, load)
    body = solve_static(beam, free=free, f_ext=load)
    system = solve_static(clamped_system(beam, load))
    np.testing.assert_array_equal(body.e, direct.e)
    np.testing.assert_allclose(system.e, direct.e, atol=1e-12)
    assert body.iterations == direct.iterations == system.iterations
    assert system.q.size == beam.n_dofs - 12  # the clamp is eliminated
    tip = body.body(beam).position(1.0, (0.01, 0.0))
    np.testing.assert_allclose(tip, beam.position(direct.e, 1.0, (0.01, 0.0)), atol=0)
    np.testing.assert_allclose(system.body(beam).position(1.0), beam.position(direct.e, 1.0),
                               atol=1e-12)
    point = material_point(beam, direct.e, 0.2, (0.02, -0.01))
    for name, view in (("strain", body.body(beam).strain), ("stress", body.body(beam).stress),
                       ("cauchy", body.body(beam).cauchy),
                       ("von_mises", body.body(beam).von_mises)):
        np.testing.assert_allclose(view(0.2, (0.02, -0.01)), point[name], atol=0)
    energies = body.body(beam).energies()
    assert energies["strain"] == pytest.approx(beam.strain_energy(direct.e), rel=1e-15)


def test_a_system_state_load_is_the_body_state_load_through_the_elimination():
    beam = cantilever()
    moment = beam.moment(-1, (0.0, 0.0, 0.5 * EI))
    free = free_coordinates(beam, clamp(beam, at=0.0))
    body = solve_static(beam, free=free, state_load=moment)
    system = solve_static(clamped_system(beam, np.zeros(beam.n_dofs)), state_load=(beam, moment))
    np.testing.assert_allclose(system.e, body.e, atol=1e-11)


def test_the_static_entry_point_refuses_what_does_not_apply():
    beam = cantilever(2)
    system = clamped_system(beam, np.zeros(beam.n_dofs))
    with pytest.raises(TypeError, match=r"free: expected None for a system \(its supports are"):
        solve_static(system, free=np.arange(3))
    with pytest.raises(TypeError, match=r"f_ext: expected None for a system \(add loads"):
        solve_static(system, f_ext=np.zeros(beam.n_dofs))
    with pytest.raises(TypeError, match=r"free: expected the free coordinates of the body"):
        solve_static(beam)
    with pytest.raises(TypeError, match=r"t: expected None for a body"):
        solve_static(beam, free=np.arange(12, beam.n_dofs), t=1.0)
    with pytest.raises(TypeError, match=r"t: expected None with a function assemble"):
        solve_static(beam.internal_force_and_tangent, beam.e0, np.arange(12, beam.n_dofs),
                     np.zeros(beam.n_dofs), t=1.0)
    with pytest.raises(TypeError, match=r"assemble: expected a function .* got dict"):
        solve_static({})
    with pytest.raises(TypeError, match=r"body: a result of solve_static\(assemble"):
        solve_static(beam.internal_force_and_tangent, beam.e0, np.arange(12, beam.n_dofs),
                     np.zeros(beam.n_dofs)).body(beam)
    with pytest.raises(ValueError, match=r"body: expected the body that was solved"):
        solve_static(beam, free=np.arange(12, beam.n_dofs)).body(cantilever(2))
    with pytest.raises(ValueError, match=r"velocity: a static result has no velocities"):
        solve_static(beam, free=np.arange(12, beam.n_dofs)).body(beam).velocity(1.0)
    floating = System()
    floating.add(RigidBody(1.0, np.eye(3)))
    with pytest.raises(ValueError, match=r"static solver needs every constraint eliminated, got "
                                         r"6 rows kept with multipliers \(orthonormality of body 0"):
        solve_static(floating)


def test_a_dynamics_result_views_its_bodies_over_the_stored_times():
    """A beam hanging from a rigid link: every body's positions, velocities and energies."""
    beam, link = cantilever(3), RigidBody(2.0, np.diag([0.1, 0.2, 0.25]),
                                          position=(-0.2, 0.0, 0.0))
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(link)
    system.add(beam)
    system.spherical((link, (0.0, 0.0, 0.0)), (-0.2, 0.0, 0.0))
    system.rigid_connection((link, (0.2, 0.0, 0.0)), (beam, 0))
    reduced = system.reduce()
    result = integrate(reduced, *reduced.initial_state(), 0.02, 0.005, scheme=Scheme.generalized_alpha(0.9),
                       progress=False)
    assert result.y.shape == (2 * reduced.n_coordinates, result.t.size)
    np.testing.assert_array_equal(result.y[:, -1], np.r_[result.q[-1], result.v[-1]])
    tip, tip_velocity = result.body(beam).position(1.0), result.body(beam).velocity(1.0)
    assert tip.shape == tip_velocity.shape == (result.t.size, 3)
    for k, t in enumerate(result.t):
        e, edot = reduced.coordinates(result.q[k], t), reduced.velocities(result.v[k], t)
        np.testing.assert_allclose(tip[k], beam.position(e[system.block(beam)], 1.0), atol=1e-15)
        np.testing.assert_allclose(tip_velocity[k], beam.position(edot[system.block(beam)], 1.0),
                                   atol=1e-15)
        np.testing.assert_allclose(result.body(link).position((0.2, 0.0, 0.0))[k],
                                   link.position(e[system.block(link)], (0.2, 0.0, 0.0)),
                                   atol=1e-15)
    assert tip[-1, 1] < tip[0, 1]  # it falls
    parts = [result.body(b).energies() for b in system.bodies]
    for name in ("kinetic", "strain", "gravitational"):
        np.testing.assert_allclose(sum(p[name] for p in parts), result.energies[name],
                                   rtol=1e-12, atol=1e-12 * np.abs(result.energies[name]).max())


def test_a_dynamics_result_of_a_problem_without_bodies_says_so():
    from ancf_fem.solvers.dynamics_result import DynamicsResult
    result = DynamicsResult(*(np.zeros((1, 1)) for _ in range(5)), True, "", 0, 0, 0, 0, 0, 0,
                            {}, np.zeros(1), np.zeros(1), 0.0, problem=object())
    with pytest.raises(TypeError, match="body: expected a result of a problem with bodies"):
        result.body(None)
