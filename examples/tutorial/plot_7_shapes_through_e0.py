"""
7. Shapes through e0
====================

An ANCF element has one set of shape functions, whatever the shape of the body: a straight
and a curved beam, a flat plate and a curved shell differ only in their reference nodal
coordinates e0, the positions and position gradients at the nodes (Shabana (2023), sec. 5.9
and its Fig. 1). Here two 3243 beam elements and two 3443 plate elements on fixed parameter
meshes take three shapes each, and we draw them from the bodies' own positions.
"""

# %%
# Three beams on one mesh
# -----------------------
# The mesh is the arc length [0, L] in two elements; each node carries r, r_x1 (the unit
# tangent) and r_x2, r_x3 (the unit section axes). The straight beam runs along x. The curved
# one is a quarter circle of the same length in the x-y plane (positions and tangents on the
# arc, r_x2 towards its centre: ``curved_beam``). The twisted one keeps the straight beam's positions and tangents and turns
# only its section axes r_x2, r_x3, by 90 degrees from end to end.
import numpy as np
from skfem import MeshLine1, MeshQuad

from ancf_fem import (Beam, Material, Plate, RectangularSection, curved_beam, flat_coordinates,
                      straight_beam)
from ancf_fem.model.surfaces import cylinder, surface_coordinates

material = Material(E=1e7, nu=0.3, rho=1000.0)
L = 1.0
line = MeshLine1.init_tensor(np.linspace(0.0, L, 3))
s = line.p[0]  # the nodes' arc lengths
zero, one = np.zeros_like(s), np.ones_like(s)
R_beam = L / (np.pi / 2)
along_arc = np.column_stack([R_beam * np.sin(s / R_beam), R_beam * (1 - np.cos(s / R_beam)),
                             zero])
arc_tangents = np.column_stack([np.cos(s / R_beam), np.sin(s / R_beam), zero])
twist = np.pi / 2 * s / L
beam_e0 = {
    "straight": straight_beam(line),
    "curved": curved_beam(line, along_arc, arc_tangents,
                          np.column_stack([-arc_tangents[:, 1], arc_tangents[:, 0], zero])),
    "twisted": curved_beam(line, np.column_stack([s, zero, zero]), (1.0, 0.0, 0.0),
                           np.column_stack([zero, np.cos(twist), np.sin(twist)])),
}
section = RectangularSection(0.16, 0.04)  # 16 cm along r_x2 (height), 4 cm along r_x3
beams = {name: Beam(line, e0, section, material) for name, e0 in beam_e0.items()}

# %%
# What changed, node by node: the largest change of the nodal positions r, of the tangents
# r_x1 and of the section axes r_x2, r_x3 against the straight beam.
straight = beam_e0["straight"].reshape(-1, 4, 3)
print("beam      |dr|    |dr_x1|  |dr_x2, dr_x3|")
for name, e0 in beam_e0.items():
    change = np.abs(e0.reshape(-1, 4, 3) - straight).max(axis=(0, 2))
    print(f"{name:9s} {change[0]:.3f}   {change[1]:.3f}    {change[2:].max():.3f}")

# %%
# Three plates on one mesh
# ------------------------
# The parameter mesh is the rectangle [0, 1] x [0, 2] in two elements along x2. The flat
# plate is the identity map (``flat_coordinates``). The shell is the same rectangle rolled
# about an axis along x1 (``cylinder``: x2 is the arc length around the axis, radius 1). The
# third is the saddle z = k (x1 - 1/2) (x2 - 1), given by a function of the parameters that
# returns the points and the two tangents r_x1, r_x2 (``surface_coordinates``); every builder
# computes the unit normal r_x3 = ``(r_x1 x r_x2) / |r_x1 x r_x2|``. A plate refuses an e0 whose
# r_x3 is not that normal at the nodes, whose reference Jacobian is singular or inverted at a
# quadrature point, or whose gradients do not fit the mesh's parameter lengths.
sheet = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 2), np.linspace(0.0, 2.0, 3))
k = 0.5  # the saddle's twist, z = k (x1 - 1/2) (x2 - 1)


def saddle(x):
    u, v = x[0] - 0.5, x[1] - 1.0
    zero, one = np.zeros_like(u), np.ones_like(u)
    return (np.array([x[0], x[1], k * u * v]), np.array([one, zero, k * v]),
            np.array([zero, one, k * u]))


plate_e0 = {"flat": flat_coordinates(sheet), "curved": cylinder(sheet, 1.0),
            "saddle": surface_coordinates(sheet, saddle)}
thickness = 0.02
plates = {name: Plate(sheet, e0, thickness, material) for name, e0 in plate_e0.items()}

# %%
# Each shape is the reference state of its body, so it is stress-free: the internal force at
# e0 is round-off, here against ``|K0 e0|``, the force of a unit strain (e0 taken as the
# displacement u = X). The volume comes from the mass matrix (the gravity force over rho):
# the curved one's is short of the rolled rectangle's 2 h because its r_x3 is interpolated
# bilinearly between the nodal normals, theta = 1 rad apart, and is shorter than 1 between
# them: the thickness of the 3443 is exact at its nodes only, short by theta^2 / 12 = 8.3 % on
# average here. The beams' section vectors are interpolated linearly in the same way: the
# twisted beam's section, turned by 45 degrees per element, is cos(22.5 deg) = 0.92 of its
# size between the nodes.
print("body             |f(e0)| / |K0 e0|   volume / h")
for kind, bodies in (("beam", beams), ("plate", plates)):
    for name, body in bodies.items():
        f, K0 = body.internal_force_and_tangent(body.e0)
        ratio = np.abs(f).max() / np.abs(K0 @ body.e0).max()
        volume = -body.gravity((0.0, 0.0, -1.0))[2::12].sum() / material.rho
        extra = f"{volume / thickness:.4f}" if kind == "plate" else ""
        print(f"{name:8s} {kind:5s}   {ratio:.1e}           {extra}")

# %%
# The drawings
# ------------
# ``body.positions(e, X)`` evaluates r = S(X) e at local points X of every element: for a
# beam (xi, x2, x3) with x2, x3 the section coordinates (here the four long faces), for a
# plate (xi1, xi2, x3) with x3 through the thickness (here the mid-surface). The arrows are
# the nodal vectors of e0: r_x1 red, r_x2 green, r_x3 blue.
import matplotlib.pyplot as plt

xi = np.linspace(0.0, 1.0, 17)
colours = ("tab:red", "tab:green", "tab:blue")


def draw_arrows(ax, e0, size):
    nodes = e0.reshape(-1, 4, 3)
    for j, colour in enumerate(colours):
        ax.quiver(*nodes[:, 0].T, *(size * nodes[:, 1 + j]).T, color=colour, lw=1.2)


def beam_faces(beam):
    """The four long faces of a rectangular beam: (3, elements, len(xi), 2) each."""
    a, b = section.height / 2, section.width / 2  # along x2, x3
    edges = [((-a, -b), (a, -b)), ((a, -b), (a, b)), ((a, b), (-a, b)), ((-a, b), (-a, -b))]
    for (y0, z0), (y1, z1) in edges:
        X = np.array([[x, y, z] for x in xi for y, z in ((y0, z0), (y1, z1))]).T
        yield beam.positions(beam.e0, X).reshape(3, -1, xi.size, 2)


fig = plt.figure(figsize=(9, 3.4), layout="constrained")
for n, (name, beam) in enumerate(beams.items()):
    ax = fig.add_subplot(1, 3, n + 1, projection="3d")
    for face in beam_faces(beam):
        for element in range(face.shape[1]):
            ax.plot_surface(*face[:, element], color="0.8", edgecolor="0.5", lw=0.2)
    draw_arrows(ax, beam.e0, 0.2)
    ax.set_title(f"{name} beam")
    ax.set_aspect("equal")
    ax.set_axis_off()  # equal axes: the beam's thickness would crowd the ticks
plt.show()

grid = np.array([[u, v, 0.0] for u in np.linspace(0.0, 1.0, 11)
                 for v in np.linspace(0.0, 1.0, 11)]).T
fig = plt.figure(figsize=(9, 3.6), layout="constrained")
for n, (name, plate) in enumerate(plates.items()):
    ax = fig.add_subplot(1, 3, n + 1, projection="3d")
    surface = plate.positions(plate.e0, grid).reshape(3, -1, 11, 11)
    for element in range(surface.shape[1]):
        ax.plot_surface(*surface[:, element], color="0.85", edgecolor="0.5", lw=0.3)
    draw_arrows(ax, plate.e0, 0.3)
    ax.set_title(f"{name} plate")
    ax.set_aspect("equal")
    ax.set_axis_off()
plt.show()

# %%
# What the builders guarantee
# ---------------------------
# The cylinder's and the sphere's nodal vectors are the exact point, partial derivatives and
# unit normal of the surface; the element interpolates them with cubic Hermite functions, so
# the reference is the interpolant. Its radius and mid-surface area converge as h^4 and its
# thickness as h^2 (``tests/test_surfaces.py``). A sphere in latitude and longitude
# (``ancf_fem.model.surfaces.sphere``, ``hemisphere``) needs a hole at the pole: there
# r_x1 = 0 and det J0 = 0.
