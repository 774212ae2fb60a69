"""Export of deformed beams for visualization."""

import meshio
import numpy as np

from .beam import Beam
from ..validation import instance, positive_int

# Corners of the section in (x2, x3), counter-clockwise, in units of the
# half height and half width.
_CORNERS = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)


def beam_volume_mesh(beam, e, n_subdivisions=4):
    """Hexahedra swept over the rectangular section along the deformed beam.

    Each element is cut into ``n_subdivisions`` slices along its axis; the
    vertices are the material points (xi, x2, x3) at the section corners,
    mapped with r = S e. Returns ``(points (n, 3), hexahedra (m, 8))``.
    """
    instance("beam", beam, Beam, "an ancf_fem.Beam")
    n_subdivisions = positive_int("n_subdivisions", n_subdivisions)
    xi = np.linspace(0.0, 1.0, n_subdivisions + 1)
    corners = _CORNERS * [beam.section.height / 2, beam.section.width / 2]
    X = np.vstack([np.repeat(xi, 4), np.tile(corners.T, len(xi))])
    points = beam.positions(e, X)  # (3, n_elements, 4 (n_subdivisions + 1))
    n_elements, per_element = points.shape[1], X.shape[1]
    slices = np.arange(n_subdivisions)[:, None] * 4
    local = np.hstack([slices + np.arange(4), slices + 4 + np.arange(4)])
    cells = (np.arange(n_elements)[:, None, None] * per_element + local).reshape(-1, 8)
    return points.reshape(3, -1).T, cells


def write_vtu(beam, e, path, n_subdivisions=4):
    """Write the deformed beam ``e`` to ``path`` as a VTU hexahedral volume mesh (meshio).

    The point data ``displacement`` is the motion from the reference state.
    Non-finite coordinates are refused (``e``).
    """
    points, cells = beam_volume_mesh(beam, e, n_subdivisions)
    displacement = points - beam_volume_mesh(beam, beam.e0, n_subdivisions)[0]
    meshio.write(path, meshio.Mesh(points, [("hexahedron", cells)],
                                   point_data={"displacement": displacement}))
