"""Peer rows of the flexible pendulum (ancf_fem.studies.peers): ours against Exudyn's cable."""

import json
import math

import numpy as np
import pytest

from ancf_fem.studies import peers
from ancf_fem.studies.scenes import pendulum
from ancf_fem.studies.scenes.exudyn_peer import PEER_VARIANTS


@pytest.fixture(scope="module")
def quick_rows():
    """Every row of the quick series (8 elements, 0.2 s, steps 4e-3 and 2e-3; about 3 s)."""
    pytest.importorskip("exudyn")
    return peers.peer_comparison(quick=True)


def _kind(rows, kind):
    return [row for row in rows if row["kind"] == kind]


def test_rows_are_flat_json_with_the_report_keys(quick_rows):
    for row in quick_rows:
        assert {"study", "kind", "model", "error", "seconds"} <= row.keys()
        assert row["study"] == "pendulum"
        assert json.loads(json.dumps(row)) == row
    codes = {(row["code"], row["variant"]) for row in _kind(quick_rows, "run")}
    assert codes == {("ancf_fem", "default"), ("exudyn", "default"),
                     ("exudyn", "useReducedOrderIntegration=2")}


def test_both_codes_converge_at_second_order_against_their_own_reference(quick_rows):
    runs = _kind(quick_rows, "run")
    references = {row["model"]: row for row in _kind(quick_rows, "reference")}
    for model in {row["model"] for row in runs}:
        series = [row for row in runs if row["model"] == model]
        assert [row["h"] for row in series] == list(peers.QUICK["steps"])
        assert all(row["success"] and row["newton_iterations"] > 0 for row in series)
        # Generalized-alpha (both codes: Chung-Hulbert parameters, rho_inf = 0.8) is second
        # order in the positions. Over 0.2 s the tip is still in the asymptotic range: measured
        # 1.91 to 1.92 for all three series (the demo: 1.92); +-0.3 leaves room for the
        # O(h^3) terms at h omega ~ 0.1 and for the different quadratures of the two codes.
        assert series[0]["order"] is None
        assert series[1]["order"] == pytest.approx(2.0, abs=0.3)
        # The error is the tip's distance to the code's own reference, / L.
        reference = references[model]
        for row in series:
            assert row["error"] == pytest.approx(np.linalg.norm(
                np.subtract(row["tip"], reference["tip"])) / pendulum.LENGTH, rel=1e-12)
        # The reference is far finer than the finest step, so the order is the integrator's:
        # Exudyn's Richardson estimate (measured 1e-7 L) is below 1 % of the finest error
        # (2.6e-5 L); ours is DOP853 at rtol 1e-12 (None: time-exact to its tolerance).
        if reference["code"] == "exudyn":
            assert reference["h"] == pytest.approx(series[-1]["h"] / peers.REFERENCE_REFINEMENT)
            assert 0 < reference["error"] < 1e-2 * series[-1]["error"]
        else:
            assert reference["error"] is None and reference["integrator"] == "DOP853"


def test_model_difference_is_reported_per_exudyn_variant(quick_rows):
    references = {(row["code"], row["variant"]): row for row in _kind(quick_rows, "reference")}
    differences = _kind(quick_rows, "model difference")
    assert [row["variant"] for row in differences] == list(PEER_VARIANTS)
    ours = references["ancf_fem", "default"]
    for row in differences:
        peer = references["exudyn", row["variant"]]
        assert row["tip_ancf_fem"] == ours["tip"] and row["tip_exudyn"] == peer["tip"]
        assert row["error"] == pytest.approx(np.linalg.norm(
            np.subtract(ours["tip"], peer["tip"])) / pendulum.LENGTH, rel=1e-12)
        assert row["reference_errors"] == [ours["error"], peer["error"]]


def test_time_to_error_ratios_divide_our_time_by_exudyns(quick_rows):
    reach = _kind(quick_rows, "time to error")
    targets = peers.QUICK["targets"]
    assert len(reach) == 3 * len(targets)
    ours = {row["target"]: row for row in reach if row["code"] == "ancf_fem"}
    for row in reach:
        assert row["error"] is None and row["n_steps"] is None and row["reached"]
        assert 50 < row["steps_to_target"] < 100 and row["steps_first"] == 100
        assert row["t_first_s"] >= row["seconds"] * (1 - 1e-12)  # interpolated below it
        if row["code"] == "exudyn":
            assert row["ratio_ours"] == pytest.approx(
                ours[row["target"]]["seconds"] / row["seconds"], rel=1e-12)
            assert row["ratio_ours_first"] == pytest.approx(
                ours[row["target"]]["t_first_s"] / row["t_first_s"], rel=1e-12)
    # Both targets lie between the two steps: interpolated, not the first step's time.
    assert all(row["method"].startswith("log-log between 50 and 100 steps") for row in reach)


def test_without_exudyn_the_rows_say_it_is_skipped(monkeypatch, capsys):
    monkeypatch.setattr(peers, "load_exudyn", lambda: None)
    rows = peers.pendulum_rows(2, 0.02, (1e-2, 5e-3), repeats=1)
    assert rows[-1]["kind"] == "skipped" and rows[-1]["skipped"] is True
    assert "exudyn is not installed" in rows[-1]["reason"]
    assert {row.get("code") for row in rows[:-1]} == {"ancf_fem"}
    assert all("ratio_ours" not in row for row in _kind(rows, "time to error"))
    peers.main(["--quick"])  # the script too: JSON lines, ours and the skip row
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert lines[-1]["kind"] == "skipped"
    assert {line["kind"] for line in lines} == {"reference", "run", "time to error", "skipped"}


def test_series_are_checked():
    with pytest.raises(ValueError, match="steps: expected one or more decreasing"):
        peers.our_pendulum(2, 0.02, (5e-3, 1e-2))
    with pytest.raises(ValueError, match="steps: expected steps that divide t_end"):
        peers.our_pendulum(2, 0.02, (3e-3,))
    with pytest.raises(ValueError, match="variant: expected one of"):
        peers.exudyn_pendulum(None, 2, 0.02, (1e-2,), variant="full")
    with pytest.raises(ValueError, match="ours: expected a reference row"):
        peers.model_difference({"kind": "run"}, {"kind": "reference"})


def test_step_series_times_both_codes_at_each_step():
    rows = peers.step_series(n_elements=(2,), steps=(1e-2,), t_end=0.02, repeats=1)
    assert [row["newton"] for row in rows] == ["modified", "full"]
    for row in rows:
        json.dumps(row)
        assert row["kind"] == "series" and row["loop"] == "compiled" and row["success"]
        assert row["n_steps"] == 2 and row["seconds"] > 0 and row["compile_s"] >= 0
        assert row["us_per_iteration"] == pytest.approx(
            1e6 * row["seconds"] / row["newton_iterations"], rel=1e-12)
        if row["exudyn_seconds"] is None:
            assert row["ratio"] is None
        else:
            assert row["ratio"] == pytest.approx(row["seconds"] / row["exudyn_seconds"],
                                                 rel=1e-12)


def test_profile_shares_our_run_by_phase():
    profile = peers.profile_ours(2, 0.02, 5e-3)
    assert profile["n_steps"] == 4 and profile["newton_iterations"] >= 4
    assert all(0 <= share <= 1 for share in profile["shares"].values())
    assert profile["top_cumulative"] and all(0 < share <= 1 + 1e-9
                                             for _, share in profile["top_cumulative"])
    assert math.isfinite(profile["seconds_per_iteration"])
    json.dumps(profile)
