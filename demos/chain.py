"""A chain of flexible links joined by spatial revolute joints, eliminated before the run.

Seed sec. 6.3: the pin joints of a chain (the tracked vehicle of its Fig. 3)
are linear in the ANCF coordinates, Shabana (2023), eq. 9, r^a = r^b and equal gradients
along the joint axis, so they can be eliminated before the run, e = T q,
instead of being kept with Lagrange multipliers. This demo builds the same
chain both ways, integrates both over the same steps and compares the cost
and the motion.

Data (chosen here, not a benchmark): N steel links (E = 2.1e11 Pa, nu = 0.3,
rho = 7850 kg/m^3), each 0.25 m long with a rectangular 12 mm x 6 mm section
(12 mm in the plane of motion, the section axis x2 = +y; 0.141 kg, first
free-free bending frequency 6.4e3 rad/s), each a :class:`~ancf_fem.Beam` of two
3243 elements (default model: ECM, nodal transverse strains). Link k lies
along +x from (k L, 0, 0); a revolute joint with axis z joins the last node of
link k to node 0 of link k + 1, and link 0 is hinged to the ground at the
origin (same joint, the axis keeps its direction). Released at rest from the
horizontal under gravity 9.81 m/s^2 along -y, the chain swings in the x-y
plane and whips as it straightens below the hinge.

Coordinates: 12 per node, 3 nodes per link, so 36 N; each revolute joint has
six rows, N joints, so eliminating them leaves 30 N independent coordinates
and no multipliers, while keeping them gives 36 N coordinates and 6 N
multiplier rows. Both runs solve the same discrete equations (the joints are
scleronomic and linear, so e = T q maps the generalized-alpha relations of q
onto those of e exactly), so their motions differ only by the Newton
tolerance (``tol`` = 1e-10 relative per step).

Integration: generalized-alpha, rho_inf = 0.8, h = 2.5e-3 s (with 12 links and
h = 5e-3 s a Newton iteration fails at t = 1.17 s, where the free end whips).
Measured (full mode: 12 links, 3 m, over 1 s, 400 steps, repeats alternating
between the variants, median of 3): 432 coordinates, 360 independent ones
after eliminating the 72 joint rows, against 432 coordinates and 72
multiplier rows kept; the same 1321 Newton iterations; 0.0072 s per step
eliminated and 0.0079 s per step with multipliers (x 1.11; about 21 s for
the demo). Both variants run the compiled step loop (the multipliers on the
saddle matrix, by band LU); before it 0.0095 and 0.0117 s, and with the
numpy fast path before the compiled kernels 0.0384 and 0.0405 s. The
internal forces of the 12 links are one batch, one kernel call per elastic
term (:mod:`ancf_fem.model.assembly.system`), which both variants pay alike
and which is most of the step; the multipliers add the constraint values of
the kept rows and a larger saddle-point factorization. The node positions of
the two runs differ by at most 1.0e-14 m (3.4e-15 of the chain length), far
below the Newton tolerance. The joints hold exactly when
eliminated (measured 0: the dependent coordinates are copies) and to 7e-27 m
with multipliers (linear rows: one Newton iteration solves them). rho_inf = 0.8 dissipates 1.1e-3 of
m g L / 2 over the run, in the whip. The quick mode (3 links, 0.1 s) measures
108 -> 90 coordinates and a difference of 1.5e-15 m.

Run ``python demos/chain.py`` to print the table and save ``chain.png``
(snapshots of the chain, both runs overlaid, and the tip trajectory).
"""

import time
from pathlib import Path

import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.solvers import Scheme, integrate

LINK_LENGTH = 0.25
ELEMENTS_PER_LINK = 2
SECTION = RectangularSection(height=0.012, width=0.006)  # height in the plane of motion
MATERIAL = Material(E=2.1e11, nu=0.3, rho=7850.0)
GRAVITY = 9.81
AXIS = (0.0, 0.0, 1.0)
RHO_INF = 0.8
FULL = {"n_links": 12, "h": 2.5e-3, "t_end": 1.0, "repeats": 3}
#: Quick mode: 3 links over 0.1 s (40 steps), one run of each.
QUICK = {"n_links": 3, "h": 2.5e-3, "t_end": 0.1, "repeats": 1}
#: Snapshots of the chain drawn in ``chain.png``.
SNAPSHOTS = 6


def build(n_links, eliminate=True):
    """(links, reduced system) of the chain; ``eliminate=False`` keeps the joints (multipliers)."""
    system = System(gravity=(0.0, -GRAVITY, 0.0))
    links = []
    for k in range(n_links):
        mesh = MeshLine1.init_tensor(np.linspace(0.0, LINK_LENGTH, ELEMENTS_PER_LINK + 1))
        e0 = straight_beam(mesh, origin=(k * LINK_LENGTH, 0.0, 0.0), section_axis=(0.0, 1.0, 0.0))
        links.append(system.add(Beam(mesh, e0, SECTION, MATERIAL)))
    system.revolute((links[0], 0), (0.0, 0.0, 0.0), AXIS, name="hinge", eliminate=eliminate)
    for k, (link, following) in enumerate(zip(links, links[1:])):
        system.revolute((link, -1), (following, 0), AXIS, name=f"pin {k + 1}",
                        eliminate=eliminate)
    return links, system.reduce()


def node_positions(links, reduced, result):
    """Node positions (n_stored, n_links, nodes per link, 3) of the stored states."""
    blocks = [reduced.system.block(link) for link in links]
    out = []
    for t, q in zip(result.t, result.q):
        e = reduced.coordinates(q, t)
        out.append([e[block].reshape(-1, 12)[:, :3] for block in blocks])
    return np.array(out)


def joint_gap(positions):
    """max |r_a - r_b| over the joints and the stored states (the hinge against the origin)."""
    pins = np.linalg.norm(positions[:, :-1, -1] - positions[:, 1:, 0], axis=-1)
    hinge = np.linalg.norm(positions[:, 0, 0], axis=-1)
    return float(max(pins.max(initial=0.0), hinge.max()))


def chain_mass(n_links):
    """Mass of the chain (kg)."""
    return n_links * MATERIAL.rho * SECTION.area * LINK_LENGTH


def simulate(n_links, h, t_end, eliminate):
    """Integrate the chain from rest at the horizontal; returns a dict of the run.

    Keys: ``t``, ``positions`` (:func:`node_positions`), the coordinate counts
    of ``reduced.report``, ``seconds``, ``seconds_per_step``,
    ``newton_iterations``, ``joint_gap`` and ``energy_error`` (max |E(t) - E(0)|
    relative to m g L_chain / 2, the energy released by a rigid chain swinging
    down to the vertical: rho_inf < 1 dissipates).
    """
    links, reduced = build(n_links, eliminate)
    start = time.perf_counter()
    result = integrate(reduced, *reduced.initial_state(), t_end, h,
                       scheme=Scheme.generalized_alpha(RHO_INF), progress=False)
    seconds = time.perf_counter() - start
    if not result.success:
        raise RuntimeError(f"chain of {n_links} links, h = {h:g}: {result.message}")
    positions = node_positions(links, reduced, result)
    energy = sum(result.energies.values())
    scale = chain_mass(n_links) * GRAVITY * n_links * LINK_LENGTH / 2
    return {"t": result.t, "positions": positions,
            **{key: reduced.report[key] for key in ("coordinates", "independent_coordinates",
                                                    "multiplier_rows")},
            "seconds": seconds, "steps": len(result.t) - 1,
            "seconds_per_step": seconds / (len(result.t) - 1),
            "newton_iterations": result.newton_iterations, "joint_gap": joint_gap(positions),
            "energy_error": float(np.abs(energy - energy[0]).max() / scale)}


def main(quick=False, output_dir=None):
    """Run the chain with its joints eliminated and kept with multipliers; returns a dict.

    Keys: ``eliminated`` and ``multipliers`` (the :func:`simulate` dicts of the
    last repeat, with ``seconds_per_step`` replaced by the median over the
    repeats), ``difference`` (max |r_eliminated - r_multipliers| over all
    nodes and stored states, m), ``relative_difference`` (over the chain
    length), ``speedup`` (seconds per step with multipliers / eliminated),
    ``tip`` (tip trajectory (n_stored, 3) of the eliminated run), ``t`` and
    the settings. The repeats alternate between the two variants.
    ``quick``: 3 links over 0.1 s, one run each. With ``output_dir`` the plot
    is written there.
    """
    settings = QUICK if quick else FULL
    n_links, h, t_end = settings["n_links"], settings["h"], settings["t_end"]
    timings = {True: [], False: []}
    for _ in range(settings["repeats"]):
        runs = {eliminate: simulate(n_links, h, t_end, eliminate) for eliminate in (True, False)}
        for eliminate, run in runs.items():
            timings[eliminate].append(run["seconds_per_step"])
    for eliminate, run in runs.items():
        run["seconds_per_step"] = float(np.median(timings[eliminate]))
    eliminated, multipliers = runs[True], runs[False]
    difference = float(np.abs(eliminated["positions"] - multipliers["positions"]).max())
    out = {"eliminated": eliminated, "multipliers": multipliers, "difference": difference,
           "relative_difference": difference / (n_links * LINK_LENGTH),
           "speedup": multipliers["seconds_per_step"] / eliminated["seconds_per_step"],
           "tip": eliminated["positions"][:, -1, -1], "t": eliminated["t"], **settings}
    if output_dir is not None:
        plot(out, Path(output_dir) / "chain.png")
    return out


def plot(out, path):
    """Snapshots of the chain (eliminated: solid, multipliers: dashed) and the tip trajectory."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(8, 6.5))
    t = out["t"]
    axes.plot(out["tip"][:, 0], out["tip"][:, 1], color="0.6", lw=0.8, label="tip trajectory")
    for k, index in enumerate(np.linspace(0, t.size - 1, SNAPSHOTS).astype(int)):
        color = plt.cm.viridis(k / (SNAPSHOTS - 1))
        for name, style in (("eliminated", "o-"), ("multipliers", "x--")):
            shape = out[name]["positions"][index].reshape(-1, 3)
            axes.plot(shape[:, 0], shape[:, 1], style, color=color, ms=3, lw=1,
                      label=f"t = {t[index]:.2f} s" if name == "eliminated" else None)
    axes.plot([0.0], [0.0], "k^", ms=9)
    axes.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", adjustable="datalim",
             title=f"chain of {out['n_links']} links: joints eliminated (solid) and with "
                   f"multipliers (dashed)\nlargest difference of the node positions "
                   f"{out['difference']:.1e} m")
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(out):
    print(f"{out['n_links']} links x {ELEMENTS_PER_LINK} elements, {out['n_links']} revolute "
          f"joints; h = {out['h']:g} s, rho_inf = {RHO_INF:g}, t_end = {out['t_end']:g} s, "
          f"seconds per step: median of {out['repeats']}")
    print(f"{'joints':>12} {'coordinates':>11} {'independent':>11} {'multipliers':>11} "
          f"{'s/step':>9} {'newton':>7} {'joint gap [m]':>13} {'energy err':>10}")
    for name in ("eliminated", "multipliers"):
        run = out[name]
        print(f"{name:>12} {run['coordinates']:11d} {run['independent_coordinates']:11d} "
              f"{run['multiplier_rows']:11d} {run['seconds_per_step']:9.4f} "
              f"{run['newton_iterations']:7d} {run['joint_gap']:13.2e} {run['energy_error']:10.2e}")
    print(f"multipliers / eliminated, seconds per step: {out['speedup']:.2f}; largest difference "
          f"of the node positions {out['difference']:.2e} m ({out['relative_difference']:.1e} "
          f"of the chain length); tip at t_end {np.array2string(out['tip'][-1], precision=4)}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote chain.png")
