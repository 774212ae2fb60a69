"""Spin-up of a flexible beam (Simo and Vu-Quoc 1987 data, docs/benchmarks.rst sec. 5).

The model is :mod:`ancf_fem.studies.scenes.spin_up`: a beam L = 10 m,
E = 7e10 Pa, A = 4e-4 m^2, I = 2e-7 m^4, rho = 3000 kg/m^3, no gravity,
clamped to a hub at the origin whose angle about z is prescribed
(``hub_angle``): a smooth spin-up from rest to omega_s over T_s = 15 s, then
constant speed. The drive is eliminated, so the integrator sees no
multipliers.

The quantity is the tip deflection in the hub frame: the component of
R(theta)^T r_tip along the hub's y axis. The first bending frequency of the
clamped beam is 1.875^2 sqrt(EI / (rho A L^4)) = 3.80 rad/s; for omega_s
above it a linear model without geometric (centrifugal) stiffening diverges,
while the nonlinear ANCF model stays bounded: the beam lags behind the hub
during the spin-up and is left with a small residual vibration about the
straight, stretched state after it.

Integration: generalized-alpha with rho_inf = 0.8 (it damps the axial modes
that the step does not resolve; there are no multipliers whose errors would
need damping), 8 elements and h = 0.01 s, chosen by the convergence check of
``main`` at omega_s = 10 (the fastest rotation, omega_s h = 0.1). Measured:
the peak deflection 0.8535 m changes by 0.1 % with h / 2 and by 0.5 % with
16 elements; the residual vibration after the spin-up, 5.8e-3 m, by 4 % and
10 % (its phase drifts: the histories differ by up to 2.4e-3 and 7.3e-3 m
after 15 s). With h = 0.02 a Newton iterate turns an element inside out at
t = 23.4 s (steady rotation); after the retried half steps the residual
vibration is 9e-2 m instead of 6.7e-3 m. Measured maxima (8 elements, h = 0.01 s,
30 s): 0.398, 0.571 and 0.854 m during the spin-up and 4.1e-3, 3.2e-3 and
5.8e-3 m after it for omega_s = 4, 6 and 10 rad/s, unchanged over the last
2 s.

Run ``python demos/spin_up.py`` to print the maximum deflections and the
checks and save ``spin_up.png`` (deflection histories).
"""

import time
from pathlib import Path

import numpy as np

from ancf_fem.solvers import Scheme, integrate
from ancf_fem.studies.scenes.spin_up import (FIRST_BENDING_FREQUENCY, N_ELEMENTS, OMEGAS, RHO_INF,
                                             SPIN_UP_TIME, STEP, T_END, build)

#: Time between stored states (s): the deflection history and its maxima are sampled at it.
STORE_INTERVAL = 0.02
#: The last seconds of a run, over which ``max_deflection_final`` is taken (no growth: bounded).
FINAL_WINDOW = 2.0
#: Quick mode: omega_s = 4 only, on 4 elements with h = 0.04 s up to 20 s.
QUICK = {"omegas": (4.0,), "n_elements": 4, "h": 0.04, "t_end": 20.0}
FULL = {"omegas": OMEGAS, "n_elements": N_ELEMENTS, "h": STEP, "t_end": T_END}


def hub_deflections(beam, reduced, angle, result):
    """Tip deflection along the hub frame's y axis, (R(theta)^T r_tip)_y, of the stored states."""
    rows = beam.point_rows(-1)
    out = []
    for t, q in zip(result.t, result.q):
        x, y, _ = rows @ reduced.coordinates(q, t)
        theta = angle(t)[0]
        out.append(-np.sin(theta) * x + np.cos(theta) * y)
    return np.array(out)


def simulate(omega_s, n_elements=N_ELEMENTS, h=STEP, t_end=T_END, rho_inf=RHO_INF):
    """Spin the beam up from rest; returns a dict of the run (history and maxima).

    Keys: ``t``, ``deflection`` (hub frame), ``max_deflection`` (max |.| over
    the run), ``max_deflection_after`` (for t >= T_s, None if t_end < T_s),
    ``max_deflection_final`` (over the last ``FINAL_WINDOW`` seconds),
    ``coordinates`` and ``independent_coordinates``, ``newton_iterations``,
    ``rejected_steps`` (steps retried with half the size), ``seconds``. The
    states are stored every ``STORE_INTERVAL``.
    """
    beam, reduced, angle = build(omega_s, n_elements)
    start = time.perf_counter()
    result = integrate(reduced, *reduced.initial_state(), t_end, h,
                       scheme=Scheme.generalized_alpha(rho_inf), adaptive=True,
                       store_every=max(1, round(STORE_INTERVAL / h)), progress=False)
    if not result.success:
        raise RuntimeError(f"spin-up omega_s = {omega_s:g}, h = {h:g}: {result.message}")
    seconds = time.perf_counter() - start
    deflection = hub_deflections(beam, reduced, angle, result)
    after, final = result.t >= SPIN_UP_TIME, result.t >= t_end - FINAL_WINDOW
    return {"omega_s": omega_s, "n_elements": n_elements, "h": h, "t": result.t,
            "deflection": deflection, "max_deflection": float(np.abs(deflection).max()),
            "max_deflection_after": (float(np.abs(deflection[after]).max()) if after.any()
                                     else None),
            "max_deflection_final": float(np.abs(deflection[final]).max()),
            "coordinates": reduced.report["coordinates"],
            "independent_coordinates": reduced.report["independent_coordinates"],
            "newton_iterations": result.newton_iterations,
            "rejected_steps": result.rejected_steps, "seconds": seconds}


def main(quick=False, output_dir=None):
    """Spin up to omega_s = 4, 6, 10 rad/s; returns a dict.

    Keys: ``runs`` (one :func:`simulate` dict per omega_s) and, in the full
    mode, ``checks``: :func:`convergence_checks` of the omega_s = 10 run.
    ``quick`` runs omega_s = 4 only on 4 elements, h = 0.04 s, up to 20 s,
    without the checks. With ``output_dir`` the plot is written there.
    """
    settings = QUICK if quick else FULL
    runs = [simulate(omega, settings["n_elements"], settings["h"], settings["t_end"])
            for omega in settings["omegas"]]
    out = {"runs": runs, "first_bending_frequency": FIRST_BENDING_FREQUENCY,
           "rho_inf": RHO_INF, **settings}
    if not quick:
        out["checks"] = convergence_checks(runs[-1])
    if output_dir is not None:
        plot(runs, Path(output_dir) / "spin_up.png")
    return out


def convergence_checks(chosen):
    """The run ``chosen`` repeated with twice and half the step and with twice the elements.

    One dict per run (``chosen`` first): n_elements, h, max_deflection,
    max_deflection_after, rejected_steps and the largest differences of the
    deflection history from ``chosen`` over the run and after the spin-up
    (``difference``, ``difference_after``), interpolated linearly at the
    stored times of ``chosen`` (steps retried with half the size shift the
    stored times of a run).
    """
    omega, n, h, t = chosen["omega_s"], chosen["n_elements"], chosen["h"], chosen["t"]
    after = t >= SPIN_UP_TIME
    rows = []
    for run in (chosen, simulate(omega, n, 2 * h, t[-1]), simulate(omega, n, h / 2, t[-1]),
                simulate(omega, 2 * n, h, t[-1])):
        difference = np.abs(np.interp(t, run["t"], run["deflection"]) - chosen["deflection"])
        rows.append({**{key: run[key] for key in ("n_elements", "h", "max_deflection",
                                                  "max_deflection_after", "rejected_steps")},
                     "difference": float(difference.max()),
                     "difference_after": float(difference[after].max())})
    return rows


def plot(runs, path):
    """Hub-frame tip deflection histories of the runs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for run in runs:
        axes.plot(run["t"], run["deflection"], label=f"omega_s = {run['omega_s']:g} rad/s")
    axes.axvline(SPIN_UP_TIME, color="k", lw=0.8, ls=":")
    axes.set(xlabel="t [s]", ylabel="tip deflection in the hub frame [m]",
             title=f"spin-up, {runs[0]['n_elements']} elements, h = {runs[0]['h']:g} s, "
                   f"rho_inf = {RHO_INF:g}")
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(out):
    run = out["runs"][0]
    print(f"{run['n_elements']} elements, {run['coordinates']} coordinates, "
          f"{run['independent_coordinates']} after eliminating the hub; h = {out['h']:g} s, "
          f"rho_inf = {out['rho_inf']:g}, t_end = {out['t_end']:g} s; first bending frequency "
          f"{out['first_bending_frequency']:.3f} rad/s")
    print(f"max |deflection| [m] over the run, after the spin-up (t >= {SPIN_UP_TIME:g} s) and "
          f"over the last {FINAL_WINDOW:g} s")
    print(f"{'omega_s':>7} {'run':>10} {'after':>10} {'last':>10} {'newton':>7} {'rejected':>8} "
          f"{'seconds':>8}")
    for run in out["runs"]:
        print(f"{run['omega_s']:7g} {run['max_deflection']:10.4e} "
              f"{run['max_deflection_after']:10.4e} {run['max_deflection_final']:10.4e} "
              f"{run['newton_iterations']:7d} {run['rejected_steps']:8d} {run['seconds']:8.2f}")
    if "checks" in out:
        print(f"convergence check at omega_s = {out['runs'][-1]['omega_s']:g}: max |deflection| "
              "over the run and after the spin-up, largest change of the history from the first "
              "row over the run and after the spin-up [m]")
        print(f"{'elements':>8} {'h':>6} {'run':>10} {'after':>10} {'change':>10} "
              f"{'after':>10} {'rejected':>8}")
        for row in out["checks"]:
            print(f"{row['n_elements']:8d} {row['h']:6g} {row['max_deflection']:10.4e} "
                  f"{row['max_deflection_after']:10.4e} {row['difference']:10.3e} "
                  f"{row['difference_after']:10.3e} {row['rejected_steps']:8d}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote spin_up.png")
