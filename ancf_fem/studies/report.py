"""The report: every study in one folder, with ``report.md``, the PNG plots, the CSVs and a summary.

    python -m ancf_fem.studies.report [--out DIR] [--quick | --full]
                                      [--workers N | --scheduler ADDRESS]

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

The sections are independent cases of a sweep (:mod:`ancf_fem.studies.sweep`):
``--workers N`` runs them on a local dask.distributed cluster of N processes,
each with one thread and one BLAS thread, so that a section runs alone in
its process (default: one process per CPU when dask is installed, the
``sweeps`` extra; in turn in this process otherwise or with ``--workers 1``);
``--scheduler ADDRESS`` on a running dask cluster. Every section writes its
files as it ends and ``sweep.jsonl`` records it; the CSVs are those of a
serial run but for their timing columns. Sections sharing a small machine's
cores slow each other down a little (memory bandwidth): ``--workers 1``
gives the quietest timings. In this process the BLAS threads are one too:
run as a script, the module restarts itself with ``OPENBLAS_NUM_THREADS=1``
(and the OpenMP and MKL counterparts) unless the caller set it, since
``python -m`` has imported numpy (through ``ancf_fem``) before this module
runs, too late for the variable to take effect. ``report.md`` and
``provenance.json`` record the commit, the versions, the CPU, the threads and
the workers.

Sections
--------
Each section is a function ``section(mode, out) -> Section`` (:class:`Mode`,
the output folder); it writes its files into ``out`` and returns its title,
its markdown text (with its tables), the files it wrote and its summary rows.

1. :func:`cantilever_section`: the k = 3 cantilever of
   :mod:`ancf_fem.studies.scenes.cantilever` for every element (its
   ``run_ours`` rows, and ``run_exudyn`` rows when ``exudyn`` is importable)
   over the mesh series, errors against the extensible elastica, observed
   orders, solve times and ``time_to_error``; ``cantilever.csv``,
   ``cantilever_time_to_error.csv``, ``cantilever.png``.
2. :func:`roll_up_section`: :mod:`ancf_fem.studies.scenes.roll_up`'s
   ``solve_series(quick)`` and ``plot``, tip and shape errors per element and
   lambda; ``roll_up.csv``, ``roll_up.png``.
3. :func:`solids_section`: the 3243 beam against Lagrange solids
   (:mod:`ancf_fem.studies.cantilever_solids`), :data:`SOLIDS_SUBSET` or the
   whole sweep; ``solids.csv``, ``solids.png``.

Hooks
-----
The sections other studies provide are :class:`Hook` s (:data:`HOOKS`). A hook
is used when its module exists (``importlib.util.find_spec``) and has its
function; otherwise report.md says that the section was skipped and why.
A hook calls

    results = <module>.<function>(quick=<bool>[, repeats=<the mode's repeats>])

with ``quick`` true except in ``--full``, and ``repeats`` (the timed runs per row,
whose median and spread the rows report) if the function takes it. ``results`` is a non-empty list of
harness :class:`~ancf_fem.studies.harness.Study` objects (one table row per
level: the study's name as ``model``, ``error``, ``order``, ``t_total_s`` as
``seconds``) or of dicts (one table row each). If the module has
``write_<function>(folder, results, quick=<bool>)``, the report calls it with
the subfolder ``<slug>/`` of the report and lists the files it returns (a
list of paths or a {name: path} dict; PNGs are shown in report.md);
otherwise it writes the rows to ``<slug>/<slug>.csv``. report.md's table shows
every key of the rows, or only the keys of the module's tuple
``<FUNCTION>_COLUMNS`` (upper case) if it has one (the CSV keeps them all). The summary has one
line per distinct ``model``, from its last row (the finest level), with
``error`` as the headline and ``seconds`` as the cost, when every row has
these keys. The hooks:

- 4. modal comparison: ``ancf_fem.studies.free_beam_modes.compare``;
- 5. pendulum and spin-up: ``ancf_fem.studies.dynamics.work_precision`` and
  ``write_work_precision``;
- 6. peers: ``ancf_fem.studies.peers.peer_comparison`` and ``PEER_COMPARISON_COLUMNS``;
- 7. plate strip: ``ancf_fem.studies.report_plates.strip_rows`` and ``STRIP_ROWS_COLUMNS``;
- 8. square plate frequencies: ``ancf_fem.studies.report_plates.frequency_rows`` and
  ``FREQUENCY_ROWS_COLUMNS``.

The pendulum and the spin-up share one section: ``work_precision`` returns
the studies of both in one call.

Modules
-------
This module is the command line and the assembly of ``report.md``; the
sections live beside it: :mod:`~ancf_fem.studies.report_scenes` (1, 2),
:mod:`~ancf_fem.studies.report_solids` (3), :mod:`~ancf_fem.studies.report_hooks`
(the hooks), :mod:`~ancf_fem.studies.report_plates` (the rows of hooks 7 and 8),
on the modes, section records and writers of
:mod:`~ancf_fem.studies.report_parts`.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import sys
import time
from pathlib import Path

from .provenance import describe, run_provenance
from .report_hooks import HOOKS, Hook
from .report_parts import DEFAULT_REPEATS, MODES, Mode, Section, SummaryRow, markdown_table
from .report_scenes import cantilever_section, roll_up_section
from .report_solids import SOLIDS_QUICK, SOLIDS_SUBSET, solids_section
from .sweep import Case, Failure, dask_available, run_cases

__all__ = ["DEFAULT_REPEATS", "HOOKS", "Hook", "MODES", "Mode", "SECTIONS", "SOLIDS_QUICK",
           "SOLIDS_SUBSET", "Section", "SummaryRow", "cantilever_section", "main",
           "roll_up_section",
           "run_report", "solids_section"]

#: The BLAS thread variables set to 1 when the report runs as a script.
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

#: The sections in report order: the implemented ones, then the hooks.
SECTIONS = (cantilever_section, roll_up_section, solids_section,
            *(hook.section for hook in HOOKS))


def run_report(out, mode: Mode, sections=SECTIONS, emit=print, workers=1, scheduler=None) -> Path:
    """Run ``sections`` into the folder ``out``, write ``report.md``, ``emit`` the summary table.

    The sections are the independent cases of a sweep (:func:`~ancf_fem.studies.sweep.run_cases`):
    in turn in this process (``workers=1``), on a local dask cluster of ``workers`` processes
    with one thread and one BLAS thread each, or on the cluster at ``scheduler``. Each section
    writes its files as it ends, and ``sweep.jsonl`` gets a line per ended section; a section
    that raises is reported as failed and the others go on. Returns the path of ``report.md``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stream = out / "sweep.jsonl"
    stream.unlink(missing_ok=True)
    start = time.perf_counter()
    cases = [Case(_title(section), section, (mode, out)) for section in sections]
    results = run_cases(cases, workers=workers, scheduler=scheduler, stream=stream)
    done = [(_failed(result) if isinstance(result, Failure) else result) for result in results]
    total = time.perf_counter() - start
    summary = markdown_table(("section", "model", "headline", "cost"),
                             [(s.title, row.model, row.headline, row.cost)
                              for s in done for row in s.summary])
    ended = {entry["index"]: entry["seconds"] for entry in map(json.loads, stream.open())}
    path = out / "report.md"
    runner = f"the cluster at {scheduler}" if scheduler is not None else workers
    path.write_text(_markdown(out, mode, list(zip(done, (ended[k] for k in range(len(done))))),
                              summary, total, runner))
    emit(summary)
    emit(f"wrote {path} ({total:.1f} s)")
    return path


def _title(section) -> str:
    """A section function's title before it runs: a hook's, else the function's name."""
    return getattr(getattr(section, "__self__", None), "title", None) or section.__name__


def _failed(failure: Failure) -> Section:
    """The section of a case that raised: its error and traceback, a summary line saying so."""
    return Section(failure.name, f"Failed: `{failure.error}`\n\n```\n{failure.traceback}```\n",
                   (), (SummaryRow("-", "failed", "-"),))


def _markdown(out, mode, done, summary, total, workers) -> str:
    """report.md: the header with the run's provenance, the summary, then every section."""
    record = run_provenance(workers)
    (out / "provenance.json").write_text(json.dumps(record, indent=1) + "\n")
    lines = "\n".join(describe(record, _workers_note(record["workers"])))
    parts = [f"""# ancf_fem report

Mode `{mode.name}`, written {datetime.datetime.now().isoformat(timespec="seconds")} in
{total:.1f} s.

{lines}

The same record is in `provenance.json`.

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


def _workers_note(workers) -> str:
    if workers == 1:
        return "every section in turn in one process"
    return "one section at a time per worker process, with one thread and one BLAS thread"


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
    parallel = parser.add_mutually_exclusive_group()
    parallel.add_argument("--workers", type=int, default=None, metavar="N",
                          help="run the sections on a local dask cluster of N processes "
                               "(default: one per CPU if dask.distributed is installed, "
                               "else 1: in turn in this process)")
    parallel.add_argument("--scheduler", default=None, metavar="ADDRESS",
                          help="run the sections on the dask cluster at ADDRESS")
    return parser


def main(argv=None) -> Path:
    """Parse ``argv`` (``sys.argv[1:]`` if None), run the report; the path of report.md."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.out.exists() and not args.out.is_dir():
        parser.error(f"--out: expected a folder, got the existing file {args.out}")
    mode = MODES["quick" if args.quick else "full" if args.full else "default"]
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers: expected an integer >= 1, got {args.workers}")
    if args.workers is not None and args.workers > 1 and not dask_available():
        parser.error("--workers: more than 1 needs dask.distributed (pip install -e .[sweeps])")
    workers = args.workers or ((os.cpu_count() or 1) if dask_available() else 1)
    return run_report(args.out, mode, workers=workers, scheduler=args.scheduler)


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
