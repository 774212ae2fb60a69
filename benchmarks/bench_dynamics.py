"""Time integrators on the flexible pendulum of ``demos/pendulum.py`` (Berzeri and Shabana).

The 16-element pendulum (the demo's model: pin eliminated, 201 independent
coordinates) is released from the horizontal and integrated over 1 s by the
implicit schemes (generalized-alpha with rho_inf = 1 and 0.8, HHT with
alpha = 0.1, spectral radius 0.82 at infinity, and the energy-conserving
scheme), each with the steps 4e-3, 2e-3 and 1e-3 s, and by the explicit ones
in Cholesky coordinates (DOP853 and VODE's Adams) at rtol 1e-6 and 1e-8.
Prints one JSON object per (integrator, dt or rtol), with the same keys:

* ``dt`` (the step; the mean step for the explicit ones) and ``tolerance`` (Newton's
  for the implicit ones, rtol for the explicit ones);
* ``tip_error``: |r_tip(t_end) - r_ref(t_end)| / L against the demo's
  reference run (DOP853 at rtol 1e-12; computed once per process), and
  ``tip_error_max``, its largest value over the run;
* ``energy_error``: max_t |E(t) - E(0)| / (m g L / 2);
* ``newton_iterations``, ``factorizations``, ``force_evaluations`` of the
  run, ``n_dofs`` (the independent coordinates);
* ``t_s``: the median wall time of 3 runs (every step stored with its
  energies, as the energy error needs);
* ``loop``: where the implicit steps ran ("compiled" or "python", see
  ``integrate``'s ``loop``).

``--quick`` runs the step 4e-3 and rtol 1e-6 only, once, over 0.5 s against
a reference at rtol 1e-10.

``--newton`` prints instead, for generalized-alpha rho_inf = 0.8 on the 3243
pendulum and on the 2222 cable of ``demos/pendulum.py`` (16 elements, the
steps 2e-3, 1e-3, 5e-4; with ``--quick`` 2e-3 only, over 0.2 s) one row per
Newton mode of ``integrate`` ("full", "modified") with the keys above plus
``newton``, ``element``, ``tangent_evaluations``, ``s_per_iteration``,
``compile_s`` (the first, unreported run's time minus the median: compiling
or loading the cached loop in this process) and
``ratio_to_full`` (wall time over that of the full Newton, the same run),
and the same two rows for Hex2 solid cantilevers (``cantilever_solids``, L/h = 20,
nu = 0.3, 40 x 2 x 2 and 60 x 3 x 3 bricks; 20 x 1 x 1 with ``--quick``) released
from rest under 100 g for 20 steps of 1e-3 s, where a factorization costs more than
an evaluation of the forces and tangents (their ``tip_error`` is the largest
coordinate difference to the full Newton's end state).

    python benchmarks/bench_dynamics.py [--quick] [--newton] [--label NAME]
"""

import argparse
import functools
import json
import statistics
import time

import numpy as np

from ancf_fem import System
from ancf_fem.solvers import Scheme, integrate
from ancf_fem.studies.cantilever_solids import Cantilever, solid_model
from ancf_fem.studies.scenes import pendulum

IMPLICIT = {**pendulum.IMPLICIT, "HHT alpha=0.1": Scheme.hht(0.1)}
INTEGRATORS = (*IMPLICIT, *pendulum.EXPLICIT)
#: --quick: (steps, rtols, repeats, t_end, reference rtol)
QUICK = ((4e-3,), (1e-6,), 1, 0.5, 1e-10)
FULL = (pendulum.STEPS, pendulum.RTOLS, 3, pendulum.T_END, pendulum.REFERENCE_RTOL)


@functools.lru_cache(maxsize=None)
def reference(t_end, reference_rtol):
    """The reference tip r(t) of the run DOP853 at ``reference_rtol`` (a cubic Hermite spline)."""
    beam, reduced = pendulum.build()
    result = pendulum.simulate_explicit(reduced, "DOP853", reference_rtol, t_end)
    return pendulum.reference_tip(beam, reduced, result)


def run(integrator, setting, repeats, t_end=pendulum.T_END,
        reference_rtol=pendulum.REFERENCE_RTOL):
    """Run ``integrator`` with the step (implicit) or rtol (explicit) ``setting``; the JSON row."""
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator: expected one of {INTEGRATORS}, got {integrator!r}")
    beam, reduced = pendulum.build()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        if integrator in IMPLICIT:
            result = pendulum.simulate(beam, reduced, IMPLICIT[integrator], setting, t_end)
        else:
            result = pendulum.simulate_explicit(reduced, integrator, setting, t_end)
        times.append(time.perf_counter() - start)
    tip_error, tip_error_max = pendulum.tip_errors(
        result, pendulum.tip_positions(beam, reduced, result), reference(t_end, reference_rtol))
    mean_step = (result.t[-1] - result.t[0]) / result.n_steps
    return {"integrator": integrator, "dt": setting if integrator in IMPLICIT else mean_step,
            "tolerance": 1e-10 if integrator in IMPLICIT else setting, "t_end": t_end,
            "reference_rtol": reference_rtol, "n_dofs": reduced.n_coordinates,
            "tip_error": tip_error, "tip_error_max": tip_error_max,
            "energy_error": pendulum.energy_error(result),
            "newton_iterations": result.newton_iterations,
            "factorizations": result.factorizations,
            "force_evaluations": result.force_evaluations, "t_s": statistics.median(times),
            "loop": getattr(result, "loop", "python")}


def newton_modes(reduced, t_end, h, repeats, element, errors):
    """Rows of the full and the modified Newton on ``reduced``; ``errors(result)`` gives the error keys."""
    rows = []
    for mode in ("full", "modified"):
        times = []
        for _ in range(repeats + 1):  # the first run compiles or loads the cache: compile_s
            start = time.perf_counter()
            result = integrate(reduced, *reduced.initial_state(), t_end, h,
                               scheme=Scheme.generalized_alpha(0.8), newton=mode, progress=False)
            times.append(time.perf_counter() - start)
        first, times = times[0], times[1:]
        rows.append({"integrator": "generalized-alpha rho_inf=0.8", "newton": mode,
                     "loop": result.loop, "compile_s": max(first - statistics.median(times), 0.0),
                     "element": element, "dt": h, "t_end": t_end,
                     "n_dofs": reduced.n_coordinates, **errors(result),
                     "newton_iterations": result.newton_iterations,
                     "factorizations": result.factorizations,
                     "force_evaluations": result.force_evaluations,
                     "tangent_evaluations": result.tangent_evaluations,
                     "t_s": statistics.median(times),
                     "s_per_iteration": statistics.median(times) / result.newton_iterations})
    for row in rows:
        row["ratio_to_full"] = row["t_s"] / rows[0]["t_s"]
    return rows


def pendulum_newton_rows(element, h, repeats, t_end):
    """:func:`newton_modes` of ``element``'s pendulum, tip errors against its DOP853 reference."""
    beam, reduced = pendulum.build(element=element)
    tip = reference_of(element, t_end)

    def errors(result):
        error, error_max = pendulum.tip_errors(result, pendulum.tip_positions(beam, reduced, result),
                                               tip)
        return {"tip_error": error, "tip_error_max": error_max}
    return newton_modes(reduced, t_end, h, repeats, element, errors)


def solid_newton_rows(divisions, repeats, steps=20, h=1e-3):
    """:func:`newton_modes` of a clamped Hex2 cantilever released under 100 g.

    ``tip_error`` is the largest coordinate difference of the end state to
    the full Newton's (the first run).
    """
    model = solid_model(Cantilever(20.0, 0.3, 3e-4), "hex2", divisions)
    system = System(gravity=(0.0, -100 * 9.81, 0.0))
    system.add(model.body)
    system.fix(model.body, np.setdiff1d(np.arange(model.body.n_dofs), model.free))
    ends = []

    def errors(result):
        ends.append(result.q[-1])
        return {"tip_error": float(np.max(np.abs(ends[-1] - ends[0])))}
    return newton_modes(system.reduce(), steps * h, h, repeats,
                        "hex2 " + "x".join(map(str, divisions)), errors)


@functools.lru_cache(maxsize=None)
def reference_of(element, t_end):
    """The reference tip of ``element``'s pendulum: DOP853 at pendulum.REFERENCE_RTOL."""
    beam, reduced = pendulum.build(element=element)
    result = pendulum.simulate_explicit(reduced, "DOP853", pendulum.REFERENCE_RTOL, t_end)
    return pendulum.reference_tip(beam, reduced, result)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="the step 4e-3 and rtol 1e-6 only, one run over 0.5 s, reference "
                             "at rtol 1e-10")
    parser.add_argument("--label", default=None, help="add a 'label' key to every row")
    parser.add_argument("--newton", action="store_true",
                        help="full against modified Newton (generalized-alpha, both models)")
    args = parser.parse_args()
    if args.newton:
        steps, repeats, t_end = ((2e-3,), 1, 0.2) if args.quick else (pendulum.CABLE_STEPS, 3,
                                                                      pendulum.T_END)
        solids = ((20, 1, 1),) if args.quick else ((40, 2, 2), (60, 3, 3))
        runs = [(pendulum_newton_rows, (element, h, repeats, t_end))
                for element in pendulum.ELEMENTS for h in steps]
        runs += [(solid_newton_rows, (divisions, 1)) for divisions in solids]
        for function, arguments in runs:
            for row in function(*arguments):
                print(json.dumps(row if args.label is None else {"label": args.label, **row}),
                      flush=True)
        return
    steps, rtols, repeats, t_end, reference_rtol = QUICK if args.quick else FULL
    for integrator in INTEGRATORS:
        for setting in steps if integrator in IMPLICIT else rtols:
            row = run(integrator, setting, repeats, t_end, reference_rtol)
            if args.label is not None:
                row = {"label": args.label, **row}
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
