"""Every demo runs in quick mode and is covered by a test."""

import sys
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.studies.scenes.pendulum import IMPLICIT
from ancf_fem.studies.scenes.spin_up import SPIN_UP_TIME, hub_angle

DEMOS = Path(__file__).parents[1] / "demos"
sys.path.insert(0, str(DEMOS))
TESTED = {"cantilever", "chain", "inverse_dynamics", "pendulum", "roll_up", "slider_crank",
          "spin_up", "thermal_expansion"}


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


def test_pendulum_demo_quick(tmp_path):
    import pendulum
    out = pendulum.main(quick=True, output_dir=tmp_path)
    # 9 nodes x 12 coordinates; the eliminated pin removes the 3 of node 0's position.
    assert (out["coordinates"], out["independent_coordinates"]) == (108, 105)
    rows = {(row["integrator"], row["tolerance"] if row["newton_iterations"] == 0 else row["dt"]):
            row for row in out["rows"]}
    implicit = [(name, h) for name in IMPLICIT for h in (4e-3, 2e-3)]
    assert list(rows) == implicit + [("DOP853", 1e-6), ("adams", 1e-6)]
    # The system is conservative. The trapezoidal rule (rho_inf = 1) keeps the energy up to
    # O(h^2) on a nonlinear problem: measured 5.1e-5 m g L / 2 at h = 4e-3 over 0.2 s (1.3e-5
    # at 2e-3, order 2.0). The energy-conserving scheme keeps it to the Newton tolerance:
    # measured 1e-16 and 3e-16 (tests/test_energy_conserving.py derives the bound).
    ga, ec = "generalized-alpha rho_inf=1", "energy-conserving"
    assert rows[(ga, 4e-3)]["energy_error"] < 1e-4
    assert rows[(ga, 2e-3)]["energy_error"] < rows[(ga, 4e-3)]["energy_error"] / 3
    assert max(rows[(ec, h)]["energy_error"] for h in (4e-3, 2e-3)) < 1e-12
    # Every implicit scheme is second order; measured tip errors 3.6e-5 to 5.8e-5 L at 4e-3,
    # observed orders 2.6 to 2.9 against the DOP853 reference (rtol 1e-10) over this short run.
    for name in IMPLICIT:
        assert rows[(name, 4e-3)]["tip_error"] < 1e-4
        assert rows[(name, 2e-3)]["tip_error"] < rows[(name, 4e-3)]["tip_error"] / 2**1.5
        assert out["orders"]["tip_error"][name][0] > 1.5
    # The explicit integrators control their local error: at rtol 1e-6 DOP853 is 2.3e-12 L
    # off the reference (its steps are set by stability, 7.8e-4 s), Adams 4.4e-9 L.
    assert rows[("DOP853", 1e-6)]["tip_error"] < 1e-9
    assert rows[("adams", 1e-6)]["tip_error"] < 1e-6
    assert (tmp_path / "pendulum.png").stat().st_size > 0
    assert (tmp_path / "pendulum_vtu" / "pendulum.pvd").stat().st_size > 0


def test_spin_up_drive_derivatives():
    omega, T = 6.0, SPIN_UP_TIME
    angle = hub_angle(omega)
    assert angle(0.0) == (0.0, 0.0, 0.0)  # starts from rest
    # theta, theta' and theta'' are continuous at T_s (the ramp ends with theta'' = 0).
    np.testing.assert_allclose(angle(T), (omega * T / 2, omega, 0.0), atol=1e-12)
    np.testing.assert_allclose(angle(T * (1 + 1e-12)), angle(T), atol=1e-9)
    # Central differences: truncation d^2 theta''' / 6 ~ 1e-11, round-off eps theta / d ~ 1e-9.
    d = 1e-5
    for t in (1e-3, 3.7, 7.5, 14.9, T, 15.2, 22.0):
        _, rate, acceleration = angle(t)
        assert rate == pytest.approx((angle(t + d)[0] - angle(t - d)[0]) / (2 * d), abs=1e-7)
        assert acceleration == pytest.approx((angle(t + d)[1] - angle(t - d)[1]) / (2 * d),
                                             abs=1e-7)


def test_spin_up_demo_quick(tmp_path):
    import spin_up
    out = spin_up.main(quick=True, output_dir=tmp_path)
    assert out["first_bending_frequency"] == pytest.approx(3.80, abs=5e-3)
    (run,) = out["runs"]
    # 5 nodes x 12 coordinates; the hub drive eliminates the 12 of node 0.
    assert (run["coordinates"], run["independent_coordinates"]) == (60, 48)
    assert run["omega_s"] == 4.0 and run["t"][-1] == pytest.approx(20.0)
    assert run["deflection"][0] == pytest.approx(0.0, abs=1e-12)
    # The beam lags behind the hub: the peak angular acceleration 2 omega_s / T_s loads it with
    # rho A alpha x, a quasi-static tip deflection 11 rho A alpha L^4 / (120 EI) = 0.42 m
    # (measured 0.393 m with h = 0.04, 0.392 m with h = 0.02).
    assert 0.3 < run["max_deflection"] < 0.5
    # After the spin-up only a small residual vibration is left, and it does not grow
    # (measured 4.1e-3 m; a linear model without centrifugal stiffening would diverge).
    assert run["max_deflection_after"] < 1e-2
    assert run["max_deflection_final"] <= run["max_deflection_after"]
    assert (tmp_path / "spin_up.png").stat().st_size > 0


def test_roll_up_demo_quick(tmp_path):
    import roll_up
    out = roll_up.main(quick=True, output_dir=tmp_path)
    rows = {(row["element"], row["lambda"]): row for row in out["rows"]}
    planar, spatial = rows[("ElementCableANCF2222", 1.0)], rows[("ElementCableANCF3223", 1.0)]
    # 16 elements: the cables close the circle to 1.0e-4 L (O(h^4): 6.2e-6 at 32 elements),
    # the 3D cable exactly as the planar one; the 3243 is 2.5e-2 L off (O(h^2)).
    assert planar["tip_error"] < 2e-4
    assert spatial["tip_error"] == pytest.approx(planar["tip_error"], rel=1e-6)
    assert 10 * planar["tip_error"] < rows[("ElementBeamANCF3243", 1.0)]["tip_error"] < 5e-2
    assert (tmp_path / "roll_up.png").stat().st_size > 0
