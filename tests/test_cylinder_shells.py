"""Cylindrical shell benchmarks (ancf_fem.studies.cylinder_shells): the thin plate 3433 and the
plate 3443 on the Scordelis-Lo roof and the pinched cylinder."""

import numpy as np
import pytest

from ancf_fem.studies import cylinder_shells as shells
from ancf_fem.studies.surface_bodies import ELEMENTS


def test_the_supports_fix_what_the_docstring_says():
    """Diaphragm: y, z of r, r_x2 (and r_x3); middle: x of r, r_x2 (r_x3), y, z of r_x1; crown:
    y of r, r_x1 (r_x3), x, z of r_x2; the pinched cylinder's equator x2 = R pi / 2: z of r,
    r_x1 (r_x3), x, y of r_x2 (module docstring): the fixed coordinates are exactly the union
    of those, node by node (a corner takes both edges' sets)."""
    edges = {"diaphragm": (0, "low", ("r.y", "r.z", "r_x2.y", "r_x2.z", "r_x3.y", "r_x3.z")),
             "middle": (0, "high", ("r.x", "r_x2.x", "r_x1.y", "r_x1.z", "r_x3.x")),
             "crown": (1, "low", ("r.y", "r_x1.y", "r_x2.x", "r_x2.z", "r_x3.y")),
             "equator": (1, "high", ("r.z", "r_x1.z", "r_x2.x", "r_x2.y", "r_x3.z"))}
    for scene, names in ((shells.ROOF, ("diaphragm", "middle", "crown")),
                         (shells.PINCHED, ("diaphragm", "middle", "crown", "equator"))):
        for element in ELEMENTS:
            system, body = shells.panel(scene, 2, element)
            expected = set()
            for name in names:
                axis, side, labels = edges[name]
                value = body.mesh.p[axis].max() if side == "high" else 0.0
                for node in np.flatnonzero(np.isclose(body.mesh.p[axis], value)):
                    expected |= {f"node {node} {label}" for label in labels
                                 if label.split(".")[0] in body.nodal_vectors}
            dofs = shells.support_dofs(body, scene["supports"])
            assert {body.dof_label(dof) for dof in dofs} == expected
            assert body.n_dofs - system.reduce().n_coordinates == len(expected)
    with pytest.raises(ValueError, match=r"element: expected one of \('3433', '3443', '3423'\)"):
        shells.panel(shells.ROOF, 2, "3843")


def test_the_roof_thin_plate_is_within_a_percent_from_four_elements():
    """Measured deflection / 0.3024 - 1: 3433 -0.41 % on 4 x 4 and 8 x 8 (-0.55 %, -0.59 % on 16,
    32; its Richardson limit 0.30058, -0.60 %), 3443 -18.0 % and -1.69 % (then -0.60 %, -0.48 %,
    limit 0.30098 at order 3.3: locked on coarse meshes). Bounds: the measured values with
    margins of about 0.1 %."""
    thin, _ = shells.series(shells.solve_roof, (4, 8), "3433")
    assert all(-5.2e-3 < row["error"] < -3.0e-3 for row in thin), thin
    thick, summary = shells.series(shells.solve_roof, (4, 8), "3443")
    assert summary["limit"] is None  # two meshes: no extrapolation
    assert -0.19 < thick[0]["error"] < -0.17 and -1.8e-2 < thick[1]["error"] < -1.6e-2
    assert thick[1]["order"] > 3


def test_the_pinched_cylinder_converges_towards_the_thin_shell_value():
    """Measured deflection / 1.8248e-5 - 1 on 4, 8, 16 elements: 3433 -0.466, -0.0516, +0.0099
    (then +0.0076 on 32: the thin plate's limit is 0.75 % above the reference), 3443 -0.816,
    -0.346, -0.082 (then -0.013; its shear-deformable point load converges slowly). Bounds: the
    measured values with margins of a few per cent of each."""
    thin, _ = shells.series(shells.solve_pinched, (4, 8, 16), "3433")
    errors = [row["error"] for row in thin]
    assert -0.48 < errors[0] < -0.45 and -0.055 < errors[1] < -0.048 and 0 < errors[2] < 0.011
    thick, _ = shells.series(shells.solve_pinched, (4, 8), "3443")
    assert -0.83 < thick[0]["error"] < -0.80 and -0.36 < thick[1]["error"] < -0.33


def test_the_shell_3423_does_not_lock_and_its_plain_strains_do():
    """Measured deflection / reference - 1 of the 3423 with its assumed and enhanced strains:
    roof +0.0473, +0.0052 on 4 x 4, 8 x 8 (then -0.0027, -0.0042 on 16, 32), pinched cylinder
    -0.243, -0.0677 on 8, 16 (then -0.0116 on 32); with the plain continuum strains and no
    enhancement roof -0.877 and pinched -0.931 on 8 x 8 (-0.462 and -0.680 still on 32 x 32:
    transverse shear and curvature-thickness locking). Bounds: the measured values with margins
    of about 5 % of each (0.2 % of the deflection on the roof's 8 x 8)."""
    roof, _ = shells.series(shells.solve_roof, (4, 8), "3423")
    assert 0.045 < roof[0]["error"] < 0.050 and 0.003 < roof[1]["error"] < 0.0072
    pinched, _ = shells.series(shells.solve_pinched, (8, 16), "3423")
    assert -0.255 < pinched[0]["error"] < -0.23 and -0.072 < pinched[1]["error"] < -0.064
    locked = {"strains": "plain", "enhanced": False}
    assert shells.solve_roof(8, "3423", **locked)["error"] < -0.83
    assert shells.solve_pinched(8, "3423", **locked)["error"] < -0.88


def test_the_benchmark_script_prints_the_rows_and_a_summary_per_element(capsys):
    """The quick pinched series (2, 4, 8 elements) is not yet asymptotic (an extrapolation fits
    an order of 0.1 through the 3433's, measured): its summary says it did not extrapolate."""
    import json
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
    import bench_shells
    bench_shells.main(["--quick", "--part", "pinched"])
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [row.get("summary") for row in rows] == ([None] * 3 + ["limit"]) * len(ELEMENTS)
    summaries = [row for row in rows if "summary" in row]
    assert all(row["limit"] is None and row["no_limit"] == "not asked" for row in summaries)
    with pytest.raises(ValueError, match="part: expected one of"):
        bench_shells.run("buckling")
