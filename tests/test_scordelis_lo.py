"""The Scordelis-Lo roof (ancf_fem.studies.scordelis_lo): the thin plate 3433 and the plate 3443
as shells on the quarter roof, against MacNeal and Harder's 0.3024."""

import numpy as np
import pytest

from ancf_fem.studies import scordelis_lo as roof


def test_the_supports_fix_what_the_docstring_says():
    """Diaphragm: y, z of r, r_x2 (and r_x3); middle: x of r, r_x2 (r_x3), y, z of r_x1; crown:
    y of r, r_x1 (r_x3), x, z of r_x2 (module docstring): the fixed coordinates are exactly the
    union of those, node by node (a corner takes both edges' sets)."""
    edges = {"diaphragm": (0, 0.0, ("r.y", "r.z", "r_x2.y", "r_x2.z", "r_x3.y", "r_x3.z")),
             "middle": (0, 25.0, ("r.x", "r_x2.x", "r_x1.y", "r_x1.z", "r_x3.x")),
             "crown": (1, 0.0, ("r.y", "r_x1.y", "r_x2.x", "r_x2.z", "r_x3.y"))}
    for element in ("3433", "3443"):
        system, body = roof.roof(2, element)
        expected = set()
        for axis, value, labels in edges.values():
            for node in np.flatnonzero(np.isclose(body.mesh.p[axis], value)):
                expected |= {f"node {node} {label}" for label in labels
                             if label.split(".")[0] in body.nodal_vectors}
        assert {body.dof_label(dof) for dof in roof.support_dofs(body)} == expected
        assert body.n_dofs - system.reduce().n_coordinates == len(expected)
    with pytest.raises(ValueError, match=r"element: expected one of \('3433', '3443'\)"):
        roof.roof(2, "3843")


def test_the_thin_plate_is_within_a_percent_from_four_elements():
    """Measured deflection / 0.3024 - 1: 3433 -0.41 % on 4 x 4 and 8 x 8 (-0.55 %, -0.59 % on 16,
    32: its limit, about 0.6 % below the reference), 3443 -18.0 % and -1.69 % (then -0.60 %,
    -0.48 %: locked on coarse meshes). Bounds: the measured values with margins of 0.1 %."""
    thin, _ = roof.roof_series((4, 8), "3433")
    assert all(-5.2e-3 < row["error"] < -3.0e-3 for row in thin), thin
    thick, summary = roof.roof_series((4, 8), "3443")
    assert summary["limit"] is None  # two meshes: no extrapolation
    assert -0.19 < thick[0]["error"] < -0.17 and -1.8e-2 < thick[1]["error"] < -1.6e-2
    assert np.isfinite(thick[1]["order"]) and thick[1]["order"] > 3
