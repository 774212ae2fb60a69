"""Sweeps of independent cases, in turn and on a local dask cluster (ancf_fem.studies.sweep)."""

import csv
import json
import os

import pytest

from ancf_fem.studies import report, sweep
from ancf_fem.studies.report_scenes import roll_up_section
from ancf_fem.studies.sweep import Case, Failure, run_cases


def square_or_fail(k):
    """k^2 with the worker's BLAS setting; case 2 raises."""
    if k == 2:
        raise ValueError("case two fails")
    return k * k, os.environ.get("OPENBLAS_NUM_THREADS")


CASES = [Case(f"case {k}", square_or_fail, (k,)) for k in range(5)]


@pytest.mark.parametrize("workers", [1, 2])
def test_results_come_in_case_order_and_a_failure_is_recorded(tmp_path, workers):
    stream = tmp_path / "sweep.jsonl"
    results = run_cases(CASES, workers=workers, stream=stream)
    assert [r[0] for r in results if not isinstance(r, Failure)] == [0, 1, 9, 16]
    failure = results[2]
    assert isinstance(failure, Failure) and failure.name == "case 2"
    assert failure.error == "ValueError: case two fails" and "square_or_fail" in failure.traceback
    if workers > 1:  # every worker process runs with one BLAS thread
        assert {r[1] for r in results if not isinstance(r, Failure)} == {"1"}
    lines = [json.loads(line) for line in stream.read_text().splitlines()]
    assert sorted(line["index"] for line in lines) == list(range(5))  # one line per ended case
    assert [line["failed"] for line in sorted(lines, key=lambda line: line["index"])] == [
        None, None, "ValueError: case two fails", None, None]


def test_bad_arguments_are_named(monkeypatch):
    with pytest.raises(ValueError, match=r"^workers: expected an integer >= 1, got 0$"):
        run_cases(CASES, workers=0)
    with pytest.raises(TypeError, match=r"^cases\[0\]: expected an ancf_fem.studies.sweep.Case"):
        run_cases([square_or_fail])
    monkeypatch.setattr(sweep, "dask_available", lambda: False)
    with pytest.raises(ImportError, match=r"needs dask.distributed \(pip install -e .\[sweeps\]\)"):
        run_cases(CASES, workers=2)


def timing_free(path):
    """The rows of a CSV without its timing columns (seconds, t_*, *_s)."""
    with open(path, newline="") as file:
        rows = list(csv.DictReader(file))
    return [{key: value for key, value in row.items()
             if not (key == "seconds" or key.startswith("t_") or key.endswith("_s"))}
            for row in rows]


def test_a_parallel_report_writes_the_serial_report_s_csvs(tmp_path):
    """Two quick sections, in turn and on two workers: the same CSV rows in the same order,
    timings apart; the header records the workers, sweep.jsonl every section."""
    sections = (roll_up_section, report.HOOKS[0].section)
    for workers in (1, 2):
        report.run_report(tmp_path / str(workers), report.MODES["quick"], sections=sections,
                          emit=lambda text: None, workers=workers)
    for name in ("roll_up.csv", "modal/modal.csv"):
        assert timing_free(tmp_path / "2" / name) == timing_free(tmp_path / "1" / name)
    header = (tmp_path / "2" / "report.md").read_text().split("## Summary")[0]
    assert "workers: 2, one section at a time per worker process" in header
    assert json.loads((tmp_path / "2" / "provenance.json").read_text())["workers"] == 2
    assert len((tmp_path / "2" / "sweep.jsonl").read_text().splitlines()) == 2


def test_a_failing_section_is_reported_and_the_others_go_on(tmp_path):
    def broken(mode, out):
        raise RuntimeError("this section broke")
    path = report.run_report(tmp_path, report.MODES["quick"], sections=(broken, roll_up_section),
                             emit=lambda text: None)
    text = path.read_text()
    assert "## 1. broken\n\nFailed: `RuntimeError: this section broke`" in text
    assert "| broken | - | failed | - |" in text and "## 2. Roll-up" in text


def test_the_command_line_refuses_workers_without_dask(monkeypatch, capsys):
    monkeypatch.setattr(report, "dask_available", lambda: False)
    with pytest.raises(SystemExit) as exit:
        report.main(["--quick", "--workers", "2"])
    assert exit.value.code == 2
    assert "--workers: more than 1 needs dask.distributed" in capsys.readouterr().err


class Failing:
    """A harness case whose finest level raises."""

    name, measure, levels = "failing", "h", (1, 2, 4)

    def run(self, level):
        from ancf_fem.studies import Sample
        if level == 4:
            raise ValueError("the finest level fails")
        return Sample(value=1.0 / level, n_dofs=level, h=1.0 / level)


def test_a_failed_parallel_accuracy_run_is_raised_with_its_level():
    from ancf_fem.studies import run_study
    with pytest.raises(RuntimeError, match=r"^failing at 4 failed: ValueError: the finest level"):
        run_study(Failing(), 0.0, repeats=0, parallel=2, progress=False)
