"""The validation page's plate and shell tables (docs/_ext/validation_tables.py) and the recorded
CSVs they read (docs/validation/plate_strip.csv, plate_frequencies.csv and plates_provenance.json;
shells.csv and shells_provenance.json).

The CSVs are a full-mode run of the report's two plate sections (``report_plates``) and one of
its shell section (``report_shells``): these tests
check that they hold every series the sections run, that the recorded numbers converge as the
module docstrings say, and that the page's tables show every row.
"""

import json
import math
import sys
from pathlib import Path

import pytest

from ancf_fem.studies import (plate_frequencies, plate_strip, report_plates, report_shells,
                              surface_bodies)

sys.path.insert(0, str(Path(__file__).parents[1] / "docs" / "_ext"))
import validation_tables  # noqa: E402

#: The full series of each strip problem (the sections' ``quick=False``).
STRIP_MESHES = {"shear": plate_strip.SHEAR_MESHES, "roll-up": plate_strip.ROLL_UP_MESHES}


def _series(rows):
    """The rows grouped by ``model``, in their order."""
    groups = {}
    for row in rows:
        groups.setdefault(row["model"], []).append(row)
    return groups


def _values(rows, key):
    return [float(row[key]) for row in rows]


def test_the_strip_csv_holds_every_full_series():
    """Both problems with both thickness strains of the 3443 on the meshes of the full series, and
    with the 3433 and the 3423 (each on its own meshes, falling to its own limit, its finest
    within the 3443's bounds of the references). Against the
    strip's own Richardson limit every series falls on every mesh (recorded: the end shear on the
    Gauss points 0.35 to 8.8e-7 L, at the nodes 3.6e-2 to 7.7e-7 L), at orders 1.99 to 2.41 at
    512 elements; against the reference the finest error is the model difference, the same for
    both rules (recorded 9.14e-5 and 8.97e-5 L from the elastica, 1.32e-3 and 1.27e-3 L from the
    closed circle, nodes and Gauss points: 10 % apart at most)."""
    rows = validation_tables.rows("plate_strip.csv")
    assert {*report_plates.STRIP_ROWS_COLUMNS, "reference", "thickness_strain"} <= set(rows[0])
    series = _series(rows)
    assert len(series) == len(plate_strip.STRIP_SERIES) * len(report_plates.STRIP_MODELS)
    finest = {}
    for part, meshes in STRIP_MESHES.items():
        reference = report_plates.STRIP_REFERENCES[part]
        for rule in plate_strip.THICKNESS_STRAINS:
            (own,) = [group for group in series.values() if group[0]["reference"] == reference
                      and group[0]["thickness_strain"] == rule]
            assert [row["mesh"] for row in own] == [f"{n} x 1" for n in meshes]
            to_limit = _values(own, "error_to_limit")
            assert all(map(math.isfinite, to_limit + _values(own, "error")))
            assert all(b < a for a, b in zip(to_limit, to_limit[1:])), (part, rule, to_limit)
            assert 1.8 < float(own[-1]["order_to_limit"]) < 2.6
            finest[part, rule] = float(own[-1]["error"])
    for part, bound in (("shear", 1.5e-4), ("roll-up", 2e-3)):
        assert finest[part, "nodes"] < bound and finest[part, "gauss"] < bound
        assert finest[part, "nodes"] == pytest.approx(finest[part, "gauss"], rel=0.1)
    for part in STRIP_MESHES:  # the 3433 and the 3423: every series falls to its own limit
        reference = report_plates.STRIP_REFERENCES[part]
        for element in ("3433", "3423"):
            (own,) = [group for group in series.values() if group[0]["reference"] == reference
                      and group[0]["element"].split()[-1] == element]  # "shell 3423"
            assert [row["mesh"] for row in own] == [
                f"{n} x 1" for n in plate_strip.series_meshes(part, element)]
            to_limit = _values(own, "error_to_limit")
            assert all(b < a for a, b in zip(to_limit, to_limit[1:])), (part, element, to_limit)
            assert float(own[-1]["error"]) < (1.5e-4 if part == "shear" else 2e-3)


def test_the_frequency_csv_holds_every_case_and_converges():
    """Every case (a/h, law) on the meshes of the full series; every family's error against the
    limit falls on every mesh; the (1, 1) order at 32 x 32 is 2 at a/h = 10 (recorded 2.02 for
    both laws) and above at a/h = 100 (the shear locking's l^4 / h^2: 2.96 and 3.03); plain SVK
    stays 10.7 % above Kirchhoff (the Poisson thickness locking: 1.1068 less the mesh's error),
    the split law 9.2e-5 above it (bound 2e-3)."""
    rows = validation_tables.rows("plate_frequencies.csv")
    assert set(report_plates.FREQUENCY_ROWS_COLUMNS) <= set(rows[0])
    series = _series(rows)
    assert list(series) == [f"a/h = {s:g}, {law}" for s, law in plate_frequencies.FREQUENCY_CASES]
    keys = ("error", *(f"error_{m}_{n}" for m, n in report_plates.OTHER_FAMILIES))
    for (slenderness, law), own in zip(plate_frequencies.FREQUENCY_CASES, series.values()):
        assert [row["mesh"] for row in own] == [f"{n} x {n}"
                                                for n in plate_frequencies.PLATE_MESHES]
        for key in keys:
            errors = _values(own, key)
            assert all(0 < b < a for a, b in zip(errors, errors[1:])), (law, slenderness, key)
        low, high = (1.95, 2.1) if slenderness == 10 else (2.2, 3.2)
        assert low < float(own[-1]["order"]) < high
        offset = float(own[-1]["error_kirchhoff"])
        if slenderness == 100 and law == "svk":
            assert offset == pytest.approx(0.107, abs=2e-3)
        elif slenderness == 100:
            assert abs(offset) < 2e-3


def test_the_page_shows_every_row_and_the_run_that_recorded_them():
    """Each plate table has a line per CSV row; the plate tables name their own run, whose
    record has the report's provenance keys, the command and the date."""
    record = json.loads((validation_tables.DATA / validation_tables.PLATES_PROVENANCE).read_text())
    assert {"command", "date", "commit", "versions", "workers", "blas_threads"} <= set(record)
    titles = [title for title, _, _ in validation_tables.SECTIONS]
    for name, build in (("plate_strip.csv", validation_tables.plate_strip),
                        ("plate_frequencies.csv", validation_tables.plate_frequencies)):
        assert build.__name__ in {b.__name__ for _, _, b in validation_tables.SECTIONS}
        text = build()
        assert text.count("   * - ") == len(validation_tables.rows(name)) + 1  # and the header
        assert validation_tables.PLATES_PROVENANCE in text or record["command"] in text
    assert "Square plate frequencies" in titles


def test_the_shell_table_shows_every_row_and_its_run():
    """The shell table has a line per CSV row and names its own run, whose record has the
    report's provenance keys, the command and the date."""
    record = json.loads((validation_tables.DATA / validation_tables.SHELLS_PROVENANCE).read_text())
    assert {"command", "date", "commit", "versions", "workers", "blas_threads"} <= set(record)
    assert "report_shells" in record["command"]
    assert validation_tables.shells in [build for _, _, build in validation_tables.SECTIONS]
    text = validation_tables.shells()
    assert text.count("   * - ") == len(validation_tables.rows("shells.csv")) + 1  # and the header
    assert record["command"] in text


def test_the_shell_csv_holds_every_full_series():
    """Every scene with every element on the meshes of the full series; against the element's
    own Richardson limit every series falls on every mesh (recorded to 5.8e-5 for the 3433's
    hemisphere, 2.7e-2 for the 3423's pinched cylinder at 32 x 32), and the limit is within
    1.2 % of the reference (recorded roof -0.60, -0.47, -0.45 %, pinched cylinder +0.75, +1.1 %,
    hemisphere -0.52, -0.05, -0.56 %: the 3433, the 3443, the 3423), but for the 3423's pinched
    cylinder, +1.5 %: a fit through 8, 16, 32 that is pre-asymptotic (64 x 64 gives +0.52 %;
    under a point load the shear-deformable series rise as the logarithm of the mesh), bound
    2 %; the finest mesh is within 1.5 % (at most 1.33 %, the 3443's pinched cylinder)."""
    rows = validation_tables.rows("shells.csv")
    assert set(report_shells.SHELL_ROWS_COLUMNS) <= set(rows[0])
    series = _series(rows)
    assert list(series) == [f"{scene}, {element}" for scene, _ in report_shells.SCENES
                            for element in surface_bodies.ELEMENTS]
    for model, own in series.items():
        assert [row["mesh"] for row in own] == [f"{n} x {n}" for n in report_shells.FULL_MESHES]
        to_limit = [abs(error) for error in _values(own, "error_to_limit")]
        assert all(map(math.isfinite, to_limit + _values(own, "error")))
        assert all(b < a for a, b in zip(to_limit, to_limit[1:])), (model, to_limit)
        finest = own[-1]
        limit = float(finest["deflection"]) / (1 + float(finest["error_to_limit"]))
        bound = 0.02 if model == "pinched cylinder, 3423" else 0.012
        assert abs(limit / float(finest["reference"]) - 1) < bound, model
        assert abs(float(finest["error"])) < 0.015, model
