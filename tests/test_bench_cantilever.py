"""The time-to-error cantilever (ancf_fem.studies.scenes.cantilever) and its benchmark script
(benchmarks/bench_cantilever.py): rows, errors, summary, peer."""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.elastica import elastica_tip_load
from ancf_fem.studies.scenes import cantilever
from ancf_fem.studies.scenes.exudyn_peer import load_exudyn

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_cantilever  # noqa: E402

KEYS = {"code", "element", "variant", "n_elements", "n_dofs", "error", "tip", "newton_iterations",
        "t_solve_s", "t_build_s", "converged", "converges_to", "settings", "version", "assembler",
        "loop", "blas_threads"}


def test_reference_is_the_extensible_elastica_of_the_demo_beam():
    # L = 1, h = 0.01: EA L^2 / EI = 12 (L/h)^2 = 1.2e5 for the square section.
    exact = elastica_tip_load(3.0, axial_stiffness=1.2e5)
    np.testing.assert_allclose(cantilever.reference_tip(),
                               (1 - exact.tip_shortening, -exact.tip_deflection), rtol=0,
                               atol=1e-14)


def test_planar_cable_rows_converge_at_fourth_order():
    rows = [cantilever.run_ours("ElementCableANCF2222", n, repeats=1) for n in (4, 8)]
    for row, n in zip(rows, (4, 8)):
        json.dumps(row)
        assert row.keys() == KEYS
        assert row["code"] == "ancf_fem" and row["variant"] == "default" and row["converged"]
        assert row["n_elements"] == n and row["n_dofs"] == 4 * (n + 1)
        assert row["converges_to"] == "extensible elastica"
        assert row["t_solve_s"] > 0 and row["t_build_s"] > 0 and row["newton_iterations"] > 0
        # The error is the tip's distance to the reference, relative to L = 1.
        tip = np.array(row["tip"])
        assert row["error"] == pytest.approx(
            np.linalg.norm(tip - cantilever.reference_tip()), rel=1e-12)
    # Measured 1.014e-4 and 6.28e-6 (log2 ratio 4.01): the O(h^4) tip error of the cable.
    assert 5e-5 < rows[0]["error"] < 2e-4
    assert 3.7 < math.log2(rows[0]["error"] / rows[1]["error"]) < 4.3


def test_the_compiled_static_row_is_a_variant_of_ours_with_the_same_error():
    python, compiled = (cantilever.run_ours("ElementCableANCF2222", 4, repeats=1, loop=loop)
                        for loop in ("auto", "compiled"))
    assert (python["variant"], python["loop"]) == ("default", "python")
    assert (compiled["variant"], compiled["loop"]) == ("loop=compiled", "compiled")
    # the same iterations to round-off: the linear solves differ (band Cholesky, dense LU)
    assert compiled["newton_iterations"] == python["newton_iterations"]
    assert compiled["error"] == pytest.approx(python["error"], rel=1e-9)


def test_the_3243_row_says_what_it_converges_to():
    row = cantilever.run_ours("ElementBeamANCF3243", 2, repeats=1)
    assert row.keys() == KEYS and row["n_dofs"] == 3 * 12
    assert row["converges_to"].startswith("shear-deformable")
    with pytest.raises(ValueError, match="element"):
        cantilever.build("ElementBeam", 2)


def _synthetic(code, element, variant, factor, meshes=(2, 4, 8, 16, 32, 64)):
    """error = n^-4, t = factor n: log t is linear in log error, so interpolation is exact."""
    return [{"code": code, "element": element, "variant": variant, "n_elements": n,
             "error": float(n) ** -4, "t_solve_s": factor * n} for n in meshes]


def test_time_to_error_interpolates_log_log_and_divides_by_the_peer():
    rows = (_synthetic("ancf_fem", "ElementCableANCF2222", "default", 1.5e-3)
            + _synthetic("exudyn", "ObjectANCFCable2D", "default", 1e-3)
            + _synthetic("exudyn", "ObjectANCFCable2D", "useReducedOrderIntegration=2", 4e-3,
                         meshes=(8, 16)))
    summary = cantilever.time_to_error(rows)
    json.dumps(summary)
    ours = summary["entries"][0]
    # 1e-6 = n^-4 at n = 10^1.5, between 16 (1.5e-5) and 32 (9.5e-7); first reached at 32.
    reach = ours["1e-06"]
    assert reach["n_elements"] == pytest.approx(10**1.5, rel=1e-12)
    assert reach["t_solve_s"] == pytest.approx(1.5e-3 * 10**1.5, rel=1e-12)
    assert (reach["n_elements_first"], reach["t_first_s"]) == (32, 1.5e-3 * 32)
    assert reach["method"] == "log-log between 16 and 32 elements"
    # 1e-3 is first reached at 8 (2.4e-4), interpolated from 4 (3.9e-3) at n = 10^0.75.
    assert ours["1e-03"]["n_elements"] == pytest.approx(10**0.75, rel=1e-12)
    ratios = summary["ratios"]["1e-06"]["ElementCableANCF2222 / ObjectANCFCable2D default"]
    assert ratios["interpolated"] == pytest.approx(1.5) and ratios["first_reached"] == 1.5
    assert summary["goal_met"] is True
    slower = cantilever.time_to_error(
        _synthetic("ancf_fem", "ElementCableANCF2222", "default", 3e-3) + rows[6:12])
    assert slower["goal_met"] is False
    # The variant on (8, 16): 1e-3 already below at its first mesh, 1e-6 never reached.
    variant = summary["entries"][2]
    assert variant["1e-03"]["method"] == "first mesh (already below the target)"
    assert variant["1e-03"]["t_solve_s"] == 4e-3 * 8
    assert variant["1e-06"] == {"reached": False, "n_elements_first": None, "t_first_s": None,
                                "n_elements": None, "t_solve_s": None, "method": "not reached"}
    key = "ElementCableANCF2222 / ObjectANCFCable2D useReducedOrderIntegration=2"
    assert summary["ratios"]["1e-06"][key] == {"interpolated": None, "first_reached": None}


def test_time_to_error_is_at_most_the_first_run_below_the_target():
    """A coarser run that took longer (modified Newton at a large step, or noise) does not make
    the target cost more than the first run below it."""
    rows = [{"code": "ancf_fem", "element": "ElementCableANCF2222", "variant": "default",
             "n_elements": n, "error": error, "t_solve_s": t}
            for n, error, t in ((4, 1e-2, 3.0), (8, 1e-4, 2.0))]
    reach = cantilever.time_to_error(rows, targets=(1e-3,))["entries"][0]["1e-03"]
    assert reach["t_solve_s"] == reach["t_first_s"] == 2.0
    assert reach["method"] == ("log-log between 4 and 8 elements, capped at the first below it "
                               "(faster)")


def test_without_the_peer_the_script_says_it_skipped_it(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "exudyn", None)  # import exudyn raises ImportError
    monkeypatch.setattr(bench_cantilever, "QUICK_MESHES", (2, 4))
    monkeypatch.setattr(bench_cantilever, "ELEMENTS", ("ElementCableANCF2222",))
    assert load_exudyn() is None
    bench_cantilever.main(["--quick", "--label", "test"])
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [line["n_elements"] for line in lines[:2]] == [2, 4]
    assert [(line["variant"], line["loop"]) for line in lines[:4]] == [
        ("default", "python")] * 2 + [("loop=compiled", "compiled")] * 2
    # docs/benchmarks.rst sec. 1: measured 2.0e-10 m and 1.8e-11 m off the 12-digit tip (O(h^4)).
    check = lines[4]
    assert check["code"] == "ancf_fem" and check["check"].startswith("docs/benchmarks.rst sec. 1")
    assert [m["n_elements"] for m in check["meshes"]] == [128, 256]
    assert check["meshes"][0]["deviation_m"] < 1e-9 and check["meshes"][1]["deviation_m"] < 1e-10
    assert lines[5]["peer"] == "exudyn" and lines[5]["skipped"] is True
    assert lines[6]["summary"] == "time_to_error" and lines[6]["ratios"] == {}
    assert lines[6]["goal_met"] is None and len(lines) == 7
    assert all(line["label"] == "test" for line in lines)


def test_exudyn_planar_cable_rows():
    exu = pytest.importorskip("exudyn")
    ours = cantilever.run_ours("ElementCableANCF2222", 16, repeats=1)
    row = cantilever.run_exudyn(exu, 16, "default", repeats=1)
    json.dumps(row)
    assert row.keys() == ours.keys()
    assert row["code"] == "exudyn" and row["element"] == "ObjectANCFCable2D" and row["converged"]
    assert row["n_dofs"] == ours["n_dofs"] == 68
    # Measured 1.16e-5 L at 16 elements (ours 3.9e-7 L): the same limit, a larger error.
    assert 5e-6 < row["error"] < 3e-5
    # docs/benchmarks.rst sec. 1: measured 9.7e-11 m off the 12-digit tip at 256 elements.
    check = bench_cantilever.check_exudyn_sec1(exu, meshes=(256,))
    assert check["meshes"][0]["converged"] and check["meshes"][0]["deviation_m"] < 1e-9
