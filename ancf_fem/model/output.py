"""Time series for ParaView that a killed run leaves readable: one VTU per stored state and body,
and a ``.pvd`` index rewritten (atomically) after every state.

meshio's XDMF time-series writer completes its file only when it is
closed; here every file on disk is complete at any moment.
"""

import os
from pathlib import Path

import meshio
import numpy as np
from skfem.io.meshio import to_meshio

from .beam import Beam
from .io import beam_volume_mesh
from .solid import SolidBody


def _body_mesh(body, e):
    """(points, cells, displacement) of a body that can be drawn; None for other bodies."""
    if isinstance(body, Beam):
        points, cells = beam_volume_mesh(body, e)
        return points, [("hexahedron", cells)], points - beam_volume_mesh(body, body.e0)[0]
    if isinstance(body, SolidBody):
        vertices = body.basis.nodal_dofs  # (3, n_vertices): the position DOFs of each vertex
        points = np.asarray(e)[vertices].T
        cells = [(block.type, block.data) for block in to_meshio(body.mesh).cells]  # VTK order
        return points, cells, points - body.e0[vertices].T
    return None


class SeriesWriter:
    """Callback ``writer(t, q, v)`` that writes the state of a reduced system into ``folder``.

    ``reduced`` is a :class:`~ancf_fem.model.reduced_system.ReducedSystem`;
    beams are written as hexahedral volumes, solids as their meshes, with
    the point data ``displacement``; bodies without a drawing (rigid bodies)
    are skipped. ``name.pvd`` lists every file written so far.
    """

    def __init__(self, reduced, folder, name="state"):
        self.reduced, self.name = reduced, str(name)
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.entries, self.count = [], 0

    def __call__(self, t, q, v):
        e = self.reduced.coordinates(q, t)
        system = self.reduced.system
        for k, body in enumerate(system.bodies):
            drawing = _body_mesh(body, e[system.block(body)])
            if drawing is None:
                continue
            points, cells, displacement = drawing
            filename = f"{self.name}_{self.count:06d}_body{k}.vtu"
            meshio.write(self.folder / filename,
                         meshio.Mesh(points, cells, point_data={"displacement": displacement}))
            self.entries.append((float(t), k, filename))
        self.count += 1
        self._write_index()

    def _write_index(self):
        lines = ['<?xml version="1.0"?>',
                 '<VTKFile type="Collection" version="0.1">', "  <Collection>"]
        lines += [f'    <DataSet timestep="{t!r}" part="{part}" file="{filename}"/>'
                  for t, part, filename in self.entries]
        lines += ["  </Collection>", "</VTKFile>", ""]
        index = self.folder / f"{self.name}.pvd"
        temporary = index.with_suffix(".pvd.tmp")
        temporary.write_text("\n".join(lines))
        os.replace(temporary, index)
