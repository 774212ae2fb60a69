"""Point data of the drawings (velocity, strain, stresses), any section's sweep, and the checks of
the writers at creation (ancf_fem.model.output.vtu, series, results)."""

import meshio
import numpy as np
import pytest
from meshio._vtk_common import meshio_to_vtk_order
from skfem import ElementHex1, ElementHex2, MeshLine1

from ancf_fem import Beam, PlanarBeam, RectangularSection, System, straight_planar_beam
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.model.output.results import SolidPoints, material_point
from ancf_fem.model.output.series import SeriesWriter
from ancf_fem.model.output.vtu import (deformed_mesh, drawn_fields, volume_mesh, write_vtu)

from conftest import STEEL
from test_io import BODIES, PLANAR_DIRECTION, pendulum_cable, smoothly_deformed, solid

N_SUBDIVISIONS = 3
LINE_BODIES = ["3243", "3333", "2232", "2222", "3223"]


class MixedSection(RectangularSection):
    """A rectangle drawn as a quadrilateral (its left half in x2) and two triangles (the right
    half): the sweep makes hexahedra and wedges. Points (x2, x3): the corners and the middles of
    the edges x3 = -b/2 and x3 = +b/2, every cell counter-clockwise."""

    def drawing(self):
        h, b = self.height / 2, self.width / 2
        points = np.array([[-h, 0.0, h, h, 0.0, -h], [-b, -b, -b, b, b, b]])
        return points, [("quad", np.array([[0, 1, 4, 5]])),
                        ("triangle", np.array([[1, 2, 3], [1, 3, 4]]))]


class ClockwiseSection(RectangularSection):
    """The rectangle's corners in the wrong (clockwise) order."""

    def drawing(self):
        points, _ = super().drawing()
        return points, [("quad", np.array([[0, 3, 2, 1]]))]


class Undrawable:
    """A RectangularSection without drawing(): every other attribute is the rectangle's."""

    def __init__(self, section):
        self._section = section

    def __getattr__(self, name):
        if name == "drawing":
            raise AttributeError(name)
        return getattr(self._section, name)


def line_body(kind, section):
    """The straight line body ``kind`` of test_io with another ``section``."""
    body = BODIES[kind]()
    if isinstance(body, Cable):
        return Cable(body.mesh, body.e0, section, STEEL)
    if isinstance(body, PlanarBeam):
        return PlanarBeam(body.mesh, body.e0, section, STEEL)
    return Beam(body.mesh, body.e0, section, STEEL, element=body.element.elem)


def drawn_material_points(body):
    """(point index, s, section point (2,)) of the drawn points on interior slices, where the
    element holding s is the one drawn (the 3333's strain jumps between elements)."""
    xi = np.linspace(0.0, 1.0, N_SUBDIVISIONS + 1)
    section = (body.section.section if isinstance(body, PlanarBeam) else body.section).drawing()[0]
    c, k = section.shape[1], xi.size
    start, end = body.mesh.p[0, body.mesh.t]
    for t in range(body.mesh.t.shape[1]):
        for j in range(1, k - 1):
            for i in range(c):
                yield (t * k + j) * c + i, start[t] + xi[j] * (end[t] - start[t]), section[:, i]


def embedded(tensor):
    """A d x d tensor in the upper left block of a 3 x 3 one, flattened as VTK's 9 components."""
    out = np.zeros((3, 3))
    d = np.shape(tensor)[0]
    out[:d, :d] = tensor
    return out.ravel()


def material_point_at(body, e, mesh, p, s, section_point):
    """material_point at the material point that drawn point ``p`` shows."""
    if isinstance(body, Cable):  # the fibre through the point: y in the plane, the offset in 3D
        offset = section_point[0] if body.dim == 2 else mesh.points[p] - body.position(e, s)
        return material_point(body, e, s, offset)
    return material_point(body, e, s, section_point if body.dim == 3 else section_point[0])


@pytest.mark.parametrize("kind", LINE_BODIES)
def test_drawn_fields_of_line_bodies_equal_material_point(tmp_path, kind):
    """Every material field at the drawn points of a random large deformed state (conftest's
    ``deformed`` for the 3D bodies) equals material_point at the same material point to round-off:
    the beams with their default laws (ECM centre term, nodal transverse rule, Saint-Venant
    torsion terms), the cables' fibres; tensors as 9 VTK components, 2 x 2 ones embedded."""
    body = BODIES[kind]()
    e = smoothly_deformed(body)
    fields = drawn_fields(body)[2:]
    path = tmp_path / "body.vtu"
    write_vtu(body, e, path, N_SUBDIVISIONS, fields=fields)
    mesh = meshio.read(path)
    for p, s, section_point in drawn_material_points(body):
        expected = material_point_at(body, e, mesh, p, s, section_point)
        for name in fields:
            value = np.ravel(expected[name])
            want = value if value.size == 1 else embedded(expected[name])
            scale = np.abs(mesh.point_data[name]).max()
            np.testing.assert_allclose(mesh.point_data[name][p], want, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("element", [ElementHex1(), ElementHex2()], ids=["hex1", "hex2"])
def test_solid_points_equal_material_point_and_nodes_average_their_elements(element):
    """SolidPoints at random points of every element equal material_point at their reference
    positions (a random deformed state); a drawn node holds the mean of its elements' values at
    it: a corner of the box (one element) material_point's value there, a node on the face
    between two elements (F jumps there) the mean of both."""
    body = solid(element)
    rng = np.random.default_rng(3)  # a smooth map and nodal noise, so F jumps between elements
    e = smoothly_deformed(body) + 5e-4 * rng.standard_normal(body.n_dofs)
    local = rng.uniform(0.05, 0.95, (3, 4))
    values = SolidPoints(body, local).fields(e)
    X = body.mesh.mapping().F(local)  # (3, n_elements, 4)
    for t in range(body.mesh.t.shape[1]):
        for q in range(local.shape[1]):
            expected = material_point(body, e, X[:, t, q])
            for name, value in expected.items():
                np.testing.assert_allclose(values[name][..., t, q], value, rtol=0,
                                           atol=1e-12 * np.abs(value).max())
    mesh = deformed_mesh(body, e, fields=("strain", "von_mises"))
    nodes = body.e0.reshape(-1, 3)
    corner = int(np.argmin(nodes.sum(axis=1)))
    at_corner = material_point(body, e, nodes[corner])
    np.testing.assert_allclose(mesh.point_data["strain"][corner], at_corner["strain"].ravel(),
                               atol=1e-14)
    shared = int(np.flatnonzero(np.all(np.isclose(nodes, [1 / 3, 0.0, 0.0]), axis=1))[0])
    holders = np.flatnonzero(np.any(body.dofs.element_dofs[0::3] // 3 == shared, axis=0))
    at_shared = [SolidPoints(body, body.mesh.mapping().invF(nodes[shared, :, None, None],
                                                            tind=np.array([t]))[:, 0], [t])
                 .fields(e)["von_mises"][0, 0] for t in holders]
    assert len(at_shared) == 2 and abs(at_shared[0] - at_shared[1]) > 1e-3 * at_shared[0]
    assert mesh.point_data["von_mises"][shared] == pytest.approx(np.mean(at_shared), rel=1e-13)


@pytest.mark.parametrize("kind", ["3243", "2232", "3223", "hex2"])
def test_velocity_is_that_of_the_drawn_material_point(kind):
    """Beams and solids draw x = S(X) e, linear in e: the velocity is the drawing of e'. A cable's
    drawn point moves with its centreline point r(xi) = S(xi) e (no section motion in the model)."""
    body = BODIES[kind]()
    e = smoothly_deformed(body)
    edot = np.random.default_rng(5).standard_normal(body.n_dofs)
    velocity = deformed_mesh(body, e, N_SUBDIVISIONS, ("velocity",), edot).point_data["velocity"]
    if isinstance(body, Cable):
        for p, s, _ in drawn_material_points(body):
            np.testing.assert_allclose(velocity[p], body.position(edot, s), atol=1e-12)
        return
    drawn = (volume_mesh(body, e + edot, N_SUBDIVISIONS)[0]
             - volume_mesh(body, e, N_SUBDIVISIONS)[0])
    np.testing.assert_allclose(velocity, drawn, atol=1e-12)


def vtk_volumes(points, cells):
    """Volumes of straight swept cells (prisms) in the node order that meshio writes to VTU.

    meshio 5.3 reorders its "wedge" on writing (meshio_to_vtk_order); in VTK's order a swept
    cell lists its bottom face, then its top face, and is positive when the bottom is
    counter-clockwise seen from the top (VTK 9.7 gives +1/2 for the unit wedge (0, 0, 0),
    (1, 0, 0), (0, 1, 0), then the same at z = 1, and +1 for the unit cube in VTK's hexahedron
    order). A prism's volume is the bottom's area vector 1/2 sum_i p_i x p_{i+1} dotted with the
    shift of its centroid to the top.
    """
    volumes = []
    for cell_type, connectivity in cells:
        order = meshio_to_vtk_order(cell_type)
        nodes = points[connectivity if order is None else connectivity[:, order]]
        bottom, top = np.split(nodes, 2, axis=1)
        area = 0.5 * np.cross(bottom, np.roll(bottom, -1, axis=1)).sum(axis=1)
        volumes.append(np.einsum('ci,ci->c', area, top.mean(axis=1) - bottom.mean(axis=1)))
    return np.concatenate(volumes)


@pytest.mark.parametrize("kind", ["3243", "2232", "3223"])
def test_quads_sweep_into_hexahedra_and_triangles_into_wedges_of_positive_volume(kind):
    body = line_body(kind, MixedSection(0.05, 0.04 if kind == "2232" else 0.05))
    points, cells = volume_mesh(body, body.e0, N_SUBDIVISIONS)
    assert [(cell_type, c.shape) for cell_type, c in cells] == [
        ("hexahedron", (9 * 1, 8)), ("wedge", (9 * 2, 6))]  # 3 elements x 3 slices
    volumes = vtk_volumes(points, cells)
    assert volumes.min() > 0
    assert volumes.sum() == pytest.approx(body.section.area * 1.0, rel=1e-12)
    e = smoothly_deformed(body)
    mesh = deformed_mesh(body, e, N_SUBDIVISIONS, drawn_fields(body), edot=e)
    assert all(np.all(np.isfinite(value)) for value in mesh.point_data.values())


def test_vtk_reads_the_swept_cells_with_positive_volumes(tmp_path):
    """The file as VTK (ParaView's reader) reads it: meshio's wedge order is not VTK's (vtu.py)."""
    import vtk  # the test extra's; no dependency of the package
    from vtkmodules.util.numpy_support import vtk_to_numpy
    body = line_body("3243", MixedSection(0.05, 0.03))
    write_vtu(body, body.e0, tmp_path / "mixed.vtu", N_SUBDIVISIONS)
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(tmp_path / "mixed.vtu"))
    sizes = vtk.vtkCellSizeFilter()
    sizes.SetInputConnection(reader.GetOutputPort())
    sizes.Update()
    volumes = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Volume"))
    assert volumes.min() > 0
    assert volumes.sum() == pytest.approx(body.section.area, rel=1e-12)


def test_series_writer_writes_the_fields_of_every_body(tmp_path):
    """Fields that every drawn body has (a beam, a cable, a solid), the velocities from
    e' = reduced.velocities(v, t); the rigid body is skipped."""
    bodies = [BODIES[kind]() for kind in ("3243", "3223", "hex1")] + [
        RigidBody(1.0, np.diag([2.0, 3.0, 4.0]))]
    system = System()
    for body in bodies:
        system.add(body)
    reduced = system.reduce()
    e = np.concatenate([smoothly_deformed(b) if not isinstance(b, RigidBody) else b.e0
                        for b in bodies])
    q = e[reduced.elimination.independent]
    v = np.random.default_rng(2).standard_normal(q.size)
    fields = ("displacement", "velocity", "stress", "von_mises")
    SeriesWriter(reduced, tmp_path, fields=fields)(0.0, q, v)
    edot = reduced.velocities(v, 0.0)
    for k, body in enumerate(bodies[:3]):
        block = system.block(body)
        written = meshio.read(tmp_path / f"state_000000_body{k}.vtu")
        expected = deformed_mesh(body, e[block], fields=fields, edot=edot[block])
        for name in fields:
            np.testing.assert_allclose(written.point_data[name], expected.point_data[name],
                                       rtol=1e-14, atol=1e-14 * np.abs(
                                           expected.point_data[name]).max())


def test_each_body_of_a_series_gets_the_fields_it_has(tmp_path):
    """A beam and a cable: the beam's tensor strain, the cable's fibre strain, the shared ones."""
    bodies = [BODIES[kind]() for kind in ("3243", "3223")]
    system = System()
    for body in bodies:
        system.add(body)
    reduced = system.reduce()
    SeriesWriter(reduced, tmp_path, fields=("strain", "axial_strain", "von_mises"))(
        0.0, *reduced.initial_state())
    beam, cable = (meshio.read(tmp_path / f"state_000000_body{k}.vtu") for k in (0, 1))
    assert sorted(beam.point_data) == ["strain", "von_mises"]
    assert sorted(cable.point_data) == ["axial_strain", "von_mises"]


def test_writers_refuse_at_creation_what_they_cannot_draw(tmp_path):
    """Refused when the writer is built, before the folder is made or a series replaced."""
    reduced = pendulum_cable()
    folder = tmp_path / "new"
    with pytest.raises(ValueError, match=r"^fields: expected names of the fields that a drawn "
                                         r"body of reduced has \(displacement, velocity, "
                                         r"axial_strain, stress, von_mises\), got 'strain'$"):
        SeriesWriter(reduced, folder, fields=("displacement", "strain"))
    assert not folder.exists()
    kept = SeriesWriter(reduced, tmp_path)
    kept(0.0, *reduced.initial_state())
    del kept
    with pytest.raises(ValueError, match="fields: expected names"):
        SeriesWriter(reduced, tmp_path, replace=True, fields=("cauchy",))
    assert (tmp_path / "state.pvd").exists() and (tmp_path / "state_000000_body0.vtu").exists()
    beam = line_body("3243", Undrawable(RectangularSection(0.05, 0.03)))
    system = System()
    system.add(beam)
    with pytest.raises(TypeError, match=r"^body 0 of reduced: expected a section with drawing\(\) "
                                        r".*, got a Undrawable without drawing\(\)$"):
        SeriesWriter(system.reduce(), folder)
    with pytest.raises(TypeError, match=r"^body: expected a section with drawing\(\)"):
        write_vtu(beam, beam.e0, tmp_path / "beam.vtu")
    assert not folder.exists() and not (tmp_path / "beam.vtu").exists()


def test_rigid_bodies_are_skipped_whatever_the_fields(tmp_path):
    system = System()
    beam = BODIES["3243"]()
    system.add(beam), system.add(RigidBody(1.0, np.eye(3)))
    reduced = system.reduce()
    writer = SeriesWriter(reduced, tmp_path, fields=("strain",))
    writer(0.0, *reduced.initial_state())
    assert sorted(p.name for p in tmp_path.glob("*.vtu")) == ["state_000000_body0.vtu"]


def test_bad_drawings_and_fields_are_refused_by_name(tmp_path):
    cable = BODIES["2222"]()
    beam = line_body("3243", ClockwiseSection(0.05, 0.03))
    path = tmp_path / "out.vtu"
    with pytest.raises(ValueError, match=r"^body: expected section.drawing\(\) cells "
                                         r"counter-clockwise in \(x2, x3\) \(positive area\), "
                                         r"got 'quad' cell 0 with signed area -0.0015$"):
        write_vtu(beam, beam.e0, path)
    with pytest.raises(TypeError, match=r"^fields: expected a tuple of field names \(str\), got "
                                        r"str 'strain'$"):
        write_vtu(cable, cable.e0, path, fields="strain")
    with pytest.raises(ValueError, match=r"^fields: expected distinct names, got \('stress', "
                                         r"'stress'\)$"):
        write_vtu(cable, cable.e0, path, fields=("stress", "stress"))
    with pytest.raises(ValueError, match=r"^edot: expected the velocities de/dt of the body for "
                                         r"the field 'velocity', got None$"):
        write_vtu(cable, cable.e0, path, fields=("velocity",))
    with pytest.raises(ValueError, match=r"^edot: expected None, as fields \('displacement',\) "
                                         r"holds no 'velocity', got ndarray$"):
        write_vtu(cable, cable.e0, path, edot=cable.e0)
    with pytest.raises(ValueError, match=r"^edot: expected a vector of shape \(16,\), got shape "
                                         r"\(3,\)$"):
        write_vtu(cable, cable.e0, path, fields=("velocity",), edot=np.zeros(3))
    with pytest.raises(ValueError, match=r"^path: expected a file name ending in .vtu, got "
                                         r"'.*out.vtk'$"):
        write_vtu(cable, cable.e0, tmp_path / "out.vtk")
    with pytest.raises(ValueError, match=r"^n_subdivisions: expected an integer >= 1, got 0$"):
        SeriesWriter(pendulum_cable(), tmp_path / "never", n_subdivisions=0)
    assert not list(tmp_path.iterdir())


def test_an_inverted_drawn_point_is_refused_as_material_point_refuses_it():
    """x -> -x of every nodal vector of a planar beam: det F < 0 at every point."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    beam = PlanarBeam(mesh, straight_planar_beam(mesh, (0.0, 0.0), PLANAR_DIRECTION),
                      RectangularSection(0.05, 0.03), STEEL)
    inverted = beam.e0.reshape(-1, 2).copy()
    inverted[:, 0] *= -1
    with pytest.raises(InadmissibleStateError, match=r"det F = .* <= 0 at s = 0, section point "
                                                     r"\[-0.025\]"):
        deformed_mesh(beam, inverted.ravel(), fields=("von_mises",))
    deformed_mesh(beam, inverted.ravel())  # the motion alone is drawn
