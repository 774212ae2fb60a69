"""Linear buckling (ancf_fem.solvers.buckling): Euler's column in its four classical end conditions
with 3243 beams, the double eigenvalue of a square section, the path, estimates about prestressed
states, and the errors."""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.solvers.buckling import linear_buckling

LENGTH, SIDE = 1.0, 0.01  # L/h = 100
MATERIAL = Material(E=2.1e11, nu=0.3, rho=7800.0)
EI = MATERIAL.E * SIDE**4 / 12
#: Offsets in a 3243 node's 12 coordinates [r, r_x1, r_x2, r_x3] (beam along x).
PIN = [0, 1, 2]  # the position
SLIDE = [1, 2]  # the position across the axis
TWIST = [8]  # z of r_x2: the rotation about the axis
ROTATION = [6, 8, 9, 10]  # x, z of r_x2 and x, y of r_x3: the section's rotation (not its stretch)
#: (fixed offsets at x = 0, at x = L, effective length / L).
CASES = {"clamped-free": (PIN + ROTATION, [], 2.0),
         "pinned-pinned": (PIN + TWIST, SLIDE, 1.0),
         "clamped-clamped": (PIN + ROTATION, SLIDE + ROTATION, 0.5),
         "clamped-pinned": (PIN + ROTATION, SLIDE, np.pi / np.sqrt(20.190729))}


def column(n_elements, first, last):
    """(beam, free coordinates, f_ext): n elements, ends held as given, a unit end load along -x."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(SIDE, SIDE), MATERIAL)
    fixed = np.r_[np.array(first, dtype=int), beam.node_size * n_elements + np.array(last, dtype=int)]
    return (beam, np.setdiff1d(np.arange(beam.n_dofs), fixed),
            beam.point_force(LENGTH, (-1.0, 0.0, 0.0)))


@pytest.mark.parametrize("case", list(CASES))
def test_euler_columns_converge_at_second_order_to_their_own_limit(case):
    """P_cr / (pi^2 EI / (K L)^2) - 1 on 16, 32, 64 elements (measured pinned-pinned 4.83e-3,
    9.56e-4, -8.7e-6): the Richardson order is 2 (measured 2.00 to 2.02) and the limit is the
    model difference of the extensible, shear-deformable continuum, which scales as (h / K L)^2:
    measured -3.25 to -3.51 (h / K L)^2, against (pi^2 / 12)(E / G + 1) = 2.96 of shear (k = 1)
    and axial shortening alone. Bounds: the order within 0.1 of 2, the coefficient in
    [-3.8, -2.8]. The square section buckles alike in both planes: the first two factors agree to
    round-off (1e-9)."""
    first, last, factor = CASES[case]
    euler = np.pi**2 * EI / (factor * LENGTH) ** 2
    errors = []
    for n in (16, 32, 64):
        beam, free, f = column(n, first, last)
        result = linear_buckling(beam, 2, free=free, f_ext=f)
        assert result.load_factors[1] == pytest.approx(result.load_factors[0], rel=1e-9)
        errors.append(result.load_factors[0] / euler - 1)
    ratio = (errors[0] - errors[1]) / (errors[1] - errors[2])
    assert abs(np.log2(ratio) - 2) < 0.1, errors
    limit = errors[2] - (errors[1] - errors[2]) / (ratio - 1)
    assert -3.8 < limit / (SIDE / (factor * LENGTH)) ** 2 < -2.8, limit


def test_the_path_and_the_modes():
    """dx solves K0 dx = f_ext on the free coordinates (the cantilever's tip shortens by L / EA per
    unit load, to the 3243's Poisson coupling: 1 %); the modes vanish on the fixed coordinates and
    have unit maximum; the first mode bends the cantilever (its tip moves across the axis)."""
    beam, free, f = column(8, *CASES["clamped-free"][:2])
    result = linear_buckling(beam, 1, free=free, f_ext=f)
    tip = beam.node_size * 8
    assert result.path[tip] == pytest.approx(-LENGTH / (MATERIAL.E * SIDE**2), rel=1e-2)
    fixed = np.setdiff1d(np.arange(beam.n_dofs), free)
    np.testing.assert_array_equal(result.modes[fixed], 0.0)
    assert np.abs(result.modes).max() == pytest.approx(1.0)
    assert np.hypot(*result.modes[tip + 1:tip + 3, 0]) > 0.5
    assert result.seconds > 0


def test_about_states_on_the_path_the_estimate_converges_quadratically():
    """Linearized about the static solutions at 0.5, 0.9 and 0.99 of the start's critical load
    (pinned-pinned, 16 elements), the estimates approach the nonlinear path's critical load: the
    first-order estimate errs by O(d^2) in the remaining increment d, so its changes from 0.5 to
    0.9 and from 0.9 to 0.99 are in the ratio 0.24 / 0.0099 = 24 (measured 24.3; bound 20 to 30).
    The prebuckling shortening lowers the critical load by 3.7e-5 (measured; of the order of
    P / EA = 8.2e-5), bound 1e-4."""
    from ancf_fem.solvers.static import solve_static
    beam, free, f = column(16, *CASES["pinned-pinned"][:2])
    start = linear_buckling(beam, 1, free=free, f_ext=f).load_factors[0]
    estimates = []
    for fraction in (0.5, 0.9, 0.99):
        state = solve_static(beam, free=free, f_ext=fraction * start * f)
        estimates.append(linear_buckling(beam, 1, e_start=state.e, free=free, f_ext=f,
                                         load_factor=fraction * start).load_factors[0])
    assert 20 < (estimates[0] - estimates[1]) / (estimates[1] - estimates[2]) < 30, estimates
    assert 0 < 1 - estimates[2] / start < 1e-4
    with pytest.raises(ValueError, match="e_start: expected an equilibrium at load_factor 0"):
        linear_buckling(beam, 1, e_start=state.e, free=free, f_ext=f)


def test_errors_name_the_argument():
    beam, free, f = column(4, *CASES["clamped-free"][:2])
    stretch = beam.node_size * 4 + np.array([0, 3, 4, 5])  # the tip's x and its r_x1 alone
    with pytest.raises(ValueError, match="n_modes: the load has 0 positive critical load factors"):
        linear_buckling(beam, 1, free=stretch, f_ext=-f)  # pulled: it stiffens, nothing buckles
    with pytest.raises(ValueError, match="f_ext: expected a load on the free coordinates"):
        linear_buckling(beam, 1, free=free, f_ext=np.zeros(beam.n_dofs))
    with pytest.raises(ValueError, match="n_modes: expected an integer <"):
        linear_buckling(beam, free.size, free=free, f_ext=f)
    with pytest.raises(ValueError, match="step_fraction: expected"):
        linear_buckling(beam, 1, free=free, f_ext=f, step_fraction=0.0)
    unsupported = np.arange(beam.n_dofs)
    with pytest.raises(ValueError, match="model: expected a stable start"):
        linear_buckling(beam, 1, free=unsupported, f_ext=f)
