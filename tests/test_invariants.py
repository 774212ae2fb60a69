"""Invariants that every body and integrator keep (issue 18's list of what held, kept as tests).

Free fall: an unconstrained body released at rest under gravity translates
rigidly, so its internal force stays zero (translations are stress-free) and
its acceleration is g at every position coordinate and 0 at every gradient
and orientation coordinate. Every implicit scheme here integrates a constant
acceleration exactly (Newmark's q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) a_n +
beta a_{n+1}) with a_n = a_{n+1} = g; generalized-alpha's algorithmic
acceleration starts at and stays at g; the midpoint rule of the
energy-conserving scheme), so the state at t is e0 + g t^2 / 2 on the positions
to round-off. DOP853 is exact on the quadratic too, but the stiff elastic
modes that round-off excites are integrated to its tolerance only.

Rotated models: a model rotated rigidly by R (reference, supports, loads)
has the rotated equilibrium: the Newton iterates of the two problems are
rotations of each other, so they agree to round-off times the conditioning.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from skfem import ElementHex1, ElementVector, MeshHex, MeshLine1

from ancf_fem import (Beam, Material, PlanarBeam, RectangularSection, RigidBody, SolidBody,
                      System, straight_beam, straight_planar_beam)
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.solvers import integrate
from ancf_fem.solvers.energy_conserving import EnergyConserving
from ancf_fem.solvers.explicit import integrate_explicit
from ancf_fem.solvers.scheme import Scheme
from ancf_fem.solvers.static import solve_static

from conftest import rotation

MATERIAL = Material(E=1e7, nu=0.3, rho=1e3)
SECTION = RectangularSection(0.05, 0.04)
GRAVITY = np.array([0.3, -9.81, 0.7])


def line(n_elements=2):
    return MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))


def cable(dim):
    mesh = line()
    d = np.eye(dim)[0]
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    return Cable(mesh, e0, RectangularSection(0.04, 0.04), MATERIAL)  # a 3D cable: I2 = I3


def solid():
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.1, 2), np.linspace(0, 0.1, 2))
    return SolidBody(mesh, MATERIAL, element=ElementVector(ElementHex1()))


BODIES = {
    "planar cable": lambda: cable(2),
    "3D cable": lambda: cable(3),
    "3243 beam": lambda: Beam(line(), straight_beam(line()), SECTION, MATERIAL),
    "2232 planar beam": lambda: PlanarBeam(line(), straight_planar_beam(line()), SECTION,
                                           MATERIAL),
    "rigid body": lambda: RigidBody(2.0, np.diag([0.2, 0.3, 0.4]), position=(1.0, 2.0, 3.0)),
    "Hex1 solid": solid,
}
SCHEMES = {
    "generalized-alpha 0.8": Scheme.generalized_alpha(0.8),
    "HHT 0.1": Scheme.hht(0.1),
    "Newmark": Scheme.newmark(),
    "energy-conserving": EnergyConserving(),
}


def gravity_of(body):
    """GRAVITY, without its z part for a planar body (which lies in the x-y plane)."""
    return GRAVITY * (1, 1, 0) if isinstance(body, (PlanarBeam, Cable)) and body.dim == 2 \
        else GRAVITY


def free_fall(body):
    """The reduced system of ``body`` alone under its gravity."""
    system = System(gravity=gravity_of(body))
    system.add(body)
    return system.reduce()


def position_rows(body):
    """(coordinate indices, the component of gravity at each) of the body's positions."""
    g = gravity_of(body)
    if isinstance(body, RigidBody):
        return np.arange(3), g
    if isinstance(body, SolidBody):
        return np.arange(body.n_dofs), np.tile(g, body.n_dofs // 3)
    dim = body.dim
    rows = (np.arange(body.n_dofs) % body.node_size) < dim  # r comes first at every node
    return np.flatnonzero(rows), np.tile(g[:dim], rows.sum() // dim)


def fallen(body, t):
    """The exact state at t: coordinates e0 + g t^2 / 2 and velocities g t on the positions."""
    rows, g = position_rows(body)
    e, velocity = body.e0.copy(), np.zeros(body.n_dofs)
    e[rows] += 0.5 * g * t**2
    velocity[rows] = g * t
    return e, velocity, np.abs(body.e0).max() + np.abs(g).max() * t**2


def assert_free_fall(body, reduced, t, q, v, h):
    """The exact state to round-off: of the coordinates, and, for the velocities, of the
    coordinates over h (the schemes' rates are differences of q over h)."""
    e, velocity, scale = fallen(body, t)
    assert np.abs(reduced.coordinates(q, t) - e).max() < 1e-12 * scale
    assert np.abs(reduced.coordinates(v, t) - reduced.coordinates(0 * v, t) - velocity).max() \
        < 1e-12 * scale / h


#: Every body with every scheme that runs it (the energy-conserving scheme refuses cables, whose
#: strain energy has no discrete gradient: tested in test_cable_body)
RUNS = [(name, scheme) for name in sorted(BODIES) for scheme in sorted(SCHEMES)
        if not (scheme == "energy-conserving" and "cable" in name)]


@pytest.mark.parametrize("name, scheme", RUNS)
def test_free_fall_is_exact_for_every_body_and_scheme(name, scheme):
    body = BODIES[name]()
    reduced = free_fall(body)
    q0, v0 = reduced.initial_state()
    result = integrate(reduced, q0, v0, 0.05, 0.01, scheme=SCHEMES[scheme], progress=False)
    assert result.success
    assert_free_fall(body, reduced, result.t[-1], result.q[-1], result.v[-1], 0.01)


@pytest.mark.parametrize("name", sorted(set(BODIES) - {"rigid body"}))
def test_free_fall_with_the_explicit_integrator_is_exact_to_its_tolerance(name):
    """DOP853 integrates the quadratic exactly, but the stiff elastic modes that round-off
    excites are integrated only to its step control: measured errors up to 3e-10 of the
    coordinates' scale against rtol = 1e-8. (A rigid body's orthonormality constraints are
    kept with multipliers, which the explicit integrators refuse: tested in test_explicit.)"""
    body = BODIES[name]()
    reduced = free_fall(body)
    rtol = 1e-8
    result = integrate_explicit(reduced, *reduced.initial_state(), 0.05, rtol=rtol,
                                progress=False)
    assert result.success
    expected, _, scale = fallen(body, result.t[-1])
    assert np.abs(reduced.coordinates(result.q[-1], result.t[-1]) - expected).max() < rtol * scale


def rotated_cantilever(R, n_elements=4):
    """A 3243 cantilever along R e1, section axis R e3, clamped at s = 0, tip load R (0, -P, P/2)."""
    mesh = line(n_elements)
    beam = Beam(mesh, straight_beam(mesh, origin=(0.2, -0.1, 0.3) @ R.T,
                                    direction=R[:, 0], section_axis=R[:, 2]),
                SECTION, MATERIAL)
    system = System()
    system.add(beam)
    system.clamp(beam, 0)
    P = 0.5 * MATERIAL.E * SECTION.second_moments[0]  # a large deflection
    system.add_load(beam.point_force(1.0, R @ np.array([0.0, -P, P / 2])))
    return beam, system.reduce()


@settings(max_examples=5, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
    lambda v: np.linalg.norm(v) > 0.1))
def test_a_rotated_model_has_the_rotated_equilibrium(quaternion):
    R = rotation(np.array(quaternion))
    answers = []
    for Q in (np.eye(3), R):
        beam, reduced = rotated_cantilever(Q)
        answers.append(solve_static(reduced).e.reshape(-1, 3))
    plain, rotated = answers  # the origin is rotated too: every nodal vector turns by R
    assert np.abs(rotated - plain @ R.T).max() < 1e-9 * np.abs(plain).max()
    tip = plain[-4] - plain[0]
    assert tip[1] < -0.1  # a large deflection, not a trivial one
