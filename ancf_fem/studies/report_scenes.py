"""The report's sections on the scenes: the k = 3 cantilever against the elastica, the roll-up.

Each is a section function ``section(mode, out) -> Section`` of
:mod:`ancf_fem.studies.report` (sections 1 and 2 of its docstring).
"""

from __future__ import annotations

import math
from pathlib import Path

from .harness import asymptotic_orders
from .report_parts import (Mode, Section, SummaryRow, fixed, grouped, markdown_table,
                           median_and_spread, plot_errors, sci, write_rows_csv)
from .scenes import cantilever, roll_up
from .scenes.exudyn_peer import PEER_VARIANTS, load_exudyn

__all__ = ["cantilever_section", "roll_up_section"]


def cantilever_section(mode: Mode, out: Path) -> Section:
    """The k = 3 cantilever of every element (and Exudyn's cable, if installed) over a mesh series.

    Runs ``cantilever.run_ours`` (build and solve ``mode.repeats`` times,
    median solve time) for each element and mesh, after one unrecorded
    warm-up solve per element, as ``benchmarks/bench_cantilever.py`` does; the
    quick mode takes its ``QUICK_MESHES``, the others its ``MESHES``.
    """
    series = cantilever.QUICK_MESHES if mode.quick else cantilever.MESHES
    exu = load_exudyn()
    for element in cantilever.ELEMENTS:
        cantilever.run_ours(element, series[0], 1)
    if exu is not None:
        cantilever.run_exudyn(exu, series[0], "default", 1)
    rows = [cantilever.run_ours(element, n, mode.repeats)
            for element in cantilever.ELEMENTS for n in series]
    if exu is not None:
        rows += [cantilever.run_exudyn(exu, n, variant, mode.repeats)
                 for variant in PEER_VARIANTS for n in series]
    groups = grouped(rows, lambda row: (row["code"], row["element"], row["variant"]))
    for group in groups.values():
        errors = [math.nan if row["error"] is None else row["error"] for row in group]
        for row, order in zip(group, asymptotic_orders(errors, [1.0 / row["n_elements"]
                                                                 for row in group])):
            row["order"] = float(order)
    reach = cantilever.time_to_error(rows)

    columns = ("code", "element", "variant", "n_elements", "n_dofs", "error", "order",
               "newton_iterations", "t_solve_s", "t_build_s", "converged", "converges_to")
    csv_path = write_rows_csv(out / "cantilever.csv", columns, rows)
    targets = [key for key in reach["entries"][0] if key not in ("code", "element", "variant")]
    reach_rows = [{"code": entry["code"], "element": entry["element"],
                   "variant": entry["variant"], "target": target, **entry[target]}
                  for entry in reach["entries"] for target in targets]
    reach_path = write_rows_csv(out / "cantilever_time_to_error.csv",
                                ("code", "element", "variant", "target", "reached", "n_elements",
                                 "t_solve_s", "n_elements_first", "t_first_s", "method"),
                                reach_rows)
    png = plot_errors(
        [("k = 3 cantilever, L/h = 100: the tip's distance to the extensible elastica / L",
          {" ".join(k for k in key if k != "default"):
           [(r["n_dofs"], r["error"], r["t_solve_s"]) for r in group]
           for key, group in groups.items()})],
        out / "cantilever.png", "median solve time [s]")

    table = markdown_table(
        ("code", "element", "variant", "elements", "DOFs", "|tip - elastica| / L", "order",
         "Newton", "solve [ms]"),
        [(r["code"], r["element"], r["variant"], r["n_elements"], r["n_dofs"], sci(r["error"]),
          fixed(r["order"], 2), r["newton_iterations"], fixed(1e3 * r["t_solve_s"], 2))
         for r in rows])
    reach_table = markdown_table(
        ("code", "element", "variant", *(f"to {t} L [ms] (elements)" for t in targets)),
        [(entry["code"], entry["element"], entry["variant"],
          *(_reached(entry[t]) for t in targets)) for entry in reach["entries"]])
    limits = "\n".join(f"- {element}: {cantilever.CONVERGES_TO[element]}"
                       for element in dict.fromkeys(row["element"] for row in rows))
    peer = ("Exudyn's planar cable `ObjectANCFCable2D` ran in this process (rows `exudyn`)."
            if exu is not None else
            "Exudyn is not installed (`pip install -e .[peers]`): no peer rows.")
    ratios = "".join(f"\n- {target} L, {name}: {fixed(ratio['interpolated'], 2)} "
                     f"(interpolated), {fixed(ratio['first_reached'], 2)} (first mesh below)"
                     for target, by_name in reach["ratios"].items()
                     for name, ratio in by_name.items())
    if ratios:
        ratios = f"\nTime ratios of our planar cable to Exudyn's:{ratios}\n"
    text = f"""The beam of `demos/cantilever.py` (L = 1, square section 0.01, L/h = 100, E = 2.1e11,
nu = 0) clamped at x = 0 under the dead tip force k = P L^2 / EI = 3, solved by `solve_static` with
its defaults for every element of `ancf_fem.studies.scenes.cantilever`. The table gives
|r_tip - r_ref| / L against the extensible elastica with the same EA and EI: the error of the
cables, which converge to it, and error plus model difference for the shear-deformable beams,
which converge to their own model; the order is log(e_(k-1) / e_k) / log(h_(k-1) / h_k), given
only over a checked asymptotic range (three meshes on one power law); times are the median of
{mode.repeats} solve(s) (the model build excluded), one BLAS thread. {peer}

{table}

What each element converges to (the beams' shear-deformable model levels off at about 7e-5 L
from the elastica: a model difference, not an error, and no order there):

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
            _headline(finest),
            "; ".join(f"{t} L in {_reached(entry[t])}" for t in targets)))
    return Section("Cantilever (elastica)", text, (csv_path, reach_path, png), tuple(summary))


def _headline(finest) -> str:
    """The finest mesh's distance to the elastica: an error where the element converges to it;
    otherwise its error and its model's difference to the elastica together."""
    at = f"{sci(finest['error'])} L at {finest['n_elements']} el."
    if finest["converges_to"] == "extensible elastica":
        return f"error {at}"
    return f"{at} from the elastica (error and model difference)"


def _reached(reach) -> str:
    """'2.31 ms (12.7 el.)' from a ``time_to_error`` entry, '-' if not reached."""
    if not reach["reached"]:
        return "-"
    return f"{1e3 * reach['t_solve_s']:.3g} ms ({reach['n_elements']:.3g} el.)"


def roll_up_section(mode: Mode, out: Path) -> Section:
    """``roll_up.solve_series(quick)``: its rows and plot; times: medians of ``mode.repeats``.

    The series times each roll-up once; for the median the report solves each
    (element, lambda) ``mode.repeats - 1`` more times with ``roll_up.solve``.
    """
    result = roll_up.solve_series(mode.quick)
    roll_up.plot(result["shapes"], result["rows"], out / "roll_up.png")
    rows, n = result["rows"], result["n_elements"]
    for row in rows:
        times = [row["seconds"]] + [roll_up.solve(row["element"], n, row["lambda"])[2]
                                    for _ in range(mode.repeats - 1)]
        row.update(median_and_spread(times))
    columns = ("element", "lambda", "tip_error", "shape_error", "newton_iterations", "seconds",
               "repeats", "spread_s")
    csv_path = write_rows_csv(out / "roll_up.csv", columns, rows)
    table = markdown_table(
        ("element", "lambda", "tip error / L", "shape error / L", "Newton", "solve [s]"),
        [(r["element"], f"{r['lambda']:g}", sci(r["tip_error"]), sci(r["shape_error"]),
          r["newton_iterations"], fixed(r["seconds"], 3)) for r in rows])
    text = f"""docs/benchmarks.rst sec. 2 (`ancf_fem.studies.scenes.roll_up`): a cantilever (L = 1,
L/h = 200, nu = 0) on {n} elements under the tip moment M = lambda 2 pi EI / L, a generalized
moment on the cables' tip tangent and on the 3243's nodal gradients (Shabana (2023), eq. 19). The exact
solution is a circular arc of angle 2 pi lambda, closed at lambda = 1. The shape error is the
largest distance of the nodes from the exact arc at the same arc length. Times: median of
{mode.repeats} solve(s) from the straight state (the CSV has their spread, largest less smallest).

{table}

The cables model the extensible Euler-Bernoulli rod, whose solution under a pure moment is the
exact arc: they converge at O(h^4). The 3243 is a continuum beam, about
12 (h/L)^2 L = {result['model_difference_3243']:.1e} L from the inextensible circle, and converges
at O(h^2) with a large constant (its tip over-rotates): it needs about 128 elements to close the
circle to 1e-3 L.
"""
    summary = [SummaryRow(element, f"{sci(last['tip_error'])} L at lambda = {last['lambda']:g}",
                          f"{fixed(last['seconds'], 3)} s, {n} el.")
               for element, group in grouped(rows, lambda row: row["element"]).items()
               for last in [group[-1]]]
    return Section("Roll-up", text, (csv_path, out / "roll_up.png"), tuple(summary))
