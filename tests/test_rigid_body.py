"""The rigid body as an ANCF reference node (Shabana (2023), sec. 5.10): mass, energy, momentum, constraints."""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.sparse import issparse

from ancf_fem.model.system.nonlinear_constraints import QuadraticConstraint
from ancf_fem.model.bodies.rigid_body import RigidBody

RNG_SEED = 20240611
# Every check below is exact algebra evaluated in double precision on O(1) data: the
# errors are round-off, ~1e-15; 1e-12 leaves three orders of margin.
TOL = 1e-12


def skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def rotation(rng):
    return expm(skew(rng.normal(size=3)))


def box(a, b, c, rho, Q=np.eye(3)):
    """Mass, centre and inertia about the centre of a box with edges Q [a, b, c] from a corner."""
    m = rho * a * b * c
    centre = Q @ np.array([a, b, c]) / 2
    I_box = m / 12 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    return m, centre, Q @ I_box @ Q.T


def coordinates(r, A):
    return np.concatenate([r, A.T.ravel()])


@pytest.fixture
def rng():
    return np.random.default_rng(RNG_SEED)


@pytest.fixture
def body(rng):
    m, c, I_C = box(0.3, 0.5, 0.7, 1200.0, rotation(rng))
    return RigidBody(m, I_C, centre_of_mass=c, position=rng.normal(size=3),
                     orientation=rotation(rng))


def rigid_motion(body, rng, t=0.7):
    """e, edot, eddot at time t of r = r0 + v t + acc t^2 / 2, A = exp(t W) A0, and omega, v."""
    r0, A0 = body.e0[:3], body.orientation(body.e0)
    v, acc, omega = rng.normal(size=(3, 3))
    W = skew(omega)
    A = expm(t * W) @ A0
    e = coordinates(r0 + v * t + acc * t**2 / 2, A)
    edot = coordinates(v + acc * t, W @ A)
    eddot = coordinates(acc, W @ W @ A)
    return e, edot, eddot, omega, v + acc * t


@pytest.mark.parametrize("aligned", [True, False])
def test_box_mass_matrix_against_quadrature(rng, aligned):
    a, b, c, rho = 0.3, 0.5, 0.7, 1200.0
    Q = np.eye(3) if aligned else rotation(rng)
    m, centre, I_C = box(a, b, c, rho, Q)
    M = RigidBody(m, I_C, centre_of_mass=centre, orientation=rotation(rng)).mass_matrix()
    # A 3-point Gauss rule per direction is exact for the quadratic integrand S^T S;
    # the body coordinates of the box point s in [0,a]x[0,b]x[0,c] are u = Q s.
    x, w = np.polynomial.legendre.leggauss(3)
    reference = np.zeros((12, 12))
    for (xi, wi) in zip(x, w):
        for (xj, wj) in zip(x, w):
            for (xk, wk) in zip(x, w):
                s = np.array([a, b, c]) * (1 + np.array([xi, xj, xk])) / 2
                S = RigidBody(1.0, np.eye(3)).point_matrix(Q @ s)
                reference += rho * wi * wj * wk * a * b * c / 8 * S.T @ S
    assert issparse(M) and M.shape == (12, 12)
    M = M.toarray()
    assert np.abs(M - reference).max() <= TOL * np.abs(reference).max()
    assert M[0, 0] == pytest.approx(m, rel=TOL)
    assert np.array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0


def test_mass_matrix_is_cached(body):
    assert body.mass_matrix() is body.mass_matrix()


def test_kinetic_energy_of_rigid_motion(body, rng):
    e, edot, _, omega, v = rigid_motion(body, rng)
    A = body.orientation(e)
    v_c = v + np.cross(omega, A @ body.centre_of_mass)
    I_space = A @ body.inertia @ A.T
    expected = body.mass * v_c @ v_c / 2 + omega @ I_space @ omega / 2
    assert body.kinetic_energy(edot) == pytest.approx(expected, rel=TOL)


@pytest.mark.parametrize("about", [(0.0, 0.0, 0.0), (0.4, -1.3, 2.2)])
def test_angular_momentum_of_rigid_motion(body, rng, about):
    e, edot, _, omega, v = rigid_motion(body, rng)
    A = body.orientation(e)
    x_c = body.position(e, body.centre_of_mass)
    v_c = v + np.cross(omega, A @ body.centre_of_mass)
    expected = A @ body.inertia @ A.T @ omega + body.mass * np.cross(x_c - about, v_c)
    L = body.angular_momentum(e, edot, about)
    assert np.abs(L - expected).max() <= TOL * np.abs(expected).max()


def test_orthonormality_order_offset_and_zero_on_rotations(body, rng):
    constraint = body.orthonormality(offset=24)
    assert isinstance(constraint, QuadraticConstraint)
    assert constraint.name == "orthonormality" and constraint.n_equations == 6
    assert np.array_equal(constraint.indices, 24 + np.arange(12))
    assert np.abs(constraint.residual(body.e0, 0.0)).max() <= TOL
    for _ in range(5):
        e = coordinates(rng.normal(size=3), rotation(rng))
        assert np.abs(constraint.residual(e, 0.0)).max() <= TOL
    # A non-orthonormal state shows the documented order (1,1),(2,2),(3,3),(1,2),(1,3),(2,3).
    x = rng.normal(size=12)
    a = x[3:].reshape(3, 3)
    expected = [a[0] @ a[0] - 1, a[1] @ a[1] - 1, a[2] @ a[2] - 1,
                a[0] @ a[1], a[0] @ a[2], a[1] @ a[2]]
    assert np.allclose(constraint.residual(x, 0.0), expected, rtol=0, atol=TOL)


def central(f, x, direction, h=1e-3):
    return (f(x + h * direction) - f(x - h * direction)) / (2 * h)


def test_orthonormality_derivatives_against_finite_differences(body, rng):
    # C is quadratic, so J, J^T lambda and J(x + s xdot) xdot are linear and central
    # differences have no truncation error: the error is round-off ~ eps |C| / h ~ 1e-13
    # at h = 1e-3, hence 1e-10.
    constraint = body.orthonormality()
    x, xdot, lam = rng.normal(size=12), rng.normal(size=12), rng.normal(size=6)
    identity = np.eye(12)
    J = constraint.jacobian(x, 0.0)
    fd_J = np.column_stack([central(lambda y: constraint.residual(y, 0.0), x, d) for d in identity])
    assert np.abs(J - fd_J).max() <= 1e-10
    fd_H = np.column_stack([central(lambda y: constraint.jacobian(y, 0.0).T @ lam, x, d)
                            for d in identity])
    assert np.abs(constraint.hessian(x, lam, 0.0) - fd_H).max() <= 1e-10
    fd_gamma = -central(lambda y: constraint.jacobian(y, 0.0) @ xdot, x, xdot)
    assert np.abs(constraint.gamma(x, xdot, 0.0) - fd_gamma).max() <= 1e-10


def test_rigid_motion_satisfies_velocity_and_acceleration_constraints(body, rng):
    constraint = body.orthonormality()
    e, edot, eddot, _, _ = rigid_motion(body, rng)
    J = constraint.jacobian(e, 0.0)
    assert np.abs(J @ edot).max() <= TOL
    assert np.abs(J @ eddot - constraint.gamma(e, edot, 0.0)).max() <= TOL


def test_point_matrix_position_and_point_force(body, rng):
    e = coordinates(rng.normal(size=3), rotation(rng))
    r, A = e[:3], body.orientation(e)
    u, force, de = rng.normal(size=3), rng.normal(size=3), rng.normal(size=12)
    S = body.point_matrix(u)
    assert S.shape == (3, 12)
    assert np.abs(S @ e - (r + A @ u)).max() <= TOL
    assert np.abs(body.position(e, u) - (r + A @ u)).max() <= TOL
    assert np.array_equal(body.position(e), r)
    # Virtual work: F . delta r_P with delta r_P = delta r + delta A u.
    delta_r_P = de[:3] + de[3:].reshape(3, 3).T @ u
    assert body.point_force(u, force) @ de == pytest.approx(force @ delta_r_P, rel=TOL)


def test_gravity(body):
    g = np.array([0.0, -9.81, 1.5])
    expected = body.point_matrix(body.centre_of_mass).T @ (body.mass * g)
    assert np.abs(body.gravity(g) - expected).max() <= TOL * np.abs(expected).max()
    # int rho S^T g dV = M [g, 0, 0, 0], since S(u) [g, 0, 0, 0] = g everywhere.
    uniform = body.mass_matrix() @ np.concatenate([g, np.zeros(9)])
    assert np.abs(body.gravity(g) - uniform).max() <= TOL * np.abs(uniform).max()


def test_rigid_body_modes(body, rng):
    e = coordinates(rng.normal(size=3), rotation(rng))
    modes = body.rigid_body_modes(e)
    assert modes.shape == (12, 6)
    assert np.array_equal(body.rigid_body_modes(), body.rigid_body_modes(body.e0))
    assert np.array_equal(modes[:3, :3], np.eye(3)) and not modes[3:, :3].any()
    # Rigid motions keep a_i . a_j to first order.
    assert np.abs(body.orthonormality().jacobian(e, 0.0) @ modes).max() <= TOL
    # Rotating the whole state by exp(s W_k) about the origin: central differences with
    # s = 1e-5, truncation s^2 |W^3 v| / 6 ~ 4e-11 (|v| ~ 2), round-off eps |v| / s ~ 4e-11.
    for k, axis in enumerate(np.eye(3)):
        def rotated(s):
            R = expm(s * skew(axis))
            return (e.reshape(4, 3) @ R.T).ravel()
        fd = (rotated(1e-5) - rotated(-1e-5)) / 2e-5
        assert np.abs(modes[:, 3 + k] - fd).max() <= 1e-9


def test_no_strain_energy(body):
    f, K = body.internal_force_and_tangent(body.e0)
    assert f.shape == (12,) and not f.any()
    assert issparse(K) and K.shape == (12, 12) and K.nnz == 0
    assert body.strain_energy(body.e0) == 0.0


def test_inputs_are_copied_and_e0_read_only():
    A = expm(skew([0.1, 0.2, 0.3]))
    position = np.array([1.0, 2.0, 3.0])
    body = RigidBody(1.0, np.eye(3), position=position, orientation=A)
    expected = coordinates(position, A)
    position[0], A[0, 0] = 99.0, 99.0
    assert np.array_equal(body.e0, expected)
    for array in (body.e0, body.inertia, body.centre_of_mass):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 5.0


@pytest.mark.parametrize("kwargs, error, name", [
    ({"mass": 0.0}, ValueError, "mass"),
    ({"mass": "1"}, TypeError, "mass"),
    ({"inertia": [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}, ValueError, "inertia"),
    ({"inertia": np.diag([0.0, 1.0, 1.0])}, ValueError, "inertia"),  # a rod: M singular
    ({"inertia": np.diag([1.0, 1.0, 3.0])}, ValueError, "inertia"),  # 1 + 1 < 3
    ({"inertia": np.zeros((3, 3))}, ValueError, "inertia"),  # a point mass
    ({"inertia": np.diag([-1.0, 1.0, 1.0])}, ValueError, "inertia"),
    ({"inertia": "heavy"}, TypeError, "inertia"),
    ({"orientation": np.diag([1.0, 1.0, 1.1])}, ValueError, "orientation"),
    ({"orientation": np.diag([1.0, 1.0, -1.0])}, ValueError, "orientation"),
    ({"centre_of_mass": (0.0, 1.0)}, ValueError, "centre_of_mass"),
    ({"position": (0.0, np.nan, 1.0)}, ValueError, "position"),
])
def test_bad_input(kwargs, error, name):
    arguments = {"mass": 1.0, "inertia": np.diag([1.0, 2.0, 2.5])} | kwargs
    with pytest.raises(error, match=f"^{name}: expected"):
        RigidBody(**arguments)


@pytest.mark.parametrize("centre_of_mass", [(0.0, 0.0, 0.0), (0.0, 0.0, 0.5)])
def test_plate_is_refused_wherever_the_reference_point(centre_of_mass):
    # A plate in the body x-y plane (I3 = I1 + I2): N = [1, u] of its points spans only
    # 3 of 4 dimensions, so M is singular even off the plane, where J = int rho u u^T
    # = diag(2, 1, 0.25) is positive definite: the check must be on I_C, not on J.
    with pytest.raises(ValueError, match="^inertia: expected .*plate, rod or point mass"):
        RigidBody(1.0, np.diag([1.0, 2.0, 3.0]), centre_of_mass=centre_of_mass)


def test_bad_input_of_methods(body):
    with pytest.raises(ValueError, match="^e: expected"):
        body.position(np.zeros(11))
    with pytest.raises(ValueError, match="^offset: expected"):
        body.orthonormality(offset=-1)
    with pytest.raises(ValueError, match="^u: expected"):
        body.point_matrix((1.0, 2.0))
