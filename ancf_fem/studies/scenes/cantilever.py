"""The k = 3 cantilever against the extensible elastica: our elements, Exudyn's, time to error.

The beam (also that of ``demos/cantilever.py``): L = 1, square section 0.01 x 0.01
(L/h = 100), E = 2.1e11, nu = 0, so EA = 2.1e7 and EI = E I3 = 175; clamped
at x = 0 and loaded at the tip by the dead force (0, -P) with
k = P L^2 / EI = 3 (docs/benchmarks.rst sec. 1, here at L/h = 100), over a mesh
series (:data:`MESHES`, :data:`QUICK_MESHES`). Every element that can model
it (:data:`ELEMENTS`, :func:`build`):

* ``ElementCableANCF2222`` and ``ElementCableANCF3223``: the planar and 3D
  :class:`~ancf_fem.model.bodies.cable.Cable` bodies with their default measures
  (axial strain |r'| - 1, curvature r' x r'' / |r'|^2);
* ``ElementBeamANCF3243`` and ``ElementBeamANCF3333``: the :class:`~ancf_fem.Beam`
  of the default model (ECM, nodal transverse strains, Timoshenko shear
  factors) with either element, and ``ElementBeamANCF2232``: the
  :class:`~ancf_fem.PlanarBeam` of the same model in plane stress (at nu = 0
  the same answers as the 3243);
* with the optional extra ``peers`` (``pip install -e .[peers]``), Exudyn's
  planar ANCF cable ``ObjectANCFCable2D`` on the same beam, in the same
  process (:func:`run_exudyn`; the model: :mod:`~ancf_fem.studies.scenes.exudyn_peer`),
  in each of its integration variants.

The error is |r_tip - r_ref| / L against the extensible elastica with the
same EA and EI (:func:`reference_tip`: :func:`ancf_fem.elastica.elastica_tip_load`
with ``axial_stiffness = EA L^2 / EI``: axial strain |r'| - 1, moment
EI dtheta/ds, shear-rigid). Our cables and Exudyn's (same measures) converge
to it; the 3243 converges to a shear-deformable rod, so its error levels off
at the model difference (7e-5 L at 256 elements): ``converges_to``
(:data:`CONVERGES_TO`) says which. Exudyn's error stops at 2.6e-9 L from 128
elements on: its Newton test takes relativeTolerance of the largest residual
of the first iteration (the linear predictor's overshoot, 3e4 times the
load), not of the load.

Root clamp: every coordinate of node 0 fixed (r and r_x; ours by leaving
them out of the free coordinates, Exudyn's by a ``CoordinateConstraint`` on
each of the 4 coordinates of its first node). Solvers: ours
:func:`~ancf_fem.solvers.static.solve_static` with its defaults (the whole
load at once, residual 1e-8 F and increment 1e-10 tests, the stability of the
result); Exudyn ``SolveStatic`` with its defaults (one load step, adaptive
step, full Newton, relativeTolerance 1e-8, absoluteTolerance 1e-10) and the
sparse LU (``LinearSolverType.EigenSparse``; the default dense solver costs
O(n^3)). Each repeat of :func:`run_ours` and :func:`run_exudyn` builds a
fresh model (``t_build_s``) and solves it (``t_solve_s``), medians of
``repeats``.

A row (:func:`result_row`) has ``code``, ``element``, ``variant``,
``n_elements``, ``n_dofs`` (all coordinates, the clamped ones included),
``error``, ``tip``, ``newton_iterations``, ``t_solve_s``, ``t_build_s``,
``converged``, ``converges_to``, ``settings``, ``version``,
``blas_threads`` and ``assembler``. :func:`time_to_error` summarizes rows:
for each (code, element, variant) the time to reach each target error
(:data:`TARGETS`) and the ratios of our planar cable's time to Exudyn's.
``benchmarks/bench_cantilever.py`` prints them as JSON lines.
"""

import functools
import math
import statistics
import time

import numpy as np
from skfem import MeshLine1

from ... import (Beam, Material, PlanarBeam, RectangularSection, straight_beam,
                  straight_planar_beam)
from ...elastica import elastica_tip_load
from ...elements import ElementBeamANCF3333, cable_coordinates
from ...model.bodies.cable import Cable
from ...model.system.supports import free_coordinates
from ...solvers.static import ConvergenceError, solve_static
from ..provenance import blas_threads, package_version
from .exudyn_peer import (PEER_ELEMENT, PEER_VARIANTS, STATIC_SETTINGS, build_cantilever,
                          static_solve)

LENGTH = 1.0
SECTION = RectangularSection(height=0.01, width=0.01)
MATERIAL = Material(E=2.1e11, nu=0.0, rho=7850.0)
K = 3.0
EA = MATERIAL.E * SECTION.area
EI = MATERIAL.E * SECTION.second_moments[1]
TIP_FORCE = K * EI / LENGTH**2
ELEMENTS = ("ElementCableANCF2222", "ElementCableANCF3223", "ElementBeamANCF2232",
            "ElementBeamANCF3243", "ElementBeamANCF3333")
MESHES = (2, 4, 8, 16, 32, 64, 128, 256)
QUICK_MESHES = (2, 4, 8, 16, 32)
TARGETS = (1e-3, 1e-6)
CONVERGES_TO = {"ElementCableANCF2222": "extensible elastica",
                "ElementCableANCF3223": "extensible elastica",
                "ElementBeamANCF2232": "shear-deformable rod (2232 default model, plane stress)",
                "ElementBeamANCF3243": "shear-deformable rod (3243 default model)",
                "ElementBeamANCF3333": "shear-deformable rod (3333, the 3243's default model)",
                PEER_ELEMENT: "extensible elastica"}
OUR_SETTINGS = "solve_static defaults (initial_step=1, residual_tol=1e-8, increment_tol=1e-10)"


@functools.lru_cache(maxsize=None)
def reference_tip():
    """Tip (x, y) of the extensible elastica with the beam's EA and EI (k = 3)."""
    exact = elastica_tip_load(K, axial_stiffness=EA * LENGTH**2 / EI)
    return (LENGTH * (1.0 - exact.tip_shortening), -LENGTH * exact.tip_deflection)


def tip_error(tip):
    """|tip - reference| / L; components beyond x, y must be zero in the reference."""
    tip = np.asarray(tip, dtype=float)
    reference = np.zeros(tip.size)
    reference[:2] = reference_tip()
    return float(np.linalg.norm(tip - reference) / LENGTH)


def build(element, n_elements):
    """(body, free coordinates, load vector): the cantilever of ``n_elements`` ``element``'s."""
    if element not in ELEMENTS:
        raise ValueError(f"element: expected one of {ELEMENTS}, got {element!r}")
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    if element == "ElementBeamANCF2232":
        body = PlanarBeam(mesh, straight_planar_beam(mesh), SECTION, MATERIAL)
    elif element in ("ElementBeamANCF3243", "ElementBeamANCF3333"):
        scalar = ElementBeamANCF3333() if element == "ElementBeamANCF3333" else None
        body = Beam(mesh, straight_beam(mesh, element=scalar), SECTION, MATERIAL, element=scalar)
    else:
        d = np.eye(2 if element == "ElementCableANCF2222" else 3)[0]
        e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
        body = Cable(mesh, e0, SECTION, MATERIAL)
    force = np.zeros(body.dim)
    force[1] = -TIP_FORCE
    clamped = np.arange(body.node_size)  # node 0: r and every gradient
    return body, free_coordinates(body, clamped), body.point_force(LENGTH, force)


def result_row(code, element, variant, n_elements, n_dofs, tip, iterations, t_solve, t_build,
               converged, settings, version):
    """The row of one (code, element, variant, mesh) without ``assembler`` (module docstring)."""
    return {"code": code, "element": element, "variant": variant, "n_elements": n_elements,
            "n_dofs": int(n_dofs), "error": None if tip is None else tip_error(tip),
            "tip": None if tip is None else [float(x) for x in tip],
            "newton_iterations": int(iterations), "t_solve_s": t_solve, "t_build_s": t_build,
            "converged": converged, "converges_to": CONVERGES_TO[element],
            "settings": settings, "version": version, "blas_threads": blas_threads()}


def run_ours(element, n_elements, repeats=3, loop="auto"):
    """Build and solve ``repeats`` times; the JSON row (dict) with the median times.

    ``loop`` is ``solve_static``'s; a row of another loop than the default has
    the variant ``"loop=<loop>"`` (the solve time includes building the
    compiled model) and every row records the loop that ran in ``loop``.
    """
    builds, solves = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        body, free, load = build(element, n_elements)
        builds.append(time.perf_counter() - start)
        start = time.perf_counter()
        try:
            result = solve_static(body.internal_force_and_tangent, body.e0, free, load, loop=loop)
        except ConvergenceError as error:  # a row that says so, not a crash of the series
            tip, iterations, converged = None, error.total_iterations, False
        else:
            tip, iterations, converged = None, result.total_iterations, True
        solves.append(time.perf_counter() - start)
        if converged:
            tip = body.position(result.e, LENGTH)
    row = result_row("ancf_fem", element, "default" if loop == "auto" else f"loop={loop}",
                     n_elements, body.n_dofs, tip, iterations, statistics.median(solves),
                     statistics.median(builds), converged, OUR_SETTINGS, package_version())
    row["assembler"] = type(getattr(body, "assembler", None)).__name__
    row["loop"] = result.loop if converged else None
    return row


def run_exudyn(exu, n_elements, variant="default", repeats=3):
    """Exudyn's ObjectANCFCable2D on the same beam; the JSON row (same keys as :func:`run_ours`)."""
    builds, solves = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        container, mbs, tip_node = build_cantilever(exu, n_elements, PEER_VARIANTS[variant],
                                                    LENGTH, EA, EI, TIP_FORCE,
                                                    MATERIAL.rho * SECTION.area)
        builds.append(time.perf_counter() - start)
        start = time.perf_counter()
        converged, iterations = static_solve(exu, mbs)
        solves.append(time.perf_counter() - start)
    tip = (mbs.GetNodeOutput(tip_node, exu.OutputVariableType.Position)[:2]
           if converged else None)
    row = result_row("exudyn", PEER_ELEMENT, variant, n_elements, mbs.systemData.ODE2Size(), tip,
                     iterations, statistics.median(solves), statistics.median(builds), converged,
                     STATIC_SETTINGS, exu.__version__)
    row["assembler"] = None
    row["loop"] = None  # not ours
    return row


def target_key(target):
    """The key of a target error in :func:`time_to_error`'s entries and ratios: ``"1e-03"``."""
    return f"{target:.0e}"


def _reach(rows, target):
    """Time to reach ``target``: the first mesh below it, and log-log interpolated before it."""
    rows = sorted((r for r in rows if r["error"] is not None), key=lambda r: r["n_elements"])
    for i, row in enumerate(rows):
        if row["error"] <= target:
            break
    else:
        return {"reached": False, "n_elements_first": None, "t_first_s": None,
                "n_elements": None, "t_solve_s": None, "method": "not reached"}
    out = {"reached": True, "n_elements_first": row["n_elements"], "t_first_s": row["t_solve_s"]}
    if i == 0:
        return {**out, "n_elements": row["n_elements"], "t_solve_s": row["t_solve_s"],
                "method": "first mesh (already below the target)"}
    prev = rows[i - 1]
    w = math.log(target / prev["error"]) / math.log(row["error"] / prev["error"])

    def between(key):
        return math.exp((1 - w) * math.log(prev[key]) + w * math.log(row[key]))

    seconds = between("t_solve_s")
    method = f"log-log between {prev['n_elements']} and {row['n_elements']} elements"
    if seconds > row["t_solve_s"]:  # the coarser run was the slower: the finer one reaches it first
        seconds, method = row["t_solve_s"], method + ", capped at the first below it (faster)"
    return {**out, "n_elements": between("n_elements"), "t_solve_s": seconds, "method": method}


def time_to_error(rows, targets=TARGETS, ours="ElementCableANCF2222", peer=PEER_ELEMENT):
    """Summary of the rows: for each (code, element, variant) the time to reach each target.

    ``t_solve_s`` is log(t) interpolated linearly in log(error) between the
    last mesh above the target and the first below it (``t_first_s``: that
    first mesh's own time), and at most ``t_first_s`` (where the coarser run
    took longer); ``ratios`` divide the time of our planar cable
    (variant "default") by each Exudyn variant's, interpolated and first-reached.
    """
    groups = {}
    for row in rows:
        groups.setdefault((row["code"], row["element"], row["variant"]), []).append(row)
    entries = [{"code": code, "element": element, "variant": variant,
                **{target_key(t): _reach(group, t) for t in targets}}
               for (code, element, variant), group in groups.items()]
    ratios, goal = {}, []
    mine = next((e for e in entries if e["code"] == "ancf_fem" and e["element"] == ours
                 and e["variant"] == "default"), None)
    for entry in entries:
        if mine is None or entry["element"] != peer:
            continue
        for t in targets:
            a, b = mine[target_key(t)], entry[target_key(t)]
            ok = a["reached"] and b["reached"]
            ratio = {"interpolated": a["t_solve_s"] / b["t_solve_s"] if ok else None,
                     "first_reached": a["t_first_s"] / b["t_first_s"] if ok else None}
            ratios.setdefault(target_key(t), {})[f"{ours} / {peer} {entry['variant']}"] = ratio
            if entry["variant"] == "default":
                goal.append(ok and ratio["interpolated"] <= 2.0)
    return {"summary": "time_to_error", "targets": list(targets),
            "method": "t_solve_s: log-log interpolation of the solve time over the error between "
                      "the two meshes around the target; t_first_s: the first mesh below it",
            "entries": entries, "ratios": ratios,
            "goal": f"{ours} within 2x the time of {peer} (default) at every target",
            "goal_met": all(goal) if goal else None}
