"""The assembly benchmark runs and reports consistent JSON-ready rows."""

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_assembly  # noqa: E402

from ancf_fem.threads import get_blas_threads, set_blas_threads  # noqa: E402


def test_assembly_benchmark_rows():
    """The compiled and the stock tangents agree to round-off in the rows (kernels: 1e-12 of the
    largest entry, tests/test_kernels_continuum.py), and the row keys are filled."""
    row = bench_assembly.run("assembly_3243_svk", 10, stock=True)
    json.dumps(row)
    assert row["n_elements"] == 10 and row["n_dofs"] == 11 * 12
    assert row["quadrature_points"] == 45
    assert row["speedup"] == row["t_stock_s"] / row["t_fast_s"]
    assert row["relative_difference"] < 1e-12
    default = bench_assembly.run("assembly_3243", 10, stock=False)
    assert default["t_stock_s"] is None
    # full, centre (ECM), the two torsion slope rules and nodal terms
    assert default["quadrature_points"] == 45 + 5 + 2 * 15 + 18
    hex2 = bench_assembly.run_hex2(2)
    assert hex2["quadrature_points"] == 27 and hex2["relative_difference"] < 1e-12
    chain = bench_assembly.run_chain(2)
    assert chain["equal"] and chain["n_dofs"] == 2 * 36


def test_load_stepping_benchmark_row():
    import bench_load_stepping
    row = bench_load_stepping.run("arc_in_plane", 1)
    json.dumps(row)
    assert row["converged"] and row["load_level_reached"] == 1.0
    # Measured 18 steps (4 rejected), 273 iterations; the foundation's step rule
    # (grow only after <= 4 iterations) took 64 steps and 515 iterations.
    assert row["load_steps"] <= 20 and row["newton_iterations"] < 300
    # The closed arc is an unstable equilibrium (measured 6 negative eigenvalues).
    assert row["negative_eigenvalues"] > 0


def test_dynamics_benchmark_rows():
    import bench_dynamics
    implicit = bench_dynamics.run("energy-conserving", 4e-3, 1, t_end=0.05,
                                  reference_rtol=1e-10)
    explicit = bench_dynamics.run("DOP853", 1e-6, 1, t_end=0.05, reference_rtol=1e-10)
    for row in (implicit, explicit):
        json.dumps(row)
        # 17 nodes x 12 coordinates minus the 3 of the eliminated pin.
        assert row["n_dofs"] == 201 and row["t_end"] == 0.05 and row["t_s"] > 0
    assert implicit.keys() == explicit.keys()
    assert (implicit["loop"], explicit["loop"]) == ("compiled", "python")
    assert implicit["dt"] == 4e-3 and implicit["tolerance"] == 1e-10
    # One factorization per Newton iteration and one for the start accelerations.
    assert implicit["factorizations"] == implicit["newton_iterations"] + 1
    # 13 steps of the smooth start of the fall (the tip drops 1.2 cm): the tip error against
    # the DOP853 reference is the O(h^2) error of the step, the energy error the Newton
    # tolerance's; the explicit run has no Newton iterations and one Cholesky factorization.
    assert implicit["tip_error"] < 1e-7 and implicit["energy_error"] < 1e-12
    assert explicit["newton_iterations"] == 0 and explicit["factorizations"] == 1
    assert explicit["tolerance"] == 1e-6 and explicit["tip_error"] < 1e-7


def test_band_benchmark_rows(monkeypatch, capsys):
    import bench_banded
    monkeypatch.setattr(sys, "argv", ["bench_banded.py", "--quick"])
    threads = get_blas_threads()
    try:
        bench_banded.main()  # it sets one BLAS thread
    finally:
        set_blas_threads(threads)
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert rows and all(row["ours_cholesky_us"] > 0 and row["scipy_splu_us"] > 0 for row in rows)
    for row in rows:
        assert row["scipy_splu_over_ours_cholesky"] == pytest.approx(
            row["scipy_splu_us"] / row["ours_cholesky_us"], rel=1e-12)
        # well-conditioned SPD bands (measured 3e-16 to 6e-16 between the solvers' solutions):
        # backward-stable solves differ by a few n eps at most
        assert row["max_solution_difference"] < 1e-12


def test_multipliers_benchmark_rows():
    import bench_multipliers
    rows = bench_multipliers.rows(2, eliminate=False, repeats=1)
    assert [row["loop"] for row in rows] == ["compiled", "python"]
    compiled, python = rows
    # two boxes (24 coordinates), all kept: 2 x 6 orthonormality rows and 2 x 6 revolute rows,
    # of which one per joint duplicates the orthonormality of the axis and is dropped
    assert compiled["n_dofs"] == 24 and compiled["multipliers"] == 22
    assert compiled["newton_iterations"] == python["newton_iterations"]
    assert compiled["ratio_to_python"] == pytest.approx(compiled["t_s"] / python["t_s"])
    # the loops agree to round-off (tests/test_compiled_multipliers.py)
    assert compiled["max_q_difference"] < 1e-12
