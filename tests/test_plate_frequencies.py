"""The plate benchmarks of the 3443 (ancf_fem.studies.plate_benchmarks, benchmarks/bench_plates.py).

The plain St. Venant-Kirchhoff 3443 converges to a Mindlin plate with a director that may stretch
(the module docstring): its Poisson thickness locking (D* = (lambda + 2 mu) h^3 / 12 instead of
D at nu != 0), its unit shear factor, and its locking under large rotations (the strip) and in
the plate's transverse shear (the square plate at a/h = 100), which refinement removes. The
measured numbers are in docs/howto/plates.md; the bounds below are those measurements with the
margins said at each, above the solver tolerances (Newton residual 1e-8 of the load; the
modal Rayleigh quotients to round-off).
"""

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.model.material import Material
from ancf_fem.studies import plate_benchmarks as plates

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_plates  # noqa: E402

LOCKING = (1 - 0.3) / np.sqrt(1 - 2 * 0.3)  # omega* / omega of D* / D at nu = 0.3: 1.1068


def orders(errors, meshes):
    errors = np.abs(np.asarray(errors, dtype=float))
    return np.log(errors[:-1] / errors[1:]) / np.log(np.asarray(meshes[1:]) / meshes[:-1])


def test_end_force_is_the_consistent_line_load():
    """The edge functions are cubic Hermite in x2 and the edge load's Gauss rule exact: q b_e / 2
    on r of each segment end and +-q b_e^2 / 12 on its r_x2 (two segments of b_e = 1/2)."""
    _, plate = plates.strip(2, 10.0, n_width=2)
    force = np.array([0.3, -0.2, 4.0])
    Q = plates.end_force(plate, 10.0, force).reshape(plate.n_nodes, 4, 3)
    nodes = plates.edge_nodes(plate, 0, 10.0)  # x2 = 0, 0.5, 1
    expected = np.zeros_like(Q)
    expected[nodes, 0] = np.outer([0.25, 0.5, 0.25], force)  # q b_e / 2 per segment end
    expected[nodes, 2] = np.outer([1.0, 0.0, -1.0], force) * 0.5**2 / 12  # q = force / 1
    np.testing.assert_allclose(Q, expected, rtol=0, atol=1e-15 * np.abs(force).max())


def test_end_moments_share_the_moment_by_the_hat_integrals():
    """The nodes of the edge carry M / 4, M / 2, M / 4 (two segments): at the flat state, where
    J = I, G^T M puts M x a_l / 2 = M x e_l / 2 on each r_xl (Shabana (2023), eq. 19)."""
    _, plate = plates.strip(2, 12.0, n_width=2)
    moment = np.array([0.5, -2.0, 0.7])
    pairs = plates.end_moments(plate, 12.0, moment)
    assert [body for body, _ in pairs] == [plate] * 3
    Q = sum(load(plate.e0)[0] for _, load in pairs).reshape(plate.n_nodes, 4, 3)
    nodes = plates.edge_nodes(plate, 0, 12.0)
    expected = np.zeros_like(Q)
    for node, share in zip(nodes, (0.25, 0.5, 0.25)):
        expected[node, 1:] = share * np.cross(moment, np.eye(3)) / 2
    np.testing.assert_allclose(Q, expected, rtol=0, atol=1e-15 * np.abs(moment).max())


def test_at_nu_zero_the_split_law_is_plain_svk():
    """The ``"ecm"`` split is the isotropic law at nu = 0 (its mid-surface part vanishes): on the
    same rule (``thickness_strain="gauss"``) the same strip to round-off of the Newton solution
    (residual 1e-8 of the load)."""
    tips = [plates.solve_strip(8, 10.0, force=(0.0, 0.0, 4.0), elasticity=law,
                               thickness_strain="gauss")["tip"] for law in ("ecm", "svk")]
    np.testing.assert_allclose(tips[0], tips[1], rtol=0, atol=1e-9)


def test_the_linear_strip_converges_at_second_order_to_the_shear_flexible_beam():
    """k = 4e-4: no locking, O(l^2) from 2 elements on (bending from the bilinear r_x3: constant
    curvature per element); the limit is w = P L^3 / (3 EI) + P L / (G A), the shear factor 1
    of r_x3 constant through the thickness. Measured errors / L 8.33e-6, 2.08e-6, 5.14e-7, orders
    2.004, 2.014; the Richardson limit within 7e-7 of that w (the geometric nonlinearity at this
    k and the next term of the series are below 1e-6)."""
    rows, summary = plates.tip_shear_series((2, 4, 8), force=4e-4)
    assert all(row["load_steps"] == 1 and row["newton_iterations"] <= 3 for row in rows)
    assert np.all((orders([row["error"] for row in rows], [2, 4, 8]) > 1.95)
                  & (orders([row["error"] for row in rows], [2, 4, 8]) < 2.05))
    assert summary["limit_order"] == pytest.approx(2.0, abs=1e-3)
    shear_area = plates.STRIP_MATERIAL.shear_modulus * plates.WIDTH * plates.THICKNESS
    w = 4e-4 * 10.0**3 / (3 * plates.EI) + 4e-4 * 10.0 / shear_area
    assert summary["limit"][1] == pytest.approx(w, rel=2e-6)


def test_the_end_shear_strip_locks_in_large_rotation_then_converges():
    """k = 4, the thickness strain on the Gauss points: the bilinear r_x3 shortens between nodal
    normals turned apart (thickness locking), an error of order l^4 / h^2 on coarse meshes.
    Measured errors / L against the elastica 1.055e-2 and 7.03e-4 at 16 and 32 elements (order
    3.91; 3.20 from 8, where the locked tip reaches only 89 % of w; O(l^2) beyond 64, tests
    below)."""
    rows, _ = plates.tip_shear_series((16, 32), thickness_strain="gauss")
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
    rows, _ = plates.tip_shear_series((4, 8, 16))
    assert all(row["thickness_strain"] == "nodes" for row in rows)
    errors = [row["error"] for row in rows]
    assert errors[0] < 0.04 and errors[1] < 2.6e-3 and errors[2] < 1.05e-3
    assert errors[1] < errors[0] / 10

@pytest.mark.slow  # 7 s; the plate's nodal moments: tests/test_plate_brick.py (end moment, locking)
def test_the_end_moment_rolls_the_strip_into_a_circle():
    """M = 2 pi EI / L from the flat state by solve_static's adaptive load steps (8, 3 of them
    rejected). Measured tip errors / L against the closed circle 0.203 and 0.0195 at 16 and 32
    elements (order 3.38, the large-rotation locking as in the end shear)."""
    rows, _ = plates.roll_up_series((16, 32), thickness_strain="gauss")
    assert rows[1]["error"] < 0.02 and 3.2 < rows[1]["order"] < 3.6
    assert rows[1]["rejected_steps"] <= rows[1]["load_steps"]


def test_closed_forms():
    """Mindlin's SS square at a/h = 10, nu = 0.3, kappa^2 = pi^2 / 12: omega h sqrt(rho / G) =
    0.0930 (the value of Mindlin's theory in the literature, e.g. Srinivas, Rao and Rao, J. Sound
    Vib. 12 (1970) 187); the thin limit of plain SVK is Kirchhoff's x the locking factor, that of
    the default split Kirchhoff's, and at nu = 0 both are Mindlin's with kappa^2 = 1."""
    material = plates.PLATE_MATERIAL
    scale = 0.1 * np.sqrt(material.rho / material.shear_modulus)
    assert plates.mindlin_reference(1, 1, 1.0, 0.1, material) * scale == pytest.approx(
        0.0930, abs=5e-5)
    kirchhoff = plates.kirchhoff_frequency(1, 1, 1.0, 1e-4, material)
    for law, ratio in (("svk", LOCKING), ("ecm", 1.0)):
        thin = plates.continuum_limit_frequencies(1, 1, 1.0, 1e-4, material, law)["flexural"]
        assert thin / kirchhoff == pytest.approx(ratio, rel=1e-7)  # Mindlin's O((h / a)^2)
    free = Material(E=material.E, nu=0.0, rho=material.rho)
    mindlin = plates.mindlin_frequencies(2, 1, 1.0, 0.1, free.rho, free.E * 1e-3 / 12,
                                         free.shear_modulus, 1.0)[0]
    for law in ("svk", "ecm"):
        assert plates.continuum_limit_frequencies(2, 1, 1.0, 0.1, free, law)["flexural"] == \
            pytest.approx(mindlin, rel=1e-14)


def test_thin_plain_svk_plate_converges_to_the_poisson_locked_limit():
    """a/h = 100, nu = 0.3, plain SVK: the (1, 1) error against the element's limit falls 0.557,
    0.0358, 0.00288 on 4, 8, 16 (orders 3.96, 3.64: the l^4 / h^2 term of the transverse shear
    the bilinear r_x3 cannot follow; 2.96 to 32), the frequencies tend to 1.1068 Kirchhoff's
    (the Poisson thickness locking, mesh-independent), from above (Rayleigh-Ritz)."""
    rows = plates.frequency_series(100.0, (4, 8, 16), elasticity="svk")
    first = [row for row in rows if row["family"] == [1, 1]]
    assert [row["method"] for row in first] == ["dense", "sparse", "sparse"]
    assert all(row["omega"] is not None for row in rows)  # every family among the 16 lowest
    assert all(row["error_limit"] > 0 for row in rows)
    assert 3.8 < first[1]["order"] < 4.1 and 3.5 < first[2]["order"] < 3.8
    assert first[2]["error_limit"] < 3e-3
    assert first[2]["omega"] / first[2]["kirchhoff"] == pytest.approx(LOCKING, rel=3.5e-3)


def test_thin_default_plate_converges_to_kirchhoff():
    """a/h = 100, nu = 0.3, the default split (plane stress in the mid-surface): no Poisson
    locking; the shear term as above. Measured (1, 1) errors against Kirchhoff 0.654, 0.0427,
    3.03e-3 (orders against the limit 3.93, 3.69); the limit is 3.17e-4 below Kirchhoff (shear
    and rotary inertia of Mindlin's plate with kappa^2 = 1)."""
    rows = plates.frequency_series(100.0, (4, 8, 16))
    first = [row for row in rows if row["family"] == [1, 1]]
    assert all(row["elasticity"] == "ecm" and row["error_limit"] > 0 for row in rows)
    assert 3.8 < first[1]["order"] < 4.1 and 3.5 < first[2]["order"] < 3.8
    assert 0 < first[2]["error_kirchhoff"] < 3.5e-3
    assert first[2]["limit"] / first[2]["kirchhoff"] - 1 == pytest.approx(-3.17e-4, abs=1e-6)


def test_thick_default_plate_converges_at_second_order_to_mindlin_with_unit_shear_factor():
    """a/h = 10: measured (1, 1) errors against the limit 2.47e-2, 4.53e-3, 1.06e-3 (orders 2.45,
    2.10: O(l^2), the shear term 100 times smaller than at a/h = 100); the limit, Mindlin with
    kappa^2 = 1, is 0.47 % above Mindlin's kappa^2 = pi^2 / 12."""
    rows = plates.frequency_series(10.0, (4, 8, 16))
    first = [row for row in rows if row["family"] == [1, 1]]
    assert 2.0 < first[2]["order"] < 2.2
    assert first[2]["limit"] / first[2]["mindlin"] - 1 == pytest.approx(4.7e-3, abs=1e-4)
    assert 0 < first[2]["error_mindlin"] < 6e-3


def test_thickness_modes_are_identified_by_their_kinetic_energy():
    """Every mode of the 4 x 4 plate at a/h = 10 is one kind (shares in one symmetry pair); the
    lowest of each against its closed form: measured flexural 2.5e-2 (the mesh), thickness-twist
    2.1e-4, in-plane shear wave 3.2e-6, thickness-stretch 1.8e-4 (the default law; plain SVK
    differs in the flexural modes only), all with the thickness strain on the Gauss points; on
    the nodes (the default) the stretch is 8.1e-2 high on 4 x 4 and 1.9e-2 on 8 x 8 (order 2.07,
    the corner rule's error) and the other kinds do not change."""
    rows = plates.thickness_modes(4, 10.0, thickness_strain="gauss")
    json.dumps(rows)
    assert sum(row["count"] for row in rows) == 188
    bounds = {"flexural": 3e-2, "thickness-shear": 1e-3, "in-plane": 1e-5,
              "thickness-stretch": 1e-3}
    for row in rows:
        assert 0 < row["error"] < bounds[row["kind"]], row
        shares = dict(zip(plates.SHARES, row["shares"]))
        antisymmetric = shares["flexural"] + shares["thickness-shear"]
        assert antisymmetric == pytest.approx(
            1.0 if row["kind"] in ("flexural", "thickness-shear") else 0.0, abs=1e-12)
    # The thickness modes are 36 (thickness-shear) and 68 (stretch) times the lowest flexural.
    omega = {row["kind"]: row["omega"] for row in rows}
    assert omega["thickness-shear"] > 30 * omega["flexural"]
    nodal = [{row["kind"]: row["error"] for row in plates.thickness_modes(n, 10.0)} for n in (4, 8)]
    for kind in ("flexural", "thickness-shear", "in-plane"):
        assert nodal[0][kind] == pytest.approx(  # the same stiffness: E33 = 0 in these modes
            next(row["error"] for row in rows if row["kind"] == kind), abs=1e-9)
    stretch = [errors["thickness-stretch"] for errors in nodal]
    assert 0 < stretch[1] < stretch[0] < 0.09 and 1.9 < np.log2(stretch[0] / stretch[1]) < 2.2


def test_benchmark_script_rows():
    rows = bench_plates.run("thickness")
    assert [row["part"] for row in rows] == ["thickness"] * 4
    json.dumps(rows)
    with pytest.raises(ValueError, match="part: expected one of"):
        bench_plates.run("buckling")


@pytest.mark.slow
def test_full_strip_series_reach_their_limits_at_second_order():
    """Measured: end shear to the Richardson limit of 128, 256, 512 elements at order 2.11, a
    model difference of 9.1e-5 L to the elastica; the roll-up at order 2.4 (not yet 2),
    1.28e-3 L off the closed circle (O((kappa h)^2), kappa h = 0.052)."""
    shear, summary = plates.tip_shear_series(thickness_strain="gauss")
    assert 1.9 < summary["limit_order"] < 2.3
    assert summary["model_difference"] == pytest.approx(9.06e-5, rel=0.02)
    assert shear[-1]["error"] == pytest.approx(summary["model_difference"], rel=0.02)
    roll, summary = plates.roll_up_series(thickness_strain="gauss")
    assert 2.0 < summary["limit_order"] < 2.8
    assert summary["model_difference"] == pytest.approx(1.28e-3, rel=0.02)


@pytest.mark.slow
def test_full_frequency_series_to_32_elements():
    """Measured at 32 x 32 against the limits: a/h = 100 3.7e-4 (svk) and 4.1e-4 (ecm) for (1, 1),
    up to 3.3e-3 for (1, 3), orders 2.3 to 3.1 (still above 2); a/h = 10 2.5e-4 and 2.6e-4,
    orders 2.01 to 2.02. Plain SVK stays 0.1068 above Kirchhoff, the default 9e-5."""
    for law, offset in (("svk", LOCKING - 1), ("ecm", 0.0)):
        rows = plates.frequency_series(100.0, elasticity=law)
        last = [row for row in rows if row["mesh"] == [32, 32]]
        assert all(0 < row["error_limit"] < 4e-3 and 2.2 < row["order"] < 3.2 for row in last)
        assert last[0]["error_kirchhoff"] == pytest.approx(offset, abs=1e-3)
        rows = plates.frequency_series(10.0, elasticity=law)
        last = [row for row in rows if row["mesh"] == [32, 32]]
        assert all(1.95 < row["order"] < 2.05 for row in last)
        assert last[0]["error_limit"] < 3e-4


def test_the_code_block_of_the_plates_page_computes_what_it_says():
    """docs/howto/plates.md: the 16 x 1 strip built from the library's pieces is the scene's."""
    page = Path(__file__).parents[1] / "docs" / "howto" / "plates.md"
    (block,) = re.findall(r"```python\n(.*?)```", page.read_text(), re.S)
    namespace = {}
    exec(compile(block, "docs/howto/plates.md", "exec"), namespace)
    row = plates.solve_strip(16, 10.0, force=(0.0, 0.0, 4.0))
    np.testing.assert_allclose(namespace["tip"] - (10.0, 0.5, 0.0), row["tip"], rtol=0, atol=1e-9)
    assert row["tip"][0] == pytest.approx(-3.2970, abs=5e-5)
    assert row["tip"][2] == pytest.approx(6.7052, abs=5e-5)
