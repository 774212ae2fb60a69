"""Boundary conditions and thermal expansion: Fig. 2 of Shabana (2023) with planar 2232 beams.

Seed sec. 5.10, Fig. 2: a rectangular structure of planar fully parameterized
ANCF beam elements, heated uniformly, expands into a tapered shape when its
first end is fully clamped, and keeps its rectangular shape when only the
position of that end is held. Here the rectangle is L x H = 1 x 0.25 (section
height H in the plane, thickness 0.01), steel-like E = 2.1e11, nu = 0.3 and
nu = 0, heated by dT = 500 K with alpha_T = 1.2e-5: theta = alpha_T dT = 6e-3.
The model is the default :class:`~ancf_fem.PlanarBeam` (ECM law, nodal
transverse rule).

Thermal strain: the laws take the mechanical strain E_m = E - theta I, a
Green-Lagrange eigenstrain, so a free body stretches by
lambda = sqrt(1 + 2 theta) = 1.0059822 in every direction, not by
1 + theta (the linear thermal strain): lambda - (1 + theta) = -theta^2 / 2 +
O(theta^3) = -1.8e-5.

Two supports of node 0 (x = 0), each solved by ``solve_static`` from e0 with
no external load (the load is the internal force of the thermal strain; the
solver's force scale is then ||f_int(e0)|| on the free coordinates):

* clamped: r, r_x1, r_x2 fixed. The end section keeps its width h |r_x2| = h
  and its axial stretch 1; away from it the structure widens to the free
  stretch lambda h. Width ratios w(x) / h are sampled along the beam (16
  points per element, w = |r(x, h/2) - r(x, -h/2)|, the width of the section
  at x), with the 99 % recovery length: the first x at which
  (w / h - 1) / (lambda - 1) reaches 0.99.
* held: r fixed and r_x1.y (which removes the rigid rotation about z); r_x1.x
  and r_x2 free. The free stretch e = lambda e0 satisfies these supports and
  is stress free, so it is the solution: every width lambda h, length
  lambda L, zero internal force and strain energy, for any mesh.

Measured (``python demos/thermal_expansion.py``, full mode, 2 to 128
elements): the held case is lambda e0 to 2e-14 (node widths to 2e-16), its
internal force 5e-14 to 1e-11 of the thermal force at e0, its strain energy
below 1e-24 of U(e0), in 4 Newton iterations. The clamped case is a
boundary layer whose shape depends on the mesh until the elements are
shorter than it: on 2 elements the width rises linearly over the whole
first element (0.5 L, the tapered shape of Fig. 2), the free end reaching
lambda to 1.5e-4 of lambda - 1; from about 32 elements on the profile
converges to w / h - 1 = (lambda - 1)(1 - exp(-x / l)) with l = 0.041 L
(nu = 0.3) and 0.047 L (nu = 0), the shear-lag length h sqrt(k G / (12 E))
of the model (k the Timoshenko factor: a width gradient w' is resisted only
by the shear strain 2 E12 = x2 w w'), so the 99 % recovery length falls
from one element length on coarse meshes to ln(100) l = 0.19 L (0.21 L at
nu = 0). The clamped structure is longer than lambda L by about
nu theta l (the transverse compression of the layer stretches it through
Poisson's ratio), less an O(le) shortening from the clamped r_x1 (the axial
stretch 1 at node 0) that vanishes as the mesh is refined.

Run ``python demos/thermal_expansion.py`` to print the tables and save
``thermal_expansion.png`` (initial, clamped and held outlines with the
displacements magnified, as in Fig. 2, and the clamped width profiles).
"""

import time
from pathlib import Path

import numpy as np
from skfem import MeshLine1

from ancf_fem import (Material, PlanarBeam, PlanarSection, RectangularSection,
                      straight_planar_beam)
from ancf_fem.model.system.supports import clamp, clamp_position, free_coordinates
from ancf_fem.solvers.static import solve_static

LENGTH, HEIGHT = 1.0, 0.25
SECTION = RectangularSection(HEIGHT, 0.01)  # height in the plane, thickness 0.01
YOUNG, DENSITY, ALPHA, HEATING = 2.1e11, 7850.0, 1.2e-5, 500.0
THETA = ALPHA * HEATING
STRETCH = np.sqrt(1 + 2 * THETA)  # free stretch of the Green-Lagrange eigenstrain
CASES = ("clamped", "held")
#: x / L at which the clamped width profiles are tabulated.
STATIONS = (0.0, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0)
#: Fraction of the free widening lambda - 1 that defines the recovery length.
RECOVERY = 0.99
SAMPLES_PER_ELEMENT = 16
#: solve_static's relative increment tolerance (its default), passed explicitly: the held
#: case's distance to the free stretch is bounded by the last Newton increment.
INCREMENT_TOL = 1e-10
#: Displacement magnification of the plotted outlines (the strains are 6e-3).
MAGNIFICATION = 50
FULL = {"meshes": (2, 4, 8, 16, 32, 64, 128), "poisson": (0.3, 0.0)}
QUICK = {"meshes": (2, 4, 8), "poisson": (0.3, 0.0)}


def build(n_elements, nu):
    """The heated straight beam of ``n_elements`` elements along +x."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    material = Material(E=YOUNG, nu=nu, rho=DENSITY, thermal_expansion=ALPHA)
    beam = PlanarBeam(mesh, straight_planar_beam(mesh), SECTION, material)
    beam.set_temperature_change(HEATING)
    return beam


def supports(beam, case):
    """Fixed DOFs of node 0: all of them (clamped), or r and r_x1.y (held)."""
    if case == "clamped":
        return clamp(beam, 0)
    rotation = beam.basis.get_dofs(nodes=np.array([0])).all(["u_x1^2"])  # r_x1.y
    return np.union1d(clamp_position(beam, 0), rotation)


def outline(beam, e):
    """Reference x and the points (2, n) of the edges x2 = -h/2 and +h/2, ordered along the beam."""
    xi = np.linspace(0.0, 1.0, SAMPLES_PER_ELEMENT + 1)
    edges = []
    for x2 in (-HEIGHT / 2, HEIGHT / 2):
        X = np.vstack([xi, np.full_like(xi, x2)])
        edges.append((beam.positions(beam.e0, X)[0].ravel(),
                      beam.positions(e, X).reshape(2, -1)))
    x, order = edges[0][0], np.argsort(edges[0][0], kind="stable")
    return x[order], edges[0][1][:, order], edges[1][1][:, order]


def recovery_length(x, recovered):
    """First x where ``recovered`` reaches RECOVERY (linear between samples); nan if never."""
    above = np.flatnonzero(recovered >= RECOVERY)
    if above.size == 0:
        return float("nan")
    k = above[0]
    if k == 0:
        return float(x[0])
    return float(np.interp(RECOVERY, recovered[k - 1:k + 1], x[k - 1:k + 1]))


def solve(n_elements, nu, case):
    """Solve one case; returns its row of numbers and its outline (x, lower edge, upper edge)."""
    beam = build(n_elements, nu)
    free = free_coordinates(beam, supports(beam, case))
    f_start = beam.internal_force(beam.e0)
    start = time.perf_counter()
    result = solve_static(beam.internal_force_and_tangent, beam.e0, free, np.zeros(beam.n_dofs),
                          increment_tol=INCREMENT_TOL)
    seconds = time.perf_counter() - start
    e = result.e
    nodes = e.reshape(beam.n_nodes, len(beam.nodal_vectors), beam.dim)  # [node, r/r_x1/r_x2, xy]
    order = np.argsort(beam.mesh.p[0])
    widths = np.linalg.norm(nodes[order, 2], axis=1)  # w / h = |r_x2| at the nodes
    x, lower, upper = outline(beam, e)
    width = np.linalg.norm(upper - lower, axis=0) / HEIGHT
    recovered = (width - 1) / (STRETCH - 1)
    row = {
        "case": case, "nu": nu, "elements": n_elements,
        "clamp_width": float(widths[0]), "node1_width": float(widths[1]),
        "free_end_width": float(widths[-1]),
        "length": float((nodes[order[-1], 0, 0] - nodes[order[0], 0, 0]) / LENGTH),
        "node_width_error": float(np.abs(widths - STRETCH).max()),
        "state_error": float(np.abs(e - STRETCH * beam.e0).max()),
        "newton_bound": INCREMENT_TOL * float(np.linalg.norm(e[free])),
        "force_ratio": float(np.linalg.norm(beam.internal_force(e)) / np.linalg.norm(f_start)),
        "energy_ratio": float(beam.strain_energy(e) / beam.strain_energy(beam.e0)),
        "lateral": float(np.abs(nodes[:, 0, 1]).max() / LENGTH),
        "stations": [float(np.interp(s * LENGTH, x, width)) for s in STATIONS],
        "recovery_length": recovery_length(x, recovered) / LENGTH,
        "newton_iterations": result.total_iterations, "seconds": seconds,
    }
    return row, (x, lower, upper)


def main(quick=False, output_dir=None):
    """Solve both supports for each Poisson ratio and mesh; returns a dict.

    Keys: ``rows`` (one per case, nu, elements: ``clamp_width``,
    ``node1_width``, ``free_end_width`` = |r_x2| = w / h at node 0, node 1 and
    the free end; ``length`` / L; ``node_width_error`` = max |w / h - lambda|
    and ``state_error`` = max |e - lambda e0| (the held case's distance to the
    free stretch); ``newton_bound`` = INCREMENT_TOL ||e_free||, the bound of
    solve_static's increment test; ``force_ratio`` = ||f_int(e)|| /
    ||f_int(e0)|| and ``energy_ratio`` = U(e) / U(e0); ``lateral`` =
    max |r_y| / L (zero by symmetry); ``stations``: w / h at x / L =
    STATIONS; ``recovery_length`` / L (0 when held: recovered everywhere);
    Newton iterations and seconds), ``stretch`` lambda, ``theta``,
    ``linear_stretch`` 1 + theta, ``shear_lag_length`` {nu: h sqrt(k G /
    (12 E)) / L}, ``stations``. ``quick`` runs 2, 4 and 8 elements.
    """
    settings = QUICK if quick else FULL
    rows, shapes = [], {}
    for nu in settings["poisson"]:
        for n in settings["meshes"]:
            for case in CASES:
                row, shape = solve(n, nu, case)
                rows.append(row)
                shapes[(case, nu, n)] = shape
    lag = {nu: HEIGHT * np.sqrt(PlanarSection(SECTION).shear_factor(nu) / (24 * (1 + nu)))
           / LENGTH for nu in settings["poisson"]}  # h sqrt(k G / (12 E)), G = E / (2 (1 + nu))
    if output_dir is not None:
        plot(shapes, rows, settings, Path(output_dir) / "thermal_expansion.png")
    return {"rows": rows, "stretch": float(STRETCH), "theta": THETA,
            "linear_stretch": 1 + THETA, "shear_lag_length": lag, "stations": STATIONS}


def plot(shapes, rows, settings, path):
    """Outlines as in Fig. 2 of Shabana (2023) (coarsest and finest mesh, first nu) and the widths."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    nu = settings["poisson"][0]
    meshes = (settings["meshes"][0], settings["meshes"][-1])
    figure = plt.figure(figsize=(14, 6))
    grid = figure.add_gridspec(2, 2, width_ratios=(3, 2))
    axes = [figure.add_subplot(grid[0, 0]), figure.add_subplot(grid[1, 0]),
            figure.add_subplot(grid[:, 1])]
    for ax, n in zip(axes, meshes):
        x, _, _ = shapes[("held", nu, n)]
        ax.plot([0, LENGTH, LENGTH, 0, 0], HEIGHT * np.array([-0.5, -0.5, 0.5, 0.5, -0.5]),
                "k:", lw=1, label="initial")
        for case, style in (("clamped", "-"), ("held", "--")):
            _, lower, upper = shapes[(case, nu, n)]
            reference = [np.vstack([x, np.full_like(x, y)]) for y in (-HEIGHT / 2, HEIGHT / 2)]
            lower, upper = (ref + MAGNIFICATION * (edge - ref)
                            for ref, edge in zip(reference, (lower, upper)))
            ring = np.hstack([lower, upper[:, ::-1], lower[:, :1]])
            ax.plot(ring[0], ring[1], style, lw=1.2, label=f"{case} under thermal load")
        ax.set(title=f"{n} elements, nu = {nu:g}, displacements x {MAGNIFICATION}",
               xlabel="x", ylabel="y", aspect="equal")
        ax.legend(fontsize="small", loc="center", ncol=3)
    for row in rows:
        if row["case"] == "clamped" and row["nu"] == nu:
            x, lower, upper = shapes[("clamped", nu, row["elements"])]
            axes[2].plot(x, np.linalg.norm(upper - lower, axis=0) / HEIGHT,
                         label=f"{row['elements']} elements")
    axes[2].axhline(STRETCH, color="k", ls=":", lw=1, label="free stretch lambda")
    axes[2].set(title=f"clamped: width / h along the beam (nu = {nu:g})", xlabel="x",
                xlim=(0, 0.5 * LENGTH))
    axes[2].legend(fontsize="small")
    figure.tight_layout()
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(out):
    lam, theta = out["stretch"], out["theta"]
    print(f"theta = alpha_T dT = {theta:g}: free stretch lambda = sqrt(1 + 2 theta) = {lam:.9f}, "
          f"linear 1 + theta = {out['linear_stretch']:.9f} (difference {lam - 1 - theta:.3e}, "
          f"-theta^2/2 = {-theta**2 / 2:.3e})")
    print("shear-lag length h sqrt(k G / (12 E)) / L: "
          + ", ".join(f"{value:.4f} (nu = {nu:g})"
                      for nu, value in out["shear_lag_length"].items()))
    print("\nheld (r and r_x1.y of node 0): the free stretch lambda e0")
    print(f"{'nu':>4} {'elements':>8} {'max|w/h-lam|':>13} {'max|e-lam e0|':>14} "
          f"{'bound':>8} {'L/L0-lam':>10} {'|f|/|f(e0)|':>12} {'U/U(e0)':>9} {'newton':>6}")
    for row in out["rows"]:
        if row["case"] == "held":
            print(f"{row['nu']:4g} {row['elements']:8d} {row['node_width_error']:13.1e} "
                  f"{row['state_error']:14.1e} {row['newton_bound']:8.1e} "
                  f"{row['length'] - lam:10.1e} {row['force_ratio']:12.1e} "
                  f"{row['energy_ratio']:9.1e} {row['newton_iterations']:6d}")
    print("\nclamped (r, r_x1, r_x2 of node 0): (w/h - 1) / (lambda - 1) at x/L = "
          + ", ".join(f"{s:g}" for s in out["stations"]))
    print(f"{'nu':>4} {'elements':>8} {'w0/h':>6} {'w_end/h':>12} "
          + " ".join(f"{s:>6g}" for s in out["stations"])
          + f" {'99% at x/L':>10} {'(L/L0-lam)/theta':>16} {'newton':>6} {'seconds':>7}")
    for row in out["rows"]:
        if row["case"] == "clamped":
            recovered = [(w - 1) / (lam - 1) for w in row["stations"]]
            print(f"{row['nu']:4g} {row['elements']:8d} {row['clamp_width']:6.4f} "
                  f"{row['free_end_width']:12.9f} " + " ".join(f"{r:6.4f}" for r in recovered)
                  + f" {row['recovery_length']:10.4f} {(row['length'] - lam) / theta:16.2e} "
                  f"{row['newton_iterations']:6d} {row['seconds']:7.3f}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote thermal_expansion.png")
