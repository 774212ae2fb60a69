"""The simply supported square plate of 3443's (ancf_fem.studies.plate_frequencies; the
frequency and thickness parts of benchmarks/bench_plates.py).

The plain St. Venant-Kirchhoff 3443 converges to a Mindlin plate with a director that may stretch
(the module docstring): its Poisson thickness locking (D* = (lambda + 2 mu) h^3 / 12 instead of
D at nu != 0), its unit shear factor, and its locking in the plate's transverse shear (the
square plate at a/h = 100), which refinement removes; the default split law bends with D. The
measured numbers are in docs/howto/plates.md; the bounds below are those measurements with the
margins said at each, above the solver tolerance (the modal Rayleigh quotients to round-off).
"""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.model.material import Material
from ancf_fem.studies import plate_frequencies as plates

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_plates  # noqa: E402

LOCKING = (1 - 0.3) / np.sqrt(1 - 2 * 0.3)  # omega* / omega of D* / D at nu = 0.3: 1.1068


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
