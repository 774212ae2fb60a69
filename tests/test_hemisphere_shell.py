"""The pinched hemisphere with an 18-degree hole (ancf_fem.studies.hemisphere_shell): the thin
plate 3433 and the plate 3443 on a quadrant with two symmetry planes."""

import numpy as np
import pytest

from ancf_fem.studies import hemisphere_shell as hemisphere
from ancf_fem.studies.cylinder_shells import series, support_dofs
from ancf_fem.studies.surface_bodies import ELEMENTS


def test_the_supports_fix_what_the_docstring_says():
    """lambda = 0 (the plane y = 0): y of r, r_x2 (r_x3), x, z of r_x1; lambda = pi / 2 (the
    plane x = 0): x of r, r_x2 (r_x3), y, z of r_x1; and z of r at the pin, the hole's edge at
    lambda = 0 (module docstring): the fixed coordinates are exactly the union of those, node by
    node (a corner takes both planes' sets)."""
    planes = {0.0: ("r.y", "r_x2.y", "r_x1.x", "r_x1.z", "r_x3.y"),
              hemisphere.RADIUS * np.pi / 2: ("r.x", "r_x2.x", "r_x1.y", "r_x1.z", "r_x3.x")}
    for element in ELEMENTS:
        system, body = hemisphere.quadrant(2, element)
        p = body.mesh.p
        expected = set()
        for value, labels in planes.items():
            for node in np.flatnonzero(np.isclose(p[0], value)):
                expected |= {f"node {node} {label}" for label in labels
                             if label.split(".")[0] in body.nodal_vectors}
        pin = np.flatnonzero(np.isclose(p[0], 0.0) & np.isclose(p[1], p[1].max()))
        expected.add(f"node {int(pin[0])} r.z")
        fixed = set(support_dofs(body, hemisphere.SUPPORTS)) | {body.node_size * int(pin[0]) + 2}
        assert {body.dof_label(dof) for dof in fixed} == expected
        assert body.n_dofs - system.reduce().n_coordinates == len(expected)
    with pytest.raises(ValueError, match=r"element: expected one of \('3433', '3443', '3423'\)"):
        hemisphere.quadrant(2, "3843")
    with pytest.raises(ValueError, match="pin: expected a mesh node"):
        hemisphere.quadrant(2, "3433", pin=(1.0, 1.0))


def test_the_radial_deflections_on_small_meshes():
    """Measured radial deflection under the outward load (series on 4, 8, 16, 32 elements):
    3433 0.031310, 0.088903 (then 0.093350, 0.093502, Richardson limit 0.093508), 3443 0.0040193,
    0.043298 (then 0.086325, 0.092803: locked on coarse meshes), 3423 0.097178, 0.093837 (then
    0.093328, 0.093443; with plain strains and no enhancement 0.00025 on 8 x 8: locked). Bounds:
    the measured values to 0.1 % (they repeat to 1e-6, the linear solve's nonlinear remainder;
    0.1 % still catches any change of the element or its quadrature that matters at the
    benchmark's precision)."""
    measured = {"3433": (0.031310, 0.088903), "3443": (0.0040193, 0.043298),
                "3423": (0.097178, 0.093837)}
    for element, values in measured.items():
        rows, summary = series(hemisphere.solve_hemisphere, (4, 8), element)
        assert summary["limit"] is None  # two meshes: no extrapolation
        for row, value in zip(rows, values):
            assert row["deflection"] == pytest.approx(value, rel=1e-3), row
            assert row["error"] == pytest.approx(value / 0.094 - 1, rel=1e-3)
    locked = hemisphere.solve_hemisphere(8, "3423", strains="plain",
                                         enhanced=False)["deflection"]
    assert 0 < locked < 1e-3


def test_the_two_load_points_deflect_equally_and_oppositely_and_the_pin_does_nothing():
    """The mirror plane x = y maps the outward load to the inward one reversed, so the outward
    radial displacement at the inward point is minus that at the outward point. The solve is
    nonlinear at loads scaled by LOAD_SCALE = 1e-4, whose quadratic remainder breaks the sign
    symmetry: measured (outward + inward) / outward = -1.16e-6 (3433) and -0.70e-6 (3443) on
    8 x 8, ten times that at a scale of 1e-3; bound 3e-6. Moving the z pin from the hole's edge
    to the equator changes the deflection by 4e-9 relative on 4 x 4 (measured: Newton's
    tolerances, the translation along z costs no energy); bound 1e-7."""
    for element in ELEMENTS:
        outward, inward = hemisphere.radial_deflections(8, element)
        assert outward > 0 and abs((outward + inward) / outward) < 3e-6
        pinned = hemisphere.radial_deflections(4, element)
        moved = hemisphere.radial_deflections(4, element, pin=(0.0, 0.0))
        assert moved == pytest.approx(pinned, rel=1e-7)
