"""Work-precision of the time integrators (ancf_fem.studies.dynamics), quick mode.

Quick mode: the pendulums on 4 elements over 0.1 s with the steps 1e-2 and
5e-3 s (the cable's explicit runs at rtol 1e-5 and 1e-7), the spin-up to
omega_s = 4 on 4 elements over 0.5 s with 0.04 and 0.02 s. Measured (tip
error / L at t_end, observed order of the second level):

* pendulum 3243: generalized-alpha rho_inf = 1: 1.25e-4, 2.51e-5 (2.32);
  rho_inf = 0.8: 1.29e-4, 2.73e-5 (2.24); energy-conserving: 1.28e-4,
  2.57e-5 (2.32). The next halvings gave 2.83 and 2.40 (all three schemes
  alike): the 3243's tip error is still pre-asymptotic at these steps, its
  components of different origin partly cancel. The energy errors of
  generalized-alpha converge cleanly: orders 1.96 and 1.96.
* pendulum 2222 (the scene's 5 Gauss axial points): rho_inf = 1: 9.95e-6,
  1.76e-6 (2.50); rho_inf = 0.8: 1.05e-5, 1.85e-6 (2.51). Pre-asymptotic as
  the 3243's: the next three halvings gave 1.95, 1.97, 1.99 (both schemes
  alike). Energy orders 1.98 and 1.98. (With the cable's default 3 Lobatto
  points the tip orders were 1.91 and 1.87, the energy orders 2.01 and 2.02.)

So the tip orders are asserted within [1.7, 2.6] (both second-order schemes'
measured spread with a margin; first or third order fall outside), the
energy orders of generalized-alpha within [1.9, 2.1].
"""

import csv
import math

import numpy as np
import pytest

from ancf_fem.studies import observed_orders, read_csv
from ancf_fem.studies.dynamics import (ENERGY_REFERENCE, NEWTON_TOL, DynamicsCase, Model,
                                       cases, file_stem, is_energy_study, work_precision,
                                       write_work_precision)

IMPLICIT = ("generalized-alpha rho_inf=1", "generalized-alpha rho_inf=0.8", "energy-conserving")


@pytest.fixture(scope="module")
def studies():
    """{name: Study} of the quick work-precision study (one timed repeat)."""
    return {study.name: study for study in work_precision(quick=True)}


def test_quick_mode_runs_every_affordable_integrator(studies):
    """Tip studies for every case; energy studies for the pendulums only (the spin-up is
    driven); no energy-conserving cable (it has no discrete gradient), explicit runs on the cable
    only (the 3243's section modes bound their step)."""
    names = {case.name for case in cases(quick=True)}
    assert {name for name, study in studies.items() if not is_energy_study(study)} == names
    assert {name for name, study in studies.items() if is_energy_study(study)} == \
        {f"{name}, energy" for name in names if name.startswith("pendulum")}
    assert "pendulum 2222, energy-conserving" not in names
    assert {name for name in names if "DOP853" in name or "adams" in name} == \
        {"pendulum 2222, DOP853", "pendulum 2222, adams"}


def last_order(study):
    """The observed order between the two finest levels (not checked asymptotic)."""
    return observed_orders(study.column("error"), study.column("h"))[-1]


@pytest.mark.parametrize("model", ["pendulum 3243", "pendulum 2222", "spin-up 3243"])
def test_implicit_integrators_are_second_order(studies, model):
    """Observed orders of the tip error within [1.7, 2.6], of the energy error within [1.9, 2.1]
    (measured: module docstring; the spin-up 2.00 for all three)."""
    for integrator in IMPLICIT:
        name = f"{model}, {integrator}"
        if name not in studies:
            continue
        assert 1.7 <= last_order(studies[name]) <= 2.6, name
        energy = studies.get(f"{name}, energy")
        if energy is not None and integrator != "energy-conserving":
            assert 1.9 <= last_order(energy) <= 2.1, name
        # two levels are no checked asymptotic range: the studies report no order
        assert all(math.isnan(row.order) for row in studies[name].rows), name


def test_energy_conserving_energy_error_is_at_the_newton_tolerance(studies):
    """The energy-conserving scheme's energy error (measured 1.8e-17 and 2.2e-17 of m g L / 2)
    is below the Newton tolerance 1e-10: per step the energy changes by the step's residual
    (at most tol F) times the step's motion, a relative change of O(tol). Generalized-alpha's
    (measured 4.8e-5 and 1.2e-5) is of the order h^2."""
    errors = studies["pendulum 3243, energy-conserving, energy"].column("error")
    assert errors.max() <= NEWTON_TOL
    assert studies["pendulum 3243, generalized-alpha rho_inf=1, energy"].column("error").min() \
        > 1e-6


def test_explicit_errors_decrease_with_the_tolerance(studies):
    """From rtol 1e-5 to 1e-7 the cable's tip error falls by 320 (DOP853) and 16 (Adams), the
    energy error by 38 and 62: asserted at least 3 each."""
    for method in ("DOP853", "adams"):
        for suffix in ("", ", energy"):
            errors = studies[f"pendulum 2222, {method}{suffix}"].column("error")
            assert errors[1] * 3 <= errors[0], (method, suffix, errors)


def test_files_are_written(studies, tmp_path):
    """One CSV per study that reads back, skipped.csv with the spin-up's DOP853 step, two PNGs."""
    written = write_work_precision(tmp_path / "out", list(studies.values()))
    assert len(written) == len(studies) + 3
    for study in studies.values():
        stored = read_csv(written[f"{file_stem(study.name)}.csv"])
        assert (stored.name, stored.reference) == (study.name, study.reference)
        for column in ("level", "error", "order", "t_total_s"):
            np.testing.assert_array_equal(stored.column(column), study.column(column))
    assert {"work_precision_error.png", "work_precision_energy.png", "skipped.csv"} <= \
        set(written)
    assert all(path.stat().st_size > 0 for path in written.values())
    lines = written["skipped.csv"].read_text().splitlines()
    spin_up = [line for line in lines if line.startswith("spin-up 3243,DOP853")]
    assert len(spin_up) == 1
    mean_step = float(spin_up[0].split(",")[-3])
    assert 1e-7 < mean_step < 1e-5  # measured 1.04e-6 s: the section modes
    assert all(math.isfinite(row.t_total_s) for study in studies.values() for row in study.rows)
    assert {study.reference for study in studies.values() if is_energy_study(study)} == \
        {ENERGY_REFERENCE}


def test_invalid_models_and_cases_are_refused():
    with pytest.raises(ValueError, match="element"):
        Model("pendulum", "3333", 4, 0.1, (1e-2, 5e-3))
    with pytest.raises(ValueError, match="omega_s"):
        Model("spin-up", "3243", 4, 0.1, (1e-2, 5e-3))
    with pytest.raises(ValueError, match="steps"):
        Model("pendulum", "3243", 4, 0.1, (5e-3, 1e-2))
    with pytest.raises(ValueError, match="integrator"):
        DynamicsCase(Model("pendulum", "2222", 4, 0.1, (1e-2, 5e-3)), "energy-conserving")
    with pytest.raises(ValueError, match="integrator"):
        DynamicsCase(Model("pendulum", "3243", 4, 0.1, (1e-2, 5e-3)), "DOP853")


def test_a_failed_run_is_recorded_and_the_study_goes_on(monkeypatch, tmp_path):
    from ancf_fem.studies import dynamics
    chosen = [case for case in cases(quick=True) if case.model.element == "2222"][:2]
    real_run_study = dynamics.run_study

    def run_study(case, reference, **options):
        if case is chosen[0]:
            raise RuntimeError("pendulum with h = 0.01: the step from t = 0.05 failed")
        return real_run_study(case, reference, **options)
    monkeypatch.setattr(dynamics, "cases", lambda quick: chosen)
    monkeypatch.setattr(dynamics, "run_study", run_study)
    studies = work_precision(quick=True)
    failed = [study for study in studies if study.reference.startswith(dynamics.FAILED)]
    assert [study.name for study in failed] == [chosen[0].name] and failed[0].rows == ()
    assert any(study.name == chosen[1].name and study.rows for study in studies)
    written = write_work_precision(tmp_path, studies)
    assert f"{file_stem(chosen[0].name)}.csv" not in written
    with written["failed.csv"].open(newline="") as file:
        rows = list(csv.reader(file))
    assert rows == [["study", "message"],
                    [chosen[0].name, "pendulum with h = 0.01: the step from t = 0.05 failed"]]
