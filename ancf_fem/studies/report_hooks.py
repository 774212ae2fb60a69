"""The report's hooks: the sections other studies provide (the contract: ancf_fem.studies.report).

A :class:`Hook` names a module and its function; :data:`HOOKS` are the
modal comparison, the pendulum and spin-up, the peers, the plate strip
and the square plate's frequencies, and the shells.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from .harness import Study
from .report_parts import (Mode, Section, SummaryRow, cell, grouped, markdown_table,
                           write_rows_csv)

__all__ = ["HOOKS", "Hook"]


@dataclass(frozen=True)
class Hook:
    """A section another module provides (the contract is in the report's module docstring).

    ``title`` is the section's heading, ``module`` the module to import,
    ``function`` the function that returns the results; ``slug`` names the
    subfolder (and the CSV) of its files; ``about`` is the sentence that opens
    the section: what it measures, against what.
    """

    title: str
    module: str
    function: str
    slug: str
    about: str = ""

    def section(self, mode: Mode, out: Path) -> Section:
        """The hook's section: its results as a table and its files; or a line saying it skipped."""
        if importlib.util.find_spec(self.module) is None:
            return _skipped(self.title, f"`{self.module}` does not exist yet")
        module = importlib.import_module(self.module)
        compute = getattr(module, self.function, None)
        if compute is None:
            return _skipped(self.title, f"`{self.module}` has no `{self.function}` yet")
        call, quick = f"{self.module}.{self.function}", not mode.full
        # a function that times repeated runs takes the mode's repeats: medians with a spread
        timed = "repeats" in inspect.signature(compute).parameters
        results = compute(quick=quick, repeats=mode.repeats) if timed else compute(quick=quick)
        rows = _hook_rows(call, results)
        columns = tuple(dict.fromkeys(key for row in rows for key in row))
        folder = out / self.slug
        folder.mkdir(exist_ok=True)
        writer = getattr(module, f"write_{self.function}", None)
        if writer is None:
            files = [write_rows_csv(folder / f"{self.slug}.csv", columns, rows)]
        else:
            written = writer(folder, results, quick=quick)
            files = [Path(path) for path in
                     (written.values() if isinstance(written, Mapping) else written)]
        shown = getattr(module, f"{self.function.upper()}_COLUMNS", columns)
        table = markdown_table(shown, [[cell(row.get(key)) for key in shown] for row in rows])
        text = (f"{self.about}\n\n" if self.about else "") + f"From `{call}(quick={quick})`" + (
            "" if writer is None else f" and `{self.module}.write_{self.function}`") + \
            f".\n\n{table}\n"
        summary = ()
        if all({"model", "error", "seconds"} <= row.keys() for row in rows):
            summary = tuple(_summary_row(model, group[-1])
                            for model, group in grouped(rows, lambda r: r["model"]).items())
        return Section(self.title, text, tuple(files), summary)


def _summary_row(model, row) -> SummaryRow:
    """The summary line of a model's last row; a skipped one (an optional peer that is not
    installed) says why instead of showing empty cells, a time-to-error one its target, a
    model-difference one is named so (it is no error), and an untimed one has no cost."""
    if row.get("skipped"):
        return SummaryRow(str(model), f"skipped: {row.get('reason', 'no reason given')}", "-")
    if row.get("target") is not None:  # a time-to-error row: the time to reach its target
        reached = "reached" if row.get("reached", True) else "not reached"
        return SummaryRow(str(model), f"error {cell(row['target'])} {reached}",
                          f"{cell(row['seconds'])} s")
    what = "model difference" if row.get("kind") == "model difference" else "error"
    cost = "-" if row["seconds"] is None else f"{cell(row['seconds'])} s"
    return SummaryRow(str(model), f"{what} {cell(row['error'])}", cost)


def _hook_rows(call, results) -> list[dict]:
    """A hook's results as table rows: its dicts, or one row per level of each harness Study
    (the level in a column named by the study's measure, such as ``dt`` or ``rtol``)."""
    if isinstance(results, (str, bytes)) or not isinstance(results, Sequence) or not results:
        raise TypeError(f"{call}: expected a non-empty list of dicts or of Studies, got "
                        f"{results!r:.200}")
    if all(isinstance(result, Study) for result in results):
        # the level under its measure's name: time steps and tolerances in columns of their own
        return [{"model": study.name, "reference": study.reference, study.measure: row.level,
                 "n_dofs": row.n_dofs, "error": row.error, "order": row.order,
                 "iterations": row.iterations, "seconds": row.t_total_s,
                 "repeats": row.repeats, "spread_s": row.t_spread_s}
                for study in results for row in study.rows]
    if all(isinstance(result, Mapping) for result in results):
        return [dict(result) for result in results]
    raise TypeError(f"{call}: expected a list of dicts or a list of Studies, got a list of "
                    f"{sorted({type(result).__name__ for result in results})}")


HOOKS = (
    Hook("Modal comparison", "ancf_fem.studies.free_beam_modes", "compare", "modal",
         "The first two bending frequencies of a free-free beam (L/h = 20) with 3243 elements "
         "and Hex2 solids, against Euler-Bernoulli (docs/benchmarks.rst sec. 3); `error` is f1 "
         "against the finest Hex2 mesh, the continuum reference, whose shear and rotary inertia "
         "Euler-Bernoulli lacks."),
    Hook("Pendulum and spin-up", "ancf_fem.studies.dynamics", "work_precision", "dynamics",
         "Work-precision of the integrators on the flexible pendulum and the spin-up "
         "(docs/benchmarks.rst sec. 5): each study halves the time step (`dt`) or tightens the "
         "tolerance (`rtol`), and its `error` is the tip error / L against a DOP853 reference "
         "of the same model (rtol 1e-12), or, in the energy rows, the largest |E(t) - E(0)| / "
         "(m g L / 2); `order` is given only over a checked asymptotic range."),
    Hook("Peers", "ancf_fem.studies.peers", "peer_comparison", "peers",
         "The planar cable pendulum in ancf_fem and in the peer code Exudyn (the optional "
         "extra `peers`): each code against a fine reference of its own model, the time to "
         "reach an error, and the difference of the two models."),
    Hook("Plate strip (Sze, Liu and Lo)", "ancf_fem.studies.report_plates", "strip_rows",
         "plate_strip",
         "The cantilever strip (h = 0.1, L = 10 and 12, nu = 0; docs/benchmarks.rst sec. 6) "
         "under the end shear k = 4 and rolled up by the end moment 2 pi EI / L: 3443 plate "
         "elements with the thickness strain at the nodes (the default) and on the Gauss "
         "points, thin plate 3433 and shell 3423 elements: `error` is the tip's distance / L "
         "to the inextensible elastica and to "
         "the closed circle, `error_to_limit` (full mode) to the strip's own Richardson limit."),
    Hook("Square plate frequencies", "ancf_fem.studies.report_plates", "frequency_rows",
         "plate_frequencies",
         "The lowest frequencies of the simply supported square plate of 3443's at a/h = 100 "
         "and 10, nu = 0.3, with the plain St. Venant-Kirchhoff law (`svk`: Poisson thickness "
         "locking) and the default split (`ecm`): `error` is the (1, 1) frequency against the "
         "plate the element converges to (Mindlin's closed form with kappa^2 = 1), "
         "`error_kirchhoff` and `error_mindlin` (kappa^2 = pi^2 / 12) against the plate "
         "theories, `error_m_n` the other mode families against their limits."),
    Hook("Shells (roof, pinched cylinder, hemisphere)", "ancf_fem.studies.report_shells",
         "shell_rows", "shells",
         "The linear deflections of the Scordelis-Lo roof, the pinched cylinder and the pinched "
         "hemisphere with an 18-degree hole (quarter, octant and quadrant models) of thin plate "
         "3433, plate 3443 and shell 3423 elements on n x n meshes: `error` is the deflection / reference - "
         "1 against MacNeal and Harder's 0.3024, the thin-shell 1.8248e-5 and MacNeal and "
         "Harder's rounded 0.094, `error_to_limit` (full mode) against the element's own "
         "Richardson limit of its three finest meshes."),
)


def _skipped(title, reason) -> Section:
    return Section(title, f"Skipped: {reason}.\n", (), (SummaryRow("-", "skipped", reason),))
