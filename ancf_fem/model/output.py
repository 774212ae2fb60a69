"""Time series for ParaView that a killed run leaves readable: one VTU per stored state and body,
and a ``.pvd`` index rewritten (atomically) after every state.

meshio's XDMF time-series writer completes its file only when it is
closed; here every file on disk is complete at any moment.
"""

import os
from pathlib import Path

import meshio

from ..validation import positive_int
from .io import DRAWABLE, deformed_mesh


class SeriesWriter:
    """Callback ``writer(t, q, v)`` that writes the state of a reduced system into ``folder``.

    ``reduced`` is a :class:`~ancf_fem.model.reduced_system.ReducedSystem`;
    every body of :data:`~ancf_fem.model.io.DRAWABLE` is written as
    :func:`~ancf_fem.model.io.write_vtu` writes it (beams, planar beams and
    cables as hexahedra swept over their sections with ``n_subdivisions``
    slices per element, solids as their meshes), with the point data
    ``displacement``; bodies without a drawing (rigid bodies) are skipped.
    ``name.pvd`` lists every file written so far.
    """

    def __init__(self, reduced, folder, name="state", n_subdivisions=4):
        self.reduced, self.name = reduced, str(name)
        self.n_subdivisions = positive_int("n_subdivisions", n_subdivisions)
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.entries, self.count = [], 0

    def __call__(self, t, q, v):
        e = self.reduced.coordinates(q, t)
        system = self.reduced.system
        for k, body in enumerate(system.bodies):
            if not isinstance(body, DRAWABLE):
                continue
            filename = f"{self.name}_{self.count:06d}_body{k}.vtu"
            meshio.write(self.folder / filename,
                         deformed_mesh(body, e[system.block(body)], self.n_subdivisions))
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
