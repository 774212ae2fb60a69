"""Free-beam bending frequencies: the 3243 and a Hex2 solid converge to the same continuum answer."""

import pytest

from ancf_fem.studies.free_beam_modes import BETA_L, compare


def test_ancf_and_solid_agree_below_euler_bernoulli():
    """L/h = 20, nu = 0: measured f1 / f_EB 0.99971 and 0.99239 (3243, 8 and 32 elements) and
    0.99252 (Hex2 20 x 1 x 1); both converge to 0.9919, the shear and rotary inertia that
    Euler-Bernoulli leaves out. The 3243's O(h^2) error at 32 elements (5e-4) and the Hex2's
    (6e-4) bound their difference by 1.5e-3."""
    rows = {(row["model"], row["mesh"]): row for row in compare(quick=True)}
    ancf = rows[("ElementBeamANCF3243", 32)]["f1_over_euler_bernoulli"]
    hex2 = rows[("ElementVector(ElementHex2())", (20, 1))]["f1_over_euler_bernoulli"]
    assert ancf == pytest.approx(hex2, abs=1.5e-3)
    assert 0.99 < ancf < 0.995 and 0.99 < hex2 < 0.995
    coarse = rows[("ElementBeamANCF3243", 8)]["f1_over_euler_bernoulli"]
    assert coarse > ancf  # converges from above (a stiffer coarse mesh)
    # The second pair: Euler-Bernoulli 2.7565 times the first; the continuum 2.2 % lower.
    second = rows[("ElementBeamANCF3243", 32)]["f2_over_euler_bernoulli"]
    assert second == pytest.approx((BETA_L[1] / BETA_L[0]) ** 2 * 0.98, rel=5e-3)


def test_repeated_timings_give_the_same_frequencies_and_their_spread():
    once = compare(quick=True)
    twice = compare(quick=True, repeats=2)
    for a, b in zip(once, twice):
        assert (a["f1_hz"], a["f2_hz"]) == (b["f1_hz"], b["f2_hz"])  # the same computation
        assert a["repeats"] == 1 and b["repeats"] == 2 and b["spread_s"] >= 0
