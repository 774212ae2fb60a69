"""Generalized moments through the spin tensor (Shabana (2023), eqs. 16-19) and the static solver's state loads."""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.model.loads.moments import (moment_force, nodal_moment, section_frame, spin_matrix,
                                    tangent_moment)
from ancf_fem.solvers.static import solve_static

from conftest import ELEMENTS, central_differences, deformed, rigidly_moved, rotation, straight

RNG = np.random.default_rng(7)
GRADIENTS = [np.eye(3) + 0.3 * RNG.standard_normal((3, 3)) for _ in range(5)]  # invertible J


@pytest.mark.parametrize("J", GRADIENTS)
def test_rigid_rotation_rate_is_the_angular_velocity(J):
    w = RNG.standard_normal(3)
    rates = np.cross(w, J.T)  # rows r_xl' = w x r_xl
    # exact for any invertible J: sum_l a_l x (w x r_xl) = 2 w
    np.testing.assert_allclose(spin_matrix(J) @ rates.ravel(), w, atol=1e-14 * np.abs(w).max())


@pytest.mark.parametrize("J", GRADIENTS)
def test_virtual_work_of_a_finite_rotation(J):
    M = RNG.standard_normal(3)
    Q, _ = moment_force(J, M)
    axis = RNG.standard_normal(3)
    for angle in (1e-3, 1e-4):
        pi = angle * axis / np.linalg.norm(axis)
        R = rotation(np.r_[np.cos(angle / 2), np.sin(angle / 2) * pi / angle])
        de = ((R - np.eye(3)) @ J).T.ravel()  # each r_xl turned by R
        # R - I = skew(pi) + O(angle^2): the work differs from M . pi by O(angle^2) |M| |J|.
        assert Q @ de == pytest.approx(M @ pi, abs=2 * angle**2 * np.abs(M).sum()
                                       * np.abs(J).max() * np.abs(np.linalg.inv(J)).max())


@pytest.mark.parametrize("J", GRADIENTS)
def test_moment_jacobian_matches_central_differences(J):
    M = RNG.standard_normal(3)
    _, K = moment_force(J, M)
    differences = central_differences(lambda x: moment_force(x.reshape(3, 3).T, M)[0],
                                      J.T.ravel())
    # Q is rational in J: truncation h^2 |Q'''| / 6 ~ 1e-12, round-off eps |Q| / h ~ 1e-10.
    np.testing.assert_allclose(differences, K, atol=1e-8 * np.abs(K).max())
    assert np.abs(K - K.T).max() > 1e-3 * np.abs(K).max()  # not a potential force in general


SECTION = RectangularSection(1 / 200, 1 / 200)  # L/h = 200
MATERIAL = Material(E=2.1e11, nu=0.0, rho=7850.0)
EI = MATERIAL.E * SECTION.second_moments[1]


def end_moment(n_elements, moment):
    """The cantilever (L = 1, default model) under a tip moment about z: (beam, result)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), SECTION, MATERIAL)
    free = free_coordinates(beam, clamp(beam, 0))
    result = solve_static(beam.internal_force_and_tangent, beam.e0, free, np.zeros(beam.n_dofs),
                          state_load=nodal_moment(beam, -1, (0.0, 0.0, moment)))
    return beam, result


def test_small_end_moment_gives_the_linear_rotation_and_deflection():
    beam, result = end_moment(8, 1e-4 * EI)  # curvature 1e-4 / L
    tip = beam.position(result.e, 1.0)
    section_axis = result.e.reshape(-1, 4, 3)[-1, 2]  # r_x2 at the tip
    # Linear theory: deflection M L^2 / (2 EI) = 5e-5, rotation M L / EI = 1e-4. Measured:
    # the section turns by 1e-4 (1 + 1e-10), the nonlinear terms being O(rotation^2) = 1e-8
    # relative; the deflection is 5e-5 (1 + 5e-6), the model's shear and transverse terms.
    # (The tip tangent r_x1, which takes half of the moment in Shabana (2023), eq. 19, turns by 1.7e-4 more,
    # a local effect of the last element that doubles when the elements halve.)
    assert tip[1] == pytest.approx(5e-5, rel=1e-4)
    assert np.arctan2(-section_axis[0], section_axis[1]) == pytest.approx(1e-4, rel=1e-6)


def test_roll_up_converges_to_the_circular_arc():
    phi = 2 * np.pi * 0.25  # M = 0.25 * 2 pi EI / L: a quarter circle
    exact = np.array([np.sin(phi) / phi, (1 - np.cos(phi)) / phi, 0.0])
    errors = [np.linalg.norm(beam.position(result.e, 1.0) - exact)
              for beam, result in (end_moment(n, phi * EI) for n in (8, 16, 32))]
    # Measured 4.6e-3, 1.9e-3, 4.9e-4 L (orders 1.3, 1.9; 1.4e-4 at 64 elements): O(h^2) as
    # the element's curvature converges; the model difference to the inextensible circle,
    # about 12 (h/L)^2 = 3e-4 L, is not reached yet.
    assert errors[2] < 6e-4
    assert np.log2(errors[1] / errors[2]) > 1.7


PLANAR = np.eye(2) + 0.3 * RNG.standard_normal((2, 2))


def test_planar_moment_does_the_work_of_an_in_plane_rotation_and_has_its_jacobian():
    M = 1.7
    Q, K = moment_force(PLANAR, M)
    dtheta = 1e-3
    de = np.array([[0.0, -dtheta], [dtheta, 0.0]]) @ PLANAR  # z x r_xl, first order
    assert Q @ de.T.ravel() == pytest.approx(M * dtheta, rel=1e-13)
    differences = central_differences(lambda x: moment_force(x.reshape(2, 2).T, M)[0],
                                      PLANAR.T.ravel())
    np.testing.assert_allclose(differences, K, atol=1e-8 * np.abs(K).max())


def test_planar_roll_up_converges_to_the_circular_arc():
    """The 2232 through PlanarBeam.moment: the same O(h^2) as the 3243 (test above)."""
    from ancf_fem import PlanarBeam, straight_planar_beam
    phi = 2 * np.pi * 0.25
    exact = np.array([np.sin(phi) / phi, (1 - np.cos(phi)) / phi])
    errors = []
    for n in (8, 16, 32):
        mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n + 1))
        beam = PlanarBeam(mesh, straight_planar_beam(mesh), SECTION, MATERIAL)
        result = solve_static(beam, free=free_coordinates(beam, clamp(beam, 0)),
                              state_load=beam.moment(-1, phi * EI))
        errors.append(np.linalg.norm(result.body(beam).position(1.0) - exact))
    # Measured 4.6e-3, 1.9e-3, 4.9e-4 L (orders 1.3, 1.9), as the 3243's: O(h^2) from 16 on.
    assert errors[2] < 6e-4
    assert np.log2(errors[1] / errors[2]) > 1.7


def test_state_load_is_checked():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    beam = Beam(mesh, straight_beam(mesh), SECTION, MATERIAL)
    free = free_coordinates(beam, clamp(beam, 0))
    zero = np.zeros(beam.n_dofs)
    with pytest.raises(TypeError, match="^state_load: expected a callable or None, got ndarray"):
        solve_static(beam.internal_force_and_tangent, beam.e0, free, zero, state_load=zero)
    with pytest.raises(ValueError, match=r"^state_load: expected Q of shape \(36,\), got shape \(3,\)"):
        solve_static(beam.internal_force_and_tangent, beam.e0, free, zero,
                     state_load=lambda e: (np.zeros(3), None))
    with pytest.raises(ValueError, match="^moment: expected"):
        nodal_moment(beam, -1, (1.0, 2.0))
    with pytest.raises(ValueError, match=r"^kind: expected one of \('dead', 'follower'\), got 'fixed'"):
        nodal_moment(beam, -1, (1.0, 2.0, 3.0), kind="fixed")


# --- follower moments ---------------------------------------------------------------------------

@pytest.mark.parametrize("J", GRADIENTS)
def test_section_frame_is_orthonormal_rotates_rigidly_and_has_the_fd_derivative(J):
    Q, dQ = section_frame(J)
    np.testing.assert_allclose(Q.T @ Q, np.eye(3), atol=1e-15)
    assert np.linalg.det(Q) == pytest.approx(1.0, abs=1e-15)
    R = rotation(RNG.standard_normal(4))
    np.testing.assert_allclose(section_frame(R @ J)[0], R @ Q, atol=1e-15)
    # Q is smooth in J (|J| ~ 1): truncation h^2 |Q'''| / 6 ~ 1e-12, round-off eps / h ~ 1e-10.
    differences = central_differences(lambda x: section_frame(x.reshape(3, 3))[0].ravel(),
                                      J.ravel())
    np.testing.assert_allclose(differences, dQ.reshape(9, 9), atol=1e-8)


@pytest.mark.parametrize("element", sorted(ELEMENTS))
def test_follower_moment_jacobian_matches_central_differences(element):
    beam = straight(2, element=ELEMENTS[element])
    load = nodal_moment(beam, -1, (0.3, -0.2, 1.0), kind="follower")
    e = deformed(beam)
    dQ = load(e)[1].toarray()
    np.testing.assert_allclose(central_differences(lambda x: load(x)[0], e), dQ,
                               atol=1e-7 * np.abs(dQ).max())


@pytest.mark.parametrize("element", sorted(ELEMENTS))
def test_follower_moment_turns_with_a_rigid_rotation_and_the_dead_one_does_not(element):
    beam = straight(2, element=ELEMENTS[element])
    M = np.array([0.3, -0.2, 1.0])
    R = rotation(RNG.standard_normal(4))
    e = rigidly_moved(beam, R, RNG.standard_normal(3))
    follower = nodal_moment(beam, -1, M, kind="follower")(e)[0]
    np.testing.assert_allclose(follower, nodal_moment(beam, -1, R @ M)(e)[0],
                               atol=1e-14 * np.abs(follower).max())
    assert np.abs(follower - nodal_moment(beam, -1, M)(e)[0]).max() > 0.1 * np.abs(follower).max()


def test_follower_and_dead_moments_agree_in_plane_bending():
    """M normal to the plane of bending: the section frame turns about M, which it keeps."""
    beam, result = end_moment(8, 0.25 * 2 * np.pi * EI)  # a quarter circle, dead moment
    M = (0.0, 0.0, 0.25 * 2 * np.pi * EI)
    dead, follower = (nodal_moment(beam, -1, M, kind)(result.e)[0] for kind in ("dead", "follower"))
    # Equal up to the round-off of the frame products Q(J) Q(J0)^T M (measured 2.6e-14 |Q|).
    np.testing.assert_allclose(follower, dead, atol=1e-13 * np.abs(dead).max())


# --- cables: the moment on the tangent ---------------------------------------------------------

@pytest.mark.parametrize("dim", [2, 3])
def test_tangent_moment_work_and_jacobian(dim):
    t = RNG.standard_normal(dim)
    M = RNG.standard_normal() if dim == 2 else RNG.standard_normal(3)
    load = tangent_moment(np.arange(dim), dim, M)
    Q, K = load(t)
    w = RNG.standard_normal(3)
    t3 = np.r_[t, 0.0] if dim == 2 else t
    # a rigid rotation rate w: the tangent turns by t x (w x t) / |t|^2, the part of w normal to t
    rate = np.cross(w, t3)[:dim] if dim == 3 else np.cross([0.0, 0.0, w[2]], t3)[:2]
    turn = np.cross(t3, np.cross(w, t3)) / (t3 @ t3) if dim == 3 else np.array([0, 0, w[2]])
    M3 = np.array([0.0, 0.0, M]) if dim == 2 else M
    assert Q @ rate == pytest.approx(M3 @ turn, rel=1e-13)
    np.testing.assert_allclose(central_differences(lambda x: load(x)[0], t), K.toarray(),
                               atol=1e-8 * abs(K).max())


@pytest.mark.parametrize("dim", [2, 3])
def test_cable_rolls_up_into_a_closed_circle(dim):
    from test_cable_elements import Cable, straight_cable
    height, E = 1 / 200, 2.1e11
    EI = E * height**4 / 12
    errors = []
    for n in (8, 16, 32):
        mesh, e0 = straight_cable(dim, n)
        cable = Cable(mesh, e0, dim, E * height**2, EI)
        free = np.arange(2 * dim, e0.size)  # clamp: r and r' of node 0
        moment = 2 * np.pi * EI if dim == 2 else (0.0, 0.0, 2 * np.pi * EI)  # lambda = 1
        load = tangent_moment(2 * dim * n + dim + np.arange(dim), e0.size, moment)
        result = solve_static(cable.force_and_tangent, e0, free, np.zeros(e0.size),
                              state_load=load, divergence_factor=1e12)
        errors.append(np.linalg.norm(result.e[2 * dim * n:2 * dim * n + dim]))  # tip to clamp
    # Measured (2D) 1.6e-3, 1.0e-4, 6.2e-6 L, orders 4.0, 4.0, each in one load step of 16
    # Newton iterations: the cable's curvature converges at O(h^4). The first Newton step
    # overshoots far (the linearized rotation of a full circle), hence divergence_factor.
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert errors[2] < 1e-5 and np.all(orders > 3.7), (errors, orders)
