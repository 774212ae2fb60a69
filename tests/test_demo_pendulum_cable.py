"""The flexible pendulum demo (demos/pendulum.py) with the planar 2222 cable, in quick mode."""

import sys
from pathlib import Path

import meshio
import pytest

from ancf_fem.studies.scenes.pendulum import IMPLICIT, build, implicit_integrators, simulate

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))


def test_cable_pendulum_demo_quick(tmp_path):
    import pendulum
    out = pendulum.main(quick=True, output_dir=tmp_path, element="2222")
    # 9 nodes x [r, r_x] in the plane; the eliminated pin removes the 2 of node 0's position.
    assert (out["coordinates"], out["independent_coordinates"]) == (36, 34)
    rows = {(row["integrator"], row["tolerance"] if row["newton_iterations"] == 0 else row["dt"]):
            row for row in out["rows"]}
    # The energy-conserving scheme refuses the cable (no exact discrete gradient): not run.
    implicit = [(name, h) for name in IMPLICIT if name != "energy-conserving"
                for h in (4e-3, 2e-3)]
    assert list(rows) == implicit + [("DOP853", 1e-6), ("adams", 1e-6)]
    # Generalized-alpha is second order: halving the step divides the tip error against the
    # cable's own DOP853 reference (rtol 1e-10) by about 4. Measured 9.6e-5 and 2.5e-5 L
    # (rho_inf = 1), 1.0e-4 and 2.7e-5 L (0.8): observed orders 1.92 and 1.91; unlike the
    # 3243, whose section modes make the short run pre-asymptotic (2.6 to 2.9), the cable is in
    # the asymptotic range, and the tolerance 0.25 on the order covers the O(h) correction.
    for name in ("generalized-alpha rho_inf=1", "generalized-alpha rho_inf=0.8"):
        assert rows[(name, 4e-3)]["tip_error"] < 2e-4
        (order,) = out["orders"]["tip_error"][name]
        assert order == pytest.approx(2.0, abs=0.25)
    # The trapezoidal rule keeps the energy to O(h^2): measured 5.1e-5 and 1.3e-5 m g L / 2.
    ga = "generalized-alpha rho_inf=1"
    assert out["orders"]["energy_error"][ga][0] == pytest.approx(2.0, abs=0.25)
    # DOP853 controls its local error (rtol 1e-6): measured 9.8e-9 L off the reference; its
    # step, 8.0e-3 s, is 10 times the 3243's (the cable has no section modes; 5.7e-3 s with
    # 3 Lobatto axial points). Adams 5.3e-7 L.
    assert rows[("DOP853", 1e-6)]["tip_error"] < 1e-7
    assert rows[("adams", 1e-6)]["tip_error"] < 1e-5
    assert (tmp_path / "pendulum_cable.png").stat().st_size > 0
    # The VTU series (the trapezoidal rule at 2e-3 s) draws the cable swept with its section.
    last = sorted((tmp_path / "pendulum_cable_vtu").glob("*.vtu"))[-1]
    cells = meshio.read(last).cells_dict["hexahedron"]
    assert cells.shape == (8 * 4, 8)


def test_energy_conserving_scheme_is_skipped_for_the_cable():
    assert "energy-conserving" in implicit_integrators("3243")
    assert "energy-conserving" not in implicit_integrators("2222")
    with pytest.raises(ValueError, match=r"^element: expected one of \('3243', '2222'\), got 'x'"):
        build(2, element="x")
    body, reduced = build(2, element="2222")
    with pytest.raises(ValueError, match=r"^scheme: the energy-conserving scheme needs a discrete "
                                         r"gradient"):
        simulate(body, reduced, IMPLICIT["energy-conserving"], 1e-3, 1e-3)
