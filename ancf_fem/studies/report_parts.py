"""The report's building blocks: its run modes, what a section returns, the shared writers.

:class:`Mode` (:data:`MODES`) says how much a report runs, :class:`Section`
and :class:`SummaryRow` are what a section function ``section(mode, out)``
returns (:mod:`ancf_fem.studies.report`); the rest writes CSVs, markdown
tables, numbers and the error plots of the sections.
"""

from __future__ import annotations

import csv
import math
import statistics
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .harness import spread

__all__ = ["DEFAULT_REPEATS", "MODES", "Mode", "Section", "SummaryRow", "cell", "fixed",
           "at_least_a_decade", "draw_errors", "grouped", "markdown_table", "median_and_spread",
           "plot_errors", "sci", "signed",
           "write_rows_csv"]

#: Timed runs per level outside ``--quick`` (the median is reported).
DEFAULT_REPEATS = 3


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


def median_and_spread(times) -> dict:
    """``seconds`` (the median of ``times``), ``repeats`` and ``spread_s`` (largest less smallest,
    NaN for a single time): a timed row's columns."""
    times = list(times)
    return {"seconds": statistics.median(times), "repeats": len(times), "spread_s": spread(times)}


def grouped(rows, key) -> dict:
    """``rows`` grouped by ``key(row)``, in the order of their first appearance."""
    groups = {}
    for row in rows:
        groups.setdefault(key(row), []).append(row)
    return groups


def write_rows_csv(path, columns, rows) -> Path:
    """Write the ``columns`` of ``rows`` (dicts) to the CSV ``path``; None as an empty cell."""
    with Path(path).open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(columns)
        writer.writerows([["" if row.get(c) is None else row.get(c) for c in columns]
                          for row in rows])
    return Path(path)


def markdown_table(header, rows) -> str:
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def sci(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.2e}"


def signed(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:+.2e}"


def fixed(x, digits) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def cell(value) -> str:
    """A hook's table cell: floats to 4 significant digits, None empty, the rest as text."""
    if value is None:
        return ""
    if isinstance(value, (float, np.floating)):
        return f"{value:.4g}" if math.isfinite(value) else "-"
    return str(value)


def at_least_a_decade(ax):
    """Widen a log axis's limits about their geometric middle to a decade where they span less."""
    for get, put in ((ax.get_xlim, ax.set_xlim), (ax.get_ylim, ax.set_ylim)):
        low, high = get()
        if 0 < low < high < 10 * low:
            middle = np.sqrt(low * high)
            put(middle / np.sqrt(10), middle * np.sqrt(10))


def draw_errors(ax, x, values, label):
    """A log-log line of |values| against ``x``: filled markers where a value is positive, open
    ones where it is negative (the sign a log axis cannot show)."""
    sizes = np.abs(np.asarray(values, dtype=float))
    line, = ax.loglog(x, sizes, "-", label=label)
    for position, size, value in zip(x, sizes, values):
        ax.plot(position, size, "o", ms=4, color=line.get_color(),
                markerfacecolor=line.get_color() if value > 0 else "none")
    return line


def plot_errors(panels, path, time_label, ylabel="error / L", signed=False):
    """One row per panel: error against DOFs and against seconds, one line per series (log-log).

    ``panels`` is a list of (title, {label: [(n_dofs, error, seconds), ...]});
    points with a missing, zero or non-finite error are left out. With ``signed`` the errors
    may be negative: the axes show their size, filled markers the positive ones and open
    markers the negative ones, so the sign is not lost.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError("the report needs matplotlib (pip install -e .[demos])") from None
    figure = Figure(figsize=(13.0, 4.0 * len(panels)), layout="constrained")
    axes = figure.subplots(len(panels), 2, squeeze=False)
    for (title, series), (by_dofs, by_seconds) in zip(panels, axes):
        for label, points in series.items():
            shown = [(d, t, e) for d, e, t in points
                     if e is not None and np.isfinite(e) and (e != 0 if signed else e > 0)]
            if shown:
                dofs, seconds, values = zip(*shown)
                draw_errors(by_dofs, dofs, values, label)
                draw_errors(by_seconds, seconds, values, label)
        by_dofs.set(xlabel="degrees of freedom", ylabel=ylabel)
        by_seconds.set(xlabel=time_label, ylabel=ylabel)
        if len(panels) == 1:  # over both axes, not running over the panel
            figure.suptitle(title)
        else:
            by_dofs.set_title(title, loc="left")
        for ax in (by_dofs, by_seconds):
            ax.grid(True, which="both", alpha=0.3)
            at_least_a_decade(ax)
        # outside the axes, so that no line hides under it
        by_seconds.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0),
                          borderaxespad=0.0)
    figure.savefig(path, dpi=110)
    return Path(path)
