"""Time to error on the k = 3 cantilever of ``demos/cantilever.py``: ours against Exudyn's cable.

The beam of the demo: L = 1, square section 0.01 x 0.01 (L/h = 100),
E = 2.1e11, nu = 0, so EA = 2.1e7 and EI = E I3 = 175; clamped at x = 0 and
loaded at the tip by the dead force (0, -P) with k = P L^2 / EI = 3, over a
mesh series. Every element that can model it:

* ``ElementCableANCF2222`` and ``ElementCableANCF3223``: the planar and 3D
  :class:`~ancf_fem.model.cable.Cable` bodies with their default measures
  (axial strain |r'| - 1, curvature r' x r'' / |r'|^2);
* ``ElementBeamANCF3243`` and ``ElementBeamANCF3333``: the :class:`~ancf_fem.Beam`
  of the default model (ECM, nodal transverse strains, Timoshenko shear
  factors) with either element, and ``ElementBeamANCF2232``: the
  :class:`~ancf_fem.PlanarBeam` of the same model in plane stress (at nu = 0
  the same answers as the 3243);
* with the optional extra ``peers`` (``pip install -e .[peers]``), Exudyn's
  planar ANCF cable ``ObjectANCFCable2D`` on the same beam, in the same process:
  its default integration (``variant`` "default": 5 Gauss points for the
  axial term, 3 for bending) and ``useReducedOrderIntegration=2`` (3 Lobatto
  points axial, 2 Gauss bending; the closest to our cable's 3 Lobatto + 3 Gauss).

The error is |r_tip - r_ref| / L against the extensible elastica with the
same EA and EI (:func:`ancf_fem.elastica.elastica_tip_load` with
``axial_stiffness = EA L^2 / EI``: axial strain |r'| - 1, moment EI dtheta/ds,
shear-rigid). Our cables and Exudyn's (same measures, checked in its
documentation: eps = |r'| - 1, K = e3 . r' x r'' / |r'|^2) converge to it;
the 3243 converges to a shear-deformable rod, so its error levels off at the
model difference (7e-5 L at 256 elements): ``converges_to`` says which.
Exudyn's error stops at 2.6e-9 L from 128 elements on: its Newton test takes
relativeTolerance of the largest residual of the first iteration (the
linear predictor's overshoot, 3e4 times the load), not of the load.

Root clamp: every coordinate of node 0 fixed (r and r_x; ours by leaving
them out of the free coordinates, Exudyn's by a ``CoordinateConstraint`` on
each of the 4 coordinates of its first node). Solvers: ours
:func:`~ancf_fem.solvers.static.solve_static` with its defaults (the whole
load at once, residual 1e-8 F and increment 1e-10 tests, the stability of the
result); Exudyn ``SolveStatic`` with its defaults (one load step, adaptive
step, full Newton, relativeTolerance 1e-8, absoluteTolerance 1e-10) and the
sparse LU (``LinearSolverType.EigenSparse``; the default dense solver costs
O(n^3)). Each repeat builds a fresh model (``t_build_s``) and solves it
(``t_solve_s``), medians of 3 (1 with ``--quick``), after one unprinted warm-up
solve per code. Run as a script it pins BLAS to one thread (``blas_threads``;
see the comment at the imports), as Exudyn runs on one.

Prints one JSON object per (code, element, variant, mesh) with ``code``,
``element``, ``variant``, ``n_elements``, ``n_dofs`` (all coordinates, the
clamped ones included), ``error``, ``tip``, ``newton_iterations``,
``t_solve_s``, ``t_build_s``, ``converged``, ``converges_to`` (and
``settings``, ``version``, ``assembler``, ``blas_threads``); then a line per code checking
its planar cable on BENCHMARKS.md sec. 1 (L = 2, b = h = 0.1, E = 2.07e11,
k = 3: the 12-digit tip of the extensible rod, at 128 and 256 elements); then one
summary line (:func:`time_to_error`) with, for each (code, element,
variant), the time to reach 1e-3 L and 1e-6 L and the ratios of our planar
cable to Exudyn's; with ``--profile`` a last line with the cProfile of our
planar cable at the first mesh that reaches 1e-6 L (:func:`profile_solve`).
Without Exudyn a line ``{"peer": "exudyn", "skipped": true, ...}`` says so.

    python benchmarks/bench_cantilever.py [--quick] [--label NAME] [--profile]
"""

import os
import sys

# One BLAS thread (Exudyn runs with numberOfThreads = 1), set before numpy loads OpenBLAS: on this
# 2-core machine its default 2 threads make the small dense eigh of solve_static's stability check
# 3-8x slower whenever another process is busy (16 elements: 6 ms -> 25 ms). An environment
# variable set by the caller wins; "default" when numpy was loaded before this module.
if "numpy" not in sys.modules:
    for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_name, "1")
BLAS_THREADS = os.environ.get("OPENBLAS_NUM_THREADS", "default")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import functools  # noqa: E402
import importlib.metadata  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import pstats  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from skfem import MeshLine1  # noqa: E402

from ancf_fem import (Beam, Material, PlanarBeam, RectangularSection, straight_beam,  # noqa: E402
                      straight_planar_beam)
from ancf_fem.elastica import elastica_tip_load  # noqa: E402
from ancf_fem.elements import ElementBeamANCF3333, cable_coordinates  # noqa: E402
from ancf_fem.model.cable import Cable  # noqa: E402
from ancf_fem.model.constraints import free_coordinates  # noqa: E402
from ancf_fem.solvers.static import ConvergenceError, solve_static  # noqa: E402

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))
import cantilever  # noqa: E402  (the demo's beam; demos/ is not a package)

LENGTH, SECTION, MATERIAL = cantilever.LENGTH, cantilever.SECTION, cantilever.MATERIAL
K = 3.0
EA = MATERIAL.E * SECTION.area
EI = MATERIAL.E * SECTION.second_moments[1]
TIP_FORCE = K * EI / LENGTH**2
ELEMENTS = ("ElementCableANCF2222", "ElementCableANCF3223", "ElementBeamANCF2232",
            "ElementBeamANCF3243", "ElementBeamANCF3333")
PEER_ELEMENT = "ObjectANCFCable2D"
#: Exudyn variants: name -> useReducedOrderIntegration
PEER_VARIANTS = {"default": 0, "useReducedOrderIntegration=2": 2}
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
PEER_SETTINGS = ("SolveStatic defaults (numberOfLoadSteps=1, adaptiveStep, full Newton, "
                 "relativeTolerance=1e-8 of the adapted initial residual, "
                 "absoluteTolerance=1e-10), EigenSparse")
#: BENCHMARKS.md sec. 1, extensible variant: L = 2, b = h = 0.1, E = 2.07e11, k = 3
SEC1 = dict(length=2.0, E=2.07e11, side=0.1, tip_displacement=(-0.508537304326, -1.207239854549))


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


def _row(code, element, variant, n_elements, n_dofs, tip, iterations, t_solve, t_build,
         converged, settings, version):
    return {"code": code, "element": element, "variant": variant, "n_elements": n_elements,
            "n_dofs": int(n_dofs), "error": None if tip is None else tip_error(tip),
            "tip": None if tip is None else [float(x) for x in tip],
            "newton_iterations": int(iterations), "t_solve_s": t_solve, "t_build_s": t_build,
            "converged": converged, "converges_to": CONVERGES_TO[element],
            "settings": settings, "version": version, "blas_threads": BLAS_THREADS}


def _our_version():
    try:
        return importlib.metadata.version("ancf_fem")
    except importlib.metadata.PackageNotFoundError:  # run from a source tree without install
        return None


def run_ours(element, n_elements, repeats=3):
    """Build and solve ``repeats`` times; the JSON row (dict) with the median times."""
    builds, solves = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        body, free, load = build(element, n_elements)
        builds.append(time.perf_counter() - start)
        start = time.perf_counter()
        try:
            result = solve_static(body.internal_force_and_tangent, body.e0, free, load)
        except ConvergenceError as error:  # a row that says so, not a crash of the series
            tip, iterations, converged = None, error.total_iterations, False
        else:
            tip, iterations, converged = None, result.total_iterations, True
        solves.append(time.perf_counter() - start)
        if converged:
            tip = body.position(result.e, LENGTH)
    row = _row("ancf_fem", element, "default", n_elements, body.n_dofs, tip, iterations,
               statistics.median(solves), statistics.median(builds), converged,
               OUR_SETTINGS, _our_version())
    row["assembler"] = type(getattr(body, "assembler", None)).__name__
    return row


def load_exudyn():
    """The ``exudyn`` module, or None if it is not installed (the optional extra ``peers``)."""
    try:
        import exudyn
    except ImportError:
        return None
    return exudyn


def peer_skipped_row():
    return {"peer": "exudyn", "skipped": True,
            "reason": "exudyn is not installed (pip install -e .[peers]); only ancf_fem rows"}


def build_exudyn(exu, n_elements, integration=0, length=LENGTH, EA=EA, EI=EI,
                 tip_force=TIP_FORCE, mass_per_length=MATERIAL.rho * SECTION.area):
    """(system container, mbs, tip node) of Exudyn's planar cable cantilever, assembled."""
    from exudyn.beams import GenerateBeamElementsAlongLine
    from exudyn.itemInterface import LoadForceVector, MarkerNodePosition, ObjectANCFCable2D
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    template = ObjectANCFCable2D(massPerLength=mass_per_length, bendingStiffness=EI,
                                 axialStiffness=EA, useReducedOrderIntegration=integration)
    # groundConstraintsStart: a CoordinateConstraint on each of r_x, r_y, r'_x, r'_y of node 0
    cable = GenerateBeamElementsAlongLine(mbs, [0.0, 0.0, 0.0], [length, 0.0, 0.0], n_elements,
                                          template, groundConstraintsStart=[1, 1, 1, 1])
    tip = cable["nodes"][-1]
    marker = mbs.AddMarker(MarkerNodePosition(nodeNumber=tip))
    mbs.AddLoad(LoadForceVector(markerNumber=marker, loadVector=[0.0, -tip_force, 0.0]))
    mbs.Assemble()
    return container, mbs, tip


def solve_exudyn(exu, mbs):
    """Exudyn's static solve with its defaults and the sparse LU; (converged, newton iterations)."""
    settings = exu.SimulationSettings()
    settings.staticSolver.verboseMode = 0
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.solution.file.write = False
    printing = exu.config.printToConsole
    exu.config.printToConsole = False  # its failure message would break the JSON lines
    try:
        converged = bool(exu.SolveStatic(mbs, settings))
    except exu.SolverError:
        converged = False
    finally:
        exu.config.printToConsole = printing
    return converged, int(mbs.sys["staticSolver"].it.newtonStepsCount)


def run_exudyn(exu, n_elements, variant="default", repeats=3):
    """Exudyn's ObjectANCFCable2D on the same beam; the JSON row (same keys as :func:`run_ours`)."""
    builds, solves = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        container, mbs, tip_node = build_exudyn(exu, n_elements, PEER_VARIANTS[variant])
        builds.append(time.perf_counter() - start)
        start = time.perf_counter()
        converged, iterations = solve_exudyn(exu, mbs)
        solves.append(time.perf_counter() - start)
    tip = (mbs.GetNodeOutput(tip_node, exu.OutputVariableType.Position)[:2]
           if converged else None)
    row = _row("exudyn", PEER_ELEMENT, variant, n_elements, mbs.systemData.ODE2Size(), tip,
               iterations, statistics.median(solves), statistics.median(builds), converged,
               PEER_SETTINGS, exu.__version__)
    row["assembler"] = None
    return row


def _sec1_line(code, element, meshes):
    """The check line: ``meshes`` are (n_elements, converged, iterations, tip displacement)."""
    reference = np.array(SEC1["tip_displacement"])
    return {"check": "BENCHMARKS.md sec. 1 extensible (L=2, b=h=0.1, E=2.07e11, k=3)",
            "code": code, "element": element, "variant": "default",
            "reference_tip_displacement": list(SEC1["tip_displacement"]),
            "meshes": [{"n_elements": n, "converged": converged, "newton_iterations": iterations,
                        "tip_displacement": [float(x) for x in u],
                        "deviation_m": float(np.max(np.abs(np.asarray(u) - reference)))}
                       for n, converged, iterations, u in meshes]}


def check_ours_sec1(meshes=(128, 256)):
    """Our planar cable on BENCHMARKS.md sec. 1: tip displacement against the 12-digit value."""
    L, side = SEC1["length"], SEC1["side"]
    section = RectangularSection(side, side)
    material = Material(E=SEC1["E"], nu=0.0, rho=7850.0)
    out = []
    for n in meshes:
        mesh = MeshLine1.init_tensor(np.linspace(0.0, L, n + 1))
        e0 = cable_coordinates(mesh, lambda x: (np.outer((1.0, 0.0), x),
                                                np.outer((1.0, 0.0), np.ones_like(x))))
        cable = Cable(mesh, e0, section, material)
        tip_force = 3 * SEC1["E"] * section.second_moments[1] / L**2
        load = cable.point_force(L, (0.0, -tip_force))
        result = solve_static(cable.internal_force_and_tangent, cable.e0,
                              free_coordinates(cable, np.arange(cable.node_size)), load)
        out.append((n, True, result.total_iterations, cable.position(result.e, L) - (L, 0.0)))
    return _sec1_line("ancf_fem", "ElementCableANCF2222", out)


def check_exudyn_sec1(exu, meshes=(128, 256)):
    """Exudyn's default cable on BENCHMARKS.md sec. 1: its tip against the 12-digit value."""
    L, E, side = SEC1["length"], SEC1["E"], SEC1["side"]
    ea, ei = E * side**2, E * side**4 / 12
    out = []
    for n in meshes:
        container, mbs, tip = build_exudyn(exu, n, 0, L, ea, ei, 3 * ei / L**2, 7850 * side**2)
        converged, iterations = solve_exudyn(exu, mbs)
        out.append((n, converged, iterations,
                    mbs.GetNodeOutput(tip, exu.OutputVariableType.Displacement)[:2]))
    return _sec1_line("exudyn", PEER_ELEMENT, out)


def _key(target):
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

    return {**out, "n_elements": between("n_elements"), "t_solve_s": between("t_solve_s"),
            "method": f"log-log between {prev['n_elements']} and {row['n_elements']} elements"}


def time_to_error(rows, targets=TARGETS, ours="ElementCableANCF2222", peer=PEER_ELEMENT):
    """Summary of the rows: for each (code, element, variant) the time to reach each target.

    ``t_solve_s`` is log(t) interpolated linearly in log(error) between the
    last mesh above the target and the first below it (``t_first_s``: that
    first mesh's own time); ``ratios`` divide the time of our planar cable
    (variant "default") by each Exudyn variant's, interpolated and first-reached.
    """
    groups = {}
    for row in rows:
        groups.setdefault((row["code"], row["element"], row["variant"]), []).append(row)
    entries = [{"code": code, "element": element, "variant": variant,
                **{_key(t): _reach(group, t) for t in targets}}
               for (code, element, variant), group in groups.items()]
    ratios, goal = {}, []
    mine = next((e for e in entries if e["code"] == "ancf_fem" and e["element"] == ours
                 and e["variant"] == "default"), None)
    for entry in entries:
        if mine is None or entry["element"] != peer:
            continue
        for t in targets:
            a, b = mine[_key(t)], entry[_key(t)]
            ok = a["reached"] and b["reached"]
            ratio = {"interpolated": a["t_solve_s"] / b["t_solve_s"] if ok else None,
                     "first_reached": a["t_first_s"] / b["t_first_s"] if ok else None}
            ratios.setdefault(_key(t), {})[f"{ours} / {peer} {entry['variant']}"] = ratio
            if entry["variant"] == "default":
                goal.append(ok and ratio["interpolated"] <= 2.0)
    return {"summary": "time_to_error", "targets": list(targets),
            "method": "t_solve_s: log-log interpolation of the solve time over the error between "
                      "the two meshes around the target; t_first_s: the first mesh below it",
            "entries": entries, "ratios": ratios,
            "goal": f"{ours} within 2x the time of {peer} (default) at every target",
            "goal_met": all(goal) if goal else None}


def _bucket(stats, file_end, name):
    """Cumulative seconds of ``name`` in a file ending ``file_end``."""
    return sum(v[3] for (f, _, n), v in stats.items() if f.endswith(file_end) and n == name)


def profile_solve(element="ElementCableANCF2222", n_elements=16, solves=20):
    """cProfile of ``solves`` static solves of one model; the shares of the solve time."""
    body, free, load = build(element, n_elements)
    result = solve_static(body.internal_force_and_tangent, body.e0, free, load)  # warm up
    profile = cProfile.Profile()
    profile.enable()
    for _ in range(solves):
        solve_static(body.internal_force_and_tangent, body.e0, free, load)
    profile.disable()
    stats = pstats.Stats(profile).stats
    total = _bucket(stats, "solvers/static.py", "solve_static")
    buckets = {
        "internal force and tangent (body)": _bucket(stats, "model/ancf_body.py",
                                                     "internal_force_and_tangent"),
        "stability: inertia of K_ff (start and result)": _bucket(stats, "ancf_fem/stability.py",
                                                                 "inertia"),
        "K_ff = K[free][:, free] (Newton equations)": _bucket(stats, "solvers/static.py",
                                                              "equations"),
        "LU of K_ff (dense or sparse, Newton loop)": _bucket(stats, "solvers/static.py",
                                                             "solve_linear"),
        "round-off floor |K_ff| |e|": _bucket(stats, "solvers/static.py", "_round_off_floor"),
    }
    shares = {name: seconds / total for name, seconds in buckets.items()}
    shares["rest"] = 1.0 - sum(shares.values())
    top = sorted(((v[3], f"{Path(f).parent.name}/{Path(f).name}:{n}") for (f, _, n), v
                  in stats.items()), reverse=True)[1:13]
    return {"profile": element, "n_elements": n_elements, "solves": solves,
            "newton_iterations": result.total_iterations,
            "t_per_solve_profiled_s": total / solves,
            "assembler": type(getattr(body, "assembler", None)).__name__,
            "shares": shares, "top_cumulative": [[name, t / total] for t, name in top],
            "note": "shares of the profiled solve_static time"}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"meshes {QUICK_MESHES}, one run each (under a minute)")
    parser.add_argument("--label", default=None, help="add a 'label' key to every line")
    parser.add_argument("--profile", action="store_true",
                        help="profile our planar cable at the first mesh that reaches 1e-6 L")
    args = parser.parse_args(argv)
    meshes, repeats = (QUICK_MESHES, 1) if args.quick else (MESHES, 3)

    def emit(line):
        if args.label is not None:
            line = {"label": args.label, **line}
        print(json.dumps(line), flush=True)

    exu = load_exudyn()
    for element in ELEMENTS:  # warm up (first calls of scipy and numpy paths), not printed
        run_ours(element, meshes[0], 1)
    if exu is not None:
        run_exudyn(exu, meshes[0], "default", 1)
    rows = []
    for element in ELEMENTS:
        for n in meshes:
            rows.append(run_ours(element, n, repeats))
            emit(rows[-1])
    emit(check_ours_sec1())
    if exu is None:
        emit(peer_skipped_row())
    else:
        for variant in PEER_VARIANTS:
            for n in meshes:
                rows.append(run_exudyn(exu, n, variant, repeats))
                emit(rows[-1])
        emit(check_exudyn_sec1(exu))
    summary = time_to_error(rows)
    emit(summary)
    if args.profile:
        reach = next(e for e in summary["entries"] if e["code"] == "ancf_fem"
                     and e["element"] == "ElementCableANCF2222")[_key(1e-6)]
        emit(profile_solve(n_elements=reach["n_elements_first"] or meshes[-1]))


if __name__ == "__main__":
    main()
