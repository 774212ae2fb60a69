"""Convergence and work-precision studies: one case over a refinement series.

A :class:`Case` runs one model at each of its refinement ``levels`` (a mesh,
a time step, or both) and reports a :class:`Sample`: the result quantity, the
DOFs, the size ``h`` its error is expected to scale with, the Newton
iterations and the seconds spent in assembly and in linear solves.
:func:`run_study` runs every level and returns a :class:`Study`, one
:class:`Row` per level:

* ``error``: the 2-norm of ``value - reference`` against a :class:`Reference`,
  exact or Richardson-extrapolated from the three finest levels (labelled
  ``"richardson"``, with the order it fitted);
* ``order``: the observed order log(e_{k-1} / e_k) / log(h_{k-1} / h_k) from the
  previous level, with the actual ratio of the case's ``h``, where the range is
  checked asymptotic (:func:`asymptotic_orders`: above the case's
  ``error_floor``, if it has one, and on one power law over three levels);
  NaN elsewhere, and for tolerance levels (:data:`TOLERANCE_MEASURES`);
* ``peak_memory_bytes``: the peak of the memory traced by ``tracemalloc``
  during the run above what was allocated at its start: Python objects and
  numpy arrays (numpy reports its buffers to tracemalloc), not the memory
  that compiled libraries allocate themselves (SuperLU's factors, LAPACK
  workspace). It is measured in the accuracy run (tracing made the planar
  cable cantilever 2.4 to 3.3 times slower, so it is off in the timed runs);
* ``t_total_s`` and its split ``t_assembly_s``, ``t_linear_solve_s`` and
  ``t_rest_s = t_total_s - t_assembly_s - t_linear_solve_s``: ``repeats``
  serial runs in this process after the accuracy runs, the split of the run
  whose total is the median (the lower median for an even count), so that the
  split sums to the total; ``repeats`` is their number and ``t_spread_s`` the
  largest total less the smallest (NaN for fewer than two runs), so a
  median's scatter is in the row. The harness times ``case.run(level)`` as a whole
  (model build, solve and postprocessing); the case reports the two phases it
  measured inside (:class:`~ancf_fem.solvers.timing.Stopwatch`,
  ``StaticResult.seconds``). A phase the case does not report is NaN, and so
  is the rest.

The accuracy runs (one per level: the value, the iterations and the memory)
may run in parallel, on a local dask.distributed cluster (``parallel``; the
``sweeps`` extra); the timed runs never do, since
two runs sharing the 2 cores of a small machine distort each other's times.
For the same reason run timed studies with one BLAS thread
(``OPENBLAS_NUM_THREADS=1`` before numpy is imported): with the default two
threads and another process busy, the 32-element planar cable took a median
1.1 s per run (0.87 s in its dense LU solves) against 10 ms with one.
:func:`write_csv` and :func:`read_csv` store a study, :func:`plot` draws
studies as error against DOFs and error against seconds (log-log).
"""

from __future__ import annotations

import ast
import csv
import math
import os
import time
import tracemalloc
from collections.abc import Mapping, Sequence
from dataclasses import astuple, dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from scipy.optimize import brentq
from tqdm import tqdm

from ..validation import float_array, number_in, positive_int
from . import sweep

__all__ = ["Case", "PHASES", "Reference", "Row", "Sample", "Study", "asymptotic_orders",
           "observed_orders", "plot", "read_csv", "run_study", "write_csv"]

#: The phases a case may report in ``Sample.seconds``; the rest of a run's time is ``t_rest_s``.
PHASES = ("assembly", "linear_solve")
#: Seconds by which the phases a case reports may exceed the run's total (perf_counter round-off).
CLOCK_SLACK = 1e-9
#: The orders a Richardson fit searches: (0, MAX_ORDER].
MAX_ORDER = 64.0


@dataclass(frozen=True)
class Sample:
    """What one run of a case reports.

    Attributes
    ----------
    value : float or array_like
        The result quantity (a tip position, an energy, a state vector).
    n_dofs : int >= 1
        Degrees of freedom of the discretization.
    h : float > 0
        The size the error is expected to scale with, ``error ~ C h^p``: an
        element length, a time step, or for example ``n_dofs ** (-1 / d)``;
        the case's ``measure`` says which.
    iterations : int >= 0, optional
        Newton iterations of the run.
    seconds : mapping, optional
        Seconds spent in the phases of :data:`PHASES` that the case measured;
        a ``"total"`` entry is allowed and ignored (the harness times the
        whole run), so ``StaticResult.seconds`` and
        :meth:`~ancf_fem.solvers.timing.Stopwatch.seconds` can be passed as
        they are.
    """

    value: Any
    n_dofs: int
    h: float
    iterations: int | None = None
    seconds: Mapping[str, float] = field(default_factory=dict)


class Case(Protocol):
    """A model run over a refinement series, coarse to fine.

    ``name`` names it, ``measure`` says what ``Sample.h`` is (``"h = L / n"``,
    ``"dt"``), ``levels`` lists the refinement levels (at least two, ``h``
    decreasing; any objects ``ast.literal_eval`` reads back from their
    ``repr`` round-trip through CSV), ``run(level)`` returns a :class:`Sample`.
    An optional ``error_floor`` is the round-off level of its errors: no order is
    reported below it (:func:`asymptotic_orders`). For ``run_study(parallel=...)``
    the case must be picklable.
    """

    name: str
    measure: str
    levels: Sequence

    def run(self, level) -> Sample:
        ...


@dataclass(frozen=True)
class Reference:
    """The value errors are measured against, and how it was obtained.

    ``label`` is ``"exact"`` (or a name the caller chose) for a known value,
    ``"richardson"`` for an extrapolation (:meth:`richardson`), which also
    keeps the fitted ``order`` and the ``h`` of the levels it used.
    """

    value: np.ndarray
    label: str
    order: float = math.nan
    h: tuple[float, ...] = ()

    @classmethod
    def exact(cls, value, label: str = "exact") -> Reference:
        """A known reference value (an analytic solution, a much finer run), named ``label``."""
        if not isinstance(label, str):
            raise TypeError(f"label: expected a str, got {type(label).__name__}")
        if not label:
            raise ValueError("label: expected a non-empty str, got ''")
        return cls(_finite("reference", value), label)

    @classmethod
    def richardson(cls, values, h) -> Reference:
        """The limit a0 of three values a_i = a0 + C h_i^p (h decreasing), p fitted.

        The order solves ``||a_1 - a_2|| / ||a_2 - a_3|| = (h_1^p - h_2^p) / (h_2^p - h_3^p)``
        (for a constant ratio r = h_1 / h_2 = h_2 / h_3 that is r^p); then
        ``a0 = a_3 + (a_3 - a_2) / ((h_2 / h_3)^p - 1)``. Vector values share one
        order (the fit uses the norms of the differences) and are extrapolated
        componentwise; exact for a0 + C h^p with a vector C. A further term
        D h^q (q > p) leaves an error of order D h_3^q.
        """
        values = [_finite(f"values[{i}]", v) for i, v in enumerate(values)]
        if len(values) != 3 or len({v.shape for v in values}) != 1:
            raise ValueError("values: expected three values of one shape, got shapes "
                             f"{[v.shape for v in values]}")
        h = [number_in(f"h[{i}]", x, 0.0) for i, x in enumerate(h)]
        if len(h) != 3 or not h[0] > h[1] > h[2]:
            raise ValueError(f"h: expected three decreasing sizes, got {h}")
        h1, h2, h3 = h
        d12, d23 = (float(np.linalg.norm(values[0] - values[1])),
                    float(np.linalg.norm(values[1] - values[2])))
        log_a, log_b = math.log(h1 / h3), math.log(h2 / h3)

        def fit(p):  # (a^p - b^p) / (b^p - 1) - d12 / d23 with a = h1 / h3, b = h2 / h3
            return (math.expm1(p * log_a) - math.expm1(p * log_b)) / math.expm1(p * log_b) \
                - d12 / d23

        low, high = 1e-8, 1.0
        while d23 > 0 and fit(high) < 0 and high < MAX_ORDER:
            high *= 2
        if not (d23 > 0 and fit(low) < 0 <= fit(high)):
            raise ValueError(
                f"values: expected a sequence converging as C h^p with 0 < p <= {MAX_ORDER:g}, "
                f"got differences {d12:.3e} and {d23:.3e} between consecutive values; the "
                "levels are not in the asymptotic range")
        p = brentq(fit, low, high, xtol=1e-15)
        limit = values[2] + (values[2] - values[1]) / math.expm1(p * log_b)
        return cls(limit, "richardson", p, (h1, h2, h3))


@dataclass(frozen=True)
class Row:
    """One level of a :class:`Study` (see the module docstring for each column)."""

    level: Any
    n_dofs: int
    h: float
    error: float
    order: float
    iterations: int | None
    peak_memory_bytes: int
    t_assembly_s: float
    t_linear_solve_s: float
    t_rest_s: float
    t_total_s: float
    repeats: int = 0
    t_spread_s: float = math.nan


@dataclass(frozen=True)
class Study:
    """A case's rows over its levels, with the reference they were measured against."""

    name: str
    measure: str
    reference: str
    reference_order: float
    rows: tuple[Row, ...]

    def column(self, name: str) -> np.ndarray:
        """The column ``name`` of every row (a field of :class:`Row`) as an array."""
        names = [f.name for f in fields(Row)]
        if name not in names:
            raise ValueError(f"name: expected one of {names}, got {name!r}")
        return np.array([getattr(row, name) for row in self.rows])


def observed_orders(errors, h) -> np.ndarray:
    """log(e_{k-1} / e_k) / log(h_{k-1} / h_k) for k >= 1; NaN first and where an error is 0."""
    errors, h = np.asarray(errors, dtype=float), np.asarray(h, dtype=float)
    orders = np.full(errors.shape, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = np.log(errors[:-1] / errors[1:]) / np.log(h[:-1] / h[1:])
    orders[1:] = np.where(np.isfinite(ratios), ratios, np.nan)
    return orders


#: Two consecutive observed orders that differ by at most this follow one power law.
ORDER_AGREEMENT = 0.1
#: Measures whose levels are tolerances, not mesh or step sizes: they have no order.
TOLERANCE_MEASURES = ("rtol",)


def asymptotic_orders(errors, h, floor=0.0) -> np.ndarray:
    """The observed orders (:func:`observed_orders`) where the range is checked asymptotic; NaN elsewhere.

    The order between levels k - 1 and k is kept when both errors are above ``floor`` (the
    round-off level of the quantity) and it agrees within :data:`ORDER_AGREEMENT` with the
    order of a neighbouring pair that is above the floor too: three levels on one power law.
    A series of two levels, or orders that drift (a model difference or round-off reached),
    report none.
    """
    orders = observed_orders(errors, h)
    errors = np.asarray(errors, dtype=float)
    valid = np.zeros(orders.shape, dtype=bool)
    valid[1:] = (errors[:-1] > floor) & (errors[1:] > floor) & np.isfinite(orders[1:])
    kept = np.full(orders.shape, np.nan)
    for k in np.flatnonzero(valid):
        if any(0 < j < orders.size and valid[j] and abs(orders[j] - orders[k]) <= ORDER_AGREEMENT
               for j in (k - 1, k + 1)):
            kept[k] = orders[k]
    return kept


def run_study(case: Case, reference="richardson", *, repeats: int = 3, parallel=False,
              progress: bool = True) -> Study:
    """Run ``case`` at each of its levels; the :class:`Study` of errors, orders, costs.

    Parameters
    ----------
    case : Case
        The model and its refinement levels, coarse to fine.
    reference : Reference, array_like or "richardson"
        A :class:`Reference`, an exact value (``Reference.exact``), or
        ``"richardson"``: extrapolated from the three finest levels.
    repeats : int >= 0
        Timed runs per level (serial, in this process); 0 for an accuracy
        sweep without timings (the time columns are NaN).
    parallel : bool or int >= 1
        Worker processes for the accuracy runs: False or 1 runs them here,
        True on ``os.cpu_count()`` processes, an int on that many (a local
        dask cluster: :func:`~ancf_fem.studies.sweep.run_cases`).
    progress : bool
        A tqdm progress bar over the runs on stderr (silent when stderr is
        not a terminal).
    """
    levels = _check_case(case)
    if isinstance(reference, str) and reference == "richardson" and len(levels) < 3:
        raise ValueError(f"reference: 'richardson' needs at least three levels, got "
                         f"{len(levels)} in case.levels")
    repeats = positive_int("repeats", repeats, 0)
    workers = _workers(parallel)
    with tqdm(total=len(levels) * (1 + repeats), disable=None if progress else True,
              desc=case.name, unit="run") as bar:
        accuracy = _accuracy_runs(case, levels, workers, bar)
        h = np.array([sample.h for sample, _ in accuracy])
        reference, errors = _errors(case, levels, [sample for sample, _ in accuracy], reference)
        timings = [_timed_runs(case, level, repeats, bar) for level in levels]
    orders = (np.full(len(levels), np.nan) if case.measure in TOLERANCE_MEASURES
              else asymptotic_orders(errors, h, getattr(case, "error_floor", 0.0)))
    rows = tuple(Row(level, s.n_dofs, s.h, error, float(order), s.iterations, peak, *split)
                 for level, (s, peak), error, order, split
                 in zip(levels, accuracy, errors, orders, timings))
    return Study(case.name, case.measure, reference.label, reference.order, rows)


def _check_case(case) -> list:
    """The case's levels as a list, after checking its attributes."""
    for name in ("name", "measure"):
        value = getattr(case, name, None)
        if not isinstance(value, str):
            raise TypeError(f"case.{name}: expected a str, got {type(value).__name__}")
        if not value:
            raise ValueError(f"case.{name}: expected a non-empty str, got ''")
    if not callable(getattr(case, "run", None)):
        raise TypeError(f"case.run: expected a method run(level) -> Sample, got "
                        f"{getattr(case, 'run', None)!r}")
    levels = getattr(case, "levels", None)
    if isinstance(levels, (str, bytes)) or not isinstance(levels, Sequence) or len(levels) < 2:
        raise ValueError(f"case.levels: expected a sequence of at least two refinement levels, "
                         f"got {levels!r}")
    return list(levels)


def _workers(parallel) -> int:
    """Worker processes of the accuracy runs (1: this process)."""
    if isinstance(parallel, (bool, np.bool_)):
        return (os.cpu_count() or 1) if parallel else 1
    return positive_int("parallel", parallel, 1)


def _finite(name: str, value) -> np.ndarray:
    """``value`` as a finite float array (0D for a scalar)."""
    array = float_array(name, value)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite values, got {value!r}")
    return array


def _errors(case, levels, samples, reference) -> tuple[Reference, list[float]]:
    """The reference (given, exact, or Richardson from the finest samples) and the errors."""
    h = [sample.h for sample in samples]
    if not all(coarse > fine for coarse, fine in zip(h, h[1:])):
        raise ValueError(f"case.levels: expected levels from coarse to fine (h decreasing), "
                         f"got h = {h}")
    values = [_finite(f"{case.name}.run({level!r}).value", sample.value)
              for level, sample in zip(levels, samples)]
    if isinstance(reference, str):
        if reference != "richardson":
            raise ValueError(f"reference: expected a Reference, a value or 'richardson', got "
                             f"{reference!r}")
        reference = Reference.richardson(values[-3:], h[-3:])
    elif not isinstance(reference, Reference):
        reference = Reference.exact(reference)
    shapes = sorted({value.shape for value in values})
    if shapes != [reference.value.shape]:
        raise ValueError(f"reference: expected the shape of the case's values {shapes}, got "
                         f"{reference.value.shape}")
    return reference, [float(np.linalg.norm(value - reference.value)) for value in values]


def _checked_sample(case, level, sample) -> Sample:
    """What ``case.run(level)`` returned, checked, with int and float fields as Python numbers."""
    where = f"{case.name}.run({level!r})"
    if not isinstance(sample, Sample):
        raise TypeError(f"{where}: expected a Sample, got {type(sample).__name__}")
    if not isinstance(sample.seconds, Mapping):
        raise TypeError(f"{where}.seconds: expected a mapping of phase to seconds, got "
                        f"{type(sample.seconds).__name__}")
    unknown = set(sample.seconds) - {*PHASES, "total"}
    if unknown:
        raise ValueError(f"{where}.seconds: expected phases among {PHASES} (and 'total'), "
                         f"got {sorted(unknown)}")
    return replace(
        sample, n_dofs=positive_int(f"{where}.n_dofs", sample.n_dofs, 1),
        h=number_in(f"{where}.h", sample.h, 0.0),
        iterations=(None if sample.iterations is None else
                    positive_int(f"{where}.iterations", sample.iterations, 0)),
        seconds={phase: number_in(f"{where}.seconds[{phase!r}]", seconds, 0.0, closed_low=True)
                 for phase, seconds in sample.seconds.items() if phase != "total"})


def _accuracy_run(case, level) -> tuple[Sample, int]:
    """``case.run(level)`` under tracemalloc: the sample and the peak bytes above the start."""
    tracing = tracemalloc.is_tracing()
    if not tracing:
        tracemalloc.start()
    tracemalloc.reset_peak()
    start = tracemalloc.get_traced_memory()[0]
    try:
        sample = _checked_sample(case, level, case.run(level))
    finally:
        peak = tracemalloc.get_traced_memory()[1] - start
        if not tracing:
            tracemalloc.stop()
    return sample, peak


def _accuracy_runs(case, levels, workers, bar) -> list[tuple[Sample, int]]:
    """:func:`_accuracy_run` of every level, here or on a local dask cluster of ``workers``
    processes (:func:`~ancf_fem.studies.sweep.run_cases`, the finest level submitted first)."""
    if workers == 1:
        runs = []
        for level in levels:
            runs.append(_accuracy_run(case, level))
            bar.update()
        return runs
    cases = [sweep.Case(f"{case.name} at {level!r}", _accuracy_run, (case, level))
             for level in reversed(levels)]
    runs = sweep.run_cases(cases, workers=min(workers, len(levels)))[::-1]
    bar.update(len(levels))
    for run in runs:
        if isinstance(run, sweep.Failure):
            raise RuntimeError(f"{run.name} failed: {run.error}\n{run.traceback}")
    return runs


def spread(times) -> float:
    """The scatter of repeated timings: the largest less the smallest, NaN for fewer than two."""
    times = list(times)
    return max(times) - min(times) if len(times) > 1 else math.nan


def _timed_runs(case, level, repeats, bar) -> tuple:
    """(assembly, linear solve, rest, total) seconds of the median of ``repeats`` runs, then
    ``repeats`` and the spread (largest less smallest total; NaN for fewer than two)."""
    if repeats == 0:
        return (math.nan,) * 4 + (0, math.nan)
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        sample = case.run(level)
        total = time.perf_counter() - start
        runs.append((total, _checked_sample(case, level, sample).seconds))
        bar.update()
    total, seconds = sorted(runs, key=lambda run: run[0])[(repeats - 1) // 2]
    if sum(seconds.values()) > total + CLOCK_SLACK:
        raise ValueError(f"{case.name}.run({level!r}).seconds: expected phases that sum to at "
                         f"most the run's {total:.6g} s, got {dict(seconds)}")
    phases = [seconds.get(phase, math.nan) for phase in PHASES]
    rest = max(total - sum(phases), 0.0) if seconds.keys() >= set(PHASES) else math.nan
    return (*phases, rest, total, repeats, spread([run[0] for run in runs]))


_COLUMNS = ("case", "measure", "reference", "reference_order") + tuple(f.name for f in fields(Row))


def write_csv(study: Study, path) -> Path:
    """Write ``study`` to the CSV file ``path``, one line per row; the path written.

    The columns are the study's ``case`` (name), ``measure``, ``reference``
    and ``reference_order``, repeated on every line, then the fields of
    :class:`Row`; floats are written by ``repr`` (they read back exactly),
    levels by ``repr``, a missing iteration count as an empty cell.
    """
    if not isinstance(study, Study):
        raise TypeError(f"study: expected a Study, got {type(study).__name__}")
    path = Path(path)
    with path.open("w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(_COLUMNS)
        for row in study.rows:
            cells = (study.name, study.measure, study.reference, study.reference_order,
                     *astuple(row))
            writer.writerow([_cell(name, cell) for name, cell in zip(_COLUMNS, cells)])
    return path


def _cell(name, value) -> str:
    if name == "level":
        return repr(value)
    if value is None:
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def read_csv(path) -> Study:
    """The :class:`Study` of a file written by :func:`write_csv`."""
    with Path(path).open(newline="") as file:
        reader = csv.reader(file)
        header = tuple(next(reader, ()))
        if header != _COLUMNS:
            raise ValueError(f"path: expected a CSV file written by write_csv with the columns "
                             f"{_COLUMNS}, got {header} in {path}")
        lines = [dict(zip(_COLUMNS, line)) for line in reader]
    if not lines:
        raise ValueError(f"path: expected at least one row, got none in {path}")
    rows = tuple(Row(level=_literal(line["level"]), n_dofs=int(line["n_dofs"]), h=float(line["h"]),
                     error=float(line["error"]), order=float(line["order"]),
                     iterations=int(line["iterations"]) if line["iterations"] else None,
                     peak_memory_bytes=int(line["peak_memory_bytes"]),
                     **{name: float(line[name]) for name in
                        ("t_assembly_s", "t_linear_solve_s", "t_rest_s", "t_total_s",
                         "t_spread_s")}, repeats=int(line["repeats"]))
                 for line in lines)
    first = lines[0]
    return Study(first["case"], first["measure"], first["reference"],
                 float(first["reference_order"]), rows)


def _literal(text: str):
    """A level read back: the literal its repr spells, else the text itself."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def plot(studies, path, title: str | None = None) -> Path:
    """Draw error against DOFs and error against total seconds (log-log); the PNG path written.

    ``studies`` is a :class:`Study` or a sequence of them, one line each
    (labelled with its name and reference). Levels with a zero error or
    (in the second panel) without timings are left out. Needs matplotlib
    (the ``demos`` extra); it draws on a ``matplotlib.figure.Figure``, which
    saves through the Agg canvas, so it neither imports pyplot nor changes
    the backend.
    """
    try:
        from matplotlib.figure import Figure
        from matplotlib.ticker import NullFormatter
    except ImportError:
        raise ImportError("plot: needs matplotlib (pip install -e .[demos])") from None
    studies = [studies] if isinstance(studies, Study) else list(studies)
    if not studies or not all(isinstance(s, Study) for s in studies):
        raise TypeError(f"studies: expected a Study or a non-empty sequence of Studies, got "
                        f"{[type(s).__name__ for s in studies]}")
    figure = Figure(figsize=(10.0, 4.0), layout="constrained")
    by_dofs, by_seconds = figure.subplots(1, 2)
    for study in studies:
        error = study.column("error")
        label = f"{study.name} (against {study.reference})"
        shown = error > 0
        by_dofs.loglog(study.column("n_dofs")[shown], error[shown], "o-", label=label)
        seconds = study.column("t_total_s")
        timed = shown & np.isfinite(seconds)
        if timed.any():
            by_seconds.loglog(seconds[timed], error[timed], "o-", label=label)
    by_dofs.set(xlabel="degrees of freedom", ylabel="error", title="error against DOFs")
    by_seconds.set(xlabel="wall time per run [s] (median)", ylabel="error",
                   title="error against seconds")
    for axes in (by_dofs, by_seconds):
        axes.grid(True, which="both", alpha=0.3)
        axes.xaxis.set_minor_formatter(NullFormatter())  # minor labels overlap on short decades
        if axes.has_data():
            axes.legend(fontsize="small")
        else:
            axes.text(0.5, 0.5, "no timed runs (repeats=0)", ha="center", va="center",
                      transform=axes.transAxes)
    if title is not None:
        figure.suptitle(title)
    path = Path(path)
    figure.savefig(path, dpi=120)
    return path
