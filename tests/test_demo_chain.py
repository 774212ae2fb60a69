"""The chain demo (demos/chain.py) runs in quick mode: joints eliminated and kept agree."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))

#: Default relative Newton tolerance of :func:`ancf_fem.solvers.integrate`.
NEWTON_TOL = 1e-10


def test_chain_demo_quick(tmp_path):
    import chain
    out = chain.main(quick=True, output_dir=tmp_path)
    n_links = out["n_links"]
    nodes = n_links * (chain.ELEMENTS_PER_LINK + 1)
    length = n_links * chain.LINK_LENGTH
    eliminated, multipliers = out["eliminated"], out["multipliers"]
    # 12 coordinates per node; n_links revolute joints (the hinge and n_links - 1 pins) of six
    # rows each (Shabana (2023), eq. 9): eliminated, or kept as multiplier rows.
    assert eliminated["coordinates"] == multipliers["coordinates"] == 12 * nodes
    assert (eliminated["independent_coordinates"], eliminated["multiplier_rows"]) == (
        12 * nodes - 6 * n_links, 0)
    assert (multipliers["independent_coordinates"], multipliers["multiplier_rows"]) == (
        12 * nodes, 6 * n_links)
    # Both runs solve the same discrete equations; each step is converged to NEWTON_TOL relative
    # to max |q| (~ the chain length), so over n steps they can drift apart by about n tol
    # (4e-9 relative here; measured 2e-15: Newton converges quadratically far below it).
    assert eliminated["steps"] == multipliers["steps"] == 40
    assert out["relative_difference"] < eliminated["steps"] * NEWTON_TOL
    # Eliminated joints hold exactly (the dependent coordinates are copies); kept ones to the
    # Newton tolerance on C = 0.
    assert eliminated["joint_gap"] < 1e-14 * length
    assert multipliers["joint_gap"] < NEWTON_TOL * length
    # The swing (period ~ 1 s) is resolved, so rho_inf = 0.8 dissipates almost nothing of the
    # energy released (measured 5e-6 of m g L / 2 after 0.1 s).
    assert eliminated["energy_error"] < 1e-4
    # A planar swing: the tip falls and stays at z = 0 to round-off.
    assert out["tip"][-1, 1] < 0 and abs(out["tip"][:, 2]).max() < 1e-12
    assert (tmp_path / "chain.png").stat().st_size > 0
