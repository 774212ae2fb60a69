"""Inverse dynamics (Shabana (2023), sec. 5.11): actuation forces -C_sq^T lambda_s and their round trip."""

import sys
from pathlib import Path

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.model.system.supports import clamp
from ancf_fem.model.system.inverse_dynamics import TabulatedLoad, actuation_forces
from ancf_fem.solvers import Scheme, integrate

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))

LENGTH = 1.0
TRAVEL, FREQUENCY = 0.1, 4.0  # root drive x(t) = TRAVEL (1 - cos(FREQUENCY t)): at rest at t = 0
H, N_STEPS, TOL = 0.01, 30, 1e-10
GRAVITY = (0.0, -9.81, 0.0)
#: Out-of-plane coordinates of a node (r.z, r_x1.z, r_x2.z, r_x3.x, r_x3.y): a vertical guide.
PLANE_DOFS = np.array([2, 5, 8, 9, 10])


def root_drive(t):
    """(x, x', x'') of the 12 root coordinates: the position moves along x, the gradients stay."""
    x, v, a = (np.zeros(12) for _ in range(3))
    x[3:] = np.eye(3).ravel()
    x[0] = TRAVEL * (1 - np.cos(FREQUENCY * t))
    v[0] = TRAVEL * FREQUENCY * np.sin(FREQUENCY * t)
    a[0] = TRAVEL * FREQUENCY**2 * np.cos(FREQUENCY * t)
    return x, v, a


def model(driven=True, n_elements=2):
    """(beam, system): a soft beam in a vertical guide under gravity, its root driven (kept)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)),
                RectangularSection(0.02, 0.02), Material(E=1e8, nu=0.0, rho=1000.0))
    system = System(gravity=GRAVITY)
    system.add(beam)
    system.fix(beam, (12 * np.arange(beam.n_nodes)[:, None] + PLANE_DOFS).ravel(), name="guide")
    if driven:
        system.prescribe(beam, clamp(beam, 0), root_drive, name="root", eliminate=False)
    return beam, system


def run(reduced, h=H, n_steps=N_STEPS, store_every=1):
    result = integrate(reduced, *reduced.initial_state(), n_steps * h, h,
                       scheme=Scheme.generalized_alpha(0.8), tol=TOL, store_every=store_every,
                       progress=False)
    assert result.success
    return result


@pytest.fixture(scope="module")
def inverse():
    beam, system = model()
    reduced = system.reduce()
    return beam, system, reduced, run(reduced)


def forward(forces, times, h=H, n_steps=N_STEPS):
    """The guided beam under gravity without the drive, loaded by the tabulated forces.

    Returns the result and the coordinates e of its stored states.
    """
    _, system = model(driven=False)
    system.add_load(TabulatedLoad(times, forces))
    reduced = system.reduce()
    result = run(reduced, h, n_steps)
    return result, coordinates(reduced, result)


def coordinates(reduced, result):
    """The coordinates e (n_stored, N) of the stored states."""
    return np.array([reduced.coordinates(q, t) for t, q in zip(result.t, result.q)])


def test_actuation_force_is_minus_A_transpose_lambda(inverse):
    beam, system, reduced, result = inverse
    forces = actuation_forces(reduced, result, "root")
    assert forces.shape == (N_STEPS + 1, system.n_coordinates)
    # The guide holds the root's five out-of-plane coordinates: those rows of the drive are
    # dropped as trivial, and the drive acts on the seven other coordinates of node 0 only
    # (on r, r_x1 and r_x2 in the plane; the thickness r_x3.z needs no force with nu = 0).
    dropped = [row for name, row, why in reduced.report["dropped_rows"] if name == "root"]
    assert sorted(dropped) == sorted(PLANE_DOFS.tolist())
    kept = np.setdiff1d(clamp(beam, 0), PLANE_DOFS)
    in_plane = np.array([0, 1, 3, 4, 6, 7])  # r.x, r.y, r_x1.x, r_x1.y, r_x2.x, r_x2.y
    assert np.array_equal(np.flatnonzero(np.abs(forces).max(axis=0)), in_plane)
    # The drive is the only constraint with multipliers: Q_a[kept] = -lambda (A = identity rows).
    np.testing.assert_array_equal(forces[:, kept], -result.multipliers)
    # Sign (Shabana (2023), eq. 11): the inverse states satisfy M e'' + f_int - f_ext - Q_a = 0 in the free
    # coordinates of the guided beam without the drive, to the Newton tolerance.
    _, free_system = model(driven=False)
    T = free_system.reduce().T
    M = system.mass_matrix()
    for t, e, a, force in zip(result.t, coordinates(reduced, result), result.a, forces):
        residual = M @ (reduced.T @ a) + system.internal_force_and_tangent(e)[0] \
            - system.external_force(t) - force
        assert np.abs(T.T @ residual).max() < 1e-9 * np.abs(force).max()


def test_round_trip_reproduces_the_motion_to_the_newton_tolerance(inverse):
    beam, system, reduced, result = inverse
    e_inverse = coordinates(reduced, result)
    forces = actuation_forces(reduced, result, "root")
    forward_result, e_forward = forward(forces, result.t)
    np.testing.assert_array_equal(forward_result.t, result.t)  # the same step times
    error = np.abs(e_forward - e_inverse).max() / LENGTH
    # Each Newton solve stops after an increment below tol max|q| (max|q| = L here), so each
    # run is within tol L of its step's solution, and both solve the same step equations
    # (the loads are evaluated at the tabulated t_{n+1}). A position error delta carries the
    # velocity error gamma delta / (beta h) (Newmark), which the free rigid-body modes turn
    # into drift: N steps give at most 2 tol L (N + gamma N (N - 1) / (2 beta)) = 1.8e-7 L.
    # Newton's last step converges quadratically: measured 1.4e-14 L, below tol L itself.
    scheme = Scheme.generalized_alpha(0.8)
    bound = 2 * TOL * (N_STEPS + scheme.gamma * N_STEPS * (N_STEPS - 1) / (2 * scheme.beta))
    assert error < TOL < bound
    # It tracks the drive: |A e - b(t)| at the same level.
    drive = np.array([root_drive(t)[0] for t in result.t])
    assert np.abs(e_forward[:, clamp(beam, 0)] - drive).max() < TOL * LENGTH
    # On another step grid the forward run solves other discrete equations (the load is
    # interpolated between the tabulated times, and the time discretization differs): with
    # h / 2 it misses the inverse motion by 2.4e-3 L.
    _, e_half = forward(forces, result.t, H / 2, 2 * N_STEPS)
    assert np.abs(e_half[::2] - e_inverse).max() > 1e-4 * LENGTH


def test_tabulated_load_is_exact_at_the_times_and_linear_between():
    times = np.array([0.0, 0.1, 0.3, 0.35])
    values = np.random.default_rng(0).normal(size=(4, 5))
    load = TabulatedLoad(times, values)
    for t, value in zip(times, values):
        assert np.array_equal(load(t), value)
    np.testing.assert_allclose(load(0.2), (values[1] + values[2]) / 2, rtol=1e-14)
    np.testing.assert_allclose(load(0.3375), (values[2] + 3 * values[3]) / 4, rtol=1e-13)
    load(0.1)[:] = 0.0  # a copy: the table stays
    assert np.array_equal(load(0.1), values[1])
    for t in (-1e-12, 0.35 + 1e-12):
        with pytest.raises(ValueError, match=r"t: expected a time in the tabulated range"):
            load(t)
    with pytest.raises(ValueError, match="times: expected strictly increasing"):
        TabulatedLoad([0.0, 0.2, 0.2], np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"values: expected a finite array of shape \(2, N\)"):
        TabulatedLoad([0.0, 1.0], np.zeros((3, 2)))
    with pytest.raises(ValueError, match="times: expected a 1D array of at least 2"):
        TabulatedLoad([0.0], np.zeros((1, 2)))


def test_actuation_forces_refuse_wrong_input(inverse):
    _, _, reduced, result = inverse
    with pytest.raises(ValueError, match=r"name: expected .* one of \['root'\], got 'drive'"):
        actuation_forces(reduced, result, "drive")
    with pytest.raises(ValueError, match="'guide', which was eliminated .* eliminate=False"):
        actuation_forces(reduced, result, "guide")
    with pytest.raises(ValueError, match="result: expected every step stored .* store_every=1"):
        actuation_forces(reduced, run(reduced, n_steps=4, store_every=2), "root")
    _, other = model(driven=False)
    with pytest.raises(ValueError, match="result: expected a run of this system"):
        actuation_forces(reduced, run(other.reduce(), n_steps=2), "root")
    beam, roped = model()
    roped.distance((beam, 1), (beam, 2), name="rope")
    roped_reduced = roped.reduce()
    with pytest.raises(ValueError, match="got 'rope' .*nonlinear constraint"):
        actuation_forces(roped_reduced, run(roped_reduced, n_steps=2), "rope")


def test_inverse_dynamics_demo_quick(tmp_path):
    import inverse_dynamics
    out = inverse_dynamics.main(quick=True, output_dir=tmp_path)
    # The forward run on the table reproduces the inverse motion to below the Newton tolerance
    # tol L (the worst-case bound of the module docstring is 7.1e-7 L); measured 1.6e-14 L.
    assert out["round_trip_error"] < inverse_dynamics.TOL < out["round_trip_bound"]
    assert (tmp_path / "inverse_dynamics.png").stat().st_size > 0
