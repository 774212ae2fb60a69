"""Point-level tests of the Kirchhoff-Love thin-plate energy (forms/thin_plate.py) on random jets.

A jet is y = (r_1, r_2, r_11, r_12, r_22) (15 numbers) of the current state with a reference jet
(R_1, R_2, R_11, R_12, R_22); no element is needed. References are curved (R_ab != 0) and their
parameters neither arc lengths nor orthogonal unless a test says otherwise. The last test checks
that the scikit-fem forms assemble consistently on a stock C1 plate basis (Bogner-Fox-Schmit).
"""

import numpy as np
import pytest
from skfem import CellBasis, ElementQuadBFS, ElementVector, MeshQuad, asm

from ancf_fem.forms import thin_plate as tp

H, YOUNG, NU = 0.05, 2.0, 0.3  # thickness, Young's modulus, Poisson ratio (O(1) units)
D = YOUNG * H**3 / (12 * (1 - NU**2))  # bending stiffness
C11 = YOUNG / (1 - NU**2)
LAW = (H, YOUNG, NU)
N_POINTS = 40


def random_rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    return Q if np.linalg.det(Q) > 0 else -Q


def jet_of(tangents, second):
    """Jet (..., 15) of tangents (..., 3, 2) [r_1 r_2] and second derivatives (..., 3, 2, 2)."""
    return np.concatenate([tangents[..., 0], tangents[..., 1], second[..., 0, 0], second[..., 0, 1],
                           second[..., 1, 1]], -1)


def skew_tangents(rng, n):
    """(t, Q): n in-plane parameter tangents t (n, 2, 2) (columns t_1, t_2 in the local frame of
    the plane, lengths 0.5-2, non-orthogonal) and n random rotations Q (n, 3, 3) placing the plane."""
    a = rng.uniform(0.5, 2.0, size=n)
    c = rng.uniform(0.5, 2.0, size=n)
    b = rng.uniform(-0.6, 0.6, size=n)
    t = np.zeros((n, 2, 2))
    t[:, 0, 0], t[:, 0, 1], t[:, 1, 1] = a, b, c
    return t, np.array([random_rotation(rng) for _ in range(n)])


def random_reference(rng, n=N_POINTS, curved=True):
    """Reference jets (n, 15): skew parameters on a rotated plane, R_ab random (curved) or 0."""
    t, Q = skew_tangents(rng, n)
    tangents = Q[:, :, :2] @ t
    second = 0.5 * rng.normal(size=(n, 3, 2, 2)) if curved else np.zeros((n, 3, 2, 2))
    second = 0.5 * (second + np.swapaxes(second, -1, -2))
    return jet_of(tangents, second)


def random_state(rng, reference, size=0.3):
    """A large deformation of ``reference``: rotated, then perturbed by ``size`` (relative)."""
    Q = np.array([random_rotation(rng) for _ in range(len(reference))])
    moved = np.einsum('nij,nkj->nki', Q, reference.reshape(-1, 5, 3)).reshape(-1, 15)
    return moved + size * rng.normal(size=moved.shape)


def central_difference(function, y, step):
    """d function / dy (..., out..., 15) by central differences in each of the 15 jet entries."""
    columns = []
    for j in range(15):
        dy = np.zeros(15)
        dy[j] = step
        columns.append((function(y + dy) - function(y - dy)) / (2 * step))
    return np.stack(columns, -1)


def relative(error, scale):
    """max over points of |error| / max |scale| of the point."""
    axes = tuple(range(1, error.ndim))
    return float(np.max(np.max(np.abs(error), axis=axes) / np.max(np.abs(scale), axis=axes)))


# 1. derivatives against central differences --------------------------------------------------------

def part(function, which):
    """The membrane (h) or bending (h^3) part of a point function f(y, Y, h, E, nu) = h f_m + h^3 f_b,
    per unit h or h^3, so that neither hides the other (at h = 0.05 the bending part of W is
    3e-4 of the membrane part, median over these states):

        f_b = (f(2 t) - 2 f(t)) / (6 t^3) with t = 10,   f_m = (8 f(t) - f(2 t)) / (6 t) with t = 0.1,

    t chosen so that the part sought dominates f and the cancellation costs little round-off."""
    def bending(y, reference):
        t = 10.0
        f_t, f_2t = (function(y, reference, h, YOUNG, NU) for h in (t, 2 * t))
        return (f_2t - 2 * f_t) / (6 * t**3)

    def membrane(y, reference):
        t = 0.1
        f_t, f_2t = (function(y, reference, h, YOUNG, NU) for h in (t, 2 * t))
        return (8 * f_t - f_2t) / (6 * t)
    return {"membrane": membrane, "bending": bending}[which]


# W is a smooth rational function of the jet (|r_1 x r_2| stays away from 0 on these states): the
# central difference with step s errs by s^2 |f'''| / 6 (truncation) plus eps |f| / s (round-off).
# Measured, worst of 40 points, relative to the point's largest entry: the error falls as s^2 from
# s = 1e-4 to 1e-5 (bending on the curved reference: 3.8e-6, 3.8e-8; one point has |f'''| / |f'|
# ~ 2e3), so truncation dominates there; at s = 1e-6 it is 2e-10 to 5e-10 (round-off reached).
# Asserted 1e-7 at s = 1e-6: a wrong term of the Hessian would show at O(1).
FD_STEP, FD_TOL = 1e-6, 1e-7
PARTS = pytest.mark.parametrize("which", ["membrane", "bending"])
REFERENCES = pytest.mark.parametrize("curved", [True, False], ids=["curved", "flat"])


@PARTS
@REFERENCES
def test_gradient_matches_central_differences_of_energy(which, curved):
    """Measured relative error: membrane 5e-10 (curved), 3e-10 (flat); bending 4e-10, 2e-10."""
    rng = np.random.default_rng(1)
    reference = random_reference(rng, curved=curved)
    y = random_state(rng, reference)
    g = part(tp.energy_gradient, which)(y, reference)
    fd = central_difference(lambda z: part(tp.energy_density, which)(z, reference), y, FD_STEP)
    assert relative(fd - g, g) < FD_TOL


@PARTS
@REFERENCES
def test_hessian_matches_central_differences_of_gradient(which, curved):
    """Measured relative error: membrane 2e-10 (curved), 2e-10 (flat); bending 3e-10, 3e-10."""
    rng = np.random.default_rng(2)
    reference = random_reference(rng, curved=curved)
    y = random_state(rng, reference)
    Hy = part(tp.energy_hessian, which)(y, reference)
    fd = central_difference(lambda z: part(tp.energy_gradient, which)(z, reference), y, FD_STEP)
    assert relative(fd - Hy, Hy) < FD_TOL


def test_full_hessian_matches_central_differences_at_the_working_thickness():
    """The sum at a plate's thickness, h = 0.05: measured 2e-10."""
    rng = np.random.default_rng(3)
    reference = random_reference(rng)
    y = random_state(rng, reference)
    Hy = tp.energy_hessian(y, reference, *LAW)
    fd = central_difference(lambda z: tp.energy_gradient(z, reference, *LAW), y, FD_STEP)
    assert relative(fd - Hy, Hy) < FD_TOL


# 2. rigid motions -----------------------------------------------------------------------------------

# A rigid motion r = Q R + c maps the jet to (Q R_1, Q R_2, Q R_11, Q R_12, Q R_22) (a translation c
# drops out of every derivative). eps and kappa are then round-off, ~1e-16 times the O(1) jet
# entries: W ~ E h eps^2 and dW/dy ~ E h eps |r_a| (bending h^3 / 12 smaller). Measured:
# |eps| <= 1.3e-15, |kappa| <= 4e-16, |W| <= 2e-31 E h, |dW/dy| <= 7e-16 E h; asserted 1e-14,
# 1e-14, 1e-28 E h and 1e-14 E h.
@pytest.mark.parametrize("curved", [True, False])
def test_rigid_motion_gives_zero_energy_and_gradient(curved):
    rng = np.random.default_rng(4)
    reference = random_reference(rng, curved=curved)
    Q = np.array([random_rotation(rng) for _ in range(len(reference))])
    y = np.einsum('nij,nkj->nki', Q, reference.reshape(-1, 5, 3)).reshape(-1, 15)
    eps, kappa = tp.covariant_strains(y, reference)
    assert np.abs(eps).max() < 1e-14 and np.abs(kappa).max() < 1e-14
    assert np.abs(tp.energy_density(y, reference, *LAW)).max() < 1e-28 * YOUNG * H
    assert np.abs(tp.energy_gradient(y, reference, *LAW)).max() < 1e-14 * YOUNG * H


def test_infinitesimal_rotations_are_in_the_hessian_null_space():
    """On the rigid manifold dW/dy = 0, so d2W/dy2 annihilates its tangents w x y (each 3-vector of
    the jet crossed with w). |H (w x y)| / (|H| |w x y|) is round-off: measured 3e-16, asserted 1e-13."""
    rng = np.random.default_rng(5)
    reference = random_reference(rng)
    Q = np.array([random_rotation(rng) for _ in range(len(reference))])
    y = np.einsum('nij,nkj->nki', Q, reference.reshape(-1, 5, 3)).reshape(-1, 15)
    Hy = tp.energy_hessian(y, reference, *LAW)
    w = rng.normal(size=(len(y), 1, 3))
    mode = np.cross(w, y.reshape(-1, 5, 3)).reshape(-1, 15)
    residual = np.einsum('nij,nj->ni', Hy, mode)
    scale = np.abs(Hy).max(axis=(1, 2)) * np.abs(mode).max(axis=1)
    assert np.max(np.abs(residual).max(axis=1) / scale) < 1e-13
    # and it is positive semi-definite there (a minimum): eigenvalues >= -1e-13 |H| (measured
    # -1.3e-16 |H|)
    assert np.linalg.eigvalsh(Hy).min(axis=1).min() > -1e-13 * np.abs(Hy).max()


# 3. the energy is a function of the geometry, not of the parameterization ---------------------------

def reparameterized(jet, A):
    """The jet of r(A xi): r_b -> r_a A_ab, r_bc -> A_ab r_ad A_dc."""
    parts = jet.reshape(-1, 5, 3)
    tangents = np.stack([parts[:, 0], parts[:, 1]], -1)
    second = np.stack([np.stack([parts[:, 2], parts[:, 3]], -1),
                       np.stack([parts[:, 3], parts[:, 4]], -1)], -1)
    return jet_of(tangents @ A, np.einsum('ab,nkad,dc->nkbc', A, second, A))


@pytest.mark.parametrize("A", [np.array([[2.0, 0.7], [-0.4, 0.5]]),  # scale, shear, rotate
                               np.array([[0.0, 1.0], [1.0, 0.0]]),  # swap (orientation flips)
                               np.array([[np.cos(1.1), -np.sin(1.1)], [np.sin(1.1), np.cos(1.1)]])],
                         ids=["general", "swap", "rotation"])
def test_energy_density_is_independent_of_the_parameterization(A):
    """x = A xi, constant A: W per unit reference area is unchanged, |R_1 x R_2| scales by |det A|.
    Measured: relative change of W <= 5e-15; asserted 1e-12 (round-off of the frame change)."""
    rng = np.random.default_rng(6)
    reference = random_reference(rng)
    y = random_state(rng, reference)
    W = tp.energy_density(y, reference, *LAW)
    W_new = tp.energy_density(reparameterized(y, A), reparameterized(reference, A), *LAW)
    assert np.max(np.abs(W_new - W) / np.abs(W)) < 1e-12
    np.testing.assert_allclose(tp.area_ratio(reparameterized(reference, A)),
                               abs(np.linalg.det(A)) * tp.area_ratio(reference), rtol=1e-13)


# 4. closed forms ------------------------------------------------------------------------------------

def plane_map(rng, n=N_POINTS):
    """A flat reference with skew parameters: X = x_1 t_1 + x_2 t_2 in a rotated plane. Returns
    the reference jets, the local tangents t (n, 2, 2) and the rotations Q (n, 3, 3), whose
    columns are the in-plane basis and the normal N."""
    t, Q = skew_tangents(rng, n)
    reference = jet_of(Q[:, :, :2] @ t, np.zeros((n, 3, 2, 2)))
    return reference, t, Q


def in_plane_direction(t, Q, phi):
    """(d, a, td, ta): in-plane unit vectors d (angle phi from Q's first axis) and a = N x d, and the
    components t_a . d, t_a . a (n, 2) of the parameter tangents."""
    d2 = np.stack([np.cos(phi), np.sin(phi)], -1)
    a2 = np.stack([-np.sin(phi), np.cos(phi)], -1)
    d = np.einsum('nij,nj->ni', Q[:, :, :2], d2)
    a = np.einsum('nij,nj->ni', Q[:, :, :2], a2)
    return d, a, np.einsum('nja,nj->na', t, d2), np.einsum('nja,nj->na', t, a2)


def test_bending_to_a_cylinder_stores_D_over_2_rho_squared():
    """Bend the flat plate inextensibly around an in-plane axis a: with xi = X . d,
    r = rho sin(xi / rho) d + (X . a) a + rho (1 - cos(xi / rho)) N. W = D / (2 rho^2) exactly.
    Measured: relative error 2e-15; asserted 1e-12. The membrane strain is round-off (4e-16)."""
    rng = np.random.default_rng(7)
    reference, t, Q = plane_map(rng)
    n = len(reference)
    d, a, td, ta = in_plane_direction(t, Q, rng.uniform(0, np.pi, n))
    N = Q[:, :, 2]
    rho = rng.uniform(0.5, 5.0, n)[:, None, None]
    theta = (rng.uniform(-2, 2, n))[:, None, None]  # xi / rho at the point
    dv, av, Nv = d[:, :, None], a[:, :, None], N[:, :, None]
    tangents = (np.cos(theta) * dv + np.sin(theta) * Nv) * td[:, None, :] + av * ta[:, None, :]
    second = ((-np.sin(theta) * dv + np.cos(theta) * Nv)[..., None] / rho[..., None]
              * (td[:, :, None] * td[:, None, :])[:, None])
    y = jet_of(tangents, second)
    E, K = tp.local_strains(y, reference)
    assert np.abs(E).max() < 1e-15
    W = tp.energy_density(y, reference, *LAW)
    np.testing.assert_allclose(W, D / (2 * rho.ravel()**2), rtol=1e-12)


def test_uniaxial_stretch_stores_h_C11_E11_squared_over_2():
    """r = X + (lambda - 1) (X . d) d: E = (lambda^2 - 1) / 2 d d, W = (h / 2) C11 E_dd^2, in any
    in-plane direction d (isotropy). Measured relative error 8e-15; asserted 1e-12."""
    rng = np.random.default_rng(8)
    reference, t, Q = plane_map(rng)
    n = len(reference)
    d, a, td, ta = in_plane_direction(t, Q, rng.uniform(0, np.pi, n))
    stretch = rng.uniform(0.5, 1.8, n)
    tangents = (Q[:, :, :2] @ t) + (stretch - 1)[:, None, None] * d[:, :, None] * td[:, None, :]
    y = jet_of(tangents, np.zeros((n, 3, 2, 2)))
    E_dd = (stretch**2 - 1) / 2
    W = tp.energy_density(y, reference, *LAW)
    np.testing.assert_allclose(W, 0.5 * H * C11 * E_dd**2, rtol=1e-12)


@pytest.mark.parametrize("curvatures", [(0.0, 0.0, 0.8), (1.3, -0.4, 0.6), (0.7, 0.7, 0.0)])
def test_quadratic_surface_stores_the_kirchhoff_bending_energy(curvatures):
    """z = (k_x xi^2 + 2 k_xy xi eta + k_y eta^2) / 2 over the flat plate (xi = X . d, eta = X . a),
    at X = 0 (no membrane strain there): W = D / 2 ((k_x + k_y)^2 - 2 (1 - nu) (k_x k_y - k_xy^2));
    the pure twist (0, 0, k_xy) gives D (1 - nu) k_xy^2. Measured relative error 2e-15;
    asserted 1e-12."""
    kx, ky, kxy = curvatures
    rng = np.random.default_rng(9)
    reference, t, Q = plane_map(rng)
    n = len(reference)
    d, a, td, ta = in_plane_direction(t, Q, rng.uniform(0, np.pi, n))
    N = Q[:, :, 2]
    # d2z/dx_a dx_b = t_a^T k t_b with k = [[kx, kxy], [kxy, ky]] in the (d, a) coordinates
    local = np.stack([td, ta], 1)  # (n, 2 (d, a), 2 (parameter))
    k = np.array([[kx, kxy], [kxy, ky]])
    hz = np.einsum('nia,ij,njb->nab', local, k, local)
    y = jet_of(Q[:, :, :2] @ t, N[:, :, None, None] * hz[:, None])
    W = tp.energy_density(y, reference, *LAW)
    expected = D / 2 * ((kx + ky)**2 - 2 * (1 - NU) * (kx * ky - kxy**2))
    np.testing.assert_allclose(W, expected, rtol=1e-12)
    if curvatures[:2] == (0.0, 0.0):
        np.testing.assert_allclose(W, D * (1 - NU) * kxy**2, rtol=1e-12)


def test_local_strains_are_the_voigt_map_of_the_covariant_ones():
    """(E_11, E_22, 2 E_12) = M eps and likewise K: :func:`strain_transformation` (used by the
    derivatives) agrees with Q0^-T eps Q0^-1 (used by the energy). Round-off: measured 2e-16,
    asserted 1e-13."""
    rng = np.random.default_rng(10)
    reference = random_reference(rng)
    y = random_state(rng, reference)
    M = tp.strain_transformation(reference)
    for covariant, local in zip(tp.covariant_strains(y, reference), tp.local_strains(y, reference)):
        voigt = np.stack([local[:, 0, 0], local[:, 1, 1], 2 * local[:, 0, 1]], -1)
        np.testing.assert_allclose(np.einsum('nij,nj->ni', M, covariant), voigt,
                                   atol=1e-13 * np.abs(voigt).max())


# 5. symmetry ----------------------------------------------------------------------------------------

def test_hessian_is_symmetric():
    """Formed from symmetric pieces; only the order of floating-point sums differs.
    Measured |H - H^T| / |H| = 2e-16; asserted 1e-14."""
    rng = np.random.default_rng(11)
    reference = random_reference(rng)
    Hy = tp.energy_hessian(random_state(rng, reference), reference, *LAW)
    assert relative(Hy - np.swapaxes(Hy, -1, -2), Hy) < 1e-14


# forms on a CellBasis -------------------------------------------------------------------------------

def bfs_plate():
    """A C1 plate basis of stock scikit-fem: the Bogner-Fox-Schmit element (nodal r, r_x, r_y, r_xy,
    the 3443 plate's bicubic sibling) on a 2 x 1 parameter mesh of [0, 1] x [0, 0.6], and the
    nodal coordinates of a surface given with its derivatives."""
    mesh = MeshQuad.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.6, 2))
    basis = CellBasis(mesh, ElementVector(ElementQuadBFS(), 3), intorder=6)

    def coordinates(surface):
        e = np.zeros(basis.N)
        for m, values in enumerate(surface(*mesh.p)):  # r, r_x, r_y, r_xy: each (3, n_nodes)
            for c in range(3):
                e[basis.nodal_dofs[3 * m + c]] = values[c]
        return e
    return basis, coordinates


def curved_reference(x, y):
    """A bicubic, skew-parameterized reference surface with its derivatives (r, r_x, r_y, r_xy)."""
    z, o = np.zeros_like(x), np.ones_like(x)
    return (np.array([x + 0.3 * y, 0.8 * y, 0.3 * x**2 - 0.2 * x * y + 0.1 * y**3]),
            np.array([o, z, 0.6 * x - 0.2 * y]), np.array([0.3 * o, 0.8 * o, -0.2 * x + 0.3 * y**2]),
            np.array([z, z, -0.2 * o]))


def test_forms_assemble_energy_force_and_tangent_consistently():
    """On the BFS basis: the force is the derivative of the energy and the tangent that of the
    force (directional central differences, step 1e-6: errors ~ step^2 + eps / step ~ 1e-10
    relative, the energy's against sum |q_i v_i| since q . v may cancel; measured 3e-11 and 5e-11,
    asserted 1e-7), the tangent is symmetric (measured 1e-16, asserted 1e-14), and a rigid motion
    of the curved reference gives zero energy and force (measured 3e-31 E and 5e-16 E, asserted
    1e-24 E and 1e-12 E). At h = 1 bending is 73 % of the energy of the perturbed state, so the
    hess path of the test functions is exercised as much as the grad path."""
    basis, coordinates = bfs_plate()
    rng = np.random.default_rng(12)
    e0 = coordinates(curved_reference)
    reference = basis.interpolate(e0)
    law = (1.0, YOUNG, NU)  # thick enough that the bending part (h^2 / 12 of the membrane's) shows
    energy, force, tangent = (f(*law) for f in (tp.thin_plate_energy, tp.thin_plate_force,
                                                tp.thin_plate_tangent))

    def U(e):
        return asm(energy, basis, position=basis.interpolate(e), reference=reference)

    def f(e):
        return asm(force, basis, position=basis.interpolate(e), reference=reference)

    e = e0 + 0.05 * rng.normal(size=basis.N)
    q = f(e)
    K = asm(tangent, basis, position=basis.interpolate(e), reference=reference).toarray()
    assert np.abs(K - K.T).max() < 1e-14 * np.abs(K).max()
    step = 1e-6
    for _ in range(3):
        v = rng.normal(size=basis.N)
        dU = (U(e + step * v) - U(e - step * v)) / (2 * step)
        assert abs(dU - q @ v) < 1e-7 * np.abs(q * v).sum()
        df = (f(e + step * v) - f(e - step * v)) / (2 * step)
        assert np.abs(df - K @ v).max() < 1e-7 * np.abs(K @ v).max()

    Q, c = random_rotation(rng), np.array([0.3, -1.0, 2.0])
    moved = np.zeros(basis.N)
    for m in range(4):
        dofs = basis.nodal_dofs[3 * m:3 * m + 3]  # (3, n_nodes)
        moved[dofs] = Q @ e0[dofs] + (c[:, None] if m == 0 else 0)
    assert abs(U(moved)) < 1e-24 * YOUNG
    assert np.abs(f(moved)).max() < 1e-12 * YOUNG


def test_forms_name_wrong_input():
    with pytest.raises(ValueError, match="h: expected a finite positive number"):
        tp.thin_plate_energy(-0.1, YOUNG, NU)
    with pytest.raises(ValueError, match="nu: expected a Poisson ratio"):
        tp.thin_plate_force(H, YOUNG, 0.5)
    basis, coordinates = bfs_plate()
    field = basis.interpolate(coordinates(curved_reference))
    with pytest.raises(ValueError, match="reference: expected the assembly keyword"):
        asm(tp.thin_plate_energy(*LAW), basis, position=field)
