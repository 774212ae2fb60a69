"""VTU export of every body: the swept line bodies (3243, 3333, 2232, 2222, 3223) and solids."""

from pathlib import Path

import meshio
import numpy as np
import pytest
from skfem import (ElementHex0, ElementHex1, ElementHex2, ElementHexS2, ElementVector, MeshHex,
                   MeshLine1)

from ancf_fem import PlanarBeam, RectangularSection, System, straight_planar_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.output.vtu import beam_volume_mesh, deformed_mesh, volume_mesh, write_vtu
from ancf_fem.model.output.series import SeriesWriter
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.model.bodies.solid import SolidBody

from conftest import ELEMENTS, SECTION, STEEL, deformed, rotation, straight

#: The skew direction of the straight line bodies (conftest.straight uses it for the 3D beams).
DIRECTION = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
PLANAR_DIRECTION = np.array([1.0, 2.0]) / np.sqrt(5.0)
SOLID_ELEMENTS = {"hex1": ElementHex1(), "hexS2": ElementHexS2(), "hex2": ElementHex2()}
#: Box of the solids: (0, 1) x (0, 0.05) x (0, 0.03), 3 x 1 x 1 hexahedra.
BOX = np.array([1.0, 0.05, 0.03])
#: A 3D cable bends alike in every plane: a square section (I2 = I3).
SQUARE = RectangularSection(0.05, 0.05)


def straight_cable(dim, n_elements=3):
    """A straight cable of length 1 along a skew direction, with the conftest section."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    d = DIRECTION if dim == 3 else PLANAR_DIRECTION
    e0 = cable_coordinates(mesh, lambda x: (0.1 + np.outer(d, x), np.outer(d, np.ones_like(x))))
    return Cable(mesh, e0, SQUARE if dim == 3 else SECTION, STEEL)


def planar_beam(n_elements=3):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    return PlanarBeam(mesh, straight_planar_beam(mesh, (0.1, -0.2), PLANAR_DIRECTION), SECTION,
                      STEEL)


def solid(element):
    mesh = MeshHex.init_tensor(*(np.linspace(0.0, side, n + 1) for side, n in zip(BOX, (3, 1, 1))))
    return SolidBody(mesh, STEEL, element=ElementVector(element))


#: Every body kind that has a drawing, each built with a straight (box-shaped) reference.
BODIES = {"3243": lambda: straight(3, element=ELEMENTS["3243"]),
          "3333": lambda: straight(3, element=ELEMENTS["3333"]),
          "2232": planar_beam,
          "2222": lambda: straight_cable(2),
          "3223": lambda: straight_cable(3),
          **{name: (lambda element=element: solid(element))
             for name, element in SOLID_ELEMENTS.items()}}
each_body = pytest.mark.parametrize("kind", list(BODIES))


def hexahedron_volume(corners):
    """Volume of a box-shaped hexahedron from its 8 VTK-ordered corners."""
    a, b, d = corners[1] - corners[0], corners[3] - corners[0], corners[4] - corners[0]
    return np.dot(np.cross(a, b), d)


def body_volume(body):
    """The volume of the body: the section area times the length, or the box."""
    return np.prod(BOX) if isinstance(body, SolidBody) else body.section.area * 1.0


def smoothly_deformed(body):
    """A large non-rigid state: random nodal perturbations (line bodies), a smooth map (solids)."""
    if isinstance(body, SolidBody):
        x, y, z = body.e0.reshape(-1, 3).T
        bent = np.stack([x + 0.1 * y * x, y + 0.2 * x**2 + 0.05 * z, z - 0.1 * x * y])
        return bent.T.ravel()
    if body.dim == 3:
        return deformed(body)
    rng = np.random.default_rng(0)
    return body.e0 + 0.05 * rng.standard_normal(body.n_dofs)


def tip_points(body, e):
    """Independent positions of points the drawing must contain, at the end x1 = 1 (or x = 1)."""
    if isinstance(body, SolidBody):
        return e.reshape(-1, 3)[np.argmax(body.e0.reshape(-1, 3) @ [1.0, 1.0, 1.0])][None]
    if isinstance(body, PlanarBeam):
        h, b = body.section.section.height, body.section.section.width
        return np.append(body.position(e, 1.0, h / 2), b / 2)[None]
    if isinstance(body, Cable):  # its drawing has no centre point: the tip corners' mean
        return None
    h, b = body.section.height, body.section.width
    return body.position(e, 1.0, (h / 2, b / 2))[None]


@each_body
def test_reference_mesh_fills_the_body_volume(kind):
    body = BODIES[kind]()
    points, cells = volume_mesh(body, body.e0, n_subdivisions=2)
    ((cell_type, connectivity),) = cells
    assert len(connectivity) == (3 * 2 if not isinstance(body, SolidBody) else 3)
    volumes = [hexahedron_volume(points[c[:8]]) for c in connectivity]
    # Straight references: every hexahedron is an exact box of positive volume (VTK order).
    assert min(volumes) > 0
    assert sum(volumes) == pytest.approx(body_volume(body), rel=1e-12)


@each_body
def test_written_file_holds_the_deformed_body_and_its_displacement(tmp_path, kind):
    body = BODIES[kind]()
    e = smoothly_deformed(body)
    path = tmp_path / "body.vtu"
    write_vtu(body, e, path, n_subdivisions=3)
    mesh = meshio.read(path)
    points, cells = volume_mesh(body, e, 3)
    ((cell_type, connectivity),) = cells
    np.testing.assert_array_equal(mesh.cells_dict[cell_type], connectivity)
    np.testing.assert_allclose(mesh.points, points, atol=1e-14)
    expected = tip_points(body, e)
    if expected is None:  # a cable: the tip section is centred on the tip of the centreline
        expected = body.position(e, 1.0)
        tip = mesh.points[connectivity[-1, 4:]]
        np.testing.assert_allclose(np.mean(tip, axis=0)[:body.dim], expected, atol=1e-12)
    else:
        assert np.min(np.linalg.norm(mesh.points - expected, axis=1)) < 1e-12
    reference = volume_mesh(body, body.e0, 3)[0]
    np.testing.assert_allclose(mesh.point_data["displacement"], mesh.points - reference,
                               atol=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_cable_section_turns_with_the_tangent_in_the_plane(dim):
    """A cable along x bent into an arc in the x-y plane: the drawn section keeps its height
    along t turned by +90 degrees and its width along z. In 3D this is the rotation-minimizing
    frame of a plane curve whose start normal (y, the axis least aligned with x) lies in its
    plane; the reflections keep it there exactly."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    x_axis, y_axis = np.eye(dim)[0], np.eye(dim)[1]
    cable = Cable(mesh, cable_coordinates(mesh, lambda x: (np.outer(x_axis, x), np.outer(
        x_axis, np.ones_like(x)))), SQUARE if dim == 3 else SECTION, STEEL)
    radius = 1 / 2.5  # turns the unit length by 2.5 rad
    arc = cable_coordinates(mesh, lambda x: (
        radius * (np.outer(x_axis, np.sin(x / radius)) + np.outer(y_axis, 1 - np.cos(x / radius))),
        np.outer(x_axis, np.cos(x / radius)) + np.outer(y_axis, np.sin(x / radius))))
    points, ((_, cells),) = beam_volume_mesh(cable, arc, n_subdivisions=2)
    h, b = cable.section.height, cable.section.width
    tip = radius * np.array([np.sin(2.5), 1 - np.cos(2.5), 0.0])
    normal, z = np.array([-np.sin(2.5), np.cos(2.5), 0.0]), np.array([0.0, 0.0, 1.0])
    # The last slice: corners (-h/2, -b/2), (h/2, -b/2), (h/2, b/2), (-h/2, b/2).
    expected = [tip + s2 * h / 2 * normal + s3 * b / 2 * z
                for s2, s3 in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    np.testing.assert_allclose(points[cells[-1, 4:]], expected, atol=1e-12)


def test_rigid_rotation_normal_to_a_3d_cable_moves_its_drawing_rigidly():
    """The start frame is the reference normal carried by the smallest rotation from the
    reference tangent to the deformed one: a rotation about an axis normal to the straight
    cable is that rotation, so the drawing moves rigidly with it."""
    cable = straight_cable(3)
    axis = np.cross(DIRECTION, [0.3, -0.4, 0.5])
    R = rotation(np.r_[np.cos(0.6), np.sin(0.6) * axis / np.linalg.norm(axis)])
    c = np.array([0.4, -1.0, 2.0])
    nodal = cable.e0.reshape(-1, 2, 3) @ R.T
    nodal[:, 0] += c
    moved = beam_volume_mesh(cable, nodal.ravel())[0]
    np.testing.assert_allclose(moved, beam_volume_mesh(cable, cable.e0)[0] @ R.T + c, atol=1e-12)


def test_3d_cable_frame_converges_to_the_rotation_minimizing_frame_of_a_helix():
    """On a helix (radius a, pitch 2 pi b, c = sqrt(a^2 + b^2), torsion tau = b / c^2) the
    rotation-minimizing normal turns against the Frenet normal N by -tau s: n = cos(theta) N
    + sin(theta) B, theta = theta0 - tau s. The double reflection is O(h^4) on exact
    tangents (Wang et al. 2008); the cable's cubic Hermite tangents are O(h^3), so the drawn
    normal converges at O(h^3). Measured errors 1.0e-2, 1.5e-3, 1.9e-4, 2.4e-5 on 4 to 32
    elements (orders 2.8, 2.95, 2.99)."""
    a, b, length = 0.5, 0.3, 3.0
    c = np.hypot(a, b)

    def frame(u):  # Frenet frame of the helix at the parameter u = s / c
        tangent = np.array([-a * np.sin(u), a * np.cos(u), b * np.ones_like(u)]) / c
        normal = np.array([-np.cos(u), -np.sin(u), np.zeros_like(u)])
        return tangent, normal, np.cross(tangent, normal, axis=0)
    errors = []
    for n_elements in (8, 16, 32):
        mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
        e0 = cable_coordinates(mesh, lambda x: (
            np.array([a * np.cos(x / c), a * np.sin(x / c), b * x / c]), frame(x / c)[0]))
        cable = Cable(mesh, e0, SQUARE, STEEL)
        points, ((_, cells),) = beam_volume_mesh(cable, e0, n_subdivisions=4)
        corners = points[cells[:, :4]]  # (elements x slices, 4 corners, 3): slice starts
        normals = (corners[:, 1] - corners[:, 0]) / SQUARE.height
        s = np.repeat(mesh.p[0, :-1], 4) + np.tile(np.arange(4) / 4, n_elements) * (
            length / n_elements)
        _, N, B = frame(s / c)
        theta = np.arctan2(normals[0] @ B[:, 0], normals[0] @ N[:, 0]) - b / c**2 * s
        exact = np.cos(theta) * N + np.sin(theta) * B
        errors.append(np.abs(normals - exact.T).max())
    orders = np.log2(np.divide(errors[:-1], errors[1:]))
    assert errors[-1] < 5e-5
    assert min(orders) > 2.7


@pytest.mark.parametrize("name", ["hexS2", "hex2"])
def test_solid_nodes_are_written_in_vtk_order(name):
    """Each node of a higher-order hexahedron sits at its VTK parametric point of the cell.

    VTK's order (vtkTriQuadraticHexahedron, parametric coordinates in [0, 1]^3): the corners
    (0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), then the same at 1, the midpoints of the edges
    (0,1), (1,2), (2,3), (3,0), (4,5), (5,6), (6,7), (7,4), (0,4), (1,5), (2,6), (3,7), the
    centres of the faces p1 = 0, p1 = 1, p2 = 0, p2 = 1, p3 = 0, p3 = 1 and the centre; the
    20-node hexahedron is its first 20 nodes. On a box cell the node at p is the trilinear
    interpolation of the cell's corners."""
    corners = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1),
                        (1, 1, 1), (0, 1, 1)], dtype=float)
    edges = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5),
             (2, 6), (3, 7)]
    pcoords = np.vstack([corners, [(corners[a] + corners[b]) / 2 for a, b in edges],
                         [(0, .5, .5), (1, .5, .5), (.5, 0, .5), (.5, 1, .5), (.5, .5, 0),
                          (.5, .5, 1), (.5, .5, .5)]])
    trilinear = np.prod(np.where(corners[None] == 1, pcoords[:, None], 1 - pcoords[:, None]),
                        axis=-1)  # (27, 8): the corner weights of each node
    body = solid(SOLID_ELEMENTS[name])
    points, ((cell_type, cells),) = volume_mesh(body, body.e0)
    assert cell_type == {"hexS2": "hexahedron20", "hex2": "hexahedron27"}[name]
    for cell in cells:
        np.testing.assert_allclose(points[cell], trilinear[:len(cell)] @ points[cell[:8]],
                                   atol=1e-14)


def test_series_writer_draws_every_body_of_a_system(tmp_path):
    """One VTU per drawable body and state, equal to write_vtu's; the rigid body is skipped."""
    bodies = [BODIES[kind]() for kind in ("3243", "3223", "hex2")] + [
        RigidBody(1.0, np.diag([2.0, 3.0, 4.0]))]
    system = System()
    for body in bodies:
        system.add(body)
    reduced = system.reduce()
    states = [smoothly_deformed(body) if not isinstance(body, RigidBody) else body.e0
              for body in bodies]
    e = np.concatenate(states)
    q = e[reduced.elimination.independent]
    SeriesWriter(reduced, tmp_path)(0.0, q, np.zeros_like(q))
    written = sorted(p.name for p in tmp_path.glob("*.vtu"))
    assert written == [f"state_000000_body{k}.vtu" for k in range(3)]
    for k, (body, state) in enumerate(zip(bodies[:3], states)):
        mesh = meshio.read(tmp_path / written[k])
        expected = deformed_mesh(body, state)
        np.testing.assert_allclose(mesh.points, expected.points, atol=1e-14)
        np.testing.assert_allclose(mesh.point_data["displacement"],
                                   expected.point_data["displacement"], atol=1e-14)


def test_bad_input_is_refused_by_name(tmp_path):
    cable = straight_cable(2)
    with pytest.raises(TypeError, match=r"^body: expected a Beam, PlanarBeam, Cable, SolidBody, "
                                        r"Plate or Brick, got RigidBody"):
        write_vtu(RigidBody(1.0, np.eye(3)), np.zeros(12), tmp_path / "rigid.vtu")
    with pytest.raises(TypeError, match=r"^body: expected a line body \(a Beam, PlanarBeam or "
                                        r"Cable\) to sweep, got SolidBody"):
        beam_volume_mesh(solid(ElementHex1()), np.zeros(48))
    with pytest.raises(ValueError, match=r"^e: expected a vector of shape \(16,\), got shape"):
        write_vtu(cable, np.zeros(5), tmp_path / "cable.vtu")
    with pytest.raises(ValueError, match=r"^e: expected shape \(48,\), got shape \(5,\)"):
        write_vtu(solid(ElementHex1()), np.zeros(5), tmp_path / "solid.vtu")
    hex0 = SolidBody(MeshHex.init_tensor(*[np.linspace(0.0, 1.0, 2)] * 3), STEEL,
                     element=ElementVector(ElementHex0()))
    with pytest.raises(TypeError, match=r"^body: expected a SolidBody of ElementVector\(ElementHex1"
                                        r"\(\)\), .* got a SolidBody of "
                                        r"ElementVector\(ElementHex0\(\)\)"):
        write_vtu(hex0, hex0.e0, tmp_path / "hex0.vtu")
    with pytest.raises(ValueError, match=r"^n_subdivisions: expected an integer >= 1, got 0"):
        write_vtu(cable, cable.e0, tmp_path / "cable.vtu", n_subdivisions=0)
    assert not list(tmp_path.iterdir())


def pendulum_cable():
    """A cable pinned at node 0 (eliminated), for series of a few states."""
    cable = straight_cable(2)
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(cable)
    system.spherical((cable, 0), cable.e0[:cable.dim], name="pin")
    return system.reduce()


def listed(folder, name="state"):
    """The (timestep, file) entries of ``name``.pvd (parsed as XML: complete at every moment)."""
    import xml.etree.ElementTree as ElementTree
    root = ElementTree.parse(Path(folder) / f"{name}.pvd").getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def test_series_writer_refuses_to_mix_series_and_escapes_names(tmp_path):
    from ancf_fem.solvers import integrate
    reduced = pendulum_cable()
    q0, v0 = reduced.initial_state()
    first = SeriesWriter(reduced, tmp_path)
    with pytest.raises(ValueError, match="no other writer of this process"):
        SeriesWriter(reduced, tmp_path)
    integrate(reduced, q0, v0, 0.004, 0.002, callback=first, progress=False)
    del first
    with pytest.raises(ValueError, match=r"folder: expected a folder without a series 'state'"):
        SeriesWriter(reduced, tmp_path)  # its index and files are there: not mixed in
    replaced = SeriesWriter(reduced, tmp_path, replace=True)
    assert not (tmp_path / "state.pvd").exists() and not list(tmp_path.glob("state_*.vtu"))
    replaced(0.0, q0, v0)
    assert [file for _, file in listed(tmp_path)] == ["state_000000_body0.vtu"]
    del replaced
    with pytest.raises(ValueError, match="name: expected a file name without path separators"):
        SeriesWriter(reduced, tmp_path, name="a/b")
    odd = SeriesWriter(reduced, tmp_path, name='a&b<"c')
    integrate(reduced, q0, v0, 0.004, 0.002, callback=odd, progress=False)
    assert [file for _, file in listed(tmp_path, 'a&b<"c')] == [
        f'a&b<"c_{k:06d}_body0.vtu' for k in range(3)]


def test_series_writer_continues_a_restarted_run(tmp_path):
    """A restart from a checkpoint continues the numbering and replaces the states the restart
    computes again; the index then equals that of the uninterrupted run."""
    from ancf_fem.solvers import integrate
    reduced = pendulum_cable()
    q0, v0 = reduced.initial_state()
    h, whole_folder, part_folder = 2.0**-9, tmp_path / "whole", tmp_path / "parts"
    integrate(reduced, q0, v0, 8 * h, h, callback=SeriesWriter(reduced, whole_folder),
              progress=False)
    path = tmp_path / "run.npz"
    writer = SeriesWriter(reduced, part_folder)

    def stop(t, q, v):
        writer(t, q, v)
        if t > 5.5 * h:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        integrate(reduced, q0, v0, 8 * h, h, callback=stop, checkpoint=path,
                  checkpoint_every=4, progress=False)
    assert [t for t, _ in listed(part_folder)] == [k * h for k in range(7)]
    resumed = SeriesWriter(reduced, part_folder, resume=True)  # takes over from ``writer``
    integrate(reduced, None, None, 8 * h, h, restart=path, callback=resumed, progress=False)
    assert [t for t, _ in listed(part_folder)] == [t for t, _ in listed(whole_folder)]
    files = [file for _, file in listed(part_folder)]
    assert len(set(files)) == len(files) == 9
    assert sorted(p.name for p in part_folder.glob("*.vtu")) == sorted(files)


def test_series_index_costs_the_same_at_every_state(tmp_path, monkeypatch):
    """The index is written whole once; after that each state writes only its entry and the
    closing tags (constant cost, where rewriting the index cost 79 ms per state at 5e4 states)."""
    import ancf_fem.model.output.series as output
    writes = []
    pwrite = output.os.pwrite
    monkeypatch.setattr(output.os, "pwrite",
                        lambda fd, data, offset: writes.append(len(data)) or pwrite(fd, data, offset))
    reduced = pendulum_cable()
    q, _ = reduced.initial_state()
    writer = SeriesWriter(reduced, tmp_path)
    for k in range(40):
        writer(k * 1e-3, q, q)
        assert len(listed(tmp_path)) == k + 1  # complete XML after every state
    # each write: one entry (repr(t) at most 24 characters) and the closing tags, whatever the
    # length of the series (the index itself is now about 40 such lines)
    entry = len(output._line(0.006999999999999999, 0, "state_000000_body0.vtu")) + len(output.TAIL)
    assert len(writes) == 39 and max(writes) <= entry + 4
    assert (tmp_path / "state.pvd").stat().st_size > 25 * max(writes)
