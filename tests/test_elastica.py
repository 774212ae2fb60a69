"""Reference solutions of the tip-loaded cantilever (ancf_fem.elastica)."""

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.elastica import ElasticaSolution, elastica_tip_load

CSV_PATH = Path(__file__).parent / "data" / "elastica_tip_load.csv"


def _csv_rows():
    """Rows (k, u/L, v/L, theta_tip) as strings, comment line skipped."""
    with CSV_PATH.open() as fh:
        lines = [line for line in fh if not line.startswith("#")]
    rows = list(csv.reader(lines))
    assert rows[0] == ["k", "u_over_L_horizontal_shortening",
                       "v_over_L_vertical", "theta_tip_rad"]
    return rows[1:]


@pytest.mark.parametrize("row", _csv_rows(), ids=lambda row: f"k={row[0]}")
def test_inextensible_reproduces_csv(row):
    # Each value is rounded to its printed decimals (9 in this file): the
    # rounding error is at most half a unit of the last place, and the
    # solver is accurate to ~1e-13, so one unit of the last place bounds
    # the deviation with a 2x margin.
    sol = elastica_tip_load(float(row[0]))
    for text, value in zip(row[1:], (sol.tip_shortening, sol.tip_deflection,
                                     sol.tip_rotation)):
        decimals = len(text.split(".")[1])
        assert decimals == 9
        assert abs(value - float(text)) <= 10.0 ** -decimals


def test_small_load_matches_linear_theory():
    # v/L = k/3, theta_tip = k/2, u/L = k^2/15 (second order) for k -> 0.
    k = 1e-4
    sol = elastica_tip_load(k)
    assert sol.tip_deflection == pytest.approx(k / 3, rel=1e-7)
    assert sol.tip_rotation == pytest.approx(k / 2, rel=1e-7)
    assert sol.tip_shortening == pytest.approx(k**2 / 15, rel=1e-4)


# Benchmark: L = 2, EA = 2.07e9, EI = 1.725e6, P = 1.29375e6 N (k = 3).
L, EA, EI, P = 2.0, 2.07e9, 1.725e6, 1.29375e6


def test_extensible_benchmark():
    # Reference printed with 12 decimals (rounding <= 5e-13 m); the solver
    # error is ~1e-13 m, so 1e-11 m leaves a wide margin.
    sol = elastica_tip_load(P * L**2 / EI, axial_stiffness=EA * L**2 / EI)
    ux, uy = -L * sol.tip_shortening, -L * sol.tip_deflection
    assert abs(ux - (-0.508537304326)) <= 1e-11
    assert abs(uy - (-1.207239854549)) <= 1e-11

    inextensible = elastica_tip_load(P * L**2 / EI)
    assert -L * inextensible.tip_shortening == pytest.approx(-0.508840,
                                                             abs=5e-7)
    assert -L * inextensible.tip_deflection == pytest.approx(-1.206507,
                                                             abs=5e-7)


def test_extensible_tends_to_inextensible_like_one_over_stiffness():
    k = 3.0
    limit = elastica_tip_load(k)

    def distance(axial_stiffness):
        sol = elastica_tip_load(k, axial_stiffness=axial_stiffness)
        return math.hypot(sol.tip_shortening - limit.tip_shortening,
                          sol.tip_deflection - limit.tip_deflection)

    a1, a2 = 1e3, 1e4
    d1, d2 = distance(a1), distance(a2)
    rate = math.log(d1 / d2) / math.log(a2 / a1)
    assert rate == pytest.approx(1.0, abs=0.01)


@pytest.mark.parametrize("k, axial_stiffness", [(3.0, None), (20.0, None),
                                                (3.0, 50.0)])
def test_shape_is_consistent(k, axial_stiffness):
    n = 2001
    sol = elastica_tip_load(k, axial_stiffness=axial_stiffness, n_points=n)
    assert isinstance(sol, ElasticaSolution)
    for arr in (sol.s, sol.x, sol.y, sol.theta):
        assert arr.shape == (n,)
        assert not arr.flags.writeable
    np.testing.assert_array_equal(sol.s, np.linspace(0.0, 1.0, n))
    assert (sol.x[0], sol.y[0], sol.theta[0]) == (0.0, 0.0, 0.0)
    assert sol.x[-1] == pytest.approx(1.0 - sol.tip_shortening, abs=1e-15)
    assert sol.y[-1] == -sol.tip_deflection
    assert sol.theta[-1] == sol.tip_rotation
    # Physical branch: theta rises monotonically, below pi/2.
    assert np.all(np.diff(sol.theta) > 0) and sol.tip_rotation < math.pi / 2

    # r' = (1 + eps)(cos theta, -sin theta), eps = (k/a) sin theta, checked
    # by central differences (error ~ h^2 |r'''| / 6, about 1e-6 here).
    h = sol.s[1] - sol.s[0]
    eps = 0.0 if axial_stiffness is None else k / axial_stiffness
    stretch = 1.0 + eps * np.sin(sol.theta[1:-1])
    dx = (sol.x[2:] - sol.x[:-2]) / (2 * h)
    dy = (sol.y[2:] - sol.y[:-2]) / (2 * h)
    np.testing.assert_allclose(dx, stretch * np.cos(sol.theta[1:-1]),
                               rtol=0, atol=2e-5)
    np.testing.assert_allclose(dy, -stretch * np.sin(sol.theta[1:-1]),
                               rtol=0, atol=2e-5)


def test_solution_is_frozen():
    sol = elastica_tip_load(1.0, n_points=2)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sol.k = 2.0


@pytest.mark.parametrize("name, kwargs", [
    ("k", {"k": 0.0}), ("k", {"k": -1.0}), ("k", {"k": math.nan}),
    ("k", {"k": math.inf}), ("k", {"k": "3"}), ("k", {"k": True}),
    ("k", {"k": None}),
    ("axial_stiffness", {"k": 1.0, "axial_stiffness": 0.0}),
    ("axial_stiffness", {"k": 1.0, "axial_stiffness": -5.0}),
    ("axial_stiffness", {"k": 1.0, "axial_stiffness": math.inf}),
    ("axial_stiffness", {"k": 1.0, "axial_stiffness": "big"}),
    ("n_points", {"k": 1.0, "n_points": 1}),
    ("n_points", {"k": 1.0, "n_points": 10.0}),
    ("n_points", {"k": 1.0, "n_points": True}),
])
def test_bad_input_raises(name, kwargs):
    with pytest.raises(ValueError, match=rf"^{name}: expected .*, got "):
        elastica_tip_load(**kwargs)


def test_ill_conditioned_case_raises_instead_of_answering():
    # theta'(1) ~ exp(sqrt(k)) dtheta'(0): at k = 800 forward shooting
    # cannot drive it to zero in double precision.
    with pytest.raises(RuntimeError, match="did not converge"):
        elastica_tip_load(800.0)
