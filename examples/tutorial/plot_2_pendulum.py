"""
2. A flexible pendulum
======================

The pendulum of Berzeri and Shabana (:doc:`/benchmarks`, sec. 5): a very soft rod, pinned
at one end and released from the horizontal under gravity. We model it with the planar
cable element, integrate one second with generalized-alpha at two step sizes and check what
the scheme promises: the energy it loses is numerical dissipation, and it falls as the step
shrinks (the two runs below print by how much).
"""

# %%
# The model
# ---------
# A planar cable carries the position r and the tangent r_x at each node; its reference
# coordinates come from a centreline function returning (r, r_x) at the nodes. A
# ``System`` holds the bodies and the joints: the pin is a spherical joint to a fixed point,
# linear in the coordinates, so ``reduce()`` eliminates it before the run.
import numpy as np
from skfem import MeshLine1

from ancf_fem import Cable, Material, RectangularSection, System
from ancf_fem.elements import cable_coordinates
from ancf_fem.solvers import Scheme, integrate

L, A, I = 1.2, 0.0018, 1.215e-8
h = np.sqrt(12 * I / A)  # a rectangle with this A and I, 0.009 m in the plane of motion
section = RectangularSection(height=h, width=A / h)
material = Material(E=0.7e6, nu=0.0, rho=5540.0)
mesh = MeshLine1.init_tensor(np.linspace(0.0, L, 9))  # 8 elements
e0 = cable_coordinates(mesh, lambda x: (np.vstack([x, 0 * x]), np.vstack([1 + 0 * x, 0 * x])))
cable = Cable(mesh, e0, section, material)

system = System(gravity=(0.0, -9.81, 0.0))
system.add(cable)
system.spherical((cable, 0), (0.0, 0.0))  # the pin at the origin
pendulum = system.reduce()
print(pendulum.report["independent_coordinates"], "independent coordinates")

# %%
# Two runs
# --------
# ``integrate`` returns the stored states as rows: ``result.q`` has the shape
# (n_stored, n_coordinates) (``result.y`` is the layout of ``solve_ivp``, [q; v] by columns).
# The energies of every stored state come with it; with the pin as datum the total energy
# starts at zero.
runs = {}
scale = material.rho * A * L * 9.81 * L / 2  # m g L / 2
for step in (4e-3, 1e-3):
    result = integrate(pendulum, *pendulum.initial_state(), 1.0, step,
                       scheme=Scheme.generalized_alpha(0.8), progress=False)
    total = sum(result.energies.values())
    runs[step] = (result, total)
    print(f"h = {step:g} s: {result.n_steps} steps, {result.newton_iterations} Newton "
          f"iterations, {result.seconds:.2f} s, energy lost {-total.min() / scale:.1e} m g L / 2")

# %%
# The tip over time
# -----------------
# ``result.body(cable).position(L)`` is the tip's position at every stored time.
import matplotlib.pyplot as plt

fig, (ax_tip, ax_energy) = plt.subplots(1, 2, figsize=(9, 3.5), layout="constrained")
for step, (result, total) in runs.items():
    tips = result.body(cable).position(L)
    ax_tip.plot(result.t, tips[:, 1], label=f"h = {step:g} s")
    ax_energy.plot(result.t, total / scale, label=f"h = {step:g} s")
ax_tip.set(xlabel="t [s]", ylabel="tip y [m]")
ax_energy.set(xlabel="t [s]", ylabel="total energy / (m g L / 2)")
ax_tip.legend(loc="lower left")
ax_energy.legend(loc="lower left")
plt.show()
