"""The report's section on the 3243 beam and the 3843 brick against Lagrange solids (section 3).

:func:`solids_section` runs the cases of
:mod:`ancf_fem.studies.cantilever_solids`: :data:`SOLIDS_SUBSET`,
:data:`SOLIDS_QUICK` in the quick mode or the whole sweep in the full mode.
Its rows are the 3243 beams, the 3843 bricks (each at the coordinates of a
Hex2 mesh of its case, :func:`~ancf_fem.studies.cantilever_solids.brick_divisions`)
and the Lagrange solids, with the observed order between consecutive meshes
of a model (:func:`_add_orders`). ``docs/validation/solids.csv`` is the
``solids.csv`` of a default run (``python -m ancf_fem.studies.report``).
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from pathlib import Path

import numpy as np

from .cantilever_solids import (CASES, Cantilever, beam_model, brick_model, meshes, solid_model,
                                solve)
from .harness import observed_orders
from .report_parts import (Mode, Section, SummaryRow, fixed, grouped, markdown_table, plot_errors,
                           signed, write_rows_csv)

__all__ = ["LINEAR_DEFLECTION", "SOLIDS_QUICK", "SOLIDS_SUBSET", "TIME_ONCE_ABOVE",
           "solids_section"]

#: Timoshenko's linear deflection is compared only below this deflection / L.
LINEAR_DEFLECTION = 1e-2
#: Solves longer than this (seconds) are timed once (:func:`_solve_median`).
TIME_ONCE_ABOVE = 1.0

def _series(builder, kind, levels):
    """(builder, (level, kind)) for a beam, (builder, (kind, level)) for a solid, per level."""
    return tuple((builder, (level, kind) if builder is beam_model else (kind, level))
                 for level in levels)


def _bricks(levels):
    """(brick_model, (divisions,)) per level: the 3843 meshes."""
    return tuple((brick_model, (divisions,)) for divisions in levels)


SLENDER_SMALL, STUBBY_SMALL, SLENDER_LARGE = (Cantilever(20.0, 0.0, 3e-4),
                                              Cantilever(4.0, 0.3, 3e-4),
                                              Cantilever(20.0, 0.0, 1.0))

#: The cases and models of the default mode, each with its finest Hex2 last (the reference),
#: all within the full sweep of :func:`~ancf_fem.studies.cantilever_solids.meshes`: the slender
#: bar at nu = 0 (beam, solid and Timoshenko agree) and the stubby bar at nu = 0.3 (the
#: clamped-face boundary layer; plain SVK's Poisson locking; Hex1's shear locking), each with
#: mesh series of every model for the plot, and the
#: slender bar under the large load (the Gauss rule's transverse-strain locking). The 3843
#: meshes have the coordinates of the case's Hex2 meshes (within 2 %: slender bar 22 x 1 x 1,
#: 55 x 2 x 2, 92 x 3 x 3 with 1104, 6048, 17856 against Hex2's 1107, 6075, 17787; stubby bar
#: 4 x 1 x 1, 11 x 2 x 2, 26 x 4 x 4 with 240, 1296, 8100 against 243, 1275, 8019).
SOLIDS_SUBSET = (
    (SLENDER_SMALL,
     _series(beam_model, "svk", (4, 8, 16, 32, 64))
     + _series(beam_model, "ecm-nodal", (4, 8, 16, 32, 64))
     + _series(solid_model, "hex1", ((20, 1, 1), (40, 2, 2), (80, 4, 4)))
     + _bricks(((22, 1, 1), (55, 2, 2), (92, 3, 3)))
     + _series(solid_model, "hexs2", ((20, 1, 1), (40, 2, 2)))
     + _series(solid_model, "hex2", ((20, 1, 1), (40, 2, 2), (60, 3, 3)))),
    (STUBBY_SMALL,
     _series(beam_model, "svk", (4, 8, 16, 32, 64))
     + _series(beam_model, "ecm-nodal", (4, 8, 16, 32, 64))
     + _series(solid_model, "hex1", ((4, 1, 1), (8, 2, 2), (16, 4, 4)))
     + _bricks(((4, 1, 1), (11, 2, 2), (26, 4, 4)))
     + _series(solid_model, "hexs2", ((4, 1, 1), (8, 2, 2), (16, 4, 4)))
     + _series(solid_model, "hex2", ((4, 1, 1), (8, 2, 2), (16, 4, 4)))),
    (SLENDER_LARGE,
     _series(beam_model, "ecm-gauss", (4, 8)) + _series(beam_model, "ecm-nodal", (4, 8))
     + _bricks(((22, 1, 1), (55, 2, 2)))
     + _series(solid_model, "hex2", ((20, 1, 1), (40, 2, 2)))),
)

#: The cases of :data:`SOLIDS_SUBSET` on fewer and cheaper meshes (the test-suite mode,
#: ``--quick``): the slender bar against Hex2 40 x 2 x 2, the stubby bar's bricks one level
#: coarser (Hex2 8 x 2 x 2 the reference), the large load against Hex2 20 x 1 x 1 (3.4e-4 from
#: the 60 x 3 x 3 of the full sweep); the 3843 at the coordinates of those Hex2 meshes.
SOLIDS_QUICK = (
    (SLENDER_SMALL,
     _series(beam_model, "ecm-nodal", (16, 32)) + _bricks(((22, 1, 1), (55, 2, 2)))
     + _series(solid_model, "hex2", ((20, 1, 1), (40, 2, 2)))),
    (STUBBY_SMALL,
     _series(beam_model, "ecm-nodal", (16, 32)) + _series(beam_model, "svk", (16, 32))
     + _series(solid_model, "hex1", ((4, 1, 1), (8, 2, 2)))
     + _bricks(((4, 1, 1), (11, 2, 2)))
     + _series(solid_model, "hex2", ((4, 1, 1), (8, 2, 2)))),
    (SLENDER_LARGE,
     _series(beam_model, "ecm-gauss", (4, 8)) + _series(beam_model, "ecm-nodal", (4, 8))
     + _bricks(((22, 1, 1),))
     + _series(solid_model, "hex2", ((20, 1, 1),))),
)

SOLIDS_TEXT = """The same weak forms and the same Newton solver run on the 3243 beam, on the ANCF
3843 brick and on scikit-fem hexahedral solids (`ancf_fem.studies.cantilever_solids`): a square
bar clamped at x = 0 under a uniform dead shear traction on its end face, k = P L^2 / (E I); the
result is the face-averaged end deflection. Errors are relative: against the finest Hex2 of the
case (the last row of each case) and, for the small load, against Timoshenko's beam with
Cowper's shear factor. The order is log(e_(k-1) / e_k) / log(h_(k-1) / h_k) between consecutive
meshes of a model, h = L / n_x the axial element length (the solids' bricks scale with it; the
3843's are 0.6 to 1 times as long as wide); none where the error is zero or changes sign.
Times: median of {repeats} solve(s) (`solve_static`, with its support and stability checks; one
solve where the first took over {once:g} s). {scope}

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
- **The 3843 brick at equal coordinates** (`3843`: each mesh within 2 % of the coordinates of a
  Hex2 mesh of its case, with as many bricks across the section): clamped on the face as the solid
  (`System.clamp(brick, brick.face(x1=0.0))`: r, r_x2 and r_x3 of the root nodes, the face held in
  place and undeformed in its plane; r_x1, the gradient across it, free). Its shape functions (each
  cubic in one coordinate, linear in the others) hold the bent bar's polynomial fields with their
  Poisson terms, and no shear or Poisson locking shows. Slender bar, nu = 0: 22 x 1 x 1 -3.3e-8,
  55 x 2 x 2 +3.4e-6, 92 x 3 x 3 +4.1e-6 against Hex2's -3.0e-4, -1.6e-5 and the reference at the
  same coordinates. The brick's finer values are the reference's own error: the Hex2 limit fitted
  through its three meshes (order 3.9) is 4.2e-6 above 60 x 3 x 3 (3.6e-6 at order 4.2), and
  against it the 3843 is at about -4.2e-6, -8e-7 and -1e-7, at least 70 and 25 times closer than
  Hex2 at equal coordinates on the first two (its orders against the finest Hex2, none then -0.36,
  measure the reference, not the element). Large load: +1.6e-5 and +2.2e-5 against Hex2's -3.2e-4
  and the reference (Hex2 40 x 2 x 2, itself about 2e-5 below the limit under the small load).
  Stubby bar, nu = 0.3, where the corner singularity of the clamped face slows every solid:
  -2.5e-2, -3.8e-3, +6.9e-5 against Hex2's -2.1e-2, -4.4e-3 and the reference, order 1.87 against
  2.26: 1.2 times Hex2's error on the coarsest mesh, smaller on the next, and within 1e-4 of Hex2
  at the reference's coordinates. Cost: a solve takes 1.5 to 2.4 times Hex2's at equal coordinates
  (0.9 on the 240-coordinate stubby mesh; up to 2.9 in another default run, as the timings of the
  second-long solves scatter on a shared machine).{brick}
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
        rows += _add_orders([_solids_row(case, result, results[-1]) for result in results])
    columns = ("case", "slenderness", "nu", "load", "model", "mesh", "n_dofs", "deflection_L",
               "error_vs_reference", "order", "error_vs_timoshenko", "newton_iterations",
               "seconds")
    csv_path = write_rows_csv(out / "solids.csv", columns, rows)
    cases = grouped(rows, lambda row: row["case"])
    png = plot_errors(
        [(name, {model: [(r["n_dofs"], r["error_vs_reference"], r["seconds"])
                         for r in group]
                 for model, group in grouped(case_rows, lambda r: r["model"]).items()})
         for name, case_rows in cases.items()],
        out / "solids.png", "median solve time [s]",
        ylabel="|deflection error| vs the finest Hex2\n(filled: above it, open: below)",
        signed=True)
    table = markdown_table(
        ("case", "model", "mesh", "DOFs", "deflection / L", "vs finest Hex2", "order",
         "vs Timoshenko", "Newton", "solve [s]"),
        [(r["case"], r["model"], r["mesh"], r["n_dofs"], f"{r['deflection_L']:.6e}",
          signed(r["error_vs_reference"]), fixed(r["order"], 2),
          signed(r["error_vs_timoshenko"]), r["newton_iterations"], fixed(r["seconds"], 3))
         for r in rows])
    scope = ("The whole sweep of `cantilever_solids.study` (`--full`)." if mode.full else
             "A subset of the study (`--full` runs every case, model and mesh).")
    text = SOLIDS_TEXT.format(repeats=mode.repeats, once=TIME_ONCE_ABOVE, scope=scope,
                              table=table,
                              **_solids_findings(rows))
    summary = []
    for name, case_rows in cases.items():
        for model, group in grouped(case_rows, lambda r: r["model"]).items():
            last = group[-1]
            headline = ("reference" if last is case_rows[-1] else
                        f"{signed(last['error_vs_reference'])} vs Hex2 {case_rows[-1]['mesh']}")
            if last["error_vs_timoshenko"] is not None:
                headline += f", {signed(last['error_vs_timoshenko'])} vs Timoshenko"
            summary.append(SummaryRow(f"{name}: {model} {last['mesh']}", headline,
                                      f"{fixed(last['seconds'], 3)} s, {last['n_dofs']} DOFs"))
    return Section("ANCF against solids", text, (csv_path, png), tuple(summary))


def _solve_median(case, model, repeats):
    """The first :func:`solve` of ``model``, with the median seconds of ``repeats`` solves.

    A first solve longer than :data:`TIME_ONCE_ABOVE` seconds is not repeated:
    the scatter the median removes (a few milliseconds) is small against it.
    """
    results = [solve(case, model)]
    if results[0].seconds <= TIME_ONCE_ABOVE:
        results += [solve(case, model) for _ in range(repeats - 1)]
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


def _axial_elements(mesh) -> int:
    """n_x of a mesh label: ``"16"`` (beam elements) or ``"22x1x1"`` (bricks along x)."""
    return int(mesh.split("x")[0])


def _add_orders(case_rows):
    """``case_rows`` (one case) with ``order`` set: the observed order of each row's
    ``error_vs_reference`` against the previous mesh of its model, in h = L / n_x
    (:func:`~ancf_fem.studies.harness.observed_orders`); None for a model's first mesh, a zero
    error (the reference) or a change of sign."""
    for group in grouped(case_rows, lambda row: row["model"]).values():
        errors = [row["error_vs_reference"] for row in group]
        orders = observed_orders(np.abs(errors), [1.0 / _axial_elements(row["mesh"])
                                                  for row in group])
        for k, (row, order) in enumerate(zip(group, orders)):
            same_sign = k > 0 and errors[k - 1] * errors[k] > 0
            row["order"] = float(order) if same_sign and math.isfinite(order) else None
    return case_rows


def _solids_findings(rows) -> dict:
    """Sentences with this run's numbers for the explanation text ('' where the rows lack them)."""
    def finest(case, model):
        matches = [r for r in rows if r["case"] == case and r["model"] == model]
        return matches[-1] if matches else None

    svk, hex1, layer, gauss, ancf_brick = [], [], [], [], []
    for case, case_rows in grouped(rows, lambda row: row["case"]).items():
        first = case_rows[0]
        small = first["deflection_L"] < LINEAR_DEFLECTION
        plain, ecm = finest(case, "3243 svk"), finest(case, "3243 ecm-nodal")
        if first["nu"] > 0 and small and plain is not None and ecm is not None:
            svk.append(f"x {plain['deflection_L'] / ecm['deflection_L']:.3f} of the ECM beam "
                       f"({case}, {plain['mesh']} elements)")
        if first["nu"] > 0 and small and ecm is not None:
            layer.append(f"{signed(ecm['error_vs_reference'])} at {case} (3243 "
                         f"{ecm['mesh']} elements against Hex2 {case_rows[-1]['mesh']})")
        brick = finest(case, "hex1")
        if brick is not None:
            hex1.append(f"{signed(brick['error_vs_reference'])} at {brick['mesh']} ({case})")
        locked = [r for r in case_rows if r["model"] == "3243 ecm-gauss"]
        if not small and locked:
            nodal = {r["mesh"]: r for r in case_rows if r["model"] == "3243 ecm-nodal"}
            gauss += [f"{r['mesh']} elements {signed(r['error_vs_reference'])} (Gauss) against "
                      f"{signed(nodal[r['mesh']]['error_vs_reference'])} (nodal) at {case}"
                      for r in locked if r["mesh"] in nodal]
        bricks = [r for r in case_rows if r["model"] == "3843"]
        hex2 = [r for r in case_rows if r["model"] == "hex2"]
        if bricks and hex2:
            pairs = []
            for r in bricks:
                near = min(hex2, key=lambda h: abs(math.log(h["n_dofs"] / r["n_dofs"])))
                order = f", order {r['order']:.2f}" if r["order"] is not None else ""
                ratio = r["seconds"] / near["seconds"]
                pairs.append(f"{r['mesh']} ({r['n_dofs']} coordinates, {ratio:.1f} x the "
                             f"Hex2's solve time) {signed(r['error_vs_reference'])}{order} "
                             f"against Hex2 {near['mesh']} ({near['n_dofs']}) "
                             f"{signed(near['error_vs_reference'])}")
            ancf_brick.append(f"{case}: {', '.join(pairs)}")
    return {"svk": f" This run: {'; '.join(svk)}." if svk else "",
            "hex1": f" This run: {'; '.join(hex1)}." if hex1 else "",
            "layer": f" This run: {'; '.join(layer)}." if layer else "",
            "gauss": f" This run: {'; '.join(gauss)}." if gauss else "",
            "brick": f" This run: {'; '.join(ancf_brick)}." if ancf_brick else ""}
