"""
5. Output for ParaView and results at a point
=============================================

Coordinates are positions and gradients; what one looks at is the deformed body and its
stresses. ``write_vtu`` writes any body in a state as a VTU volume mesh, ``SeriesWriter``
writes a time series with a ``.pvd`` index as a run goes (complete after every state, also
when the run is killed), and ``result.body(beam)`` gives the positions, strains and stresses
at a point over the stored times.
"""

# %%
# A state to look at
# ------------------
import tempfile
from pathlib import Path

import meshio
import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.model.output.vtu import write_vtu
from ancf_fem.model.output.series import SeriesWriter
from ancf_fem.solvers import integrate

mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 9))
beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.02, 0.02),
            Material(E=2e8, nu=0.3, rho=1000.0))
system = System(gravity=(0.0, -9.81, 0.0))
system.add(beam)
system.clamp(beam, at=0.0)
model = system.reduce()
result = integrate(model, *model.initial_state(), 0.5, 5e-3, progress=False)
view = result.body(beam)  # the beam's states at the stored times
print(f"tip at t = {result.t[-1]:.2f} s: {view.position(1.0)[-1].round(4)} m")

# %%
# Stresses at a point
# -------------------
# At the root, on the top fibre of the section (x2 = h/2): the Green-Lagrange strain, the
# second Piola-Kirchhoff and the Cauchy stress, and the von Mises stress, at every stored
# time in one call (``view.strain``, ``view.stress``, ``view.cauchy`` and ``view.von_mises``
# give one of them each).
point = view.material_point(0.0, (0.01, 0.0))
peak = point["von_mises"].argmax()
print(f"at t = {result.t[-1]:.2f} s: E11 = {point['strain'][-1, 0, 0]:.3e}, "
      f"S11 = {point['stress'][-1, 0, 0]:.4g} Pa, von Mises {point['von_mises'][-1]:.4g} Pa")
print(f"largest von Mises stress there {point['von_mises'][peak]:.4g} Pa, at t = "
      f"{result.t[peak]:.3f} s")

# %%
# Files for ParaView
# ------------------
# The beam is drawn as hexahedra swept over its section, with the point data
# ``displacement``. A series writer is a callback of ``integrate``: one VTU per stored state
# and body, and the index ``name.pvd`` that ParaView opens as one time series.
folder = Path(tempfile.mkdtemp())
write_vtu(beam, view.e[-1], folder / "last_state.vtu")  # the beam's coordinates at t = 0.5 s
drawn = meshio.read(folder / "last_state.vtu")
print(f"last_state.vtu: {len(drawn.points)} points, cells {[c.type for c in drawn.cells]}, "
      f"point data {list(drawn.point_data)}")

writer = SeriesWriter(model, folder / "series", name="cantilever")
integrate(model, *model.initial_state(), 0.1, 5e-3, callback=writer, store_every=4,
          progress=False)
files = sorted(p.name for p in (folder / "series").iterdir())
print(f"{len(files)} files, the first ones: {files[:3]}")
