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
import numpy as np
from skfem import ElementHex2, ElementVector, FacetBasis, MeshHex, MeshLine1, asm

from ancf_fem import (Beam, Material, RectangularSection, SolidBody, forms, straight_beam,
                      timoshenko_shear_factor)
from ancf_fem.model.system.supports import clamp, free_coordinates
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
result = solve_static(beam.internal_force_and_tangent, beam.e0,
                      free_coordinates(beam, clamp(beam, at=0.0)), beam.face_load(L, traction))
beam_end = beam.position(result.e, L) - beam.position(beam.e0, L)
print(f"3243, 8 elements: end displacement {beam_end.round(5)} ({result.seconds['total']:.2f} s)")

# %%
# The Hex2 solid
# --------------
# A ``SolidBody`` takes a scikit-fem hexahedral mesh and a vector element. Its supports are
# coordinates to fix: every node on the face x = 0. The traction is a scikit-fem facet
# assembly of ``forms.traction`` over the face x = L, and the end displacement the face
# average of the same shape functions.
grid = MeshHex.init_tensor(np.linspace(0.0, L, 11), np.linspace(-h / 2, h / 2, 3),
                           np.linspace(-h / 2, h / 2, 3))
solid = SolidBody(grid, material, element=ElementVector(ElementHex2()))
root = grid.facets_satisfying(lambda x: np.abs(x[0]) < 1e-9)
end = FacetBasis(grid, solid.element, facets=grid.facets_satisfying(lambda x: np.abs(x[0] - L) < 1e-9))
face_average = np.array([asm(forms.traction(unit), end) for unit in np.eye(3)]) / section.area
load = asm(forms.traction(traction), end)
free = free_coordinates(solid, solid.dofs.get_facet_dofs(root).all())
result = solve_static(solid.internal_force_and_tangent, solid.e0, free, load)
solid_end = face_average @ (result.e - solid.e0)
print(f"Hex2 10 x 2 x 2: end displacement {solid_end.round(5)} ({result.seconds['total']:.2f} s, "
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
