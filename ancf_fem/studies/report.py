"""The report: every study in one folder, with ``report.md``, the PNG plots, the CSVs and a summary.

    python -m ancf_fem.studies.report [--out DIR] [--quick | --full]

writes ``DIR`` (``report/`` by default) and prints the summary table: one
line per (section, model) with its headline number (the error at the finest
level, or the time to reach 1e-3 L) and its cost. Three modes:

* ``--quick``: the test-suite mode (tests/test_studies_report.py), well under
  a minute: the short mesh series, cheaper solids, one timed run per level;
* default: under 3 minutes on a 2-core machine: the long cantilever series,
  the roll-up demo's full mode and a subset of the solids study, medians of
  :data:`DEFAULT_REPEATS` timed runs;
* ``--full``: as the default, with the whole sweep of
  :mod:`ancf_fem.studies.cantilever_solids` (every case, model and mesh).

Every timing is taken serially in this process (two runs sharing the 2
cores of a small machine distort each other's times), with one BLAS thread:
run as a script, the module restarts itself with ``OPENBLAS_NUM_THREADS=1``
(and the OpenMP and MKL counterparts) unless the caller set it, since
``python -m`` has imported numpy (through ``ancf_fem``) before this module
runs, too late for the variable to take effect. ``report.md`` records the
BLAS threads it ran with.

Sections
--------
Each section is a function ``section(mode, out) -> Section`` (:class:`Mode`,
the output folder); it writes its files into ``out`` and returns its title,
its markdown text (with its tables), the files it wrote and its summary rows.

1. :func:`cantilever_section`: the k = 3 cantilever of ``demos/cantilever.py``
   for every element of ``benchmarks/bench_cantilever.py`` (its ``run_ours``
   rows, and ``run_exudyn`` rows when ``exudyn`` is importable) over the mesh
   series, errors against the extensible elastica, observed orders, solve
   times and ``time_to_error``; ``cantilever.csv``,
   ``cantilever_time_to_error.csv``, ``cantilever.png``.
2. :func:`roll_up_section`: ``demos/roll_up.py``'s ``main(quick)``, tip and
   shape errors per element and lambda; ``roll_up.csv``, ``roll_up.png``.
3. :func:`solids_section`: the 3243 beam against Lagrange solids
   (:mod:`ancf_fem.studies.cantilever_solids`), :data:`SOLIDS_SUBSET` or the
   whole sweep; ``solids.csv``, ``solids.png``.

The demos and benchmarks are scripts in the source tree, not part of the
package: the report imports them from the repository beside the package
(an editable install, ``pip install -e .``) and says so if they are missing.

Hooks
-----
The sections other studies provide are :class:`Hook` s (:data:`HOOKS`). A hook
is used when its module exists (``importlib.util.find_spec``) and has its
function; otherwise report.md says that the section was skipped and why.
A hook calls

    results = <module>.<function>(quick=<bool>)

with ``quick`` true except in ``--full``. ``results`` is a non-empty list of
harness :class:`~ancf_fem.studies.harness.Study` objects (one table row per
level: the study's name as ``model``, ``error``, ``order``, ``t_total_s`` as
``seconds``) or of dicts (one table row each). If the module has
``write_<function>(folder, results, quick=<bool>)``, the report calls it with
the subfolder ``<slug>/`` of the report and lists the files it returns (a
list of paths or a {name: path} dict; PNGs are shown in report.md);
otherwise it writes the rows to ``<slug>/<slug>.csv``. The summary has one
line per distinct ``model``, from its last row (the finest level), with
``error`` as the headline and ``seconds`` as the cost, when every row has
these keys. The hooks:

- 4. modal comparison: ``ancf_fem.studies.free_beam_modes.compare``;
- 5. pendulum and spin-up: ``ancf_fem.studies.dynamics.work_precision`` and
  ``write_work_precision``;
- 6. peers: ``ancf_fem.studies.peers.peer_comparison`` and ``write_peer_comparison``.

The pendulum and the spin-up share one section: ``work_precision`` returns
the studies of both in one call.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import datetime
import importlib
import importlib.metadata
import importlib.util
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .cantilever_solids import CASES, Cantilever, beam_model, meshes, solid_model, solve
from .harness import Study, observed_orders

__all__ = ["DEFAULT_REPEATS", "HOOKS", "Hook", "MODES", "Mode", "SECTIONS", "SOLIDS_QUICK",
           "SOLIDS_SUBSET", "Section", "SummaryRow", "cantilever_section", "main",
           "roll_up_section",
           "run_report", "solids_section"]

#: The repository root: demos/ and benchmarks/ are scripts beside the package, not in it.
ROOT = Path(__file__).resolve().parents[2]
#: Timed runs per level outside ``--quick`` (the median is reported).
DEFAULT_REPEATS = 3
#: The BLAS thread variables set to 1 when the report runs as a script.
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
#: Timoshenko's linear deflection is compared only below this deflection / L.
LINEAR_DEFLECTION = 1e-2


@dataclass(frozen=True)
class Mode:
    """How much a report runs: ``name``, timed ``repeats``, ``full``: the long series.

    ``full`` runs the whole solids sweep and calls the hooks with
    ``quick=False``; otherwise they get ``quick=True``.
    """

    name: str
    repeats: int
    full: bool

    @property
    def quick(self) -> bool:
        return self.name == "quick"


MODES = {"quick": Mode("quick", 1, False), "default": Mode("default", DEFAULT_REPEATS, False),
         "full": Mode("full", DEFAULT_REPEATS, True)}


@dataclass(frozen=True)
class SummaryRow:
    """One line of the printed summary: the model, its headline number and its cost (text)."""

    model: str
    headline: str
    cost: str


@dataclass(frozen=True)
class Section:
    """What a section function returns: its title, markdown text, files written, summary rows."""

    title: str
    text: str
    files: tuple[Path, ...] = ()
    summary: tuple[SummaryRow, ...] = ()


# ----------------------------------------------------------------------------------------------
# 1. The cantilever against the extensible elastica


def cantilever_section(mode: Mode, out: Path) -> Section:
    """The k = 3 cantilever of every element (and Exudyn's cable, if installed) over a mesh series.

    Runs ``bench_cantilever.run_ours`` (build and solve ``mode.repeats``
    times, median solve time) for each element and mesh, after one unrecorded
    warm-up solve per element, as the benchmark does; the quick mode takes its
    ``QUICK_MESHES``, the others its ``MESHES``.
    """
    bench = _repository_module("benchmarks", "bench_cantilever")
    series = bench.QUICK_MESHES if mode.quick else bench.MESHES
    exu = bench.load_exudyn()
    for element in bench.ELEMENTS:
        bench.run_ours(element, series[0], 1)
    if exu is not None:
        bench.run_exudyn(exu, series[0], "default", 1)
    rows = [bench.run_ours(element, n, mode.repeats) for element in bench.ELEMENTS for n in series]
    if exu is not None:
        rows += [bench.run_exudyn(exu, n, variant, mode.repeats)
                 for variant in bench.PEER_VARIANTS for n in series]
    groups = _groups(rows, lambda row: (row["code"], row["element"], row["variant"]))
    for group in groups.values():
        errors = [math.nan if row["error"] is None else row["error"] for row in group]
        for row, order in zip(group, observed_orders(errors, [1.0 / row["n_elements"]
                                                               for row in group])):
            row["order"] = float(order)
    reach = bench.time_to_error(rows)

    columns = ("code", "element", "variant", "n_elements", "n_dofs", "error", "order",
               "newton_iterations", "t_solve_s", "t_build_s", "converged", "converges_to")
    csv_path = _write_csv(out / "cantilever.csv", columns, rows)
    targets = [key for key in reach["entries"][0] if key not in ("code", "element", "variant")]
    reach_rows = [{"code": entry["code"], "element": entry["element"],
                   "variant": entry["variant"], "target": target, **entry[target]}
                  for entry in reach["entries"] for target in targets]
    reach_path = _write_csv(out / "cantilever_time_to_error.csv",
                            ("code", "element", "variant", "target", "reached", "n_elements",
                             "t_solve_s", "n_elements_first", "t_first_s", "method"), reach_rows)
    png = _plot([("k = 3 cantilever, L/h = 100: tip error / L against the extensible elastica",
                  {" ".join(k for k in key if k != "default"):
                   [(r["n_dofs"], r["error"], r["t_solve_s"]) for r in group]
                   for key, group in groups.items()})],
                out / "cantilever.png", "median solve time [s]")

    table = _table(("code", "element", "variant", "elements", "DOFs", "error / L", "order",
                    "Newton", "solve [ms]"),
                   [(r["code"], r["element"], r["variant"], r["n_elements"], r["n_dofs"],
                     _sci(r["error"]), _fixed(r["order"], 2), r["newton_iterations"],
                     _fixed(1e3 * r["t_solve_s"], 2)) for r in rows])
    reach_table = _table(
        ("code", "element", "variant", *(f"to {t} L [ms] (elements)" for t in targets)),
        [(entry["code"], entry["element"], entry["variant"],
          *(_reached(entry[t]) for t in targets)) for entry in reach["entries"]])
    limits = "\n".join(f"- {element}: {bench.CONVERGES_TO[element]}"
                       for element in dict.fromkeys(row["element"] for row in rows))
    peer = ("Exudyn's planar cable `ObjectANCFCable2D` ran in this process (rows `exudyn`)."
            if exu is not None else
            "Exudyn is not installed (`pip install -e .[peers]`): no peer rows.")
    ratios = "".join(f"\n- {target} L, {name}: {_fixed(ratio['interpolated'], 2)} "
                     f"(interpolated), {_fixed(ratio['first_reached'], 2)} (first mesh below)"
                     for target, by_name in reach["ratios"].items()
                     for name, ratio in by_name.items())
    if ratios:
        ratios = f"\nTime ratios of our planar cable to Exudyn's:{ratios}\n"
    text = f"""The beam of `demos/cantilever.py` (L = 1, square section 0.01, L/h = 100, E = 2.1e11,
nu = 0) clamped at x = 0 under the dead tip force k = P L^2 / EI = 3, solved by `solve_static` with
its defaults for every element of `benchmarks/bench_cantilever.py`. The error is |r_tip - r_ref| / L
against the extensible elastica with the same EA and EI; the order is log(e_(k-1) / e_k) /
log(h_(k-1) / h_k) between consecutive meshes; times are the median of {mode.repeats} solve(s) (the
model build excluded), one BLAS thread. {peer}

{table}

What each element converges to (the beams' shear-deformable model levels off at about 7e-5 L
from the elastica, so their order falls to 0 there):

{limits}

Time to reach a tip error (log(t) interpolated linearly in log(error) between the two meshes
around the target; "-" where no mesh reached it):

{reach_table}
{ratios}"""
    summary = []
    for entry in reach["entries"]:
        group = groups[(entry["code"], entry["element"], entry["variant"])]
        finest = group[-1]
        summary.append(SummaryRow(
            " ".join(k for k in (entry["code"], entry["element"], entry["variant"])
                     if k not in ("ancf_fem", "default")),
            f"{_sci(finest['error'])} L at {finest['n_elements']} el.",
            "; ".join(f"{t} L in {_reached(entry[t])}" for t in targets)))
    return Section("Cantilever (elastica)", text, (csv_path, reach_path, png), tuple(summary))


def _reached(reach) -> str:
    """'2.31 ms (12.7 el.)' from a ``time_to_error`` entry, '-' if not reached."""
    if not reach["reached"]:
        return "-"
    return f"{1e3 * reach['t_solve_s']:.3g} ms ({reach['n_elements']:.3g} el.)"


# ----------------------------------------------------------------------------------------------
# 2. The roll-up


def roll_up_section(mode: Mode, out: Path) -> Section:
    """``demos/roll_up.py``: its ``main(quick)`` rows and plot; times: medians of ``mode.repeats``.

    The demo times each roll-up once; for the median the report solves each
    (element, lambda) ``mode.repeats - 1`` more times with its ``solve``.
    """
    roll_up = _repository_module("demos", "roll_up")
    result = roll_up.main(quick=mode.quick, output_dir=out)
    rows, n = result["rows"], result["n_elements"]
    for row in rows:
        row["seconds"] = statistics.median(
            [row["seconds"]] + [roll_up.solve(row["element"], n, row["lambda"])[2]
                                for _ in range(mode.repeats - 1)])
    columns = ("element", "lambda", "tip_error", "shape_error", "newton_iterations", "seconds")
    csv_path = _write_csv(out / "roll_up.csv", columns, rows)
    table = _table(("element", "lambda", "tip error / L", "shape error / L", "Newton",
                    "solve [s]"),
                   [(r["element"], f"{r['lambda']:g}", _sci(r["tip_error"]),
                     _sci(r["shape_error"]), r["newton_iterations"], _fixed(r["seconds"], 3))
                    for r in rows])
    text = f"""BENCHMARKS.md sec. 2 (`demos/roll_up.py`): a cantilever (L = 1, L/h = 200, nu = 0) on
{n} elements under the tip moment M = lambda 2 pi EI / L, a generalized moment on the cables' tip
tangent and on the 3243's nodal gradients (seed eq. 19). The exact solution is a circular arc of
angle 2 pi lambda, closed at lambda = 1. The shape error is the largest distance of the nodes from
the exact arc at the same arc length. Times: median of {mode.repeats} solve(s) from the straight
state.

{table}

The cables model the extensible Euler-Bernoulli rod, whose solution under a pure moment is the
exact arc: they converge at O(h^4). The 3243 is a continuum beam, about
12 (h/L)^2 L = {result['model_difference_3243']:.1e} L from the inextensible circle, and converges
at O(h^2) with a large constant (its tip over-rotates): it needs about 128 elements to close the
circle to 1e-3 L.
"""
    summary = [SummaryRow(element, f"{_sci(last['tip_error'])} L at lambda = {last['lambda']:g}",
                          f"{_fixed(last['seconds'], 3)} s, {n} el.")
               for element, group in _groups(rows, lambda row: row["element"]).items()
               for last in [group[-1]]]
    return Section("Roll-up", text, (csv_path, out / "roll_up.png"), tuple(summary))


# ----------------------------------------------------------------------------------------------
# 3. ANCF against solids

#: The cases and models of the default and quick modes, each with its finest Hex2 last (the
#: reference), all within the full sweep of :func:`~ancf_fem.studies.cantilever_solids.meshes`:
#: the slender bar at nu = 0 (beam, solid and Timoshenko agree), the stubby bar at nu = 0.3
#: (the clamped-face boundary layer; plain SVK's Poisson locking; Hex1's shear locking) and the
#: slender bar under the large load (the Gauss rule's transverse-strain locking).
SOLIDS_SUBSET = (
    (Cantilever(20.0, 0.0, 3e-4),
     ((beam_model, (16, "ecm-nodal")), (beam_model, (32, "ecm-nodal")),
      (solid_model, ("hex2", (20, 1, 1))), (solid_model, ("hex2", (40, 2, 2))))),
    (Cantilever(4.0, 0.3, 3e-4),
     ((beam_model, (16, "ecm-nodal")), (beam_model, (32, "ecm-nodal")),
      (beam_model, (16, "svk")), (beam_model, (32, "svk")),
      (solid_model, ("hex1", (8, 2, 2))), (solid_model, ("hex1", (16, 4, 4))),
      (solid_model, ("hex2", (8, 2, 2))), (solid_model, ("hex2", (16, 4, 4))))),
    (Cantilever(20.0, 0.0, 1.0),
     ((beam_model, (4, "ecm-gauss")), (beam_model, (8, "ecm-gauss")),
      (beam_model, (4, "ecm-nodal")), (beam_model, (8, "ecm-nodal")),
      (solid_model, ("hex2", (20, 1, 1))), (solid_model, ("hex2", (40, 2, 2))))),
)

#: The cases of :data:`SOLIDS_SUBSET` on cheaper solids (the test-suite mode, ``--quick``): the
#: stubby bar's bricks one level coarser (Hex2 8 x 2 x 2 the reference), the large load against
#: Hex2 20 x 1 x 1 (3.4e-4 from the 60 x 3 x 3 of the full sweep).
SOLIDS_QUICK = (
    SOLIDS_SUBSET[0],
    (SOLIDS_SUBSET[1][0],
     SOLIDS_SUBSET[1][1][:4] + ((solid_model, ("hex1", (4, 1, 1))),
                                (solid_model, ("hex1", (8, 2, 2))),
                                (solid_model, ("hex2", (4, 1, 1))),
                                (solid_model, ("hex2", (8, 2, 2))))),
    (SOLIDS_SUBSET[2][0], SOLIDS_SUBSET[2][1][:5]),
)

SOLIDS_TEXT = """The same weak forms and the same Newton solver run on the 3243 beam and on
scikit-fem hexahedral solids (`ancf_fem.studies.cantilever_solids`): a square bar clamped at
x = 0 under a uniform dead shear traction on its end face, k = P L^2 / (E I); the result is the
face-averaged end deflection. Errors are relative: against the finest Hex2 of the case (the last
row of each case) and, for the small load, against Timoshenko's beam with Cowper's shear factor.
Times: median of {repeats} solve(s) (`solve_static`, with its support and stability checks). {scope}

{table}

What the differences are:

- **Slender bar, nu = 0, small load**: the 3243 (ECM, nodal transverse strains: the default
  `Beam`) converges at O(h^2) to Timoshenko's beam, and the fine Hex2 solutions are within 4e-6
  (L/h = 20) and 8e-5 (L/h = 4) of it: beam, solid and theory agree.
- **Poisson locking of plain St. Venant-Kirchhoff** (`3243 svk`, nu > 0): its linear section field
  couples the transverse strains to the axial one, and the section cannot contract as the 3D bar
  does, so bending is too stiff at every mesh: tip deflection x 0.743 at nu = 0.3 on a slender
  bar.{svk} The ECM law decouples E22, E33 from E11 and removes it.
- **Hex1 shear locking**: the trilinear brick with the full 2 x 2 x 2 rule cannot bend without
  parasitic shear strain; it is a third too stiff with one brick through the thickness and
  converges slowly (about n^-2).{hex1}
- **Clamped-face boundary layer, nu > 0**: the clamped face holds the transverse strains at zero
  where the bent bar contracts and expands by -nu eps11, so the material within about h of the root
  is stiffer; the root rotation and with it the deflection change by O(h / L). The 3243's clamped
  section has no such layer: at nu = 0.3 its converged deflection exceeds the solid's by about
  0.4 % at L/h = 20 and 1.7 % at L/h = 4 (full sweep).{layer} It is a difference of the models,
  not a discretization error of either; the corner singularity makes the solids converge slowly
  there (about n^-1.5).
- **Transverse-strain locking of the Gauss rule at large deflection** (k = 1, about 0.3 L): the
  linearly interpolated section gradients shrink inside a rotated element, and E22, E33 integrated
  at the Gauss points stiffen the bending; `3243 ecm-nodal` samples them at the nodes, where the
  interpolation is exact.{gauss} Timoshenko's linear theory does not apply to this load.
"""


def solids_section(mode: Mode, out: Path) -> Section:
    """The 3243 against Lagrange solids: :data:`SOLIDS_SUBSET` (:data:`SOLIDS_QUICK` in quick mode),
    or every case of the study in full mode.

    Each model is built once and solved ``mode.repeats`` times
    (:func:`~ancf_fem.studies.cantilever_solids.solve`); the deflection is
    that of the first solve, the time the median.
    """
    if mode.full:
        plan = tuple((case, tuple(meshes(case))) for case in CASES)
    else:
        plan = SOLIDS_QUICK if mode.quick else SOLIDS_SUBSET
    rows = []
    for case, runs in plan:
        results = [_solve_median(case, builder(case, *args), mode.repeats)
                   for builder, args in runs]
        rows += [_solids_row(case, result, results[-1]) for result in results]
    columns = ("case", "slenderness", "nu", "load", "model", "mesh", "n_dofs", "deflection_L",
               "error_vs_reference", "error_vs_timoshenko", "newton_iterations", "seconds")
    csv_path = _write_csv(out / "solids.csv", columns, rows)
    cases = _groups(rows, lambda row: row["case"])
    png = _plot([(name, {model: [(r["n_dofs"], abs(r["error_vs_reference"]), r["seconds"])
                                 for r in group]
                         for model, group in _groups(case_rows, lambda r: r["model"]).items()})
                 for name, case_rows in cases.items()],
                out / "solids.png", "median solve time [s]",
                ylabel="|deflection error| against the finest Hex2")
    table = _table(("case", "model", "mesh", "DOFs", "deflection / L", "vs finest Hex2",
                    "vs Timoshenko", "Newton", "solve [s]"),
                   [(r["case"], r["model"], r["mesh"], r["n_dofs"], f"{r['deflection_L']:.6e}",
                     _signed(r["error_vs_reference"]), _signed(r["error_vs_timoshenko"]),
                     r["newton_iterations"], _fixed(r["seconds"], 3)) for r in rows])
    scope = ("The whole sweep of `cantilever_solids.study` (`--full`)." if mode.full else
             "A subset of the study (`--full` runs every case, model and mesh).")
    text = SOLIDS_TEXT.format(repeats=mode.repeats, scope=scope, table=table,
                              **_solids_findings(rows))
    summary = []
    for name, case_rows in cases.items():
        for model, group in _groups(case_rows, lambda r: r["model"]).items():
            last = group[-1]
            headline = ("reference" if last is case_rows[-1] else
                        f"{_signed(last['error_vs_reference'])} vs Hex2 {case_rows[-1]['mesh']}")
            if last["error_vs_timoshenko"] is not None:
                headline += f", {_signed(last['error_vs_timoshenko'])} vs Timoshenko"
            summary.append(SummaryRow(f"{name}: {model} {last['mesh']}", headline,
                                      f"{_fixed(last['seconds'], 3)} s, {last['n_dofs']} DOFs"))
    return Section("ANCF against solids", text, (csv_path, png), tuple(summary))


def _solve_median(case, model, repeats):
    """The first :func:`solve` of ``model``, with the median seconds of ``repeats`` solves."""
    results = [solve(case, model) for _ in range(repeats)]
    return dataclasses.replace(results[0],
                               seconds=statistics.median(r.seconds for r in results))


def _solids_row(case, result, reference) -> dict:
    """The CSV and table row of one solve: deflection / L and its relative errors."""
    deflection = result.deflection / case.length
    timoshenko = case.timoshenko_deflection() / case.length
    return {"case": f"L/h = {case.slenderness:g}, nu = {case.nu:g}, k = {case.load:g}",
            "slenderness": case.slenderness, "nu": case.nu, "load": case.load,
            "model": result.model, "mesh": result.mesh, "n_dofs": result.n_dofs,
            "deflection_L": deflection,
            "error_vs_reference": result.deflection / reference.deflection - 1,
            "error_vs_timoshenko": (deflection / timoshenko - 1
                                    if timoshenko < LINEAR_DEFLECTION else None),
            "newton_iterations": result.newton_iterations, "seconds": result.seconds}


def _solids_findings(rows) -> dict:
    """Sentences with this run's numbers for the explanation text ('' where the rows lack them)."""
    def finest(case, model):
        matches = [r for r in rows if r["case"] == case and r["model"] == model]
        return matches[-1] if matches else None

    svk, hex1, layer, gauss = [], [], [], []
    for case, case_rows in _groups(rows, lambda row: row["case"]).items():
        first = case_rows[0]
        small = first["deflection_L"] < LINEAR_DEFLECTION
        plain, ecm = finest(case, "3243 svk"), finest(case, "3243 ecm-nodal")
        if first["nu"] > 0 and small and plain is not None and ecm is not None:
            svk.append(f"x {plain['deflection_L'] / ecm['deflection_L']:.3f} of the ECM beam "
                       f"({case}, {plain['mesh']} elements)")
        if first["nu"] > 0 and small and ecm is not None:
            layer.append(f"{_signed(ecm['error_vs_reference'])} at {case} (3243 "
                         f"{ecm['mesh']} elements against Hex2 {case_rows[-1]['mesh']})")
        brick = finest(case, "hex1")
        if brick is not None:
            hex1.append(f"{_signed(brick['error_vs_reference'])} at {brick['mesh']} ({case})")
        locked = [r for r in case_rows if r["model"] == "3243 ecm-gauss"]
        if not small and locked:
            nodal = {r["mesh"]: r for r in case_rows if r["model"] == "3243 ecm-nodal"}
            gauss += [f"{r['mesh']} elements {_signed(r['error_vs_reference'])} (Gauss) against "
                      f"{_signed(nodal[r['mesh']]['error_vs_reference'])} (nodal) at {case}"
                      for r in locked if r["mesh"] in nodal]
    return {"svk": f" This run: {'; '.join(svk)}." if svk else "",
            "hex1": f" This run: {'; '.join(hex1)}." if hex1 else "",
            "layer": f" This run: {'; '.join(layer)}." if layer else "",
            "gauss": f" This run: {'; '.join(gauss)}." if gauss else ""}


# ----------------------------------------------------------------------------------------------
# 4-7. Hooks for the sections of other studies


@dataclass(frozen=True)
class Hook:
    """A section another module provides (the contract is in the module docstring).

    ``title`` is the section's heading, ``module`` the module to import,
    ``function`` the function that returns the results; ``slug`` names the
    subfolder (and the CSV) of its files.
    """

    title: str
    module: str
    function: str
    slug: str

    def section(self, mode: Mode, out: Path) -> Section:
        """The hook's section: its results as a table and its files; or a line saying it skipped."""
        if importlib.util.find_spec(self.module) is None:
            return _skipped(self.title, f"`{self.module}` does not exist yet")
        module = importlib.import_module(self.module)
        compute = getattr(module, self.function, None)
        if compute is None:
            return _skipped(self.title, f"`{self.module}` has no `{self.function}` yet")
        call, quick = f"{self.module}.{self.function}", not mode.full
        results = compute(quick=quick)
        rows = _hook_rows(call, results)
        columns = tuple(dict.fromkeys(key for row in rows for key in row))
        folder = out / self.slug
        folder.mkdir(exist_ok=True)
        writer = getattr(module, f"write_{self.function}", None)
        if writer is None:
            files = [_write_csv(folder / f"{self.slug}.csv", columns, rows)]
        else:
            written = writer(folder, results, quick=quick)
            files = [Path(path) for path in
                     (written.values() if isinstance(written, Mapping) else written)]
        table = _table(columns, [[_cell(row.get(key)) for key in columns] for row in rows])
        text = f"From `{call}(quick={quick})`" + (
            "" if writer is None else f" and `{self.module}.write_{self.function}`") + \
            f".\n\n{table}\n"
        summary = ()
        if all({"model", "error", "seconds"} <= row.keys() for row in rows):
            summary = tuple(SummaryRow(str(model), f"error {_cell(group[-1]['error'])}",
                                       f"{_cell(group[-1]['seconds'])} s")
                            for model, group in _groups(rows, lambda r: r["model"]).items())
        return Section(self.title, text, tuple(files), summary)


def _hook_rows(call, results) -> list[dict]:
    """A hook's results as table rows: its dicts, or one row per level of each harness Study."""
    if isinstance(results, (str, bytes)) or not isinstance(results, Sequence) or not results:
        raise TypeError(f"{call}: expected a non-empty list of dicts or of Studies, got "
                        f"{results!r:.200}")
    if all(isinstance(result, Study) for result in results):
        return [{"model": study.name, "reference": study.reference, "level": row.level,
                 "n_dofs": row.n_dofs, "error": row.error, "order": row.order,
                 "iterations": row.iterations, "seconds": row.t_total_s}
                for study in results for row in study.rows]
    if all(isinstance(result, Mapping) for result in results):
        return [dict(result) for result in results]
    raise TypeError(f"{call}: expected a list of dicts or a list of Studies, got a list of "
                    f"{sorted({type(result).__name__ for result in results})}")


HOOKS = (
    Hook("Modal comparison", "ancf_fem.studies.free_beam_modes", "compare", "modal"),
    Hook("Pendulum and spin-up", "ancf_fem.studies.dynamics", "work_precision", "dynamics"),
    Hook("Peers", "ancf_fem.studies.peers", "peer_comparison", "peers"),
)

#: The sections in report order: the implemented ones, then the hooks.
SECTIONS = (cantilever_section, roll_up_section, solids_section,
            *(hook.section for hook in HOOKS))


def _skipped(title, reason) -> Section:
    return Section(title, f"Skipped: {reason}.\n", (), (SummaryRow("-", "skipped", reason),))


# ----------------------------------------------------------------------------------------------
# The report


def run_report(out, mode: Mode, sections=SECTIONS, emit=print) -> Path:
    """Run ``sections`` into the folder ``out``, write ``report.md``, ``emit`` the summary table.

    Returns the path of ``report.md``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    done = []
    for section in sections:
        begin = time.perf_counter()
        done.append((section(mode, out), time.perf_counter() - begin))
    total = time.perf_counter() - start
    summary = _table(("section", "model", "headline", "cost"),
                     [(s.title, row.model, row.headline, row.cost)
                      for s, _ in done for row in s.summary])
    path = out / "report.md"
    path.write_text(_markdown(out, mode, done, summary, total))
    emit(summary)
    emit(f"wrote {path} ({total:.1f} s)")
    return path


def _markdown(out, mode, done, summary, total) -> str:
    """report.md: the header, the summary, then every section with its files."""
    versions = ", ".join(f"{name} {_version(name)}" for name in ("numpy", "scipy", "scikit-fem"))
    blas = os.environ.get("OPENBLAS_NUM_THREADS", "default (not set)")
    parts = [f"""# ancf_fem report

Mode `{mode.name}`, written {datetime.datetime.now().isoformat(timespec="seconds")} in
{total:.1f} s on {platform.machine()} ({os.cpu_count()} CPUs), Python {platform.python_version()},
{versions}; OPENBLAS_NUM_THREADS = {blas}. Every timing is serial, in one process.

## Summary

{summary}
"""]
    for number, (section, seconds) in enumerate(done, 1):
        listing = "".join(
            f"\n\n![{f.name}]({f.relative_to(out)})\n" if f.suffix == ".png"
            else f"\n- [{f.name}]({f.relative_to(out)})" for f in section.files)
        parts.append(f"## {number}. {section.title}\n\n{section.text.rstrip()}\n"
                     + (f"\nFiles ({seconds:.1f} s):\n{listing}\n" if section.files else ""))
    return "\n".join(parts)


def _version(distribution) -> str:
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return "?"


def _repository_module(folder, name):
    """The script ``folder/name.py`` of the source tree (demos/, benchmarks/ are not packages)."""
    path = ROOT / folder
    if not (path / f"{name}.py").is_file():
        raise FileNotFoundError(
            f"the report needs {folder}/{name}.py from the source tree beside the package "
            f"(install it with pip install -e . from the repository); not found in {path}")
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))
    return importlib.import_module(name)


def _groups(rows, key) -> dict:
    """``rows`` grouped by ``key(row)``, in the order of their first appearance."""
    groups = {}
    for row in rows:
        groups.setdefault(key(row), []).append(row)
    return groups


def _write_csv(path, columns, rows) -> Path:
    """Write the ``columns`` of ``rows`` (dicts) to the CSV ``path``; None as an empty cell."""
    with Path(path).open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(columns)
        writer.writerows([["" if row.get(c) is None else row.get(c) for c in columns]
                          for row in rows])
    return Path(path)


def _table(header, rows) -> str:
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def _sci(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.2e}"


def _signed(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:+.2e}"


def _fixed(x, digits) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def _cell(value) -> str:
    """A hook's table cell: floats to 4 significant digits, None empty, the rest as text."""
    if value is None:
        return ""
    if isinstance(value, (float, np.floating)):
        return f"{value:.4g}" if math.isfinite(value) else "-"
    return str(value)


def _plot(panels, path, time_label, ylabel="error / L"):
    """One row per panel: error against DOFs and against seconds, one line per series (log-log).

    ``panels`` is a list of (title, {label: [(n_dofs, error, seconds), ...]});
    points with a missing, zero or non-finite error are left out.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError("the report needs matplotlib (pip install -e .[demos])") from None
    figure = Figure(figsize=(11.0, 4.0 * len(panels)), layout="constrained")
    axes = figure.subplots(len(panels), 2, squeeze=False)
    for (title, series), (by_dofs, by_seconds) in zip(panels, axes):
        for label, points in series.items():
            shown = [(d, e, t) for d, e, t in points if e is not None and np.isfinite(e) and e > 0]
            if shown:
                dofs, errors, seconds = zip(*shown)
                by_dofs.loglog(dofs, errors, "o-", ms=3, label=label)
                by_seconds.loglog(seconds, errors, "o-", ms=3, label=label)
        by_dofs.set(xlabel="degrees of freedom", ylabel=ylabel, title=title)
        by_seconds.set(xlabel=time_label, ylabel=ylabel)
        for ax in (by_dofs, by_seconds):
            ax.grid(True, which="both", alpha=0.3)
        by_seconds.legend(fontsize="x-small")
    figure.savefig(path, dpi=110)
    return Path(path)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m ancf_fem.studies.report", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("report"), metavar="DIR",
                        help="the folder to write (default: report)")
    size = parser.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true",
                      help="the test-suite mode: short series, one run each (under a minute)")
    size.add_argument("--full", action="store_true",
                      help="the long series: the whole ANCF-against-solids sweep")
    return parser


def main(argv=None) -> Path:
    """Parse ``argv`` (``sys.argv[1:]`` if None), run the report; the path of report.md."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.out.exists() and not args.out.is_dir():
        parser.error(f"--out: expected a folder, got the existing file {args.out}")
    mode = MODES["quick" if args.quick else "full" if args.full else "default"]
    return run_report(args.out, mode)


def _restart_with_one_blas_thread():
    """Run this module again with one BLAS thread, unless the caller chose a thread count."""
    if "OPENBLAS_NUM_THREADS" in os.environ:
        return
    environment = {**os.environ, **{name: "1" for name in BLAS_VARIABLES}}
    os.execve(sys.executable, [sys.executable, "-m", __spec__.name, *sys.argv[1:]],
              environment)


if __name__ == "__main__":
    _restart_with_one_blas_thread()
    main()
