"""Flexible pendulum of Berzeri and Shabana: energy, accuracy and cost of every integrator.

The model, docs/benchmarks.rst sec. 5 (L = 1.2 m, A = 0.0018 m^2, I = 1.215e-8 m^4,
rho = 5540 kg/m^3, E = 0.7e6 N/m^2, g = 9.81 m/s^2; nu = 0 and a rectangle of
height 0.009 m in the plane of motion), its integrators, runs and errors are
:mod:`ancf_fem.studies.scenes.pendulum`: a 3243 beam (default model, 16
elements) along +x from a pin at the origin, a spherical joint at node 0
eliminated before the run, released at rest from the horizontal under
gravity along -y; with the pin as datum the total energy is E(0) = 0.

The implicit schemes (generalized-alpha with rho_inf = 1, the trapezoidal
rule, and 0.8; the energy-conserving scheme) run with halved fixed steps, the
explicit ones in Cholesky coordinates (DOP853, VODE's Adams) with two
tolerances. The table gives, over 1 s:

* the energy error max_t |E(t) - E(0)| / (m g L / 2), E = kinetic +
  gravitational + strain energy (the system is conservative, so any change
  is the integrator's: the trapezoidal rule conserves energy only for linear
  problems, rho_inf < 1 dissipates the high frequencies, the
  energy-conserving scheme conserves it to the Newton tolerance);
* the tip error |r_tip(t_end) - r_ref(t_end)| / L against the same model
  integrated by DOP853 at rtol ``REFERENCE_RTOL`` (time-exact to its
  tolerance, interpolated by cubic Hermite splines), so that it measures the
  time discretization alone, and its largest value over the run;
* Newton iterations, force evaluations and wall time.

The observed order of an error is log2 of the ratio of consecutive errors
(the steps halve).

What was measured (16 elements, 201 coordinates; the reference: 4128 steps,
37 s; the implicit rows with h = 4e-3, 2e-3, 1e-3):

* energy error: generalized-alpha rho_inf = 1: 5.9e-3, 1.6e-3, 7.1e-4;
  rho_inf = 0.8: 6.3e-3, 1.7e-3, 1.2e-3; energy-conserving: 3e-15 to 5e-15
  (round-off). DOP853: 3.1e-9 and 2.9e-10 at rtol 1e-6 and 1e-8; Adams:
  1.5e-4 and 1.5e-8.
* tip error at t_end: 4.4e-3, 2.7e-3, 2.2e-4 L (rho_inf = 1), 4.9e-3,
  2.0e-3, 1.8e-4 L (0.8), 4.6e-3, 2.6e-3, 2.0e-4 L (energy-conserving);
  DOP853 1.5e-9 and 1.1e-10 L, Adams 6.7e-6 and 1.7e-9 L. Near the vertical
  (t = 0.45 to 0.6 s) the very soft beam whips: the strain energy rises from
  5 to 23 J within 0.1 s. That excites fast motion which the steps of the
  table do not resolve, and afterwards the error at a fixed time follows its
  phase: the tip error at t_end = 1 s is not in the asymptotic range
  (observed orders 0.7 to 1.3, then 3.4 to 3.7), and the largest tip error
  over the run decreases slowly (orders 0.05 to 1.25). Up to t = 0.2 s the
  schemes converge with order 2 (the quick mode measures 2.6 to 2.9, and
  tests/test_integrator_convergence.py 2.04 to 2.07 on 4 elements).
* cost per step: generalized-alpha 15 ms (3.1 Newton iterations of 5 ms at
  h = 1e-3), energy-conserving 22 ms (3.1 iterations of 7 ms: its force
  evaluates two states); DOP853 10 ms (14.6 force evaluations of 0.7 ms:
  12 stages, the rejected attempts and one per stored state; no
  factorization), Adams 2.3 ms (2.8 evaluations). DOP853's step, 7e-4 s at
  rtol 1e-6, is set by stability (the section modes of the 3243 near
  7.5e3 rad/s), not by accuracy, and Adams' region of absolute stability is
  smaller still (5e-5 s).

So on this soft, whipping model the explicit DOP853 is both faster and
far more accurate than the implicit schemes at the steps that would resolve
the gravity swing: 14 s for 1.5e-9 L against 15 s for 2e-4 L. The implicit
schemes pay off where the stable explicit step is much smaller than the one
accuracy needs (stiffer materials: the stable step scales with 1/sqrt(E)),
and where constraints stay as multipliers, which the explicit integrators
cannot take.

The same pendulum with the planar cable (``element="2222"``, the scene's
:class:`~ancf_fem.model.bodies.cable.Cable`: 16 elements, 68 coordinates, 66 after
the pin, the axial term on 5 Gauss points: the scene's docstring says why)
runs every integrator but the energy-conserving scheme, which has no
exact discrete gradient of the cable's strain energy
(``implicit_integrators``). Its full run uses the steps CABLE_STEPS
(2e-3, 1e-3, 5e-4): with the cable's earlier 3 Lobatto axial points the
trapezoidal rule's Newton iteration failed in the whip at 4e-3 (t = 0.856
s); with 5 Gauss points it runs there (3.6e-3 L at t_end). Measured over 1 s
(the reference: 1701 steps):

* energy error: generalized-alpha rho_inf = 1: 1.5e-3, 3.6e-4, 9.0e-5;
  rho_inf = 0.8: 1.6e-3, 3.9e-4, 9.6e-5 (orders 2.01 to 2.02); DOP853
  2.9e-7 and 4.5e-9, Adams 8.9e-6 and 1.9e-7 at rtol 1e-6 and 1e-8.
* tip error at t_end: 6.1e-3, 8.5e-4, 4.8e-4 L (rho_inf = 1), 6.3e-3,
  8.0e-4, 4.8e-4 L (0.8); DOP853 3.8e-6 and 1.5e-8 L, Adams 5.8e-5 and
  4.2e-7 L. The cable whips harder than the 3243 (its tip errors at the same
  step are 2 to 5 times larger) and is again out of the asymptotic range at
  t_end (orders 0.7 to 3.0); over the quick mode's 0.2 s both
  generalized-alpha variants converge at order 1.91 to 1.92
  (tests/test_demo_pendulum_cable.py).
* cost: generalized-alpha 2.4 to 3.2 Newton iterations per step (each a
  force, tangent and factorization of 66 unknowns against the 3243's 201);
  DOP853 takes a mean step of 2.7e-3 s at rtol 1e-6, 3.8 times the 3243's
  (no section modes limit its stability): 5788 force evaluations for 3.8e-6
  L against 4857 Newton iterations for 4.8e-4 L by generalized-alpha
  (rho_inf = 0.8) at 5e-4 s.

The two models are different rods (the 3243 is extensible, shear
deformable and has a deformable section; the cable is an Euler-Bernoulli
rod), so their tips part: between their DOP853 references
(:func:`tip_difference`) by 7.0e-4 L at 0.2 s, 2.5e-2 L at 0.5 s (entering
the whip) and at most 0.19 L (t = 0.95 s; 0.16 L at t_end) once the whip's
phase differs.

Run ``python demos/pendulum.py`` to print both tables and the tip
difference, save ``pendulum.png`` and ``pendulum_cable.png`` (tip
trajectories and energy histories) and write the energy-conserving run of
the 3243 and the trapezoidal run of the cable at the finest step as
``pendulum_vtu/pendulum.pvd`` and ``pendulum_cable_vtu/pendulum.pvd``
(ParaView; the cable swept with its section).
"""

import time
from pathlib import Path

import numpy as np

from ancf_fem.model.output.series import SeriesWriter
from ancf_fem.studies.scenes.pendulum import (CABLE_STEPS, ELEMENTS, ENERGY_SCALE, EXPLICIT,
                                              FULL, LENGTH, QUICK, build, energy_error,
                                              implicit_integrators, reference_tip, simulate,
                                              simulate_explicit, tip_errors, tip_positions,
                                              total_energy)

#: The file names of each model's plot and VTU series.
OUTPUT_STEMS = {"3243": "pendulum", "2222": "pendulum_cable"}


def observed_orders(rows, names, key="tip_error"):
    """{integrator: [log2(error(2 h) / error(h)), ...]} of the errors ``key`` (halved steps)."""
    orders = {}
    for name in names:
        errors = [row[key] for row in rows if row["integrator"] == name]
        orders[name] = [float(np.log2(a / b)) for a, b in zip(errors, errors[1:])]
    return orders


def _row(name, result, tips, reference_tip, seconds, tolerance, dt):
    tip_error, tip_error_max = tip_errors(result, tips, reference_tip)
    return {"integrator": name, "dt": dt,
            "tolerance": tolerance, "energy_error": energy_error(result),
            "tip_error": tip_error, "tip_error_max": tip_error_max,
            "newton_iterations": result.newton_iterations,
            "force_evaluations": result.force_evaluations, "seconds": seconds}


def main(quick=False, output_dir=None, element="3243"):
    """Run every integrator of IMPLICIT over STEPS and of EXPLICIT over RTOLS; returns a dict.

    ``element`` is the model of the rod (ELEMENTS: ``"3243"``, ``"2222"``);
    the cable runs every integrator but the energy-conserving scheme
    (:func:`implicit_integrators`). Keys: ``rows`` (integrator, dt (the step;
    the mean step for the explicit ones), tolerance (Newton's for the
    implicit ones, rtol for the explicit ones), energy_error, tip_error at
    t_end, tip_error_max over the run, newton_iterations, force_evaluations,
    seconds), ``orders`` ({error key: {implicit integrator: observed
    orders}}), ``coordinates`` and ``independent_coordinates`` (before and
    after the elimination of the pin), ``reference`` (its rtol, steps and
    seconds), ``reference_tip`` (the reference tip r(t), a callable:
    :func:`reference_tip`), ``element``, ``t_end``, ``n_elements``.
    ``quick`` runs 8 elements over 0.2 s with the steps 4e-3, 2e-3 and rtol
    1e-6 against a reference at rtol 1e-10. With ``output_dir`` the plot and
    the VTU series (:func:`series_integrator`, finest step) are written
    there, named by OUTPUT_STEMS.
    """
    settings = QUICK if quick else FULL if element == "3243" else {**FULL, "steps": CABLE_STEPS}
    t_end = settings["t_end"]
    body, reduced = build(settings["n_elements"], element)
    implicit = implicit_integrators(element)
    start = time.perf_counter()
    reference = simulate_explicit(reduced, "DOP853", settings["reference_rtol"], t_end)
    reference_seconds = time.perf_counter() - start
    tip = reference_tip(body, reduced, reference)
    rows, finest = [], {}

    def record(name, run, tolerance, dt=None):
        start = time.perf_counter()
        result = run()
        seconds = time.perf_counter() - start
        tips = tip_positions(body, reduced, result)
        dt = (result.t[-1] - result.t[0]) / result.n_steps if dt is None else dt
        rows.append(_row(name, result, tips, tip, seconds, tolerance, float(dt)))
        finest[name] = (result, tips)
    for name, scheme in implicit.items():
        for h in settings["steps"]:
            record(name, lambda: simulate(body, reduced, scheme, h, t_end), 1e-10, h)
    for method in EXPLICIT:
        for rtol in settings["rtols"]:
            record(method, lambda: simulate_explicit(reduced, method, rtol, t_end), rtol)
    if output_dir is not None:
        output_dir, stem = Path(output_dir), OUTPUT_STEMS[element]
        shown = series_integrator(element)
        plot(finest, shown, output_dir / f"{stem}.png")
        write_series(reduced, finest[shown][0], output_dir / f"{stem}_vtu")
    return {"rows": rows,
            "orders": {key: observed_orders(rows, implicit, key)
                       for key in ("tip_error", "tip_error_max", "energy_error")},
            "coordinates": reduced.report["coordinates"],
            "independent_coordinates": reduced.report["independent_coordinates"],
            "reference": {"rtol": settings["reference_rtol"], "steps": reference.n_steps,
                          "seconds": reference_seconds},
            "reference_tip": tip, "element": element, "t_end": t_end,
            "n_elements": settings["n_elements"]}


def series_integrator(element):
    """The run drawn in the energy panel and written as VTU: energy-conserving where it applies,
    else the trapezoidal rule (generalized-alpha with rho_inf = 1)."""
    return ("energy-conserving" if "energy-conserving" in implicit_integrators(element)
            else "generalized-alpha rho_inf=1")


def tip_difference(first, second, n_samples=1001):
    """Distance / L of the reference tips of two runs of :func:`main` (the two models).

    Both time-exact to their tolerance, on ``n_samples`` times in [0, t_end]:
    ``{"t_end": at t_end, "max": largest, "t_max": where}``; a planar tip gets z = 0.
    """
    t = np.linspace(0.0, min(first["t_end"], second["t_end"]), n_samples)
    tips = [out["reference_tip"](t) for out in (first, second)]
    tips = [np.pad(tip, ((0, 0), (0, 3 - tip.shape[1]))) for tip in tips]
    distance = np.linalg.norm(tips[0] - tips[1], axis=1) / LENGTH
    return {"t_end": float(distance[-1]), "max": float(distance.max()),
            "t_max": float(t[np.argmax(distance)])}


def write_series(reduced, result, folder, interval=0.01):
    """VTU files of the stored states about every ``interval`` seconds and their .pvd index."""
    writer = SeriesWriter(reduced, folder, name="pendulum", replace=True)  # the last run's
    every = max(1, int(round(interval / (result.t[1] - result.t[0]))))
    for t, q, v in list(zip(result.t, result.q, result.v))[::every]:
        writer(t, q, v)


def plot(finest, shown, path):
    """Tip trajectories, energy components (of the run ``shown``) and energy errors, finest runs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (trajectory, components, error) = plt.subplots(1, 3, figsize=(15, 4.5))
    for name, (result, tips) in finest.items():
        label = f"{name}, dt = {(result.t[-1] - result.t[0]) / result.n_steps:.2g} s"
        trajectory.plot(tips[:, 0], tips[:, 1], label=label)
        error.plot(result.t, (total_energy(result) - total_energy(result)[0]) / ENERGY_SCALE,
                   label=label)
    result = finest[shown][0]
    for name, values in result.energies.items():
        components.plot(result.t, values, label=name)
    components.plot(result.t, total_energy(result), "k--", label="total")
    trajectory.set(xlabel="x [m]", ylabel="y [m]", title="tip trajectory", aspect="equal",
                   adjustable="datalim")
    components.set(xlabel="t [s]", ylabel="energy [J]", title=f"energies, {shown}")
    error.set(xlabel="t [s]", ylabel="(E(t) - E(0)) / (m g L / 2)", title="energy error")
    error.set_yscale("symlog", linthresh=1e-12)
    for axes in (trajectory, components, error):
        axes.legend(fontsize="small")
    figure.tight_layout()
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(out):
    reference = out["reference"]
    print(f"{out['element']}: {out['n_elements']} elements, {out['coordinates']} coordinates, "
          f"{out['independent_coordinates']} after eliminating the pin; "
          f"t_end = {out['t_end']:g} s, reference: DOP853 at rtol {reference['rtol']:g} "
          f"({reference['steps']} steps, {reference['seconds']:.1f} s)")
    print(f"{'integrator':>30} {'dt':>9} {'tolerance':>9} {'energy error':>12} "
          f"{'tip error/L':>12} {'max over t':>12} {'newton':>7} {'forces':>7} {'seconds':>8}")
    for row in out["rows"]:
        print(f"{row['integrator']:>30} {row['dt']:9.3g} {row['tolerance']:9.0e} "
              f"{row['energy_error']:12.3e} {row['tip_error']:12.3e} {row['tip_error_max']:12.3e} "
              f"{row['newton_iterations']:7d} {row['force_evaluations']:7d} {row['seconds']:8.2f}")
    for key, orders in out["orders"].items():
        for name, values in orders.items():
            print(f"observed orders of {key}, {name}: " + ", ".join(f"{p:.2f}" for p in values))


if __name__ == "__main__":
    runs = {}
    for element in ELEMENTS:
        runs[element] = main(output_dir=".", element=element)
        print_table(runs[element])
        stem = OUTPUT_STEMS[element]
        print(f"wrote {stem}.png and {stem}_vtu/pendulum.pvd\n")
    difference = tip_difference(*runs.values())
    print(f"tip of the 2222 cable against the 3243 beam (their DOP853 references): "
          f"{difference['t_end']:.3g} L at t_end, at most {difference['max']:.3g} L "
          f"(t = {difference['t_max']:.3g} s)")
