"""Inverse dynamics of motion and shape control (Shabana (2023), sec. 5.11, Shabana (2023), eqs. 10-11) and its round trip.

A soft arm on a frictionless horizontal table: a beam L = 1 m with a square
section 0.02 x 0.02 m, E = 1e8 Pa, nu = 0, rho = 1000 kg/m^3 (default
model: ECM, nodal transverse strains), along +x from the origin, section
axis x2 = +y. The table is a planar guide, eliminated before the run: at
every node r.z, r_x1.z, r_x2.z, r_x3.x and r_x3.y stay zero (the section
may still change its thickness). Gravity acts normal to the table and is
carried by it, so it is left out.

Motion and shape are prescribed by rheonomic constraints on the nodal
coordinates (Shabana (2023), eq. 10), kept with Lagrange multipliers: the root node (all
12 coordinates) translates by (0.3, 0.2, 0) m and turns by 45 degrees
about z, and the three gradients of the tip node turn by 45 + 90 degrees,
which bends the arm by 90 degrees; the tip position is free. Both follow
the cycloidal ramp s(t) = t/T - sin(2 pi t/T)/(2 pi) over T = 1 s (s, s'
and s'' vanish at t = 0, so the prescribed motion starts from rest and
the start state e0, e0' = 0 is consistent) and are held after it. Nodal
vectors are turned by rotation matrices, so the prescribed gradients stay
orthonormal: the constraints prescribe motion and orientation, and the
shape through the tip orientation.

Inverse run: generalized-alpha (rho_inf = 0.8) with every step stored.
The actuation forces are Q_a = -C_sq^T lambda_s (Shabana (2023), eq. 11) per constraint
(:func:`~ancf_fem.model.system.inverse_dynamics.actuation_forces`); the demo also
reports the force on the root position and the moments sum_k r_xk x Q_k of
the gradient forces at the root and tip (the virtual work of a rotation
dtheta of a node is dtheta . sum_k r_xk x Q_k).

Forward run: the same beam on the table without the prescriptions, loaded
by the tabulated actuation forces
(:class:`~ancf_fem.model.system.inverse_dynamics.TabulatedLoad`), same scheme,
steps and start state. It solves, step by step, the equations that the
inverse states satisfy (the loads are evaluated at t_{n+1}), so it
reproduces the motion to the Newton tolerance. Errors are the largest
coordinate differences over the run, positions relative to L and the
(unit) gradients as they are; the tracking error is that of the forward
run against the prescribed trajectories b(t).

The bound: each Newton solve stops after an increment below tol max|q|
(tol = 1e-10, max|q| = L = 1 m), and a contracting Newton iteration is then
within that increment of its step's solution; both runs solve the same step
equations, so per step they part by at most 2 tol L in the positions, with
the velocity error gamma / (beta h) times it that the Newmark relations
attach, which the free rigid-body modes of the forward run turn into drift
over the remaining steps: sum_n 2 tol L (1 + gamma (N - n) / beta) =
2 tol L (N + gamma N (N - 1) / (2 beta)), 7.1e-7 L for the N = 60 steps of
the quick mode and 3.2e-5 L for the 400 of the full one (the open-loop
growth below multiplies it by at most the measured 2.2). Newton's last step
converges quadratically, so the measured errors are at round-off, below
tol L itself.

The forward run is open loop: nothing corrects its errors, and the table
leaves it free to translate and turn in the plane. Since the ANCF mass
matrix is constant, a perturbation obeys M de'' + K(e(t)) de = 0 without
gyroscopic terms, so a negative eigenvalue lambda_min of (K, M) along the
trajectory makes it grow at the frozen-time rate sqrt(-lambda_min): the
dead actuation loads act on a free body. On the table that rate is at most
3.0 /s and occurs only briefly: a start turned by 1e-6 rad leaves a
difference of at most 2.2 times the perturbation (0.98 at t_end in the
quick mode, 0.58 after 2 s). Without the table the same loads reproduce the
same planar motion in exact arithmetic (the reactions of the table vanish
by symmetry), but the free beam is unstable in twist: its sections turn
about the beam axis against their tiny rotary inertia rho I_p, at
frozen-time rates up to 3.4e2 /s (4 elements) and 2.1e2 /s (8 elements).
That run amplifies round-off at a measured 2.4e2 /s (quick) and 1.1e2 /s
(full), leaves the inverse motion by 1e-6 L at t = 0.38 s and 0.455 s, and
its Newton iteration fails at 0.42 s and 0.61 s. Dead actuation forces thus
reproduce a motion only while the plant is stable along it; beyond that a
controller has to feed back. The Poisson ratio is 0 on purpose: with
nu = 0.3 the prescribed orthonormal gradients also hold the root and tip
sections against their Poisson contraction, and those section forces, dead
in the forward run, raise the frozen-time rate on the table to 42 /s; the
round trip then misses by 4.3e-7 L (4 elements, h = 0.01 s, 1.2 s).

Measured (quick: 4 elements, h = 0.02 s, 1.2 s; full: 8 elements,
h = 0.005 s, 2 s): round-trip error 1.6e-14 L (full 4.9e-14 L), tracking
error the same (the inverse run holds its linear constraints exactly: max
|A e - b| = 0); actuation: root force up to 4.4 N, root moment 3.6 N m (full
3.7), tip moment 2.8 N m (full 2.9). After the ramp the arm keeps vibrating
(nothing damps its lowest modes, period about 0.6 s), and the tip moment
oscillates about its mean over the hold, 2.07 N m in the full run (2.52
over the 0.2 s of the quick one), which is the static moment of the
90-degree bend, EI (pi / 2) / L = 2.09 N m. Both runs take 3 Newton
iterations per step, about 1.5 s per run in the quick mode and 8 s in the
full one (two cores shared with other work).

Run ``python demos/inverse_dynamics.py`` to print the table and save
``inverse_dynamics.png`` (beam shapes, controlled trajectories, actuation
forces and error histories).
"""

import time
from pathlib import Path

import numpy as np
import scipy.linalg
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.model.system.supports import clamp
from ancf_fem.model.system.inverse_dynamics import TabulatedLoad, actuation_forces
from ancf_fem.model.system.rigid_modes import skew
from ancf_fem.solvers import Scheme, integrate

LENGTH = 1.0
SECTION = RectangularSection(height=0.02, width=0.02)
MATERIAL = Material(E=1e8, nu=0.0, rho=1000.0)
RAMP_TIME = 1.0
ROOT_TRAVEL = np.array([0.3, 0.2, 0.0])
ROOT_TURN = np.pi / 4
TIP_BEND = np.pi / 2
AXIS = np.array([0.0, 0.0, 1.0])
#: Moment that holds the held arm bent by TIP_BEND statically: a circular arc, EI TIP_BEND / L.
BEND_MOMENT = MATERIAL.E * SECTION.second_moments[1] * TIP_BEND / LENGTH  # about x3 = z
#: Out-of-plane coordinates of a node held by the table: r.z, r_x1.z, r_x2.z, r_x3.x, r_x3.y.
TABLE_DOFS = np.array([2, 5, 8, 9, 10])
RHO_INF = 0.8
TOL = 1e-10
#: Rigid rotation of the start state for the perturbed forward run (rad).
PERTURBATION = 1e-6
#: Departure (relative to L) that marks when the forward run without the table leaves the motion.
DEPARTURE = 1e-6
QUICK = {"n_elements": 4, "h": 0.02, "t_end": 1.2}
FULL = {"n_elements": 8, "h": 0.005, "t_end": 2.0}


def ramp(t):
    """Cycloidal ramp (s, s', s'') from 0 to 1 over RAMP_TIME: s' = s'' = 0 at both ends."""
    if t >= RAMP_TIME:
        return 1.0, 0.0, 0.0
    phase = 2 * np.pi * t / RAMP_TIME
    return (t / RAMP_TIME - np.sin(phase) / (2 * np.pi), (1 - np.cos(phase)) / RAMP_TIME,
            2 * np.pi * np.sin(phase) / RAMP_TIME**2)


def rotation(angle):
    """Rotation matrix by ``angle`` about z."""
    W = skew(AXIS)
    return np.eye(3) + np.sin(angle) * W + (1 - np.cos(angle)) * W @ W


def nodal_motion(reference, turn, travel=None):
    """``motion(t) -> (x, x', x'')`` of nodal vectors turned by R(turn s(t)) about z.

    ``reference`` (k, 3) are the gradients of a node at t = 0; with
    ``travel`` the node's position r = travel s(t) comes first. With
    theta = turn s: d(R g)/dt = theta' W R g, d^2(R g)/dt^2 = (theta'' W +
    theta'^2 W W) R g, W the cross-product matrix of the axis.
    """
    W = skew(AXIS)

    def motion(t):
        s, rate, acceleration = ramp(t)
        R = rotation(turn * s)
        vectors = [reference @ R.T, turn * rate * reference @ (W @ R).T,
                   reference @ ((turn * acceleration * W + (turn * rate) ** 2 * W @ W) @ R).T]
        if travel is not None:
            vectors = [np.vstack([travel * value, v]) for value, v in zip((s, rate, acceleration),
                                                                         vectors)]
        return tuple(v.ravel() for v in vectors)
    return motion


def build(n_elements, controlled=True, table=True):
    """(beam, system): the arm with the prescribed motion kept with multipliers (``controlled``).

    The prescriptions are named "root" (node 0: r and the three gradients)
    and "tip" (the three gradients of the last node); ``table`` adds the
    planar guide (eliminated).
    """
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)), SECTION, MATERIAL)
    system = System()
    system.add(beam)
    if table:
        system.fix(beam, (12 * np.arange(beam.n_nodes)[:, None] + TABLE_DOFS).ravel(),
                   name="table")
    if controlled:
        root, tip = clamp(beam, 0), clamp(beam, -1)[3:]
        system.prescribe(beam, root, nodal_motion(beam.e0[root[3:]].reshape(3, 3), ROOT_TURN,
                                                  ROOT_TRAVEL), name="root", eliminate=False)
        system.prescribe(beam, tip, nodal_motion(beam.e0[tip].reshape(3, 3),
                                                 ROOT_TURN + TIP_BEND), name="tip", eliminate=False)
    return beam, system


def coordinate_scales(beam):
    """L for the position coordinates, 1 for the (unit) gradients: errors are relative to these."""
    scales = np.ones(beam.n_dofs)
    scales[(12 * np.arange(beam.n_nodes)[:, None] + np.arange(3)).ravel()] = LENGTH
    return scales


def run(reduced, h, t_end, e=None):
    """Generalized-alpha from rest at ``e`` (default e0), every step stored; (result, seconds)."""
    start = time.perf_counter()
    result = integrate(reduced, *reduced.initial_state(e), t_end, h,
                       scheme=Scheme.generalized_alpha(RHO_INF), tol=TOL, progress=False)
    return result, time.perf_counter() - start


def full_coordinates(reduced, result):
    """The coordinates e (n_stored, N) of the stored states."""
    return np.array([reduced.coordinates(q, t) for t, q in zip(result.t, result.q)])


def deviation(a, b, scales):
    """max over the coordinates of |a - b| / scales, per stored state (the shorter run's length)."""
    n = min(len(a), len(b))
    return (np.abs(a[:n] - b[:n]) / scales).max(axis=1)


def tracking_error(system, result_t, e, scales):
    """max over time and rows of |A e - b(t)| (scaled) of the prescribed constraints."""
    worst = 0.0
    for constraint in system.linear:
        if constraint.kind != "prescribed":
            continue
        rows = constraint.A.tocsr()
        row_scales = rows @ scales  # each row picks one coordinate
        for t, x in zip(result_t, e):
            worst = max(worst, float(np.max(np.abs(rows @ x - constraint.rhs(t)[0]) / row_scales)))
    return worst


def moments(beam, e, force, node):
    """sum_k r_xk x Q_k at ``node``: the moment of the gradient forces (n_stored, 3)."""
    k = node % beam.n_nodes
    gradients = e[:, 12 * k + 3:12 * k + 12].reshape(-1, 3, 3)
    loads = force[:, 12 * k + 3:12 * k + 12].reshape(-1, 3, 3)
    return np.cross(gradients, loads).sum(axis=1)


def frozen_time_growth(reduced, e, every):
    """max over the states e[::every] of sqrt(-lambda_min) of (T^T K T, T^T M T), 0 if all >= 0."""
    T = reduced.T.toarray()
    M = T.T @ reduced.system.mass_matrix().toarray() @ T
    lowest = 0.0
    for x in e[::every]:
        K = T.T @ reduced.system.internal_force_and_tangent(x)[1].toarray() @ T
        lowest = min(lowest, scipy.linalg.eigh((K + K.T) / 2, M, eigvals_only=True)[0])
    return float(np.sqrt(-lowest))


def growth_rate(t, error, low=1e-11, high=1e-4):
    """Slope of log(error) over the states with low < error < high (least squares), or None."""
    window = (error > low) & (error < high)
    if np.count_nonzero(window) < 3:
        return None
    return float(np.polyfit(t[window], np.log(error[window]), 1)[0])


def simulate(n_elements, h, t_end):
    """The inverse run, its actuation forces and the forward runs; returns a dict (see main)."""
    beam, inverse_system = build(n_elements)
    inverse = inverse_system.reduce()
    inverse_result, inverse_seconds = run(inverse, h, t_end)
    if not inverse_result.success:
        raise RuntimeError(f"inverse run: {inverse_result.message}")
    t, scales = inverse_result.t, coordinate_scales(beam)
    e_inverse = full_coordinates(inverse, inverse_result)
    forces = {name: actuation_forces(inverse, inverse_result, name) for name in ("root", "tip")}

    def forward(table, start=None):
        _, system = build(n_elements, controlled=False, table=table)
        for force in forces.values():
            system.add_load(TabulatedLoad(t, force))
        reduced = system.reduce()
        result, seconds = run(reduced, h, t_end, start)
        return reduced, result, full_coordinates(reduced, result), seconds
    guided, result, e_forward, forward_seconds = forward(table=True)
    if not result.success:
        raise RuntimeError(f"forward run: {result.message}")
    nodal = beam.e0.reshape(-1, 3)  # every nodal vector turned about z through the root
    turned = (nodal @ rotation(PERTURBATION).T).ravel()
    _, _, e_perturbed, _ = forward(table=True, start=turned)
    unguided, free, e_free, _ = forward(table=False)
    round_trip = deviation(e_forward, e_inverse, scales)
    perturbation_growth = deviation(e_perturbed, e_forward, scales) / PERTURBATION
    free_error = deviation(e_free, e_inverse, scales)
    tip_moment = moments(beam, e_inverse, forces["tip"], -1)
    departed = np.flatnonzero(free_error > DEPARTURE)
    n_steps = inverse_result.n_steps
    scheme = Scheme.generalized_alpha(RHO_INF)
    every = max(1, round(0.05 / h))
    return {
        "n_elements": n_elements, "h": h, "t_end": t_end, "t": t, "beam": beam,
        "e_inverse": e_inverse, "e_forward": e_forward, "forces": forces,
        "round_trip": round_trip, "round_trip_error": float(round_trip.max()),
        "round_trip_bound": float(2 * TOL * (n_steps + scheme.gamma * n_steps * (n_steps - 1)
                                              / (2 * scheme.beta))),
        "tracking_error": tracking_error(inverse_system, t, e_forward, scales),
        "inverse_constraint_residual": float(inverse_result.constraint_residual.max()),
        "root_force": float(np.linalg.norm(forces["root"][:, :3], axis=1).max()),
        "root_moment": float(np.linalg.norm(moments(beam, e_inverse, forces["root"], 0),
                                            axis=1).max()),
        "tip_moment": float(np.linalg.norm(tip_moment, axis=1).max()),
        "tip_moment_hold": float(tip_moment[t >= RAMP_TIME, 2].mean()),
        "max_actuation_force": float(max(np.abs(f).max() for f in forces.values())),
        "perturbation_growth": perturbation_growth,
        "perturbation_amplification": float(perturbation_growth[-1]),
        "perturbation_amplification_max": float(perturbation_growth.max()),
        "table_growth_rate": frozen_time_growth(guided, e_inverse, every),
        "free_error": free_error, "free_t": free.t, "free_success": free.success,
        "free_end": float(free.t[-1]),
        "free_departure_time": float(free.t[departed[0]]) if departed.size else None,
        "free_growth_rate": growth_rate(free.t, free_error),
        "free_frozen_growth_rate": frozen_time_growth(unguided, e_inverse, every),
        "inverse_newton_iterations": inverse_result.newton_iterations,
        "forward_newton_iterations": result.newton_iterations, "n_steps": n_steps,
        "inverse_seconds": inverse_seconds, "forward_seconds": forward_seconds,
        "dropped_rows": len(inverse.report["dropped_rows"]),
    }


def main(quick=False, output_dir=None):
    """Inverse run, actuation forces, forward runs; returns a dict of the numbers.

    Keys: ``round_trip_error`` (max over the run of |e_forward - e_inverse|,
    positions / L), ``round_trip_bound`` (2 tol (N + gamma N (N - 1) / (2 beta))),
    ``tracking_error`` (forward run against the prescribed b(t)),
    ``root_force`` [N], ``root_moment`` and ``tip_moment`` [N m] (largest
    magnitudes), ``max_actuation_force`` (largest |Q_a| entry),
    ``perturbation_amplification`` and ``perturbation_amplification_max``
    (difference at t_end and largest difference of the forward run from a
    start turned by ``PERTURBATION``, divided by it),
    ``table_growth_rate`` and ``free_frozen_growth_rate`` [1/s]
    (frozen-time sqrt(-lambda_min) on and off the table),
    ``free_growth_rate`` (measured growth of the forward run without the
    table), ``free_departure_time`` (when it leaves the motion by
    ``DEPARTURE`` L), ``free_end`` (where it stopped), run times and
    Newton iterations; the histories for the plot. ``quick`` runs 4
    elements, h = 0.01 s, 1.2 s; the full mode 8 elements, h = 0.005 s, 2 s.
    With ``output_dir`` the plot is written there.
    """
    out = simulate(**(QUICK if quick else FULL))
    if output_dir is not None:
        plot(out, Path(output_dir) / "inverse_dynamics.png")
    return out


def plot(out, path):
    """Shapes and controlled trajectories, actuation forces, error histories."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (shapes, forces, errors) = plt.subplots(1, 3, figsize=(18, 5.5))
    beam, t = out["beam"], out["t"]
    points = np.vstack([np.linspace(0.0, 1.0, 9), np.zeros((2, 9))])
    for colour, k in enumerate(np.linspace(0, len(t) - 1, 6).astype(int)):
        r, rf = (beam.positions(e[k], points).reshape(3, -1)
                 for e in (out["e_inverse"], out["e_forward"]))
        shapes.plot(r[0], r[1], "-", color=f"C{colour}", label=f"t = {t[k]:.2f} s")
        shapes.plot(rf[0], rf[1], "o", ms=2.5, color=f"C{colour}")
    for node in (0, -1):
        columns = 12 * (node % beam.n_nodes) + np.arange(2)
        shapes.plot(*out["e_inverse"][:, columns].T, "k:", lw=1)
        shapes.plot(*out["e_forward"][::4, columns].T, "kx", ms=3)
    shapes.plot([], [], "k:", label="root and tip paths (x: forward)")
    shapes.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", adjustable="datalim",
               title="beam shapes: inverse (lines) and forward (dots)")
    shapes.legend(fontsize=8)
    root, tip = out["forces"]["root"], out["forces"]["tip"]
    forces.plot(t, root[:, 0], label="root force x [N]")
    forces.plot(t, root[:, 1], label="root force y [N]")
    forces.plot(t, moments(beam, out["e_inverse"], root, 0)[:, 2], label="root moment z [N m]")
    forces.plot(t, moments(beam, out["e_inverse"], tip, -1)[:, 2], label="tip moment z [N m]")
    forces.set(xlabel="t [s]", title="actuation -C_sq^T lambda_s (Shabana (2023), eq. 11)")
    forces.legend()
    floor = 1e-17
    errors.semilogy(t, np.maximum(out["round_trip"], floor), label="forward on the table")
    errors.semilogy(t[:len(out["perturbation_growth"])],
                    np.maximum(out["perturbation_growth"], floor),
                    label=f"start turned by delta = {PERTURBATION:g} rad, difference / delta")
    errors.semilogy(out["free_t"], np.maximum(out["free_error"], floor),
                    label="forward without the table")
    errors.axhline(TOL, color="k", ls=":", lw=0.8, label="tol")
    errors.set(xlabel="t [s]", ylabel="max |e_forward - e_inverse| (positions / L)",
               title="round trip (open loop)")
    errors.legend(fontsize=8)
    figure.suptitle(f"inverse dynamics, {out['n_elements']} elements, h = {out['h']:g} s, "
                    f"rho_inf = {RHO_INF:g}")
    figure.tight_layout()
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(out):
    print(f"{out['n_elements']} elements, h = {out['h']:g} s, {out['n_steps']} steps, "
          f"rho_inf = {RHO_INF:g}, tol = {TOL:g}; {out['dropped_rows']} prescribed rows "
          "dropped (held by the table)")
    rows = [
        ("round-trip error max |e_f - e_i| (positions / L)", out["round_trip_error"]),
        ("bound 2 tol (N + gamma N (N - 1) / (2 beta))", out["round_trip_bound"]),
        ("tracking error of the forward run", out["tracking_error"]),
        ("constraint residual of the inverse run", out["inverse_constraint_residual"]),
        ("max root force [N]", out["root_force"]),
        ("max root moment [N m]", out["root_moment"]),
        ("max tip moment [N m]", out["tip_moment"]),
        (f"tip moment z, mean over the hold t >= {RAMP_TIME:g} s [N m]", out["tip_moment_hold"]),
        ("static moment of the bend EI (pi / 2) / L [N m]", BEND_MOMENT),
        ("perturbed start: amplification at t_end", out["perturbation_amplification"]),
        ("perturbed start: largest amplification", out["perturbation_amplification_max"]),
        ("frozen-time growth rate on the table [1/s]", out["table_growth_rate"]),
        ("without the table: frozen-time growth rate [1/s]", out["free_frozen_growth_rate"]),
        ("without the table: measured growth rate [1/s]", out["free_growth_rate"]),
        (f"without the table: time to depart by {DEPARTURE:g} L [s]",
         out["free_departure_time"]),
        ("without the table: run ended at [s]", out["free_end"]),
    ]
    for label, value in rows:
        print(f"{label:52s} {value:.3g}" if value is not None else f"{label:52s} -")
    print(f"Newton iterations: inverse {out['inverse_newton_iterations']}, forward "
          f"{out['forward_newton_iterations']}; seconds: inverse {out['inverse_seconds']:.2f}, "
          f"forward {out['forward_seconds']:.2f}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote inverse_dynamics.png")
