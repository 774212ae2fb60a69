"""Faces of plates and bricks (``body.face(x1=...)``) and the face clamp ``System.clamp(body, face)``.

A face's positions depend only on r and the in-face gradients of its nodes; the face clamp fixes
those and leaves the normal gradient free, as a clamped continuum (the node clamp also fixes
r_x1 at the face, a zero axial strain there).
"""

import numpy as np
import pytest
from skfem import MeshHex, MeshQuad

from ancf_fem.model.bodies.plate_brick import Brick, Plate
from ancf_fem.model.bodies.solid_selection import Face
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.material import Material
from ancf_fem.model.system.system import System
from ancf_fem.solvers.static import solve_static

LENGTH, G = 2.0, 9.81
MATERIAL = Material(E=1.0e9, nu=0.0, rho=1000.0)  # strains rho g L / E = 2e-5


def plate():
    mesh = MeshQuad.init_tensor(np.linspace(0.0, LENGTH, 3), np.linspace(0.0, 0.5, 2))
    return Plate(mesh, flat_coordinates(mesh), 0.1, MATERIAL)


def brick():
    mesh = MeshHex.init_tensor(np.linspace(0.0, LENGTH, 3), np.linspace(0.0, 0.5, 2),
                               np.linspace(0.0, 0.4, 2))
    return Brick(mesh, flat_coordinates(mesh), MATERIAL)


@pytest.mark.parametrize("make", [plate, brick])
def test_a_face_holds_r_and_the_in_face_gradients_of_its_nodes(make):
    body = make()
    face = body.face(x1=0.0)
    assert isinstance(face, Face)
    nodes = np.flatnonzero(body.mesh.p[0] == 0.0)
    np.testing.assert_array_equal(face.nodes, nodes)
    np.testing.assert_array_equal(face.positions, body.e0.reshape(-1, 4, 3)[nodes, 0].T)
    vectors = np.unique(face.dofs % body.node_size // 3)
    np.testing.assert_array_equal(vectors, [0, 2, 3])  # r, r_x2, r_x3: not r_x1
    assert face.dofs.size == 9 * nodes.size
    assert body.face(x2=0.5).dofs.size == 9 * np.sum(body.mesh.p[1] == 0.5)


@pytest.mark.parametrize("make", [plate, brick])
def test_the_face_clamp_hangs_a_bar_exactly(make):
    """A bar hanging under gravity along x1 from its face x1 = 0 at nu = 0: u(x1) = rho g (L x1 -
    x1^2 / 2) / E, quadratic, which the cubic elements represent; clamping the face's positions
    gives it to the geometric nonlinearity of the St. Venant-Kirchhoff law, of the relative
    order of the strain rho g L / E = 1.96e-5 (measured -1.96e-5 for both bodies; the bound
    5e-5). The node clamp also fixes r_x1 = e1 at the root, u'(0) = 0 instead of rho g L / E:
    11.8 % short on two elements (measured), an error refinement only confines to the root
    element."""
    tips = {}
    for kind in ("face", "node"):
        body = make()
        system = System(gravity=(G, 0.0, 0.0))
        system.add(body)
        if kind == "face":
            system.clamp(body, body.face(x1=0.0))
        else:
            for node in np.flatnonzero(body.mesh.p[0] == 0.0):
                system.clamp(body, int(node))
        result = solve_static(system)
        e = result.e.reshape(-1, 4, 3)
        end = np.flatnonzero(body.mesh.p[0] == LENGTH)
        tips[kind] = np.mean(e[end, 0, 0]) - LENGTH
        if kind == "face":  # the face stays where it was, through the thickness too
            root = np.flatnonzero(body.mesh.p[0] == 0.0)
            np.testing.assert_array_equal(e[root, [[0], [2], [3]]].transpose(1, 0, 2),
                                          body.e0.reshape(-1, 4, 3)[root][:, [0, 2, 3]])
            strain = e[root, 1, 0] - 1.0  # r_x1 is free: the root stretches by rho g L / E
            np.testing.assert_allclose(strain, MATERIAL.rho * G * LENGTH / MATERIAL.E, rtol=5e-5)
    exact = MATERIAL.rho * G * LENGTH**2 / (2 * MATERIAL.E)
    assert tips["face"] == pytest.approx(exact, rel=5e-5)
    assert abs(tips["node"] / exact - 1) > 0.1


def test_face_errors():
    body = plate()
    with pytest.raises(TypeError, match=r"face: expected exactly one of x1, x2 \(a parameter "
                                        r"plane of the Plate's mesh\), got none"):
        body.face()
    with pytest.raises(TypeError, match=r"got x1=0.0, x2=0.0"):
        body.face(x1=0.0, x2=0.0)
    with pytest.raises(TypeError, match=r"expected exactly one of x1, x2 .*got x3=0.0"):
        body.face(x3=0.0)
    with pytest.raises(ValueError, match=r"face: expected criteria \(x1=1\) that select boundary "
                                         r"facets, got none selected on a mesh with x1 in \[0, "
                                         r"2\], x2 in \[0, 0.5\]"):
        body.face(x1=1.0)  # an interior line
    with pytest.raises(TypeError, match=r"node: expected an integer, got str 'left'"):
        System().clamp(body, "left")  # a plate is clamped at a node index or a Face
    system = System()
    system.add(body)
    other = system.add(brick())
    with pytest.raises(TypeError, match=r"a: a face connection ties the Lagrange nodes of a "
                                        r"solid's face, got a face of a Plate"):
        system.rigid_connection((body, body.face(x1=0.0)), (other, 0))
    assert brick().face(x3=0.4).dofs.size == 9 * 6
