"""The assembly benchmark runs and reports consistent JSON-ready rows."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_assembly  # noqa: E402


def test_assembly_benchmark_row():
    row = bench_assembly.run(10, stock=True)
    json.dumps(row)
    assert row["n_elements"] == 10 and row["n_dofs"] == 11 * 12
    assert row["quadrature_points"] == 45
    assert row["speedup"] == row["t_stock_s"] / row["t_fast_s"]
    # Fast and stock tangents agree to round-off.
    assert row["relative_difference"] < 1e-12
    assert bench_assembly.run(10, stock=False)["t_stock_s"] is None
