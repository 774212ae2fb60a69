"""Peer rows: our planar cable pendulum against Exudyn's, time to error in the same run.

The flexible pendulum of Berzeri and Shabana (docs/benchmarks.rst sec. 5,
:mod:`~ancf_fem.studies.scenes.pendulum`) with the planar cable: L = 1.2 m,
A = 0.0018 m^2, I = 1.215e-8 m^4, rho = 5540 kg/m^3, E = 0.7e6 N/m^2
(EA = 1260 N, EI = 8.505e-3 N m^2, rho A = 9.972 kg/m), gravity 9.81 m/s^2
along -y, pinned at node 0 and released from rest along +x. Two codes
integrate it with generalized-alpha (Chung-Hulbert parameters of the same
spectral radius :data:`RHO_INF` in both) over the same halving fixed steps:

* ours: ``pendulum.build(n_elements, element="2222")`` (a
  :class:`~ancf_fem.model.bodies.cable.Cable` with 5 Gauss points for the axial term
  and 3 for bending, Exudyn's default rule; the pin eliminated before the
  run), :func:`~ancf_fem.solvers.integrate` with ``Scheme.generalized_alpha(RHO_INF)``
  and :data:`OUR_NEWTON` Newton in the compiled step loop (band Cholesky,
  ``tol`` 1e-10), storing only the first and last states; the reference is the same
  model integrated by DOP853 at ``pendulum.REFERENCE_RTOL`` (time-exact to
  its tolerance: the demo measured 2.7e-8 L at rtol 1e-8);
* Exudyn (the optional extra ``peers``): :func:`build_exudyn_pendulum`, its
  planar ANCF cable ``ObjectANCFCable2D`` with the same EA, EI and rho A,
  gravity as mass-proportional loads, the pin as ``CoordinateConstraint`` s
  on the two position coordinates of node 0 (Lagrange multipliers, index
  3), ``SolveDynamic`` with ``GeneralizedAlpha`` at ``spectralRadius`` =
  RHO_INF, fixed steps, its default modified Newton (``relativeTolerance``
  1e-8, ``absoluteTolerance`` 1e-10; the Jacobian is kept over steps while
  the iteration contracts) and the sparse LU (``EigenSparse``), for each
  integration variant of ``exudyn_peer.PEER_VARIANTS`` (``"default"``:
  5 and 3 Gauss points for the axial and bending terms, our model;
  ``"useReducedOrderIntegration=2"``: 3 Lobatto points axial and 2 Gauss
  bending). Its reference is the
  same model at the step ``steps[-1] / REFERENCE_REFINEMENT``: Exudyn's
  explicit integrators (DOPRI5, ODE23, with ``eliminateConstraints``) were
  tried first and converge, as their tolerance tightens, to a tip 2.5e-3 m
  away from generalized-alpha's limit already at t = 0.2 s (where our DOP853
  and generalized-alpha agree to 3e-7 m), so they are not used. The
  reference's own error is estimated by Richardson from a second run at
  twice its step: |tip(h_r) - tip(2 h_r)| / (2^2 - 1) / L (order 2, which the
  series measures).

Each code's error is |r_tip(t_end) - r_ref(t_end)| / L against its own
reference, so that it measures the time discretization alone; the two
references differ by the model difference, reported beside
(:func:`model_difference`): the strain measures are the same (Exudyn's
documentation: eps = |r'| - 1, the bending moment EI (kappa - kappa_0)
with the material curvature), and so are the rules of the default variant:
the two references then agree to about 1e-7 L, the size of Exudyn's
reference error. With our cable's default 3 Lobatto axial points (statics
of slender cables) the 16-element model's upper axial modes are 30-60 %
too stiff, and its time error stalled between h = 1e-3 and 2.5e-4 at 4 to
12 times Exudyn's (issue 17, item 6; the pendulum scene's docstring).

Measured (16 elements, 1 s, one BLAS thread, medians of 3, ``python -m
ancf_fem.studies.peers``): the same errors in both codes, 6.29e-3, 8.0e-4,
4.8e-4, 1.6e-4, 4.0e-5 L at h = 2e-3 ... 1.25e-4 s (the two references 1.6e-7 L
apart, Exudyn's own error estimate), ours in 0.038, 0.062, 0.105, 0.153,
0.300 s and Exudyn's in 0.039, 0.062, 0.092, 0.144, 0.262 s: to 1e-2 L 0.96
and to 1e-3 L 1.00 times Exudyn's time (0.59 and 0.42 of its reduced
integration, whose model stalls near 1e-2 L). Per iteration the two codes
cost alike (12-13 us at 1.25e-4 s); Exudyn keeps one Jacobian for the whole
run at the small steps, we renew it 28 times. Before the compiled step loop
(Python loop on the compiled kernels, 3 Lobatto axial points) the ratios were
37 and 158. :func:`step_series` times both codes at every (n, h) of
:data:`SERIES`: ours / Exudyn's 0.56-1.15 with modified Newton and 0.69-2.0
with full Newton (``python -m ancf_fem.studies.peers --series``).

Times: each (code, step) runs ``repeats`` times after one unprinted warm-up
run per code; ``seconds`` (``t_solve_s``) is the median time of the
integration alone, ``t_build_s`` the median of building the model. Take them
with one BLAS thread: ``python -m ancf_fem.studies.peers`` restarts itself
with ``OPENBLAS_NUM_THREADS=1`` (and the OpenMP and MKL counterparts)
unless the caller set it, because ``python -m`` imports numpy (through
``ancf_fem``) before this module runs; a caller in its own process (the
report) sets it itself. ``blas_threads`` records the setting.

Time to error (:func:`time_to_error_rows`): ``scenes.cantilever.time_to_error``
with the number of steps as its refinement level: the solve time
interpolated log-log in the error between the two steps around each target,
and the ratios of our time to each Exudyn variant's.

Functions (every row a flat dict with ``study`` = ``"pendulum"``, ``kind``,
``model``, ``error`` and ``seconds``: the contract of the report's hooks,
:mod:`ancf_fem.studies.report`):

* ``peer_comparison(quick=False) -> list[dict]``: the report's hook:
  :func:`pendulum_rows` with :data:`QUICK` or :data:`FULL`.
* ``pendulum_rows(n_elements, t_end, steps, repeats=3, targets=TARGETS) ->
  list[dict]``: our reference and runs, then per Exudyn variant its reference
  and runs, the model differences and the time-to-error rows; without
  Exudyn our rows, their time-to-error rows and the skip row
  (:func:`skipped_row`). ``steps`` must decrease and divide ``t_end``.
* ``our_pendulum(n_elements, t_end, steps, repeats=3) -> list[dict]``: our
  reference row, then one run row per step.
* ``exudyn_pendulum(exu, n_elements, t_end, steps, variant="default",
  repeats=3) -> list[dict]``: Exudyn's reference row, then one run row per step.
* ``model_difference(ours, peer) -> dict``: the distance of two reference
  rows' tips at t_end, / L.
* ``time_to_error_rows(rows, targets=TARGETS) -> list[dict]``: one row per
  (code, variant, target) from the run rows.
* ``skipped_row() -> dict``: the row saying that Exudyn is not installed.
* ``profile_ours(n_elements, t_end, h) -> dict``: cProfile of one of our
  runs, the shares of its time by phase and the top cumulative costs.
* ``build_exudyn_pendulum(exu, n_elements, integration=0) -> (container,
  mbs, tip node)``: the Exudyn model, assembled.

Keys of a run row (``kind`` ``"run"``): ``code``, ``element``, ``variant``,
``model`` (code, element and variant), ``integrator``, ``settings``,
``version``, ``n_elements``, ``n_dofs`` (every coordinate, the pinned ones
included), ``n_unknowns`` (what Newton solves for: ours after eliminating the
pin, Exudyn's with its 2 multipliers), ``h``, ``n_steps``, ``t_end``,
``success``, ``message``, ``tip`` [x, y] at t_end, ``error``, ``order``
(log2 of the error ratio to the previous, twice larger step; None first),
``newton_iterations``, ``jacobians`` (tangent evaluations and
factorizations, ours; Jacobian updates, Exudyn), ``seconds`` and
``t_solve_s`` (the same: median solve), ``t_build_s``, ``repeats``,
``blas_threads``. A reference row (``kind`` ``"reference"``) has the
same keys, with ``error`` the estimate of its own error (None for DOP853)
and ``method``. A model-difference row: ``variant``, ``tip_ancf_fem``,
``tip_exudyn``, ``error`` (the difference / L), ``reference_errors``. A
time-to-error row: ``code``, ``variant``, ``target`` (the error / L to reach),
``reached``, ``seconds`` (interpolated), ``steps_to_target`` (the number of
steps at which the interpolated error meets the target, a real number),
``t_first_s`` and ``steps_first`` (the first run below the target), ``method``
and, on the Exudyn rows, ``ratio_ours`` and ``ratio_ours_first`` (our time /
theirs). Its ``error`` and ``n_steps`` are None: those columns hold measured
runs only (every row has the same keys), and the report's summary line of such
a row reads as the time to reach its target.

    python -m ancf_fem.studies.peers [--quick] [--profile]

prints one JSON object per row (``--profile``: a last line from
:func:`profile_ours` at the second-finest step).
"""

from __future__ import annotations

import argparse
import cProfile
import json
import math
import os
import pstats
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from ..solvers import Scheme, integrate
from ..validation import number_in, positive_int
from .harness import observed_orders
from .provenance import blas_threads, package_version
from .scenes import pendulum
from .scenes.cantilever import target_key, time_to_error
from .scenes.exudyn_peer import PEER_ELEMENT, PEER_VARIANTS, load_exudyn, peer_skipped_row

__all__ = ["FULL", "PEER_COMPARISON_COLUMNS", "QUICK", "REFERENCE_REFINEMENT", "RHO_INF", "SERIES",
           "TARGETS", "build_exudyn_pendulum", "exudyn_pendulum", "main", "model_difference",
           "our_pendulum", "peer_comparison", "pendulum_rows", "profile_ours", "skipped_row",
           "step_series", "time_to_error_rows"]

#: Spectral radius of generalized-alpha at h omega -> inf, both codes (Exudyn needs < 1 with
#: its index-3 constraints).
RHO_INF = 0.8
#: Our element, compared by ``time_to_error`` with Exudyn's ``PEER_ELEMENT``.
OUR_ELEMENT = "ElementCableANCF2222"
#: Exudyn's reference step is the finest step of the series divided by this.
REFERENCE_REFINEMENT = 16
#: Errors / L whose time to reach the summary gives.
TARGETS = (1e-2, 1e-3)
#: The full series: 16 elements, 1 s (the demo's), steps from 2e-3 s (the cable demo's
#: coarsest) to 1.25e-4 s, the first at which ours is below 1e-3 L (4.0e-4 L; 2.0e-3 L at 2.5e-4).
FULL = {"n_elements": pendulum.N_ELEMENTS, "t_end": pendulum.T_END,
        "steps": (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4), "repeats": 3}
#: The quick series (the report's quick and default modes): the demo's quick model and span;
#: its errors are 1e-4 to 3e-5 L (measured), so its targets lie between its two steps.
QUICK = {"n_elements": pendulum.QUICK["n_elements"], "t_end": pendulum.QUICK["t_end"],
         "steps": pendulum.QUICK["steps"], "repeats": 1, "targets": (5e-5, 3e-5)}
EA = pendulum.MATERIAL.E * pendulum.SECTION.area
EI = pendulum.MATERIAL.E * pendulum.SECTION.second_moments[1]  # I3: bending in the x-y plane
MASS_PER_LENGTH = pendulum.MATERIAL.rho * pendulum.SECTION.area
#: Our Newton mode in the comparison (Exudyn's default is a modified Newton too).
OUR_NEWTON = "modified"
OUR_SETTINGS = (f"integrate, Scheme.generalized_alpha({RHO_INF}) (index 3, scaled Newton matrix), "
                f"{OUR_NEWTON} Newton, the compiled step loop and band Cholesky, tol=1e-10; "
                f"pin eliminated")
#: The step series of :func:`step_series`: every (n_elements, h) at which both codes run.
SERIES = {"n_elements": (16, 32, 64), "steps": (4e-3, 2e-3, 1e-3, 5e-4), "t_end": 1.0,
          "repeats": 3}
PEER_SETTINGS = (f"SolveDynamic GeneralizedAlpha spectralRadius={RHO_INF}, fixed step, "
                 f"modified Newton defaults (relativeTolerance=1e-8, absoluteTolerance=1e-10), "
                 f"EigenSparse; pin by 2 CoordinateConstraints (index 3)")
#: The BLAS thread variables set to 1 when the module runs as a script.
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def skipped_row() -> dict:
    """The row saying that Exudyn is not installed (``exudyn_peer.peer_skipped_row``)."""
    return {"study": "pendulum", "kind": "skipped", "model": "exudyn", "error": None,
            "seconds": None, **peer_skipped_row()}


def _check_series(t_end, steps):
    """(t_end, steps as floats, numbers of steps): decreasing steps that divide t_end."""
    t_end = number_in("t_end", t_end, 0.0)
    steps = tuple(number_in("steps", h, 0.0, t_end) for h in steps)
    if len(steps) < 1 or any(fine >= coarse for coarse, fine in zip(steps, steps[1:])):
        raise ValueError(f"steps: expected one or more decreasing time steps, got {steps}")
    counts = []
    for h in steps:
        n = round(t_end / h)
        if abs(n * h - t_end) > 1e-9 * t_end:  # Exudyn takes numberOfSteps equal steps
            raise ValueError(f"steps: expected steps that divide t_end = {t_end:g}, got {h:g} "
                             f"({t_end / h:.6g} steps)")
        counts.append(n)
    return t_end, steps, counts


def _row(kind, code, variant, n_elements, h, n_steps, t_end, tip, solves, builds, **more):
    """The keys every run and reference row has (``more``: the rest)."""
    element = OUR_ELEMENT if code == "ancf_fem" else PEER_ELEMENT
    seconds = statistics.median(solves)
    return {"study": "pendulum", "kind": kind, "code": code, "element": element,
            "variant": variant, "model": f"{code} {element} {variant}", "n_elements": n_elements,
            "h": h, "n_steps": n_steps, "t_end": t_end,
            "tip": None if tip is None else [float(x) for x in tip],
            "seconds": seconds, "t_solve_s": seconds, "t_build_s": statistics.median(builds),
            "repeats": len(solves), "blas_threads": blas_threads(), **more}


def _with_errors(reference, runs):
    """``runs`` with ``error`` (against ``reference``'s tip, / L) and ``order`` filled in."""
    target = np.array(reference["tip"])
    for run in runs:
        run["error"] = (None if run["tip"] is None else
                        float(np.linalg.norm(np.array(run["tip"]) - target) / pendulum.LENGTH))
    errors = [math.nan if run["error"] is None else run["error"] for run in runs]
    for run, order in zip(runs, observed_orders(errors, [run["h"] for run in runs])):
        run["order"] = None if math.isnan(order) else float(order)
    return [reference, *runs]


# ----------------------------------------------------------------------------------------------
# Ours


def _run_ours(n_elements, h, t_end, n_steps):
    """(build seconds, solve seconds, tip or None, result, reduced system) of one run."""
    start = time.perf_counter()
    body, reduced = pendulum.build(n_elements, "2222")
    built = time.perf_counter()
    result = _integrate_ours(reduced, h, t_end, n_steps)
    solved = time.perf_counter()
    tip = pendulum.tip_positions(body, reduced, result)[-1, :2] if result.success else None
    return built - start, solved - built, tip, result, reduced


def _integrate_ours(reduced, h, t_end, n_steps, newton=OUR_NEWTON, loop="auto"):
    """Our generalized-alpha run of ``reduced`` from its initial state, storing the last state."""
    return integrate(reduced, *reduced.initial_state(), t_end, h,
                     scheme=Scheme.generalized_alpha(RHO_INF), newton=newton, loop=loop,
                     store_every=n_steps + 1, progress=False)  # first and last state only


def _our_reference(n_elements, t_end):
    """Our reference row: the same model by DOP853 at ``pendulum.REFERENCE_RTOL``."""
    start = time.perf_counter()
    body, reduced = pendulum.build(n_elements, "2222")
    built = time.perf_counter()
    result = pendulum.simulate_explicit(reduced, "DOP853", pendulum.REFERENCE_RTOL, t_end)
    solved = time.perf_counter()
    tip = pendulum.tip_positions(body, reduced, result)[-1, :2]
    return _row("reference", "ancf_fem", "default", n_elements, None, result.n_steps, t_end, tip,
                [solved - built], [built - start], error=None,
                method=f"DOP853 at rtol {pendulum.REFERENCE_RTOL:g} (error-controlled steps), "
                       f"time-exact to its tolerance",
                integrator="DOP853", settings="integrate_explicit (Cholesky coordinates)",
                version=package_version(), success=True, message="",
                **_our_sizes(reduced), newton_iterations=0, jacobians=0)


def _our_sizes(reduced):
    """n_dofs (every coordinate) and n_unknowns (after eliminating the pin) of our pendulum."""
    return {"n_dofs": reduced.report["coordinates"],
            "n_unknowns": reduced.report["independent_coordinates"]}


def our_pendulum(n_elements, t_end, steps, repeats=3) -> list[dict]:
    """Our reference row, then one run row per step (see the module docstring for the keys)."""
    n_elements = positive_int("n_elements", n_elements, 1)
    repeats = positive_int("repeats", repeats, 1)
    t_end, steps, counts = _check_series(t_end, steps)
    runs = []
    for h, n_steps in zip(steps, counts):
        builds, solves = [], []
        for _ in range(repeats):
            build_s, solve_s, tip, result, reduced = _run_ours(n_elements, h, t_end, n_steps)
            builds.append(build_s)
            solves.append(solve_s)
        runs.append(_row("run", "ancf_fem", "default", n_elements, h, n_steps, t_end, tip, solves,
                         builds, integrator=f"generalized-alpha rho_inf={RHO_INF}",
                         settings=OUR_SETTINGS, version=package_version(),
                         success=bool(result.success), message=result.message,
                         **_our_sizes(reduced),
                         newton_iterations=int(result.newton_iterations),
                         jacobians=int(result.factorizations), loop=result.loop))
    return _with_errors(_our_reference(n_elements, t_end), runs)


# ----------------------------------------------------------------------------------------------
# Exudyn


def build_exudyn_pendulum(exu, n_elements, integration=0):
    """(system container, mbs, tip node) of Exudyn's planar cable pendulum, assembled.

    ``integration`` is ``useReducedOrderIntegration`` of ``ObjectANCFCable2D``.
    """
    from exudyn.beams import GenerateBeamElementsAlongLine
    from exudyn.itemInterface import ObjectANCFCable2D
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    template = ObjectANCFCable2D(massPerLength=MASS_PER_LENGTH, bendingStiffness=EI,
                                 axialStiffness=EA, useReducedOrderIntegration=integration)
    # gravity: a LoadMassProportional per element; the pin: CoordinateConstraints on r_x, r_y
    # of node 0 (its slope stays free)
    cable = GenerateBeamElementsAlongLine(mbs, [0.0, 0.0, 0.0], [pendulum.LENGTH, 0.0, 0.0],
                                          n_elements, template,
                                          gravity=[0.0, -pendulum.GRAVITY, 0.0],
                                          groundConstraintsStart=[1, 1, 0, 0])
    mbs.Assemble()
    return container, mbs, cable["nodes"][-1]


def _solve_exudyn(exu, mbs, h, t_end, n_steps):
    """Exudyn's generalized-alpha run (settings: PEER_SETTINGS); (success, message, counts)."""
    settings = exu.SimulationSettings()
    integration = settings.timeIntegration
    integration.endTime = t_end
    integration.numberOfSteps = n_steps
    integration.adaptiveStep = False
    integration.verboseMode = 0
    integration.generalizedAlpha.spectralRadius = RHO_INF
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.solution.file.write = False
    printing = exu.config.printToConsole
    exu.config.printToConsole = False  # its failure message would break the JSON lines
    try:
        success = bool(mbs.SolveDynamic(settings,
                                        solverType=exu.DynamicSolverType.GeneralizedAlpha))
        message = "" if success else "SolveDynamic returned False"
    except exu.SolverError as error:
        success, message = False, str(error)
    finally:
        exu.config.printToConsole = printing
    counts = mbs.sys["dynamicSolver"].it
    return success, message, (int(counts.newtonStepsCount), int(counts.newtonJacobiCount))


def _run_exudyn(exu, n_elements, integration, h, t_end, n_steps):
    """(build seconds, solve seconds, tip or None, success, message, counts, mbs) of one run."""
    start = time.perf_counter()
    _, mbs, tip_node = build_exudyn_pendulum(exu, n_elements, integration)
    built = time.perf_counter()
    success, message, counts = _solve_exudyn(exu, mbs, h, t_end, n_steps)
    solved = time.perf_counter()
    tip = (mbs.GetNodeOutput(tip_node, exu.OutputVariableType.Position)[:2] if success
           else None)
    return built - start, solved - built, tip, success, message, counts, mbs


def _exudyn_row(exu, kind, variant, n_elements, h, t_end, n_steps, repeats):
    """Exudyn's row of ``kind`` ("run" or "reference") at the step ``h``."""
    builds, solves = [], []
    for _ in range(repeats):
        build_s, solve_s, tip, success, message, counts, mbs = _run_exudyn(
            exu, n_elements, PEER_VARIANTS[variant], h, t_end, n_steps)
        builds.append(build_s)
        solves.append(solve_s)
    n_dofs = mbs.systemData.ODE2Size()
    return _row(kind, "exudyn", variant, n_elements, h, n_steps, t_end, tip, solves, builds,
                integrator=f"generalized-alpha spectralRadius={RHO_INF}",
                settings=PEER_SETTINGS, version=exu.__version__, success=success,
                message=message, n_dofs=n_dofs, n_unknowns=n_dofs + mbs.systemData.AEsize(),
                newton_iterations=counts[0], jacobians=counts[1])


def exudyn_pendulum(exu, n_elements, t_end, steps, variant="default", repeats=3) -> list[dict]:
    """Exudyn's reference row, then one run row per step (keys: the module docstring).

    The reference runs at ``steps[-1] / REFERENCE_REFINEMENT`` (once, and once at
    twice that step for its Richardson error estimate).
    """
    n_elements = positive_int("n_elements", n_elements, 1)
    repeats = positive_int("repeats", repeats, 1)
    if variant not in PEER_VARIANTS:
        raise ValueError(f"variant: expected one of {tuple(PEER_VARIANTS)}, got "
                         f"{variant!r}")
    t_end, steps, counts = _check_series(t_end, steps)
    runs = [_exudyn_row(exu, "run", variant, n_elements, h, t_end, n, repeats)
            for h, n in zip(steps, counts)]
    n_reference = counts[-1] * REFERENCE_REFINEMENT
    reference, coarser = (_exudyn_row(exu, "reference", variant, n_elements, t_end / n, t_end, n,
                                      1) for n in (n_reference, n_reference // 2))
    if reference["tip"] is None or coarser["tip"] is None:
        raise RuntimeError(f"Exudyn's reference of the pendulum ({variant}, h = "
                           f"{reference['h']:g} and twice that) failed: "
                           f"{reference['message'] or coarser['message']}")
    reference["error"] = float(np.linalg.norm(np.subtract(reference["tip"], coarser["tip"]))
                               / 3 / pendulum.LENGTH)
    reference["method"] = (f"the same model at h = {reference['h']:.6g} (finest step / "
                           f"{REFERENCE_REFINEMENT}); error: Richardson estimate |tip(h) - "
                           f"tip(2 h)| / 3 / L")
    return _with_errors(reference, runs)


# ----------------------------------------------------------------------------------------------
# Comparison


def model_difference(ours, peer) -> dict:
    """The distance of two reference rows' tips at t_end / L: the difference of the models."""
    for name, row in (("ours", ours), ("peer", peer)):
        if row.get("kind") != "reference":
            raise ValueError(f"{name}: expected a reference row (kind 'reference'), got kind "
                             f"{row.get('kind')!r}")
    if ours["t_end"] != peer["t_end"]:
        raise ValueError(f"peer: expected the t_end of ours, {ours['t_end']}, got "
                         f"{peer['t_end']}")
    difference = np.linalg.norm(np.subtract(ours["tip"], peer["tip"])) / pendulum.LENGTH
    return {"study": "pendulum", "kind": "model difference",
            "model": f"model difference ancf_fem - exudyn {peer['variant']}",
            "variant": peer["variant"], "t_end": ours["t_end"], "n_elements": ours["n_elements"],
            "tip_ancf_fem": ours["tip"], "tip_exudyn": peer["tip"], "error": float(difference),
            "seconds": None, "reference_errors": [ours["error"], peer["error"]],
            "note": "|tip of our DOP853 reference - tip of Exudyn's fine-step reference| / L "
                    "at t_end; reference_errors: their estimated own errors (None: DOP853, "
                    "time-exact to its tolerance)"}


def time_to_error_rows(rows, targets=TARGETS) -> list[dict]:
    """One row per (code, variant, target) of the run rows: ``time_to_error`` by steps.

    ``time_to_error`` orders and interpolates a code's rows by
    ``n_elements``; here the refinement is the number of steps, so the rows go
    in with ``n_elements`` = ``n_steps`` and its answers come out as
    ``steps_to_target`` and ``steps_first``.
    """
    runs = [{**row, "n_elements": row["n_steps"]} for row in rows if row.get("kind") == "run"]
    summary = time_to_error(runs, targets, ours=OUR_ELEMENT, peer=PEER_ELEMENT)
    out = []
    for entry in summary["entries"]:
        for target in targets:
            reach = entry[target_key(target)]
            line = {"study": "pendulum", "kind": "time to error", "code": entry["code"],
                    "variant": entry["variant"],
                    "model": f"{entry['code']} {entry['element']} {entry['variant']}",
                    "target": target, "error": None, "n_steps": None, "reached": reach["reached"],
                    "seconds": reach["t_solve_s"], "steps_to_target": reach["n_elements"],
                    "t_first_s": reach["t_first_s"], "steps_first": reach["n_elements_first"],
                    "method": reach["method"].replace("elements", "steps")}
            if entry["code"] == "exudyn":
                ratio = summary["ratios"][target_key(target)][
                    f"{OUR_ELEMENT} / {PEER_ELEMENT} {entry['variant']}"]
                line.update(ratio_ours=ratio["interpolated"],
                            ratio_ours_first=ratio["first_reached"])
            out.append(line)
    return out


def pendulum_rows(n_elements, t_end, steps, repeats=3, targets=TARGETS) -> list[dict]:
    """Every row of the comparison (see the module docstring); Exudyn's only if installed."""
    n_elements = positive_int("n_elements", n_elements, 1)
    t_end, steps, counts = _check_series(t_end, steps)
    exu = load_exudyn()
    # warm-up runs (first calls of the numpy, scipy and Exudyn paths), not reported
    _run_ours(n_elements, steps[0], t_end, counts[0])
    if exu is not None:
        _run_exudyn(exu, n_elements, 0, steps[0], t_end, counts[0])
    ours = our_pendulum(n_elements, t_end, steps, repeats)
    if exu is None:
        return [*ours, *time_to_error_rows(ours, targets), skipped_row()]
    peers = {variant: exudyn_pendulum(exu, n_elements, t_end, steps, variant, repeats)
             for variant in PEER_VARIANTS}
    differences = [model_difference(ours[0], rows[0]) for rows in peers.values()]
    everything = [*ours, *(row for rows in peers.values() for row in rows)]
    return [*everything, *differences, *time_to_error_rows(everything, targets)]


def _timed(run, repeats):
    """(median seconds of ``repeats`` calls of ``run()`` after one more, the first call's
    seconds, the last result)."""
    start = time.perf_counter()
    result = run()
    first = time.perf_counter() - start
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return statistics.median(times), first, result


def step_series(n_elements=SERIES["n_elements"], steps=SERIES["steps"], t_end=SERIES["t_end"],
                repeats=SERIES["repeats"]) -> list[dict]:
    """Solve times of both codes at the same (n_elements, h), their ratio measured in the same run.

    One row (``kind`` "series") per (n_elements, h, our Newton mode): our
    ``seconds`` (median of ``repeats``, the model built once; the integration
    alone, as Exudyn's), ``compile_s`` (our first call's time minus the
    median: the compilation or the loading of the cached machine code in
    this process), ``loop``, Exudyn's ``exudyn_seconds`` (default variant,
    the same model built once per run as in :func:`exudyn_pendulum`: its
    solve alone) and ``ratio`` = ours / Exudyn's; without Exudyn ``ratio``
    and ``exudyn_seconds`` are None. ``error`` is None: the errors are those
    of :func:`pendulum_rows`.
    """
    t_end, steps, counts = _check_series(t_end, steps)
    repeats = positive_int("repeats", repeats, 1)
    exu = load_exudyn()
    rows = []
    for n in n_elements:
        n = positive_int("n_elements", n, 1)
        _, reduced = pendulum.build(n, "2222")
        for h, n_steps in zip(steps, counts):
            peer = None
            if exu is not None:
                _run_exudyn(exu, n, 0, h, t_end, n_steps)  # warm-up
                peer = statistics.median(_run_exudyn(exu, n, 0, h, t_end, n_steps)[1]
                                         for _ in range(repeats))
            for newton in ("modified", "full"):
                seconds, first, result = _timed(
                    lambda: _integrate_ours(reduced, h, t_end, n_steps, newton), repeats)
                rows.append({
                    "study": "pendulum", "kind": "series", "model": f"ancf_fem {OUR_ELEMENT}",
                    "n_elements": n, "h": h, "n_steps": n_steps, "t_end": t_end,
                    "newton": newton, "loop": result.loop, "success": bool(result.success),
                    "newton_iterations": int(result.newton_iterations),
                    "jacobians": int(result.factorizations), "seconds": seconds,
                    "compile_s": max(first - seconds, 0.0),
                    "us_per_iteration": 1e6 * seconds / max(result.newton_iterations, 1),
                    "exudyn_seconds": peer, "ratio": None if peer is None else seconds / peer,
                    "error": None, "repeats": repeats, "blas_threads": blas_threads()})
    return rows


#: The columns of the report's table of :func:`peer_comparison` (peers.csv keeps every key).
PEER_COMPARISON_COLUMNS = ("kind", "model", "h", "n_steps", "error", "seconds",
                           "newton_iterations", "jacobians", "target", "steps_to_target",
                           "ratio_ours")


def peer_comparison(quick=False, repeats=None) -> list[dict]:
    """The report's hook: :func:`pendulum_rows` with :data:`QUICK` or :data:`FULL` (their
    ``repeats`` unless ``repeats`` is given)."""
    settings = dict(QUICK if quick else FULL)
    if repeats is not None:
        settings["repeats"] = positive_int("repeats", repeats, 1)
    return pendulum_rows(**settings)


# ----------------------------------------------------------------------------------------------
# Profile


def _cumulative(stats, file_end, name):
    """Cumulative seconds of the function ``name`` in a file whose path ends with ``file_end``."""
    return sum(v[3] for (f, _, n), v in stats.items() if f.endswith(file_end) and n == name)


def profile_ours(n_elements, t_end, h) -> dict:
    """cProfile of one of our runs in the Python loop (cProfile does not see into the compiled
    one): shares of the integration time by phase, top costs.

    The phases overlap where one calls the other (``of which`` in the name).
    """
    t_end, (h,), (n_steps,) = _check_series(t_end, (h,))
    _run_ours(n_elements, h, t_end, n_steps)  # warm up
    _, reduced = pendulum.build(n_elements, "2222")
    profile = cProfile.Profile()
    profile.enable()  # the integration only: the shares are of its time
    result = _integrate_ours(reduced, h, t_end, n_steps, loop="python")
    profile.disable()
    stats = pstats.Stats(profile).stats
    total = max(v[3] for v in stats.values())  # the outermost call: integrate under the thread policy
    phases = {
        "reduced force and tangent: T^T f, T^T K T (ReducedSystem.forces)":
            _cumulative(stats, "model/system/reduced_system.py", "forces"),
        "of which the cable's force and tangent (CableAssembler)":
            _cumulative(stats, "model/assembly/cable.py", "internal_force_and_tangent"),
        "Newton matrix: scaled saddle-point matrix (Scheme.iteration_matrix)":
            _cumulative(stats, "solvers/scheme.py", "iteration_matrix"),
        "sparse LU factorization (SuperLU gstrf)":
            sum(v[3] for (f, _, n), v in stats.items() if n.endswith("gstrf>")),
        "constraints and their Jacobian (ReducedSystem.constraints)":
            _cumulative(stats, "model/system/reduced_system.py", "constraints"),
        "scipy.sparse matrix construction and checks (_compressed.__init__, all callers)":
            _cumulative(stats, "scipy/sparse/_compressed.py", "__init__"),
    }
    top = sorted(((v[3], f"{Path(f).parent.name}/{Path(f).name}:{n}") for (f, _, n), v
                  in stats.items()), reverse=True)[1:13]
    return {"study": "pendulum", "kind": "profile", "model": f"ancf_fem {OUR_ELEMENT} default",
            "n_elements": n_elements, "h": h, "t_end": t_end, "n_steps": n_steps,
            "newton_iterations": int(result.newton_iterations),
            "jacobians": int(result.factorizations), "seconds_profiled": total,
            "seconds_per_iteration": total / max(result.newton_iterations, 1),
            "shares": {name: seconds / total for name, seconds in phases.items()},
            "top_cumulative": [[name, seconds / total] for seconds, name in top],
            "error": None, "seconds": total, "blas_threads": blas_threads(),
            "note": "shares of the profiled integrate() time (cProfile adds overhead)"}


# ----------------------------------------------------------------------------------------------
# Script


def main(argv=None):
    """Print one JSON object per row of :func:`pendulum_rows` (and the profile with --profile)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"QUICK: {QUICK['n_elements']} elements over {QUICK['t_end']} s, "
                             f"steps {QUICK['steps']}, one run each")
    parser.add_argument("--profile", action="store_true",
                        help="profile our run at the second-finest step")
    parser.add_argument("--series", action="store_true",
                        help="only the solve times of both codes at the same (n, h), "
                             f"SERIES: {SERIES}")
    args = parser.parse_args(argv)
    if args.series:
        for row in step_series():
            print(json.dumps(row), flush=True)
        return
    settings = QUICK if args.quick else FULL
    for row in pendulum_rows(**settings):
        print(json.dumps(row), flush=True)
    if args.profile:
        steps = settings["steps"]
        print(json.dumps(profile_ours(settings["n_elements"], settings["t_end"],
                                      steps[max(len(steps) - 2, 0)])), flush=True)


if __name__ == "__main__":
    if any(name not in os.environ for name in BLAS_VARIABLES):
        os.environ.update({name: os.environ.get(name, "1") for name in BLAS_VARIABLES})
        os.execv(sys.executable, [sys.executable, "-m", "ancf_fem.studies.peers", *sys.argv[1:]])
    main()
