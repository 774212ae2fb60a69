"""The Fig. 2 of Shabana (2023) demo (demos/thermal_expansion.py) in quick mode: clamped tapers, held stays."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))

EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    import thermal_expansion
    output = tmp_path_factory.mktemp("thermal_expansion")
    return thermal_expansion.main(quick=True, output_dir=output), output


def rows(out, case):
    return [row for row in out["rows"] if row["case"] == case]


def test_cases_and_figure(demo):
    out, output = demo
    assert [(row["nu"], row["elements"], row["case"]) for row in out["rows"]] == [
        (nu, n, case) for nu in (0.3, 0.0) for n in (2, 4, 8) for case in ("clamped", "held")]
    assert (output / "thermal_expansion.png").stat().st_size > 0


def test_free_stretch_is_the_green_lagrange_one(demo):
    out, _ = demo
    theta, lam = out["theta"], out["stretch"]
    assert lam == pytest.approx(np.sqrt(1 + 2 * theta), rel=EPS)
    # sqrt(1 + 2 theta) = 1 + theta - theta^2/2 + theta^3/2 - ...: the linear thermal strain
    # would be 1.8e-5 (0.3 % of theta) wider, far above the held case's Newton bound (< 1e-9).
    assert lam - out["linear_stretch"] == pytest.approx(-theta**2 / 2, abs=theta**3)
    assert all(abs(lam - out["linear_stretch"]) > 1e4 * row["newton_bound"]
               for row in rows(out, "held"))


def test_held_end_keeps_the_rectangle(demo):
    out, _ = demo
    lam, theta = out["stretch"], out["theta"]
    for row in rows(out, "held"):
        # e = lambda e0 is the exact, stress-free solution; Newton converges quadratically, so the
        # distance of the accepted iterate to it is below its last increment, which the increment
        # test bounds by INCREMENT_TOL ||e_free|| (2.7e-10 to 4.6e-10). Measured 2e-16 to 4e-16.
        bound = row["newton_bound"]
        assert row["state_error"] <= bound
        assert row["node_width_error"] <= bound
        assert row["length"] == pytest.approx(lam, abs=bound)
        assert row["free_end_width"] == pytest.approx(lam, abs=bound)
        assert row["lateral"] <= bound
        # Stress free: the free residual passes residual_tol = 1e-8 of the force scale, which
        # is ||f_int(e0)_free||; the reactions are as small (measured 5e-14 to 3e-13 in all).
        assert row["force_ratio"] <= 1e-8
        # U is quadratic in the mechanical strain, whose error is at most the coordinate error
        # over the element length: U / U(e0) <= (n bound / theta)^2 (measured 1e-27).
        assert row["energy_ratio"] <= (row["elements"] * bound / theta) ** 2


def test_clamped_end_tapers(demo):
    out, _ = demo
    lam = out["stretch"]
    for row in rows(out, "clamped"):
        bound = row["newton_bound"]
        # r_x2 of node 0 is fixed at its unit reference value: the end keeps its width h.
        assert row["clamp_width"] == pytest.approx(1.0, abs=4 * EPS)
        # The free end widens to the free stretch: the layer decays like exp(-x / l) with
        # l ~ 0.04 L, so on these meshes it sits in the first elements and the tip is within
        # 1.5e-4 (lambda - 1) of lambda (measured 0.99986 of lambda - 1 on 2 elements, nu = 0).
        assert 1 + 0.999 * (lam - 1) < row["free_end_width"] <= lam + bound
        # Symmetric about the axis (measured 1e-17 L).
        assert row["lateral"] <= bound
    for nu in (0.3, 0.0):
        own = {row["elements"]: row for row in rows(out, "clamped") if row["nu"] == nu}
        # On 2 elements the width is linear over the first element (|r_x2| of a linearly
        # interpolated r_x2 along y) and node 1 is at least 99 % recovered (measured 99.3 and
        # 99.2 %), so the 99 % point lies in [0.99 le, le]: the whole first half is tapered.
        assert 0.99 * 0.5 <= own[2]["recovery_length"] <= 0.5
        # Refining resolves the layer: the recovery length shrinks towards ln(100) l
        # (measured 0.498, 0.407, 0.247 L at nu = 0.3; 0.19 L on 128 elements).
        lengths = [own[n]["recovery_length"] for n in (2, 4, 8)]
        assert lengths[0] > lengths[1] > lengths[2] > np.log(100) * out["shear_lag_length"][nu]
        # The taper is visible on 8 elements: node 1 (x = L/8) is only 91 % (nu = 0.3) and 89 %
        # (nu = 0) recovered.
        assert (own[8]["node1_width"] - 1) / (lam - 1) < 0.95
