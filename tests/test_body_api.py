"""The common API of every body: points, point forces, distributed loads, moments; solid faces and joints.

Each body's point force is the virtual work of its position, Q . de = F . dx_P (the position is
linear in the coordinates, so the identity holds exactly for any de), and its distributed loads
sum to the resultant over its domain (the position functions sum to one).
"""

import numpy as np
import pytest
from skfem import ElementHex1, ElementHex2, ElementVector, MeshHex, MeshLine1

from ancf_fem import (Beam, Cable, Material, PlanarBeam, RectangularSection,
                      RigidBody, SolidBody, System, straight_beam, straight_planar_beam)
from ancf_fem.elements import ElementBeamANCF3333, cable_coordinates
from ancf_fem.model.loads.moments import tangent_moment
from ancf_fem.solvers.static import solve_static

from conftest import central_differences, deformed, rotation

MATERIAL = Material(E=1e7, nu=0.3, rho=1000.0)
SECTION = RectangularSection(height=0.1, width=0.05)
SQUARE = RectangularSection(height=0.05, width=0.05)  # a 3D cable bends alike in every plane
LENGTH = 1.0
#: Round-off of sums over a few hundred entries of O(1).
ROUND_OFF = 1e-12


def beam(element=None, n_elements=4):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    return Beam(mesh, straight_beam(mesh, element=element), SECTION, MATERIAL, element=element)


def planar_beam():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, 5))
    return PlanarBeam(mesh, straight_planar_beam(mesh), SECTION, MATERIAL)


def cable(dim):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, 5))
    zero = np.zeros((dim - 1, 1))
    e0 = cable_coordinates(mesh, lambda x: (np.vstack([x, zero * x]),
                                            np.vstack([1 + 0 * x, zero * x])))
    return Cable(mesh, e0, SQUARE, MATERIAL)


def solid(element=ElementHex2(), n=(4, 2, 2)):
    mesh = MeshHex.init_tensor(np.linspace(0.0, LENGTH, n[0] + 1),
                               np.linspace(-0.05, 0.05, n[1] + 1),
                               np.linspace(-0.025, 0.025, n[2] + 1))
    return SolidBody(mesh, MATERIAL, element=ElementVector(element))


def rigid():
    return RigidBody(2.0, np.diag([1.0, 2.0, 2.5]), centre_of_mass=(0.1, 0.0, 0.0),
                     position=(0.3, 0.2, -0.1), orientation=rotation(np.array([1.0, 0.2, -0.3, 0.5])))


#: Each body with a point of it (the point arguments of position and point_force).
BODIES = {
    "3243": (lambda: beam(), (0.7, (0.03, -0.01))),
    "3333": (lambda: beam(ElementBeamANCF3333()), (0.3, (-0.02, 0.02))),
    "2232": (planar_beam, (0.55, 0.04)),
    "cable2222": (lambda: cable(2), (0.45,)),
    "cable3223": (lambda: cable(3), (0.8,)),
    "rigid": (rigid, ((0.2, -0.1, 0.3),)),
    "hex1": (lambda: solid(ElementHex1()), ((0.61, 0.01, -0.02),)),
    "hex2": (solid, ((0.61, 0.01, -0.02),)),
}


@pytest.mark.parametrize("name", BODIES)
def test_the_point_force_does_the_virtual_work_of_the_position(name):
    make, point = BODIES[name]
    body = make()
    rng = np.random.default_rng(1)
    dim = getattr(body, "dim", 3)
    force = rng.standard_normal(dim)
    e, de = body.e0 + 0.01 * rng.standard_normal(body.n_dofs), rng.standard_normal(body.n_dofs)
    Q = body.point_force(*point[:1], force, *point[1:])
    moved = body.position(e + de, *point) - body.position(e, *point)
    assert Q @ de == pytest.approx(force @ moved, rel=ROUND_OFF)
    np.testing.assert_allclose(body.point_matrix(*point) @ e, body.position(e, *point), atol=1e-14)


@pytest.mark.parametrize("name", ["3243", "3333", "2232", "cable2222", "cable3223", "hex2"])
def test_the_volume_load_sums_to_the_force_density_times_the_volume(name):
    body = BODIES[name][0]()
    dim = getattr(body, "dim", 3)
    b = np.arange(1.0, dim + 1)
    Q = body.volume_load(b)
    positions = np.repeat(body.position_vectors, dim)
    resultant = Q[positions].reshape(-1, dim).sum(axis=0)
    area = getattr(body, "section", SECTION).area
    np.testing.assert_allclose(resultant, b * area * LENGTH, rtol=ROUND_OFF)
    np.testing.assert_allclose(body.volume_load(MATERIAL.rho * b),
                               body.gravity(np.r_[b, np.zeros(3 - dim)]),
                               rtol=0, atol=ROUND_OFF * MATERIAL.rho * np.abs(Q).max())


def test_a_surface_load_on_a_solid_face_has_the_resultant_and_moment_of_the_traction():
    body = solid()
    t = np.array([0.0, -2.0, 1.0])
    Q = body.surface_load(body.face(x=LENGTH), t).reshape(-1, 3)
    np.testing.assert_allclose(Q.sum(axis=0), t * SECTION.area, rtol=ROUND_OFF)
    # about the face centre: the moment of a uniform traction vanishes
    arms = body.e0.reshape(-1, 3) - np.array([LENGTH, 0.0, 0.0])
    assert np.abs(np.cross(arms, Q).sum(axis=0)).max() < ROUND_OFF * np.abs(t).max()


def test_faces_are_selected_by_coordinates_and_errors_name_the_criteria():
    body = solid()
    face = body.face(x=0.0)
    assert face.facets.size == 2 * 2  # the 2 x 2 end facets
    np.testing.assert_allclose(face.positions[0], 0.0, atol=0)
    assert face.nodes.size == 5 * 5  # the Hex2 nodes of a 2 x 2 quadratic face
    np.testing.assert_array_equal(body.face(where=lambda X: X[0] < 1e-12).dofs, face.dofs)
    with pytest.raises(ValueError, match=r"face: expected criteria \(x=5\) that select boundary "
                                         r"facets, got none selected on a mesh with x in \[0, 1\]"):
        body.face(x=5.0)
    with pytest.raises(TypeError, match="face: expected at least one of x, y, z"):
        body.face()
    with pytest.raises(ValueError, match="where: expected a function returning"):
        body.face(where=lambda X: X[0])
    with pytest.raises(TypeError,
                       match=r"at: expected None when clamping a face \(clamp\(body, body.face"):
        System().clamp(body, at=0.0)


def test_a_rigid_body_moment_does_the_work_of_a_rotation_and_has_its_jacobian():
    body = rigid()
    M = np.array([0.3, -1.0, 2.0])
    load = body.moment(M)
    e = body.e0
    A = body.orientation(e)
    dtheta = np.array([1e-3, 2e-3, -1.5e-3])
    # a small rotation changes a_i by dtheta x a_i (and r not at all)
    de = np.r_[np.zeros(3), np.cross(dtheta, A.T).ravel()]
    Q, K = load(e)
    assert Q @ de == pytest.approx(M @ dtheta, rel=ROUND_OFF)
    e_moved = e + 0.01 * np.random.default_rng(2).standard_normal(12)
    np.testing.assert_allclose(load(e_moved)[1].toarray(),
                               central_differences(lambda x: load(x)[0], e_moved), atol=1e-7)


def test_the_cable_and_beam_moment_methods_are_the_moment_loads():
    body = cable(3)
    e = body.e0 + 0.01 * np.random.default_rng(3).standard_normal(body.n_dofs)
    M = np.array([0.0, 1.0, 2.0])
    direct = tangent_moment(body.node_size * 2 + 3 + np.arange(3), body.n_dofs, M)(e)[0]
    np.testing.assert_allclose(body.moment(2, M)(e)[0], direct, atol=0)
    b = beam()
    x = deformed(b)
    Q = b.moment(-1, M)(x)[0]
    assert np.count_nonzero(Q) > 0 and np.all(Q[:b.n_dofs - b.node_size] == 0)


def clamped_solid_system(gravity=(0.0, -9.81, 0.0)):
    body = solid()
    system = System(gravity=gravity)
    system.add(body)
    system.clamp(body, body.face(x=0.0))
    return system, body


def test_a_clamped_solid_face_fixes_exactly_its_nodes():
    system, body = clamped_solid_system()
    result = solve_static(system)
    moved = np.abs(result.e - body.e0).reshape(-1, 3).max(axis=1) > 0
    on_root = np.abs(body.e0.reshape(-1, 3)[:, 0]) == 0
    assert not np.any(moved & on_root) and np.all(moved[~on_root])
    tip = result.body(body).position((LENGTH, 0.0, 0.0))
    assert tip[1] < 0


def test_a_spherical_joint_holds_a_material_point_of_a_solid_inside_an_element():
    body = solid()
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(body)
    system.clamp(body, body.face(x=0.0))
    X = np.array([0.73, 0.02, 0.01])  # not a node: the joint interpolates the element's nodes
    system.spherical((body, X), X)
    view = solve_static(system).body(body)
    np.testing.assert_allclose(view.position(X), X, atol=1e-15)
    assert view.position((LENGTH, 0.0, 0.0))[1] < -1e-6  # the free end sags under gravity


def test_a_solid_face_rigidly_connected_to_a_beam_node_moves_with_its_section():
    body = solid()
    mesh = MeshLine1.init_tensor(np.linspace(-1.0, 0.0, 5))  # a beam ending at the solid's root
    arm = Beam(mesh, straight_beam(mesh), SECTION, MATERIAL)
    system = System()
    system.add(arm)
    system.add(body)
    system.clamp(arm, at=-1.0)
    system.rigid_connection((body, body.face(x=0.0)), (arm, 4))
    system.add_load(body.surface_load(body.face(x=LENGTH), (0.0, -50.0, 20.0)), body=body)
    result = solve_static(system)
    e_arm, e_solid = result.e[system.block(arm)], result.e[system.block(body)]
    face = body.face(x=0.0)
    J = e_arm[-9:].reshape(3, 3).T @ np.linalg.inv(arm.e0[-9:].reshape(3, 3).T)
    r = e_arm[-12:-9]
    expected = r[:, None] + J @ face.positions  # the beam node is at the origin
    np.testing.assert_allclose(e_solid.reshape(-1, 3)[face.nodes].T, expected, atol=1e-12)
    assert np.abs(r).max() > 1e-4  # the joint moved


def test_a_solid_face_rigidly_connected_to_a_rigid_body_follows_it():
    body, link = solid(n=(2, 1, 1)), RigidBody(1.0, np.eye(3))
    system = System()
    system.add(body)
    system.add(link)
    system.rigid_connection((body, body.face(x=0.0)), (link, (0.0, 0.0, 0.0)))
    reduced = system.reduce()
    face = body.face(x=0.0)
    assert reduced.report["kinds"]["rigid connection"]["eliminated"] == face.dofs.size
    R, c = rotation(np.array([0.9, 0.1, 0.3, -0.2])), np.array([0.1, 0.2, 0.3])
    e = system.e0.copy()
    e[system.block(link)] = np.r_[c, R.T.ravel()]
    e_solid = e[system.block(body)].reshape(-1, 3)
    e_solid[face.nodes] = (c[:, None] + R @ face.positions).T
    e[system.block(body)] = e_solid.ravel()
    system.check_velocities(e, np.zeros_like(e))  # the rotated pair satisfies every constraint


@pytest.mark.parametrize("joint, message", [
    (lambda s, solid, arm: s.revolute((solid, 0), (arm, 0), (0.0, 0.0, 1.0)),
     r"a: expected a body with material directions \(a beam or rigid body; not a cable or "
     r"solid\), got a SolidBody"),
    (lambda s, solid, arm: s.rigid_connection((solid, solid.face(x=0.0)), (s.bodies[2], 0)),
     r"b: expected a body with material directions .* got a Cable"),
    (lambda s, solid, arm: s.clamp_position(solid, 0),
     r"body: expected a beam or cable for clamp_position, got a SolidBody"),
    (lambda s, solid, arm: s.clamp(solid, 3), r"face: expected a Face of this solid"),
])
def test_joints_that_do_not_apply_to_a_solid_are_refused_naming_the_bodies(joint, message):
    system = System()
    body, arm = system.add(solid(n=(2, 1, 1))), system.add(beam())
    system.add(cable(3))
    with pytest.raises(TypeError, match=message):
        joint(system, body, arm)



def test_a_load_of_one_body_is_placed_in_its_block():
    system = System()
    arm, other = system.add(beam()), system.add(beam())
    force = arm.point_force(1.0, (0.0, -1.0, 0.0))
    system.add_load(force, body=other)
    system.add_load(lambda t: t * force, body=arm)
    total = system.external_force(2.0)
    np.testing.assert_array_equal(total[system.block(other)], force)
    np.testing.assert_array_equal(total[system.block(arm)], 2.0 * force)
    with pytest.raises(ValueError, match=r"load: expected a finite vector of shape \(60,\)"):
        system.add_load(np.zeros(3), body=arm)
    with pytest.raises(ValueError, match="load 2 of the body"):
        system.add_load(lambda t: np.zeros(3), body=arm)
        system.external_force(0.0)
