"""
4. A beam against a solid
=========================

The same weak forms assemble on ANCF beams and on scikit-fem's Lagrange solids, and the same
Newton solver runs both, so a 3243 beam can be checked against a hexahedral solid of the
same bar. Here: a cantilever of slenderness L/h = 10, clamped at x = 0 and loaded by a
uniform shear traction on its end face, large enough to bend it through about 25 degrees.
"""

# %%
# The bar and its load
# --------------------
# Each model is a ``System`` of one body with its support and its load, solved by
# ``solve_static(system)``: the clamp is eliminated, and ``result.body(b)`` gives the body's
# positions by its own point arguments (the arc length of the beam, a reference position of
# the solid).
import numpy as np
from skfem import ElementHex2, ElementVector, MeshHex, MeshLine1

from ancf_fem import (Beam, Material, RectangularSection, SolidBody, System, straight_beam,
                      timoshenko_shear_factor)
from ancf_fem.solvers import solve_static

L, h = 1.0, 0.1
material = Material(E=1e7, nu=0.0, rho=1000.0)
section = RectangularSection(h, h)
EI = material.E * section.second_moments[1]
P = 1.0 * EI / L**2  # k = P L^2 / (E I) = 1
traction = np.array([0.0, -P / section.area, 0.0])

# %%
# The 3243 beam
# -------------
# A uniform traction on the end face is the point force P at the section centre (the
# section field is linear in x2, x3 and the section is centred: ``Beam.face_load``).
mesh = MeshLine1.init_tensor(np.linspace(0.0, L, 9))
beam = Beam(mesh, straight_beam(mesh), section, material)
beam_model = System()
beam_model.add(beam)
beam_model.clamp(beam, at=0.0)
beam_model.add_load(beam.face_load(L, traction))
result = solve_static(beam_model)
beam_end = result.body(beam).position(L) - beam.position(beam.e0, L)
print(f"3243, 8 elements: end displacement {beam_end.round(5)} m ({result.seconds['total']:.2f} s)")

# %%
# The Hex2 solid
# --------------
# A ``SolidBody`` takes a scikit-fem hexahedral mesh and a vector element; its coordinates
# are the positions of its nodes. ``solid.face(x=0.0)`` selects the boundary facets on the
# plane x = 0 (and their nodes): the clamp fixes them, and ``surface_load`` is the traction's
# generalized force on the face x = L. The end displacement is that of the centre of the end
# face, the material point at the reference position (L, 0, 0), as for the beam.
grid = MeshHex.init_tensor(np.linspace(0.0, L, 11), np.linspace(-h / 2, h / 2, 3),
                           np.linspace(-h / 2, h / 2, 3))
solid = SolidBody(grid, material, element=ElementVector(ElementHex2()))
solid_model = System()
solid_model.add(solid)
solid_model.clamp(solid, solid.face(x=0.0))
solid_model.add_load(solid.surface_load(solid.face(x=L), traction))
result = solve_static(solid_model)
centre = (L, 0.0, 0.0)
solid_end = result.body(solid).position(centre) - solid.position(solid.e0, centre)
print(f"Hex2 10 x 2 x 2: end displacement {solid_end.round(5)} m ({result.seconds['total']:.2f} s, "
      f"{solid.n_dofs} coordinates against the beam's {beam.n_dofs})")

# %%
# Against each other and against beam theory
# ------------------------------------------
# Timoshenko's small-load deflection P L^3 / (3 E I) + P L / (kappa G A) is only a scale at
# this load: the large deflection shortens the lever arm.
kappa = timoshenko_shear_factor(material.nu)
linear = P * L**3 / (3 * EI) + P * L / (kappa * material.shear_modulus * section.area)
print(f"deflection / Timoshenko's linear: beam {-beam_end[1] / linear:.4f}, "
      f"solid {-solid_end[1] / linear:.4f}; beam / solid - 1 = {beam_end[1] / solid_end[1] - 1:+.1e}")
