"""bench_dynamics --newton: full and modified Newton rows on a Hex2 cantilever."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_dynamics  # noqa: E402


def test_solid_newton_rows():
    full, modified = bench_dynamics.solid_newton_rows((4, 1, 1), 1, steps=3)
    for row in (full, modified):
        json.dumps(row)
    assert (full["newton"], modified["newton"]) == ("full", "modified")
    assert {full["loop"], modified["loop"]} == {"compiled"}  # a narrow band at 4 x 1 x 1
    assert full["compile_s"] >= 0 and modified["compile_s"] >= 0
    # One factorization per Newton iteration and one for the start accelerations; the
    # modified Newton keeps its factorization across iterations and steps.
    assert full["factorizations"] == full["newton_iterations"] + 1
    assert modified["factorizations"] < full["factorizations"]
    assert full["tip_error"] == 0.0 and full["ratio_to_full"] == 1.0
    # Both solve every step to the same tests (tol = 1e-10 of the coordinates' scale, L = 1 m):
    # the end states agree to that.
    assert modified["tip_error"] < 1e-9
