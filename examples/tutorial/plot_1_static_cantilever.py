"""
1. A static cantilever
======================

A steel cantilever under a tip load so large that it bends through about 56 degrees: the
k = P L^2 / (E I) = 3 case of the benchmarks page (:doc:`/benchmarks`, sec. 1). We solve it
with the default 3243 beam element and compare the tip with the Euler elastica, which a
slender beam approaches up to a model difference of order (h / L)^2.
"""

# %%
# The model
# ---------
# A beam is a scikit-fem line mesh in its arc length, reference coordinates ``e0`` (here a
# straight beam along x), a cross-section and a material. Its coordinates are the
# absolute positions and position gradients of the nodes.
import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.elastica import elastica_tip_load
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers import solve_static

L, h = 1.0, 0.01
material = Material(E=2.1e11, nu=0.0, rho=7850.0)
section = RectangularSection(h, h)
mesh = MeshLine1.init_tensor(np.linspace(0.0, L, 17))  # 16 elements
beam = Beam(mesh, straight_beam(mesh), section, material)

# %%
# Load and supports
# -----------------
# ``point_force`` is the generalized force S(x_P)^T F of a force at a point of the
# beam; ``clamp`` fixes the position and all gradients of the root node, and
# ``free_coordinates`` are the others. ``solve_static(beam, free=..., f_ext=...)`` solves the
# beam on them; ``result.body(beam)`` gives its positions (and strains, stresses) by arc length.
EI = material.E * section.second_moments[0]
k = 3.0
load = beam.point_force(L, (0.0, -k * EI / L**2, 0.0))
free = free_coordinates(beam, clamp(beam, at=0.0))
result = solve_static(beam, free=free, f_ext=load)
tip = result.body(beam).position(L) - beam.position(beam.e0, L)
print(f"load steps {len(result.load_levels)}, Newton iterations {result.total_iterations}")
stability = result.stability
print(f"free tangent at the equilibrium: {stability.negative} negative, {stability.zero} zero, "
      f"{stability.positive} positive eigenvalues (a stable equilibrium)")

# %%
# Against the elastica
# --------------------
# The extensible elastica (axial strain ``|r'| - 1``, no shear) with this beam's EA. Against it
# the 3243 differs by its discretization error, which falls as the elements shrink (the
# observed orders print below; :doc:`/validation` has the long series), down to the model
# difference of its shear and section deformation, of order (h / L)^2 = 1e-4 here.
rod = elastica_tip_load(k, axial_stiffness=material.E * section.area * L**2 / EI)
reference = L * np.array([-rod.tip_shortening, -rod.tip_deflection])


def tip_error(n_elements):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, L, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), section, material)
    result = solve_static(beam, free=free_coordinates(beam, clamp(beam, at=0.0)),
                          f_ext=beam.point_force(L, (0.0, -k * EI / L**2, 0.0)))
    tip = result.body(beam).position(L) - beam.position(beam.e0, L)
    return np.abs(tip[:2] - reference).max() / L


errors = [tip_error(n) for n in (4, 8, 16)]
for n, error in zip((4, 8, 16), errors):
    print(f"{n:3d} elements: tip difference {error:.2e} L")
print("observed orders", np.log2(np.array(errors[:-1]) / np.array(errors[1:])).round(2))

# %%
# The deformed beam
# -----------------
import matplotlib.pyplot as plt

s = np.linspace(0.0, L, 101)
r = np.array([result.body(beam).position(x) for x in s])
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(s, 0 * s, "k--", lw=1, label="reference")
ax.plot(r[:, 0], r[:, 1], lw=2, label="3243, 16 elements")
ax.plot(L + reference[0], reference[1], "o", label="elastica tip")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_aspect("equal")
ax.legend(loc="lower left")
plt.show()
