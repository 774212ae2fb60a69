"""VTU export of the deformed beam as a hexahedral volume mesh."""

import meshio
import numpy as np
import pytest

from ancf_fem.model.io import beam_volume_mesh, write_vtu

from conftest import ELEMENTS, deformed, straight

each_element = pytest.mark.parametrize("element", sorted(ELEMENTS))


def hexahedron_volume(corners):
    """Volume of a box-shaped hexahedron from its 8 VTK-ordered corners."""
    a, b, d = corners[1] - corners[0], corners[3] - corners[0], corners[4] - corners[0]
    return abs(np.dot(np.cross(a, b), d))


@each_element
def test_reference_mesh_fills_the_beam_volume(element):
    beam = straight(3, element=ELEMENTS[element])
    points, cells = beam_volume_mesh(beam, beam.e0, n_subdivisions=2)
    assert cells.shape == (3 * 2, 8)
    volume = sum(hexahedron_volume(points[c]) for c in cells)
    # Straight reference: every hexahedron is an exact box.
    assert np.isclose(volume, beam.section.area * 1.0, rtol=1e-12)


@each_element
def test_write_and_read_back(tmp_path, element):
    beam = straight(3, element=ELEMENTS[element])
    e = deformed(beam)
    path = tmp_path / "beam.vtu"
    write_vtu(beam, e, path, n_subdivisions=3)
    mesh = meshio.read(path)
    assert mesh.cells_dict["hexahedron"].shape == (9, 8)
    tip_corner = beam.position(e, 1.0, (beam.section.height / 2, beam.section.width / 2))
    assert np.min(np.linalg.norm(mesh.points - tip_corner, axis=1)) < 1e-12
    np.testing.assert_allclose(mesh.point_data["displacement"],
                               mesh.points - beam_volume_mesh(beam, beam.e0, 3)[0], atol=1e-12)
