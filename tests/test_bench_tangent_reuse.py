"""The tangent-reuse benchmark counts factorizations truthfully and reaches the same state."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_tangent_reuse  # noqa: E402
from ancf_fem.studies.scenes.cantilever import build  # noqa: E402


def test_full_and_modified_newton_reach_the_same_state():
    body, free, load = build("ElementCableANCF2222", 4)
    full = bench_tangent_reuse.solve(body, free, load, 1, rho=0.0)
    modified = bench_tangent_reuse.solve(body, free, load, 1, rho=0.5)
    # Full Newton factorizes at every iteration; the modified one at fewer.
    assert full[1] == full[0]
    assert modified[1] < modified[0]
    # Both stop at |R| <= 1e-8 |f_ext| = 5.25e-6 N. The softest response is bending,
    # with the tip compliance L^3 / (3 EI) = 1.9e-3 m/N (EI = 175 N m^2, L = 1 m):
    # the two states differ by at most 1.9e-3 * 2 * 5.25e-6 = 2e-8 m.
    assert np.max(np.abs(full[2] - modified[2])) < 2e-8
