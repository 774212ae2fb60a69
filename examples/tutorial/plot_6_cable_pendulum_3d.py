"""
6. A cable pendulum in 3D
=========================

A soft rod, pinned at one end by a spherical joint, is released from the horizontal with an
out-of-plane velocity: a spherical pendulum that bends as it swings down and around the
vertical. We model it with the 3D cable element, start it with the velocities of a rigid
rotation about the pin, integrate two seconds with generalized-alpha, and look at the path of
the tip and at the energy balance.
"""

# %%
# The model
# ---------
# A 3D cable carries the position r and the tangent r_x at each node, three components each. It
# has one bending stiffness, so its section must bend alike in every direction (I2 = I3): here
# a square. The rod is 1 m long and 10 mm thick, of a rubber-like material (E = 10 MPa): its
# weight against its bending stiffness, rho A g L^3 / (E I), is about 130, so it bends as it
# swings but does not hang like a rope.
import numpy as np
from skfem import MeshLine1

from ancf_fem import Cable, Material, RectangularSection, System, rigid_motion_velocities
from ancf_fem.elements import cable_coordinates
from ancf_fem.solvers import Scheme, integrate

L, h = 1.0, 0.01
material = Material(E=1e7, nu=0.0, rho=1100.0)
section = RectangularSection(h, h)
mesh = MeshLine1.init_tensor(np.linspace(0.0, L, 17))  # 16 elements
along_x = lambda x: (np.vstack([x, 0 * x, 0 * x]), np.vstack([1 + 0 * x, 0 * x, 0 * x]))
cable = Cable(mesh, cable_coordinates(mesh, along_x), section, material)

system = System(gravity=(0.0, -9.81, 0.0))
system.add(cable)
system.spherical((cable, 0), (0.0, 0.0, 0.0))  # the pin at the origin
pendulum = system.reduce()

# %%
# The initial velocities
# ----------------------
# A rigid rotation with angular velocity w about the pin moves every nodal position r with
# w x r and turns every tangent r_x with w x r_x; ``rigid_motion_velocities`` gives these
# coordinate velocities and checks them against the system's constraints (the pin does not
# move). A rotation about the vertical y axis sends the tip out of the x-y plane, along -z.
w = 3.0  # rad/s
edot = rigid_motion_velocities(system, angular_velocity=(0.0, w, 0.0), about=(0.0, 0.0, 0.0))
q0, v0 = pendulum.initial_state(edot=edot)

# %%
# The run
# -------
# ``result.body(cable)`` gives the cable's positions and velocities at the stored times, asked
# by arc length; at t = 0 the tip moves with w x (L, 0, 0) = (0, 0, -w L).
result = integrate(pendulum, q0, v0, 2.0, 2e-3, scheme=Scheme.generalized_alpha(0.8),
                   progress=False)
view = result.body(cable)
tip = view.position(L)  # (n_stored, 3)
print(f"{result.n_steps} steps, {result.newton_iterations} Newton iterations, "
      f"{result.seconds:.2f} s ({result.loop} loop)")
print(f"tip velocity at t = 0: {view.velocity(L)[0].round(6)} m/s")
chord = np.linalg.norm(tip, axis=1)
print(f"tip distance from the pin between {chord.min():.4f} and {chord.max():.4f} m "
      f"(L = {L:g} m: the rod bends, and stretches a little)")

# %%
# The tip path
# ------------
import matplotlib.pyplot as plt

fig = plt.figure(figsize=(6, 5.5))
ax = fig.add_subplot(projection="3d")
ax.set_box_aspect(None, zoom=0.85)  # room for the axis labels
ax.plot(tip[:, 0], tip[:, 2], tip[:, 1], lw=1.5, label="tip")
ax.plot(*tip[0, [0, 2, 1]], "o", label="tip at t = 0")
rods = np.array([view.position(s) for s in np.linspace(0.0, L, 17)])  # (17, n_stored, 3)
for n, k in enumerate(np.linspace(0, result.t.size - 1, 6).astype(int)):
    ax.plot(rods[:, k, 0], rods[:, k, 2], rods[:, k, 1], "k-", lw=0.8, alpha=0.5,
            label="the rod at six times" if n == 0 else None)
ax.plot(0.0, 0.0, 0.0, "ks", label="pin")
ax.set(xlabel="x [m]", ylabel="z [m]", zlabel="y [m]")
ax.set_aspect("equal")
ax.legend(loc="upper left")
plt.show()

# %%
# The energy balance
# ------------------
# ``result.energies`` holds the kinetic, gravitational and strain energy of every stored
# state; with the pin as datum the total starts as the kinetic energy of the rotation. The
# rod has no damping, so the total is conserved, and what it departs from its initial value
# is the error of generalized-alpha (rho_inf = 0.8); at h = 1e-3 s the largest departure is
# 1.2e-4 of the initial energy, against 4.5e-4 at this step (measured): it falls as h^2.
energies = result.energies
total = sum(energies.values())
print(f"initial energy {total[0]:.4f} J (kinetic); largest strain energy "
      f"{energies['strain'].max():.4f} J")
print(f"total energy: largest departure {np.abs(total - total[0]).max() / total[0]:.1e}, "
      f"at t = 2 s {(total[-1] - total[0]) / total[0]:+.1e} of the initial")

fig, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
for name, values in energies.items():
    ax.plot(result.t, values, label=name)
ax.plot(result.t, total, "k", label="total")
ax.set(xlabel="t [s]", ylabel="energy [J]")
ax.legend(loc="lower left")
plt.show()
