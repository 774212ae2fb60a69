"""Initial velocities of a rigid motion: exact point velocities, no strain rate, checked constraints."""

import numpy as np
import pytest

from ancf_fem import Material, RigidBody, System
from ancf_fem.model.system.initial_conditions import rigid_motion_velocities

from test_body_api import BODIES, beam, rigid, solid

V = np.array([0.3, -0.2, 0.5])
W = np.array([1.0, -2.0, 0.7])
C = np.array([0.1, 0.4, -0.3])


def in_plane(body):
    """(v, w) of the motion, restricted to the plane for a planar body."""
    if getattr(body, "dim", 3) == 2:
        return V * [1, 1, 0], W * [0, 0, 1]
    return V, W


@pytest.mark.parametrize("name", BODIES)
def test_every_point_moves_with_the_rigid_velocity_and_nothing_strains(name):
    make, point = BODIES[name]
    body = make()
    v, w = in_plane(body)
    rng = np.random.default_rng(4)
    e = body.e0 + 1e-3 * rng.standard_normal(body.n_dofs)  # any state, not only e0
    edot = rigid_motion_velocities(body, v, w, C, e=e)
    x = np.r_[body.position(e, *point), np.zeros(3 - getattr(body, "dim", 3))]
    expected = v + np.cross(w, x - C)
    np.testing.assert_allclose(np.r_[body.position(edot, *point),
                                     np.zeros(3 - getattr(body, "dim", 3))], expected, atol=1e-13)
    if not hasattr(body, "orientation"):
        # the strain energy is invariant under the motion: its rate f_int . e' vanishes
        f = body.internal_force(e)
        assert abs(f @ edot) <= 1e-11 * np.abs(f).sum() * np.abs(edot).max()


def test_a_rigid_body_keeps_its_orthonormality_rates_zero():
    body = rigid()
    edot = rigid_motion_velocities(body, V, W, C)
    constraint = body.orthonormality()
    x = body.e0[constraint.indices]
    assert np.abs(constraint.jacobian(x, 0.0) @ edot[constraint.indices]).max() < 1e-15


def test_a_free_system_moves_rigidly_and_its_reduced_start_accepts_it():
    system = System()
    link, arm = system.add(RigidBody(1.0, np.eye(3), position=(-0.2, 0.0, 0.0))), system.add(beam())
    system.rigid_connection((link, (0.2, 0.0, 0.0)), (arm, 0))
    edot = rigid_motion_velocities(system, V, W, C)
    q0, v0 = system.reduce().initial_state(None, edot)
    np.testing.assert_allclose(system.reduce().velocities(v0, 0.0), edot, atol=1e-14)


def test_velocities_that_a_constraint_forbids_are_refused_naming_it():
    system = System()
    arm = system.add(beam())
    system.clamp(arm, at=0.0, name="root")
    with pytest.raises(ValueError, match="edot: expected initial velocities that satisfy the "
                                         "constraint 'root'"):
        rigid_motion_velocities(system, V, W, C)
    with pytest.raises(ValueError, match="constraint 'root'"):  # a turn about the root turns
        rigid_motion_velocities(system, angular_velocity=W, about=(0.0, 0.0, 0.0))  # its gradients
    rigid_motion_velocities(system)  # at rest
    pinned = System()
    body = pinned.add(RigidBody(1.0, np.eye(3)))
    pinned.distance((body, (1.0, 0.0, 0.0)), (0.0, 0.0, 0.0), name="rope")
    with pytest.raises(ValueError, match="constraint 'rope'"):
        rigid_motion_velocities(pinned, (1.0, 0.0, 0.0))  # along the rope: it would stretch
    rigid_motion_velocities(pinned, (0.0, 1.0, 0.0))  # across it


def test_bad_input_is_refused_naming_the_argument():
    with pytest.raises(ValueError, match="expected an in-plane motion for a planar body"):
        rigid_motion_velocities(BODIES["2232"][0](), W)
    with pytest.raises(ValueError, match=r"e: expected a finite vector of shape \(12,\)"):
        rigid_motion_velocities(rigid(), e=np.zeros(3))
    with pytest.raises(TypeError, match="model: expected a body with position_vectors"):
        rigid_motion_velocities(Material(1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="angular_velocity"):
        rigid_motion_velocities(solid(), angular_velocity=(1.0, 2.0))
