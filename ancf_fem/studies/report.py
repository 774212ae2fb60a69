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

    results = <module>.<function>(quick=<bool>)

with ``quick`` true except in ``--full``. ``results`` is a non-empty list of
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
- 6. peers: ``ancf_fem.studies.peers.peer_comparison`` and ``PEER_COMPARISON_COLUMNS``.

The pendulum and the spin-up share one section: ``work_precision`` returns
the studies of both in one call.

Modules
-------
This module is the command line and the assembly of ``report.md``; the
sections live beside it: :mod:`~ancf_fem.studies.report_scenes` (1, 2),
:mod:`~ancf_fem.studies.report_solids` (3), :mod:`~ancf_fem.studies.report_hooks`
(the hooks), on the modes, section records and writers of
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

from .provenance import run_provenance
from .report_hooks import HOOKS, Hook
from .report_parts import DEFAULT_REPEATS, MODES, Mode, Section, SummaryRow, markdown_table
from .report_scenes import cantilever_section, roll_up_section
from .report_solids import SOLIDS_QUICK, SOLIDS_SUBSET, solids_section

__all__ = ["DEFAULT_REPEATS", "HOOKS", "Hook", "MODES", "Mode", "SECTIONS", "SOLIDS_QUICK",
           "SOLIDS_SUBSET", "Section", "SummaryRow", "cantilever_section", "main",
           "roll_up_section",
           "run_report", "solids_section"]

#: The BLAS thread variables set to 1 when the report runs as a script.
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

#: The sections in report order: the implemented ones, then the hooks.
SECTIONS = (cantilever_section, roll_up_section, solids_section,
            *(hook.section for hook in HOOKS))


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
    summary = markdown_table(("section", "model", "headline", "cost"),
                             [(s.title, row.model, row.headline, row.cost)
                              for s, _ in done for row in s.summary])
    path = out / "report.md"
    path.write_text(_markdown(out, mode, done, summary, total))
    emit(summary)
    emit(f"wrote {path} ({total:.1f} s)")
    return path


def _markdown(out, mode, done, summary, total) -> str:
    """report.md: the header with the run's provenance, the summary, then every section."""
    record = run_provenance()
    (out / "provenance.json").write_text(json.dumps(record, indent=1) + "\n")
    versions = ", ".join(f"{name} {version}" if version else f"{name} not installed"
                         for name, version in record["versions"].items())
    parts = [f"""# ancf_fem report

Mode `{mode.name}`, written {datetime.datetime.now().isoformat(timespec="seconds")} in
{total:.1f} s.

- commit: {record["commit"] or "not a git checkout (an installed package)"}
- versions: {versions}
- machine: {record["machine"]}, {record["cpu"]}, {record["cpus"]} CPUs, Python {record["python"]}
- threads: BLAS {record["blas_threads"]} (OPENBLAS_NUM_THREADS), numba {record["numba_threads"]}
  (its kernels are serial); workers: {record["workers"]}, every case in turn in one process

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
