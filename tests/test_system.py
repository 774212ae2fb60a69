"""System of bodies: elimination of linear joints, constraints kept with multipliers, reactions."""

import numpy as np
import pytest
from skfem import MeshHex, MeshLine1

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.model.system.nonlinear_constraints import QuadraticConstraint
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.model.bodies.solid import SolidBody
from ancf_fem.model.system.system import System
from ancf_fem.solvers.static import solve_static

from conftest import rotation

SECTION = RectangularSection(0.01, 0.01)
STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)
EI = STEEL.E * SECTION.second_moments[1]


def beam(n_elements=4, length=1.0, **geometry):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    return Beam(mesh, straight_beam(mesh, **geometry), SECTION, STEEL)


def random_q(reduced, seed=0):
    return reduced.q0 + 0.1 * np.random.default_rng(seed).standard_normal(reduced.n_coordinates)


def test_fixed_coordinates_are_eliminated_exactly():
    b = beam()
    system = System()
    system.add(b)
    system.clamp(b, 0)
    reduced = system.reduce()
    assert reduced.report["coordinates"] == 60 and reduced.report["independent_coordinates"] == 48
    assert reduced.report["kinds"] == {"clamp": {"eliminated": 12, "multipliers": 0, "dropped": 0}}
    np.testing.assert_array_equal(reduced.coordinates(reduced.q0, 0.0), b.e0)
    e = reduced.coordinates(random_q(reduced), 0.0)
    np.testing.assert_array_equal(e[:12], b.e0[:12])


def test_joints_hold_for_any_independent_coordinates():
    """Spherical (node-node, node-ground, rigid point), revolute with a skew axis."""
    a, c = beam(), beam(origin=(1.0, 0.0, 0.0), direction=(0.0, 1.0, 0.0), section_axis=(1.0, 0, 0))
    body = RigidBody(2.0, np.diag([0.1, 0.2, 0.25]), position=(1.0, 1.0, 0.0))
    system = System()
    for x in (a, c, body):
        system.add(x)
    axis = np.array([1.0, 2.0, 2.0]) / 3
    system.spherical((a, 0), (0.0, 0.0, 0.0))
    system.revolute((a, -1), (c, 0), axis)
    system.spherical((c, -1), (body, (0.0, 0.0, 0.0)))
    reduced = system.reduce()
    assert reduced.report["independent_coordinates"] == 60 + 60 + 12 - 3 - 6 - 3
    e = reduced.coordinates(random_q(reduced), 0.0)
    ea, ec, er = e[:60], e[60:120], e[120:]
    # Elimination by a QR factorization: the joints hold to round-off.
    np.testing.assert_allclose(a.point_rows(0) @ ea, 0.0, atol=1e-14)
    np.testing.assert_allclose(a.point_rows(-1) @ ea, c.point_rows(0) @ ec, atol=1e-14)
    np.testing.assert_allclose(a.direction_rows(-1, axis) @ ea, c.direction_rows(0, axis) @ ec,
                               atol=1e-14)
    np.testing.assert_allclose(c.point_rows(-1) @ ec, body.position(er), atol=1e-14)


def test_revolute_joint_allows_rotation_about_its_axis_only():
    a, c = beam(), beam(origin=(1.0, 0.0, 0.0))
    system = System()
    system.add(a), system.add(c)
    axis = np.array([0.0, 0.6, 0.8])
    system.revolute((a, -1), (c, 0), axis)
    A = system.linear[0].A
    # Rotating body c about the axis through the joint keeps the constraints; about x it does not.
    for direction, holds in ((axis, True), (np.array([1.0, 0, 0]), False)):
        R = rotation(np.r_[np.cos(0.2), np.sin(0.2) * direction])
        nodal = c.e0.reshape(-1, 4, 3).copy()
        nodal[:, 0] -= [1.0, 0, 0]
        nodal = nodal @ R.T
        nodal[:, 0] += [1.0, 0, 0]
        e = np.r_[a.e0, nodal.ravel()]
        assert (np.abs(A @ e).max() < 1e-14) == holds


def l_frame():
    """A column (x2 = 0..1 along y) clamped at its foot, an arm (along x) rigidly joined at the top."""
    column = beam(8, direction=(0.0, 1.0, 0.0), section_axis=(-1.0, 0.0, 0.0))
    arm = beam(8, origin=(0.0, 1.0, 0.0))
    system = System()
    system.add(column), system.add(arm)
    system.clamp(column, 0)
    system.rigid_connection((column, -1), (arm, 0))
    return system, column, arm


def test_planar_l_frame_rigid_connection_carries_the_moment():
    """The planar L-frame (2232 beams): the same linear theory as the 3D one below."""
    from ancf_fem import PlanarBeam, straight_planar_beam
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 9))
    column = PlanarBeam(mesh, straight_planar_beam(mesh, direction=(0.0, 1.0)), SECTION, STEEL)
    arm = PlanarBeam(mesh, straight_planar_beam(mesh, origin=(0.0, 1.0)), SECTION, STEEL)
    system = System()
    system.add(column), system.add(arm)
    system.clamp(column, 0)
    system.rigid_connection((column, -1), (arm, 0))
    P = 1e-4 * EI
    system.add_load(arm.point_force(1.0, (0.0, -P)), body=arm)
    reduced = system.reduce()
    assert reduced.report["kinds"]["rigid connection"]["eliminated"] == 6
    tip = solve_static(reduced).body(arm).position(1.0)
    assert -(tip[1] - 1.0) == pytest.approx(P / (3 * EI) + P / EI, rel=2e-3)


def test_l_frame_rigid_connection_carries_the_moment():
    """Linear theory for a tip load P on the arm (length b) of an L-frame on a column (a):
    v = P b^3 / (3 EI) + P b^2 a / (EI) (arm bending plus the rotation of the column top),
    plus shear and axial terms of relative size (h/L)^2 ~ 1e-4. Without the gradient
    transformation the corner would be a hinge and the frame a mechanism."""
    system, column, arm = l_frame()
    P = 1e-4 * EI
    system.add_load(np.r_[np.zeros(column.n_dofs), arm.point_force(1.0, (0.0, -P, 0.0))])
    reduced = system.reduce()
    assert reduced.report["kinds"]["rigid connection"] == {"eliminated": 12, "multipliers": 0, "dropped": 0}
    result = solve_static(reduced)
    e = result.e
    tip = result.body(arm).position(1.0)
    exact = P / (3 * EI) + P / EI
    assert -(tip[1] - 1.0) == pytest.approx(exact, rel=2e-3)
    # The corner's gradients follow the gradient transformation J_a J0_a^-1 = J_b J0_b^-1.
    Ja = e[column.n_dofs - 9:column.n_dofs].reshape(3, 3).T
    Jb = e[column.n_dofs + 3:column.n_dofs + 12].reshape(3, 3).T
    J0a = column.e0[-9:].reshape(3, 3).T
    np.testing.assert_allclose(Ja @ np.linalg.inv(J0a), Jb, atol=1e-12)


def test_static_solver_on_a_system_equals_the_beam_solve():
    b = beam(8)
    load = b.point_force(1.0, (0.0, -3 * EI, 0.0))
    direct = solve_static(b.internal_force_and_tangent, b.e0, free_coordinates(b, clamp(b, 0)), load)
    system = System()
    system.add(b)
    system.clamp(b, 0)
    system.add_load(load)
    reduced = system.reduce()
    result = solve_static(reduced)
    np.testing.assert_allclose(result.e, direct.e, atol=1e-12)
    np.testing.assert_allclose(result.e, reduced.coordinates(result.q, 0.0), atol=0)
    # The eliminated clamp carries the load: A^T lambda = f_ext - f_int, whose position
    # part at the root sums the applied force (the internal forces are self-equilibrated).
    reaction = reduced.reactions(result.q, np.zeros(reduced.n_coordinates), np.zeros(0), 0.0)
    np.testing.assert_allclose(reaction["clamp 0"][:3], [0.0, -3 * EI, 0.0], atol=1e-8 * 3 * EI)


def test_prescribed_rotation_and_its_derivatives():
    b = beam()
    system = System()
    system.add(b)

    def angle(t):
        return 0.5 * t**2, t, 1.0
    system.prescribed_rotation(b, 0, angle, axis=(0, 0, 1))
    reduced = system.reduce()
    g = reduced.elimination.particular
    t, h = 0.7, 1e-5
    value, rate, acceleration = g(t)
    R = rotation([np.cos(0.245 / 2), 0, 0, np.sin(0.245 / 2)])
    np.testing.assert_allclose(value[:12].reshape(4, 3), b.e0[:12].reshape(4, 3) @ R.T, atol=1e-15)
    # Central differences of g: error h^2 g'''/6 ~ 1e-10 for O(1) derivatives.
    np.testing.assert_allclose(rate, (g(t + h)[0] - g(t - h)[0]) / (2 * h), atol=1e-9)
    np.testing.assert_allclose(acceleration, (g(t + h)[1] - g(t - h)[1]) / (2 * h), atol=1e-9)


def test_redundant_and_contradictory_constraints_name_the_constraints():
    b = beam()
    system = System()
    system.add(b)
    system.clamp(b, 0)
    system.spherical((b, 0), (0.0, 0.0, 0.0), name="pin")
    with pytest.raises(ValueError, match=r"^constraints: expected independent .* redundant .*"
                       r"clamp 0, pin"):
        system.reduce()
    system.linear.pop()
    system.spherical((b, 0), (0.0, 0.0, 1.0), name="pin")
    with pytest.raises(ValueError, match=r"contradictory .*clamp 0, pin"):
        system.reduce()


def test_trivial_orthonormality_rows_are_dropped_and_reported():
    body = RigidBody(1.0, np.diag([0.4, 0.5, 0.6]))
    system = System()
    system.add(body)
    system.revolute((body, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), axis=(0, 0, 1))
    reduced = system.reduce()
    # a3 = e_z fixed: a3 . a3 = 1 holds identically; a1 . a3 and a2 . a3 become linear.
    assert reduced.report["dropped_rows"] == [("orthonormality of body 0", 2, "trivial")]
    assert reduced.n_constraints == 5 and reduced.n_coordinates == 6


def test_fully_prescribed_body_carries_no_constraints():
    body = RigidBody(1.0, np.diag([0.4, 0.5, 0.6]))
    system = System()
    system.add(body)
    system.fix(body, np.arange(12))
    reduced = system.reduce()
    assert reduced.n_constraints == 0 and reduced.n_coordinates == 0
    assert [why for *_, why in reduced.report["dropped_rows"]] == ["trivial"] * 6


def test_linear_constraint_kept_with_multipliers():
    b = beam()
    system = System()
    system.add(b)
    system.spherical((b, 0), (0.0, 0.0, 0.0), eliminate=False)
    reduced = system.reduce()
    assert reduced.n_constraints == 3 and reduced.n_coordinates == 60
    q = random_q(reduced)
    C, C_q = reduced.constraints(q, 0.0)
    np.testing.assert_allclose(C, q[:3], atol=1e-15)
    np.testing.assert_array_equal(C_q.toarray(), np.eye(60)[:3])


def test_inconsistent_initial_state_is_named():
    b = beam()
    system = System()
    system.add(b)
    system.spherical((b, 0), (0.0, 0.0, 0.0), name="pin")
    reduced = system.reduce()
    edot = np.zeros(b.n_dofs)
    edot[1] = 1.0  # the pinned node moving
    with pytest.raises(ValueError, match=r"^edot: expected initial velocities that satisfy the "
                       r"constraint 'pin'"):
        reduced.initial_state(edot=edot)
    e = b.e0.copy()
    e[0] = 0.1
    with pytest.raises(ValueError, match=r"^e: expected initial positions .* 'pin'"):
        reduced.initial_state(e=e)


def test_bad_joints_are_named():
    b, stranger = beam(), beam()
    system = System()
    system.add(b)
    with pytest.raises(ValueError, match=r"^node: expected an integer node index in \[-5, 4\]"):
        system.spherical((b, 7), (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"^body: expected a body added to this system"):
        system.spherical((stranger, 0), (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"^body: expected a body not yet in this system"):
        system.add(b)
    system.spherical((b, 0), (0.0, 0.0, 0.0), name="pin")
    with pytest.raises(ValueError, match=r"^name: expected a constraint name not used yet"):
        system.spherical((b, -1), (1.0, 0.0, 0.0), name="pin")


def test_solid_body_in_a_system():
    mesh = MeshHex.init_tensor(np.linspace(0, 2, 3), np.linspace(0, 1, 2), np.linspace(0, 0.5, 2))
    solid = SolidBody(mesh, Material(1e3, 0.3, 2.0))
    system = System(gravity=(0.0, 0.0, -9.81))
    system.add(solid)
    reduced = system.reduce()
    # Total mass rho V = 2, in each direction; gravity sums to m g.
    M = reduced.mass_matrix()
    assert M.sum() == pytest.approx(3 * 2.0, rel=1e-12)
    assert system.gravity_force().sum() == pytest.approx(-9.81 * 2.0, rel=1e-12)
    np.testing.assert_allclose(solid.point_rows(3) @ solid.e0, mesh.p[:, 3], atol=1e-14)


@pytest.mark.parametrize("length, error, fragment", [
    (0.0, ValueError, "join them with spherical"), (-1.0, ValueError, "got -1.0"),
    (np.nan, ValueError, "got nan"), ("1", TypeError, "length: expected a real number")])
def test_distance_refuses_a_length_it_cannot_keep(length, error, fragment):
    ball = RigidBody(1.0, 0.01 * np.eye(3), position=(1.0, 0.0, 0.0))
    system = System()
    system.add(ball)
    with pytest.raises(error, match=fragment):
        system.distance((ball, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), length=length)
    with pytest.raises(ValueError, match="join them with spherical"):  # the reference distance
        system.distance((ball, (0.0, 0.0, 0.0)), (1.0, 0.0, 0.0))


def test_a_row_with_a_zero_gradient_that_is_not_identically_zero_is_refused():
    """|r|^2 = 0 at r = 0: the gradient 2 r vanishes there but the row varies with r, so it is
    not dropped as trivial (its multiplier would be undetermined) but refused."""
    ball = RigidBody(1.0, 0.01 * np.eye(3))
    system = System()
    system.add(ball)
    H = np.zeros((1, 12, 12))
    H[0, :3, :3] = 2 * np.eye(3)
    system.add_constraint(QuadraticConstraint(np.arange(12), H, np.zeros((1, 12)), [0.0],
                                              name="collapsed"))
    with pytest.raises(ValueError, match=r"row 0 of 'collapsed' .* zero gradient"):
        system.reduce()


def test_user_functions_of_time_are_checked_and_named():
    """A load, a motion or an angle of the wrong shape is refused when it is evaluated, naming
    the function, instead of being broadcast over the coordinates."""
    b = beam()
    system = System()
    system.add(b)
    system.clamp(b, 0)
    system.add_load(lambda t: 1.0)  # a scalar: numpy would add it to every coordinate
    with pytest.raises(ValueError, match=r"load 0: expected a function of t returning a finite "
                                         r"array of shape \(60,\), got shape \(\) at t = 0.0"):
        reduced = system.reduce()
        reduced.forces(reduced.q0, np.zeros(reduced.n_coordinates), 0.0)
    with pytest.raises(ValueError, match="load: expected a finite vector"):
        system.add_load(np.full(system.n_coordinates, np.nan))
    with pytest.raises(TypeError, match="motion: expected a function of t"):
        System().prescribe(b, [0], (1.0, 0.0, 0.0))
    driven = System()
    driven.add(b)
    driven.prescribe(b, [0, 1], lambda t: (np.zeros(2), np.zeros(2)), name="two parts")
    with pytest.raises(ValueError, match="motion: expected a function of t returning 3 arrays"):
        driven.reduce()
    spun = System()
    spun.add(b)
    spun.prescribed_rotation(b, 0, lambda t: (np.zeros(2), 0.0, 0.0))
    with pytest.raises(ValueError, match=r"angle: .* shape \(\) \(part 0\), got shape \(2,\)"):
        spun.reduce()
