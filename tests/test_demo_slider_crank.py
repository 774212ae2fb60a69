"""The slider-crank demo (demos/slider_crank.py) runs in quick mode and bends as physics says."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))


def test_quasi_static_deflection_at_dead_centres_and_quarter_turn():
    import slider_crank
    # At theta = 0 and pi the rod lies on the x-axis and every acceleration is along it.
    np.testing.assert_allclose(slider_crank.quasi_static_deflection(np.array([0.0, np.pi])), 0.0,
                               atol=1e-15)
    # At theta = pi / 2 the pin is at (0, a) and accelerates by -omega^2 (0, a); the slider is
    # at x = r = sqrt(b^2 - a^2), x''(theta) = a^2 / r, so it accelerates by omega^2 a^2 / r
    # along +x; the chord normal is n = (a, r) / b.
    a, b, omega = slider_crank.CRANK_LENGTH, slider_crank.ROD_LENGTH, slider_crank.OMEGA
    r = np.sqrt(b**2 - a**2)
    mean_normal_acceleration = omega**2 * (-a * r / b + a**3 / (r * b)) / 2
    expected = -5 * slider_crank.RHO_A * b**4 / (384 * slider_crank.EI) * mean_normal_acceleration
    assert slider_crank.quasi_static_deflection(np.array([np.pi / 2]))[0] == pytest.approx(
        expected, rel=1e-12)


def test_slider_crank_demo_quick(tmp_path):
    import slider_crank
    out = slider_crank.main(quick=True, output_dir=tmp_path)
    run = out["run"]
    a, b, omega = slider_crank.CRANK_LENGTH, slider_crank.ROD_LENGTH, slider_crank.OMEGA
    # Crank 12 + rod 12 per node + slider 12; eliminated: the drive 12, each pin 6 (Shabana (2023), eq. 9), the
    # guide 11 (the slider keeps x); the orthonormality rows of both bodies become trivial.
    nodes = run["n_elements"] + 1
    assert run["coordinates"] == 24 + 12 * nodes
    assert (run["independent_coordinates"], run["multiplier_rows"]) == (12 * nodes - 11, 0)
    # From rest, straight (to round-off of the cross product with the node positions).
    assert abs(run["deflection"][0]) < 1e-15 and run["slider_x"][0] == pytest.approx(a + b,
                                                                                      abs=1e-15)
    # The first bending frequency (pi / b)^2 sqrt(EI / (rho A)) = 1277 rad/s is 8.5 omega, so at
    # full speed the rod bends quasi-statically under the inertia of the rigid motion: the peak
    # deflection follows from the rigid kinematics (1.55e-3 m = 5.2e-3 b; measured 1.52e-3 m,
    # -2 %: dynamic amplification ~ (2 omega / omega_1)^2 = 5 %, the axial force and what the
    # short quick ramp leaves of the free vibration).
    first_bending = (np.pi / b) ** 2 * np.sqrt(slider_crank.EI / slider_crank.RHO_A)
    assert first_bending == pytest.approx(1277, rel=1e-3)
    assert run["peak"] == pytest.approx(run["quasi_static_peak"], rel=0.1)
    assert run["peak"] < 0.01 * b
    # The response repeats each revolution up to that free vibration (measured 7.7e-2 of the
    # peak; 1.0e-2 in the full mode with its longer ramp).
    assert run["periodicity"] < 0.15
    # The slider follows the rigid mechanism up to the change of the rod's chord c: the axial
    # strain N b / EA with N <= (m_slider + m_rod) omega^2 a (1 + a / b) (the largest
    # acceleration along a rigid rod, at top dead centre) and the bending shortening
    # pi^2 w^2 / (4 b); dx / dc = c / sqrt(c^2 - a^2 sin^2) <= b / sqrt(b^2 - a^2).
    # Bound 5.3e-5 m; measured 1.6e-5 m.
    rod_mass = slider_crank.RHO_A * b
    axial_force = (slider_crank.SLIDER_MASS + rod_mass) * omega**2 * a * (1 + a / b)
    chord_change = (axial_force * b / (slider_crank.MATERIAL.E * slider_crank.SECTION.area)
                    + np.pi**2 * run["peak"] ** 2 / (4 * b))
    full = run["full_speed"]
    slider_error = np.abs(run["slider_x"] - run["rigid_slider_x"])[full]
    assert slider_error.max() < b / np.sqrt(b**2 - a**2) * chord_change
    # The motion stays in the x-y plane to round-off.
    assert run["out_of_plane"] < 1e-12
    assert (tmp_path / "slider_crank.png").stat().st_size > 0
