"""The report (ancf_fem.studies.report): the quick mode end to end, the hooks, the command line."""

import contextlib
import csv
import importlib.metadata
import importlib.util
import io
import json
import math
import re
import sys
import time

import pytest

from ancf_fem.studies import report
from ancf_fem.studies.harness import Row, Study
from ancf_fem.studies.report_parts import grouped

IMPLEMENTED = ("Cantilever (elastica)", "Roll-up", "ANCF against solids")
FILES = ("cantilever.csv", "cantilever_time_to_error.csv", "cantilever.png", "roll_up.csv",
         "roll_up.png", "solids.csv", "solids.png")


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """``--quick --out DIR``: the folder, what it printed and its wall time."""
    out = tmp_path_factory.mktemp("report") / "quick"
    printed = io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(printed):
        path = report.main(["--quick", "--out", str(out)])
    return out, path, printed.getvalue(), time.perf_counter() - start


def _available(hook):
    spec = importlib.util.find_spec(hook.module)
    return spec is not None and hasattr(importlib.import_module(hook.module), hook.function)


def test_quick_report_writes_every_section_and_its_files(quick):
    out, path, printed, seconds = quick
    assert path == out / "report.md"
    text = path.read_text()
    assert text.startswith("# ancf_fem report\n\nMode `quick`")
    for number, title in enumerate(IMPLEMENTED, 1):
        assert f"\n## {number}. {title}\n" in text
    for name in FILES:
        assert (out / name).stat().st_size > 0, name
        assert f"]({name})" in text  # linked (CSV) or shown (PNG) in report.md
    print(f"quick report: {seconds:.1f} s")  # measured 28 s with the dynamics hook, 13 s without


def test_the_header_and_provenance_json_record_the_run(quick):
    """Commit, versions (a missing peer named as not installed), CPU, threads, workers."""
    out, path, _, _ = quick
    record = json.loads((out / "provenance.json").read_text())
    assert set(record) == {"commit", "versions", "python", "machine", "cpu", "cpus",
                           "blas_threads", "numba_threads", "workers"}
    assert record["versions"]["ancf_fem"] == importlib.metadata.version("ancf_fem")
    assert record["commit"] is None or re.fullmatch(r"[0-9a-f]{12}(-dirty)?", record["commit"])
    header = path.read_text().split("## Summary", 1)[0]
    assert f"- commit: {record['commit']}" in header or "not a git checkout" in header
    for name, version in record["versions"].items():
        assert (f"{name} {version}" if version else f"{name} not installed") in header
    assert f"BLAS {record['blas_threads']} (OPENBLAS_NUM_THREADS), numba " in header
    assert f"workers: {record['workers']}," in header


def test_every_hook_section_opens_with_what_it_measures(quick):
    _, path, _, _ = quick
    text = path.read_text()
    for number, hook in enumerate(report.HOOKS, len(IMPLEMENTED) + 1):
        assert hook.about, hook.title
        if _available(hook):
            assert text.split(f"## {number}. {hook.title}\n\n", 1)[1].startswith(hook.about)


def test_hooks_are_used_or_reported_as_skipped(quick):
    out, path, printed, _ = quick
    text = path.read_text()
    for number, hook in enumerate(report.HOOKS, len(IMPLEMENTED) + 1):
        assert f"\n## {number}. {hook.title}\n" in text
        if not _available(hook):
            body = text.split(f"## {number}. {hook.title}\n", 1)[1]
            assert body.lstrip().startswith(f"Skipped: `{hook.module}`")
            assert f"| {hook.title} | - | skipped |" in printed


def test_quick_numbers(quick):
    out, _, printed, _ = quick
    with (out / "cantilever.csv").open() as file:
        rows = list(csv.DictReader(file))
    cable = [r for r in rows if r["code"] == "ancf_fem" and r["element"] == "ElementCableANCF2222"]
    assert [int(r["n_elements"]) for r in cable] == [2, 4, 8, 16, 32]
    # Measured 2.44e-8 L at 32 elements, observed order 4.00 (the cable's O(h^4) tip).
    assert float(cable[-1]["error"]) < 5e-8 and 3.8 < float(cable[-1]["order"]) < 4.2
    assert {r["element"] for r in rows if r["code"] == "ancf_fem"} == {
        "ElementCableANCF2222", "ElementCableANCF3223", "ElementBeamANCF2232",
        "ElementBeamANCF3243", "ElementBeamANCF3333"}
    with (out / "solids.csv").open() as file:
        solids = list(csv.DictReader(file))
    assert len(solids) == sum(len(runs) for _, runs in report.SOLIDS_QUICK)
    stubby = [r for r in solids if r["nu"] == "0.3" and r["model"] == "3243 ecm-nodal"]
    # The clamped-face boundary layer at nu = 0.3, L/h = 4: measured +2.19 % (32 elements
    # against Hex2 8 x 2 x 2; +1.74 % against 16 x 4 x 4).
    assert 0.01 < float(stubby[-1]["error_vs_reference"]) < 0.03
    # The 3843 at the coordinates of the Hex2 meshes (within 2 %), face-clamped (r, r_x2, r_x3 of
    # the root nodes; r_x1 free): measured against Timoshenko -3.2e-6 and +2.0e-7 (slender,
    # 22 x 1 x 1 and 55 x 2 x 2; Hex2 20 x 1 x 1 -3.1e-4, 40 x 2 x 2 -1.9e-5); against the quick
    # references +1.6e-5, +2.0e-5 (slender: Hex2 40 x 2 x 2's own error, 1.6e-5 below 60 x 3 x 3),
    # -2.09e-2, +5.7e-4 (stubby: Hex2 8 x 2 x 2 is 4.4e-3 below 16 x 4 x 4) and +3.4e-4 (k = 1:
    # Hex2 20 x 1 x 1 is 3.2e-4 below 40 x 2 x 2). No brick order: in quick mode the only one
    # measures the coarse reference, not the element.
    bricks = [r for r in solids if r["model"] == "3843"]
    assert [r["mesh"] for r in bricks] == ["22x1x1", "55x2x2", "4x1x1", "11x2x2", "22x1x1"]
    for brick in bricks:
        counts = [int(r["n_dofs"]) for r in solids
                  if r["case"] == brick["case"] and r["model"] == "hex2"]
        assert min(abs(int(brick["n_dofs"]) / n - 1) for n in counts) < 0.02, brick
    slender_bricks, stubby_bricks, large_brick = bricks[:2], bricks[2:4], bricks[4]
    assert all(abs(float(r["error_vs_timoshenko"])) < 5e-6 for r in slender_bricks), bricks
    assert all(0 < float(r["error_vs_reference"]) < 3e-5 for r in slender_bricks), bricks
    assert -3e-2 < float(stubby_bricks[0]["error_vs_reference"]) < -1e-2
    assert 0 < float(stubby_bricks[1]["error_vs_reference"]) < 1e-3
    assert 0 < float(large_brick["error_vs_reference"]) < 5e-4
    # The summary: one line per element of the cantilever, printed as a markdown table.
    assert printed.count("| Cantilever (elastica) | ElementBeamANCF3243 |") == 1
    assert "wrote" in printed.splitlines()[-1]


def _hook_module(tmp_path, monkeypatch, name, source):
    """A hook on the module ``name`` with ``source``, written to tmp_path and importable from it."""
    (tmp_path / f"{name}.py").write_text(source)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, name, raising=False)
    return report.Hook("Probe", name, "comparison", "probe")


def test_a_hook_with_rows_and_a_writer(tmp_path, monkeypatch):
    hook = _hook_module(tmp_path, monkeypatch, "probe_rows", '''
from pathlib import Path
def comparison(quick):
    return [{"model": "a", "error": 1e-2, "seconds": 0.5}, {"model": "a", "error": 1e-3,
            "seconds": 1.0}, {"model": "b", "error": 2e-3, "seconds": 0.25, "note": quick}]
def write_comparison(folder, rows, quick):
    path = Path(folder) / "probe.png"
    path.write_bytes(b"png")
    return {"probe.png": path}
''')
    section = hook.section(report.MODES["default"], tmp_path)
    assert section.title == "Probe" and section.files == (tmp_path / "probe" / "probe.png",)
    assert "comparison(quick=True)" in section.text
    assert "| b | 0.002 | 0.25 | True |" in section.text
    assert section.summary == (report.SummaryRow("a", "error 0.001", "1 s"),
                               report.SummaryRow("b", "error 0.002", "0.25 s"))


def test_a_skipped_row_says_why_in_the_summary(tmp_path, monkeypatch):
    """An optional peer that is not installed: its row says so, with no empty cells."""
    hook = _hook_module(tmp_path, monkeypatch, "probe_skipped", '''
def comparison(quick):
    return [{"model": "ours", "error": 1e-3, "seconds": 0.5},
            {"model": "peer", "error": None, "seconds": None, "skipped": True,
             "reason": "peer is not installed"}]
''')
    section = hook.section(report.MODES["default"], tmp_path)
    assert section.summary == (report.SummaryRow("ours", "error 0.001", "0.5 s"),
                               report.SummaryRow("peer", "skipped: peer is not installed", "-"))


def test_a_model_difference_row_is_not_called_an_error(tmp_path, monkeypatch):
    hook = _hook_module(tmp_path, monkeypatch, "probe_difference", '''
def comparison(quick):
    return [{"model": "ours - peer", "kind": "model difference", "error": 2e-7, "seconds": None}]
''')
    section = hook.section(report.MODES["default"], tmp_path)
    assert section.summary == (report.SummaryRow("ours - peer", "model difference 2e-07", "-"),)


def test_a_hook_shows_the_columns_it_names(tmp_path, monkeypatch):
    hook = _hook_module(tmp_path, monkeypatch, "probe_columns", '''
COMPARISON_COLUMNS = ("model", "error")
def comparison(quick):
    return [{"model": "a", "error": 1e-2, "seconds": 0.5, "note": "long"}]
''')
    section = hook.section(report.MODES["default"], tmp_path)
    assert "| model | error |\n" in section.text and "| a | 0.01 |\n" in section.text
    assert "note" not in section.text
    # The CSV keeps every key.
    header = (tmp_path / "probe" / "probe.csv").read_text().splitlines()[0]
    assert header == "model,error,seconds,note"


def test_a_hook_with_studies_and_no_writer(tmp_path, monkeypatch):
    hook = _hook_module(tmp_path, monkeypatch, "probe_studies",
                        "def comparison(quick):\n    return STUDIES\n")
    rows = tuple(Row(level, 10 * level, 1 / level, 10.0**-level, 1.0, 3, 0, 0.1, 0.2, 0.3, 0.6)
                 for level in (1, 2))
    importlib.import_module("probe_studies").STUDIES = [
        Study("model x", "dt", "exact", float("nan"), rows),
        Study("model y", "rtol", "exact", float("nan"), rows)]
    section = hook.section(report.MODES["full"], tmp_path)
    assert section.files == (tmp_path / "probe" / "probe.csv",)
    assert "comparison(quick=False)" in section.text
    assert section.summary == (report.SummaryRow("model x", "error 0.01", "0.6 s"),
                               report.SummaryRow("model y", "error 0.01", "0.6 s"))
    # steps and tolerances in columns of their own, each blank in the other's rows
    header, *lines = (tmp_path / "probe" / "probe.csv").read_text().splitlines()
    assert header == "model,reference,dt,n_dofs,error,order,iterations,seconds,repeats,spread_s,rtol"
    assert lines[0].split(",")[2] == "1" and lines[0].split(",")[-1] == ""
    assert lines[2].split(",")[2] == "" and lines[2].split(",")[-1] == "1"


def test_hooks_skip_a_missing_module_or_function_and_check_results(tmp_path, monkeypatch):
    missing = report.Hook("Gone", "ancf_fem.studies.no_such_study", "study", "gone")
    section = missing.section(report.MODES["quick"], tmp_path)
    assert section.text.startswith("Skipped: `ancf_fem.studies.no_such_study` does not exist")
    assert section.summary[0].headline == "skipped" and section.files == ()
    hook = _hook_module(tmp_path, monkeypatch, "probe_other",
                        "def other(quick):\n    return []\n")
    assert "has no `comparison` yet" in hook.section(report.MODES["quick"], tmp_path).text
    wrong = report.Hook("Probe", "probe_other", "other", "probe")
    with pytest.raises(TypeError, match=r"probe_other.other: expected a non-empty list"):
        wrong.section(report.MODES["quick"], tmp_path)


def test_default_folder_and_modes():
    args = report._parser().parse_args([])
    assert str(args.out) == "report" and not args.quick and not args.full
    assert report.MODES["quick"].repeats == 1 and report.MODES["quick"].quick
    assert not report.MODES["default"].full and report.MODES["full"].full


@pytest.mark.parametrize("argv, named", [
    (["--bogus"], "--bogus"), (["--quick", "--full"], "--full"), (["--out"], "--out"),
    (["--repeats", "2"], "--repeats"), (["--workers", "0"], "--workers: expected an integer >= 1"),
    (["--workers", "two"], "--workers"), (["--workers", "2", "--scheduler", "tcp://x:1"],
                                           "--scheduler")])
def test_bad_arguments_exit_naming_them(argv, named, capsys):
    with pytest.raises(SystemExit) as exit:
        report.main(argv)
    assert exit.value.code == 2 and named in capsys.readouterr().err


def test_out_must_be_a_folder(tmp_path, capsys):
    file = tmp_path / "taken"
    file.write_text("")
    with pytest.raises(SystemExit):
        report.main(["--quick", "--out", str(file)])
    assert "--out: expected a folder" in capsys.readouterr().err


@pytest.mark.parametrize("first_seconds, solves", [(0.2, 3), (2.0, 1)])
def test_solids_are_timed_repeatedly_only_when_short(first_seconds, solves, monkeypatch):
    import dataclasses

    from ancf_fem.studies import report_solids
    calls = []

    @dataclasses.dataclass
    class Result:
        seconds: float

    def fake_solve(case, model):
        calls.append(model)
        return Result(first_seconds if len(calls) == 1 else 0.1 * len(calls))
    monkeypatch.setattr(report_solids, "solve", fake_solve)
    result = report_solids._solve_median(None, "model", 3)
    assert len(calls) == solves
    # The median of 0.2, 0.2, 0.3 s; a long first solve is its own time.
    assert result.seconds == (0.2 if solves == 3 else 2.0)


def test_the_beams_distance_to_the_elastica_is_not_called_an_error(quick):
    """The shear-deformable beams converge to their own model: at the finest mesh their
    distance to the elastica is labelled as error and model difference, the cables' as error."""
    _, _, printed, _ = quick
    lines = {line.split(" | ")[1]: line for line in printed.splitlines() if "Cantilever" in line}
    assert "| error " in lines["ElementCableANCF2222"]
    for beam in ("ElementBeamANCF2232", "ElementBeamANCF3243", "ElementBeamANCF3333"):
        assert "from the elastica (error and model difference)" in lines[beam]
        assert "| error " not in lines[beam]


def test_the_roll_up_rows_carry_their_repeats(quick):
    out, _, _, _ = quick
    with open(out / "roll_up.csv", newline="") as file:
        rows = list(csv.DictReader(file))
    assert all(row["repeats"] == "1" and row["spread_s"] == "nan" for row in rows)  # quick: one run


def _hook_csv(out, slug):
    with open(out / slug / f"{slug}.csv", newline="") as file:
        return list(csv.DictReader(file))


def _falls(rows, key="error"):
    """Every |error| finite and smaller on each finer mesh of its model (the rows in mesh order)."""
    errors = [abs(float(row[key])) for row in rows]
    return all(map(math.isfinite, errors)) and all(b < a for a, b in zip(errors, errors[1:]))


def test_the_plate_strip_hook_rows(quick):
    """Both problems with both thickness strains of the 3443, and with the 3433 and the 3423, on
    the short series; the tip errors fall with
    refinement (measured end shear 3.6e-2, 2.3e-3, 9.4e-4 L at the nodes, 0.35, 0.097, 0.011 on
    the Gauss points; roll-up 0.66, 0.12 and 0.93, 0.67), the nodal rule's the smaller."""
    from ancf_fem.studies import plate_strip, report_plates
    out, path, printed, _ = quick
    rows = _hook_csv(out, "plate_strip")
    assert {*report_plates.STRIP_ROWS_COLUMNS, "reference", "thickness_strain"} <= set(rows[0])
    models = grouped(rows, lambda row: row["model"])
    assert len(models) == len(plate_strip.STRIP_SERIES) * len(report_plates.STRIP_MODELS)
    for group in models.values():
        element = group[0]["element"].split()[-1]  # the code of "plate 3443", "shell 3423"
        part = next(part for part, name in report_plates.STRIP_REFERENCES.items()
                    if name == group[0]["reference"])
        assert [row["mesh"] for row in group] == [
            f"{n} x 1" for n in plate_strip.series_meshes(part, element, quick=True)]
        assert _falls(group), group[0]["model"]
    for part, meshes in plate_strip.QUICK_MESHES.items():
        for rule in plate_strip.THICKNESS_STRAINS:
            (own,) = [group for group in models.values() if group[0]["thickness_strain"] == rule
                      and group[0]["reference"] == report_plates.STRIP_REFERENCES[part]]
            assert [row["mesh"] for row in own] == [f"{n} x 1" for n in meshes]
            assert _falls(own) and all(float(row["seconds"]) > 0 for row in own)
    first = {(g[0]["reference"], g[0]["thickness_strain"]): float(g[0]["error"])
             for g in models.values()}
    assert all(first[reference, "nodes"] < first[reference, "gauss"]
               for reference in report_plates.STRIP_REFERENCES.values())
    section = path.read_text().split(". Plate strip (Sze, Liu and Lo)\n", 1)[1]
    assert "| " + " | ".join(report_plates.STRIP_ROWS_COLUMNS) + " |" in section  # the named ones
    assert "| Plate strip (Sze, Liu and Lo) | 3.1 end shear k = 4, nodes |" in printed


def test_the_square_plate_hook_rows(quick):
    """Every case (a/h, law) on 4 x 4 and 8 x 8: the (1, 1) error against the limit falls
    (measured 0.557 to 0.0358 at a/h = 100, svk; 0.0247 to 4.5e-3 at a/h = 10, ecm), every
    family is found, and plain SVK stays above Kirchhoff by the Poisson locking (1.1068 at
    nu = 0.3, less the discretization error), the split law does not."""
    from ancf_fem.studies import plate_frequencies, report_plates
    out, path, printed, _ = quick
    rows = _hook_csv(out, "plate_frequencies")
    assert set(report_plates.FREQUENCY_ROWS_COLUMNS) <= set(rows[0])
    models = grouped(rows, lambda row: row["model"])
    assert list(models) == [f"a/h = {s:g}, {law}" for s, law in plate_frequencies.FREQUENCY_CASES]
    for own in models.values():
        assert [row["mesh"] for row in own] == [f"{n} x {n}"
                                                for n in plate_frequencies.QUICK_MESHES]
        for key in ("error", *(f"error_{m}_{n}" for m, n in report_plates.OTHER_FAMILIES)):
            assert _falls(own, key), key
    assert float(models["a/h = 100, svk"][-1]["error_kirchhoff"]) > 0.1
    assert abs(float(models["a/h = 100, ecm"][-1]["error"])
               - float(models["a/h = 100, ecm"][-1]["error_kirchhoff"])) < 1e-3
    section = path.read_text().split(". Square plate frequencies\n", 1)[1]
    assert "| " + " | ".join(report_plates.FREQUENCY_ROWS_COLUMNS) + " |" in section
    assert "| Square plate frequencies | a/h = 10, ecm |" in printed


def test_the_shell_hook_rows(quick):
    """Every scene with every element on 2, 4 and 8: no limit in quick mode; on 8 x 8 the 3433
    is the closer to the reference in every scene (measured roof -4.1e-3, pinched cylinder
    -5.2e-2, hemisphere -5.4e-2; the 3443 -1.7e-2, -0.35, -0.54), whose errors fall."""
    from ancf_fem.studies import report_shells, surface_bodies
    out, path, printed, _ = quick
    rows = _hook_csv(out, "shells")
    assert set(report_shells.SHELL_ROWS_COLUMNS) <= set(rows[0])
    models = grouped(rows, lambda row: row["model"])
    assert list(models) == [f"{scene}, {element}" for scene, _ in report_shells.SCENES
                            for element in surface_bodies.ELEMENTS]
    for own in models.values():
        assert [row["mesh"] for row in own] == [f"{n} x {n}" for n in report_shells.QUICK_MESHES]
        assert all(row["error_to_limit"] == "" and float(row["seconds"]) > 0 for row in own)
    for scene, _ in report_shells.SCENES:
        thin, thick = models[f"{scene}, 3433"], models[f"{scene}, 3443"]
        assert _falls(thick)
        assert abs(float(thin[-1]["error"])) < min(0.06, abs(float(thick[-1]["error"])))
    assert {float(row["reference"]) for row in rows} == {0.3024, 1.8248e-5, 0.094}
    section = path.read_text().split(". Shells (roof, pinched cylinder, hemisphere)\n", 1)[1]
    assert "| " + " | ".join(report_shells.SHELL_ROWS_COLUMNS) + " |" in section
    assert "| Shells (roof, pinched cylinder, hemisphere) | Scordelis-Lo roof, 3433 |" in printed
