"""The Sze strip of the 3443 (ancf_fem.studies.plate_strip; the strip parts of
benchmarks/bench_plates.py).

At nu = 0 the 3443 strip converges to a shear-flexible beam with a unit shear factor (the
Mindlin plate with a director that may stretch, the module docstring); under large rotations
the thickness strain on the Gauss points locks it, which refinement removes and the nodal
thickness strain (the default) relieves. The measured numbers are in docs/howto/plates.md; the
bounds below are those measurements with the margins said at each, above the solver tolerance
(Newton residual 1e-8 of the load).
"""

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.studies import plate_strip as strips

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_plates  # noqa: E402


def orders(errors, meshes):
    errors = np.abs(np.asarray(errors, dtype=float))
    return np.log(errors[:-1] / errors[1:]) / np.log(np.asarray(meshes[1:]) / meshes[:-1])


def test_end_force_is_the_consistent_line_load():
    """The edge functions are cubic Hermite in x2 and the edge load's Gauss rule exact: q b_e / 2
    on r of each segment end and +-q b_e^2 / 12 on its r_x2 (two segments of b_e = 1/2)."""
    _, plate = strips.strip(2, 10.0, n_width=2)
    force = np.array([0.3, -0.2, 4.0])
    Q = strips.end_force(plate, 10.0, force).reshape(plate.n_nodes, 4, 3)
    nodes = strips.edge_nodes(plate, 0, 10.0)  # x2 = 0, 0.5, 1
    expected = np.zeros_like(Q)
    expected[nodes, 0] = np.outer([0.25, 0.5, 0.25], force)  # q b_e / 2 per segment end
    expected[nodes, 2] = np.outer([1.0, 0.0, -1.0], force) * 0.5**2 / 12  # q = force / 1
    np.testing.assert_allclose(Q, expected, rtol=0, atol=1e-15 * np.abs(force).max())


def test_end_moments_share_the_moment_by_the_hat_integrals():
    """The nodes of the edge carry M / 4, M / 2, M / 4 (two segments): at the flat state, where
    J = I, G^T M puts M x a_l / 2 = M x e_l / 2 on each r_xl (Shabana (2023), eq. 19)."""
    _, plate = strips.strip(2, 12.0, n_width=2)
    moment = np.array([0.5, -2.0, 0.7])
    pairs = strips.end_moments(plate, 12.0, moment)
    assert [body for body, _ in pairs] == [plate] * 3
    Q = sum(load(plate.e0)[0] for _, load in pairs).reshape(plate.n_nodes, 4, 3)
    nodes = strips.edge_nodes(plate, 0, 12.0)
    expected = np.zeros_like(Q)
    for node, share in zip(nodes, (0.25, 0.5, 0.25)):
        expected[node, 1:] = share * np.cross(moment, np.eye(3)) / 2
    np.testing.assert_allclose(Q, expected, rtol=0, atol=1e-15 * np.abs(moment).max())


def test_at_nu_zero_the_split_law_is_plain_svk():
    """The ``"ecm"`` split is the isotropic law at nu = 0 (its mid-surface part vanishes): on the
    same rule (``thickness_strain="gauss"``) the same strip to round-off of the Newton solution
    (residual 1e-8 of the load)."""
    tips = [strips.solve_strip(8, 10.0, force=(0.0, 0.0, 4.0), elasticity=law,
                               thickness_strain="gauss")["tip"] for law in ("ecm", "svk")]
    np.testing.assert_allclose(tips[0], tips[1], rtol=0, atol=1e-9)


def test_the_linear_strip_converges_at_second_order_to_the_shear_flexible_beam():
    """k = 4e-4: no locking, O(l^2) from 2 elements on (bending from the bilinear r_x3: constant
    curvature per element); the limit is w = P L^3 / (3 EI) + P L / (G A), the shear factor 1
    of r_x3 constant through the thickness. Measured errors / L 8.33e-6, 2.08e-6, 5.14e-7, orders
    2.004, 2.014; the Richardson limit within 7e-7 of that w (the geometric nonlinearity at this
    k and the next term of the series are below 1e-6)."""
    rows, summary = strips.tip_shear_series((2, 4, 8), force=4e-4)
    assert all(row["load_steps"] == 1 and row["newton_iterations"] <= 3 for row in rows)
    assert np.all((orders([row["error"] for row in rows], [2, 4, 8]) > 1.95)
                  & (orders([row["error"] for row in rows], [2, 4, 8]) < 2.05))
    assert summary["limit_order"] == pytest.approx(2.0, abs=1e-3)
    shear_area = strips.STRIP_MATERIAL.shear_modulus * strips.WIDTH * strips.THICKNESS
    w = 4e-4 * 10.0**3 / (3 * strips.EI) + 4e-4 * 10.0 / shear_area
    assert summary["limit"][1] == pytest.approx(w, rel=2e-6)


def test_the_end_shear_strip_locks_in_large_rotation_then_converges():
    """k = 4, the thickness strain on the Gauss points: the bilinear r_x3 shortens between nodal
    normals turned apart (thickness locking), an error of order l^4 / h^2 on coarse meshes.
    Measured errors / L against the elastica 1.055e-2 and 7.03e-4 at 16 and 32 elements (order
    3.91; 3.20 from 8, where the locked tip reaches only 89 % of w; O(l^2) beyond 64, tests
    below)."""
    rows, _ = strips.tip_shear_series((16, 32), thickness_strain="gauss")
    for row in rows:
        json.dumps(row)
        assert row["n_dofs"] == 12 * 2 * (row["mesh"][0] + 1)
        assert row["n_free"] == row["n_dofs"] - 24  # two clamped nodes
        assert row["tip"][1] == pytest.approx(0.0, abs=1e-12)  # nu = 0: no twist, no spread
    assert 3.7 < rows[1]["order"] < 4.1
    assert 6.5e-4 < rows[1]["error"] < 7.5e-4


def test_the_nodal_thickness_strain_unlocks_the_end_shear_strip():
    """The default (``thickness_strain="nodes"``): E33 at the nodes, where r_x3 is a nodal unit
    vector, carries no shortening. Measured errors / L against the elastica 3.59e-2, 2.33e-3,
    9.41e-4 at 4, 8, 16 elements (against 0.352, 0.0973, 0.0106 on the Gauss points); against
    the strip's own limit O(l^2) from 16 on (orders 1.97 at 32 and 64, the corner rule's
    error), 8.8e-5 L from the elastica like the Gauss rule's limit (5.5e-5 L; both
    Richardson estimates). The bounds: the measured values with 10 % margins."""
    rows, _ = strips.tip_shear_series((4, 8, 16))
    assert all(row["thickness_strain"] == "nodes" for row in rows)
    errors = [row["error"] for row in rows]
    assert errors[0] < 0.04 and errors[1] < 2.6e-3 and errors[2] < 1.05e-3
    assert errors[1] < errors[0] / 10


@pytest.mark.slow  # 7 s; the plate's nodal moments: tests/test_plate_brick.py (end moment, locking)
def test_the_end_moment_rolls_the_strip_into_a_circle():
    """M = 2 pi EI / L from the flat state by solve_static's adaptive load steps (8, 3 of them
    rejected). Measured tip errors / L against the closed circle 0.203 and 0.0195 at 16 and 32
    elements (order 3.38, the large-rotation locking as in the end shear)."""
    rows, _ = strips.roll_up_series((16, 32), thickness_strain="gauss")
    assert rows[1]["error"] < 0.02 and 3.2 < rows[1]["order"] < 3.6
    assert rows[1]["rejected_steps"] <= rows[1]["load_steps"]


@pytest.mark.slow
def test_full_strip_series_reach_their_limits_at_second_order():
    """Measured: end shear to the Richardson limit of 128, 256, 512 elements at order 2.11, a
    model difference of 9.1e-5 L to the elastica; the roll-up at order 2.4 (not yet 2),
    1.28e-3 L off the closed circle (O((kappa h)^2), kappa h = 0.052)."""
    shear, summary = strips.tip_shear_series(thickness_strain="gauss")
    assert 1.9 < summary["limit_order"] < 2.3
    assert summary["model_difference"] == pytest.approx(9.06e-5, rel=0.02)
    assert shear[-1]["error"] == pytest.approx(summary["model_difference"], rel=0.02)
    roll, summary = strips.roll_up_series(thickness_strain="gauss")
    assert 2.0 < summary["limit_order"] < 2.8
    assert summary["model_difference"] == pytest.approx(1.28e-3, rel=0.02)


def test_the_code_block_of_the_plates_page_computes_what_it_says():
    """docs/howto/plates.md: the 16 x 1 strip built from the library's pieces is the scene's."""
    page = Path(__file__).parents[1] / "docs" / "howto" / "plates.md"
    (block,) = re.findall(r"```python\n(.*?)```", page.read_text(), re.S)
    namespace = {}
    exec(compile(block, "docs/howto/plates.md", "exec"), namespace)
    row = strips.solve_strip(16, 10.0, force=(0.0, 0.0, 4.0))
    np.testing.assert_allclose(namespace["tip"] - (10.0, 0.5, 0.0), row["tip"], rtol=0, atol=1e-9)
    assert row["tip"][0] == pytest.approx(-3.2970, abs=5e-5)
    assert row["tip"][2] == pytest.approx(6.7052, abs=5e-5)


def test_the_benchmark_runs_both_thickness_strains_and_labels_the_rows():
    """bench_plates.py's strip parts: one series per thickness strain, its rows and its summary
    labelled by it; the nodal rule's coarse strips are the closer to the elastica (measured 3.6e-2
    against 0.35 L at 4 elements, test above)."""
    rows = bench_plates.run("shear", quick=True)
    json.dumps(rows)
    meshes = strips.QUICK_MESHES["shear"]
    assert [row["thickness_strain"] for row in rows] == [
        rule for rule in strips.THICKNESS_STRAINS for _ in (*meshes, "summary")]
    assert [row.get("summary") for row in rows].count("limit") == 2
    error = {(row["thickness_strain"], row["mesh"][0]): row["error"] for row in rows
             if "error" in row}
    assert all(error["nodes", n] < error["gauss", n] for n in meshes)
