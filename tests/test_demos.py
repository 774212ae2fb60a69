"""Every demo runs in quick mode and is covered by a test."""

import sys
from pathlib import Path

DEMOS = Path(__file__).parents[1] / "demos"
sys.path.insert(0, str(DEMOS))
TESTED = {"cantilever"}


def test_every_demo_has_a_test():
    assert {p.stem for p in DEMOS.glob("*.py")} == TESTED


def test_cantilever_demo_quick(tmp_path):
    import cantilever
    rows = cantilever.main(quick=True, output_dir=tmp_path)
    assert [(row["transverse"], row["elements"]) for row in rows] == [
        (t, n) for t in ("gauss", "nodal") for n in (2, 4, 8)]
    errors = {row["transverse"]: row["tip_error"] for row in rows if row["elements"] == 8}
    # k = 3 on 8 elements: measured 7.9e-2 L (gauss, locked) and 2.0e-3 L (nodal, with the
    # default ECM shear factor 5/6; 1.6e-3 L with shear factor 1).
    assert errors["nodal"] < 2.5e-3 < 0.05 < errors["gauss"] < 0.1
    assert (tmp_path / "cantilever.png").stat().st_size > 0
    assert (tmp_path / "cantilever_k3.vtu").stat().st_size > 0
