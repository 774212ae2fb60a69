"""
3. A rigid link carrying a flexible beam
========================================

A rigid link, pinned to the ground by a revolute joint, carries a flexible beam rigidly
attached to its free end; both fall under gravity from the horizontal. The rigid body is an
ANCF reference node (a position and three orientation vectors, with six orthonormality
constraints that stay with Lagrange multipliers); the joints are linear in the absolute
coordinates and are eliminated before the run. The plot shows the paths of the two tips.
"""

# %%
# The bodies
# ----------
# ``RigidBody(mass, inertia, ...)`` takes the inertia about the centre of mass in body
# axes; its reference node sits at ``position``, here the pin, with the centre of mass half
# way along the link.
import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, RigidBody, System, straight_beam
from ancf_fem.solvers import Scheme, integrate

a, m = 0.5, 2.0  # link length [m], mass [kg]
link = RigidBody(m, np.diag([1e-4, m * a**2 / 12, m * a**2 / 12]), centre_of_mass=(a / 2, 0, 0))
mesh = MeshLine1.init_tensor(np.linspace(0.0, 0.8, 9))  # 8 elements
beam = Beam(mesh, straight_beam(mesh, origin=(a, 0.0, 0.0)), RectangularSection(0.02, 0.02),
            Material(E=5e7, nu=0.3, rho=1200.0))

# %%
# Joints
# ------
# The revolute joint keeps the link's pin on the ground and its z axis fixed; the rigid
# connection makes the beam's root move with the link's tip (equal positions and equal
# gradient transformations, Shabana (2023), eqs. 1 and 9). ``reduce()`` eliminates both; of
# the link's six orthonormality rows, the unit length of its z axis holds identically once
# the revolute joint fixes that axis and is dropped, and the others stay with multipliers.
system = System(gravity=(0.0, -9.81, 0.0))
system.add(link)
system.add(beam)
system.revolute((link, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), name="pin")
system.rigid_connection((beam, 0), (link, (a, 0.0, 0.0)), name="weld")
model = system.reduce()
report = model.report
print(f"{report['coordinates']} coordinates, {report['independent_coordinates']} independent; "
      f"{report['multiplier_rows']} constraint rows kept with multipliers")
for kind, rows in report["kinds"].items():
    print(f"  {kind}: {rows['eliminated']} rows eliminated, {rows['multipliers']} kept with "
          f"multipliers, {rows['dropped']} dropped")

# %%
# The run
# -------
# The orthonormality constraints of the rigid body stay as multiplier rows; generalized-alpha
# with rho_inf < 1 keeps their multipliers stable. ``result.constraint_residual`` is
# ``max |C(q, t)|`` at every stored state.
result = integrate(model, *model.initial_state(), 0.6, 2e-3, scheme=Scheme.generalized_alpha(0.8),
                   progress=False)
print(f"{result.n_steps} steps, {result.newton_iterations} Newton iterations, "
      f"{result.seconds:.2f} s ({result.loop} loop)")
print(f"largest constraint residual {result.constraint_residual.max():.1e}")

# %%
# Motion of the two tips
# ----------------------
# ``result.body(b)`` is one body's view of the run: positions (and velocities) at the stored
# times, asked by the body's own point arguments: body coordinates u for the rigid link, the
# arc length s for the beam. The weld holds the beam's root at the link's tip at every state.
import matplotlib.pyplot as plt

link_tip = result.body(link).position((a, 0.0, 0.0))  # (n_stored, 3)
beam_tip = result.body(beam).position(0.8)
weld_gap = np.abs(result.body(beam).position(0.0) - link_tip).max()
print(f"largest distance between the beam's root and the link's tip {weld_gap:.1e} m")
fig, ax = plt.subplots(figsize=(5, 4.5), layout="constrained")
ax.plot(link_tip[:, 0], link_tip[:, 1], label="link tip")
ax.plot(beam_tip[:, 0], beam_tip[:, 1], label="beam tip")
ax.plot(0.0, 0.0, "ko", label="pin")
ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal")
ax.legend(loc="upper right")
plt.show()
