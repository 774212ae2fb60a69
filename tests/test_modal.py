"""Linearized modal analysis: cantilevers and free beams against Euler-Bernoulli and Timoshenko
theory, prestress (geometric stiffness, buckling), VTU export of modes, bad input.

The analytic frequencies of docs/benchmarks.rst sec. 3: omega_n = (beta_n L)^2 sqrt(EI / (rho A L^4)).
"""

import meshio
import numpy as np
import pytest
from scipy.optimize import brentq
from skfem import ElementHex1, ElementVector, MeshHex, MeshLine1

from ancf_fem import (Beam, Cable, Material, RectangularSection, RigidBody, SolidBody, System,
                      straight_beam)
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.output.vtu import volume_mesh, write_vtu
from ancf_fem.model.output.mode_shapes import mode_coordinates, write_modes
from ancf_fem.solvers import ModalResult, modal_analysis
from ancf_fem.solvers.static import solve_static

STEEL = Material(E=2.1e11, nu=0.0, rho=7850.0)
G = STEEL.E / 2  # nu = 0
#: beta_n L of the clamped-free and the free-free Euler-Bernoulli beam (docs/benchmarks.rst sec. 3).
CLAMPED_FREE = np.array([1.8751040687, 4.6940911330, 7.8547574382])
FREE_FREE = np.array([4.7300407449, 7.8532046241, 10.9956078380])


def euler_bernoulli(beta_L, section, length=1.0):
    """omega_n = (beta_n L)^2 sqrt(E I3 / (rho A L^4)), bending in the x-y plane."""
    return beta_L**2 * np.sqrt(STEEL.E * section.second_moments[1]
                               / (STEEL.rho * section.area)) / length**2


def timoshenko(ends, section, shear_factor, n_modes, length=1.0):
    """Lowest angular frequencies of a Timoshenko beam, clamped-free or free-free.

    Free vibration w, psi ~ cos(omega t) of EI psi'' + kGA (w' - psi) + rho I omega^2 psi = 0,
    kGA (w'' - psi') + rho A omega^2 w = 0. With p = rho A omega^2 / kGA and
    r = rho I omega^2 / EI, exp(s x) solves them when z = s^2 is a root of
    z^2 + (p + r) z + p (r - kGA / EI) = 0: below the cut-off (rho I omega^2 < kGA) one root
    alpha^2 > 0 and one -beta^2 < 0, so w = C1 cosh(alpha x) + C2 sinh(alpha x) +
    C3 cos(beta x) + C4 sin(beta x), and kGA (w'' - psi') = -rho A omega^2 w gives
    psi = (alpha^2 + p) / alpha (C1 sinh + C2 cosh) + (p - beta^2) / beta (C3 sin - C4 cos).
    Clamped end: w = psi = 0; free end: the moment EI psi' = 0 and the shear kGA (w' - psi) = 0.
    The frequencies are the roots of the 4 x 4 determinant of the end conditions, bracketed
    below each Euler-Bernoulli frequency (shear and rotary inertia lower them).
    """
    EI, rho_I = STEEL.E * section.second_moments[1], STEEL.rho * section.second_moments[1]
    kGA, rho_A = shear_factor * G * section.area, STEEL.rho * section.area

    def rows(x, end, omega):
        p, r = rho_A * omega**2 / kGA, rho_I * omega**2 / EI
        b, c = p + r, p * (r - kGA / EI)
        alpha = np.sqrt((-b + np.sqrt(b * b - 4 * c)) / 2)
        beta = np.sqrt((b + np.sqrt(b * b - 4 * c)) / 2)
        ch, sh, co, si = np.cosh(alpha * x), np.sinh(alpha * x), np.cos(beta * x), np.sin(beta * x)
        a, d = (alpha**2 + p) / alpha, (p - beta**2) / beta
        if end == "clamped":
            return [[ch, sh, co, si], [a * sh, a * ch, d * si, -d * co]]
        return [[(alpha**2 + p) * ch, (alpha**2 + p) * sh, (p - beta**2) * co, (p - beta**2) * si],
                [-p / alpha * sh, -p / alpha * ch, -p / beta * si, p / beta * co]]

    def determinant(omega):
        A = np.array(rows(0.0, ends[0], omega) + rows(length, ends[1], omega))
        return np.linalg.det(A / np.abs(A).max(axis=1, keepdims=True))
    beta_L = CLAMPED_FREE if ends[0] == "clamped" else FREE_FREE
    frequencies = []
    for omega in euler_bernoulli(beta_L[:n_modes], section, length):
        grid = np.linspace(0.7, 1.0 + 1e-9, 300) * omega
        values = np.sign([determinant(w) for w in grid])
        k = np.flatnonzero(values[:-1] != values[1:])[-1]
        frequencies.append(brentq(determinant, grid[k], grid[k + 1], xtol=1e-15 * omega))
    return np.array(frequencies)


def cantilever_mode(beta_L, x):
    """Euler-Bernoulli clamped-free mode (phi, phi', phi'', phi''') at x in [0, 1], L = 1."""
    b = beta_L
    sigma = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
    phi = np.cosh(b * x) - np.cos(b * x) - sigma * (np.sinh(b * x) - np.sin(b * x))
    slope = b * (np.sinh(b * x) + np.sin(b * x) - sigma * (np.cosh(b * x) - np.cos(b * x)))
    curvature = b**2 * (np.cosh(b * x) + np.cos(b * x) - sigma * (np.sinh(b * x) + np.sin(b * x)))
    shear = b**3 * (np.sinh(b * x) - np.sin(b * x) - sigma * (np.cosh(b * x) + np.cos(b * x)))
    return phi, slope, curvature, shear


def planar_cable(n_elements, section, length=1.0):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    e0 = cable_coordinates(mesh, lambda x: (np.outer((1.0, 0.0), x),
                                            np.outer((1.0, 0.0), np.ones_like(x))))
    return Cable(mesh, e0, section, STEEL)


def beam(n_elements, section, length=1.0):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    return Beam(mesh, straight_beam(mesh), section, STEEL)


def system_of(body, clamped, load=None):
    """The reduced system of one body, node 0 clamped (all of r and its gradients) or free."""
    system = System()
    system.add(body)
    if clamped:
        system.fix(body, np.arange(body.node_size))  # node 0: r and every gradient
    if load is not None:
        system.add_load(load)
    return system.reduce()


def orders(errors):
    """Observed orders log2(e_h / e_h/2) of errors on meshes that halve (rows)."""
    errors = np.abs(np.asarray(errors))
    return np.log2(errors[:-1] / errors[1:])


def bending_y(reduced, body, result):
    """Mask of the modes whose nodal positions move mainly along y (bending in the x-y plane)."""
    mask = []
    for k in range(result.mode_shapes.shape[1]):
        r = mode_coordinates(reduced, result, k)[reduced.system.block(body)]
        r = r.reshape(-1, body.node_size)[:, :body.dim]
        norms = np.linalg.norm(r, axis=0)
        mask.append(norms[1] > 0.9 * np.linalg.norm(norms))
    return np.array(mask)


def test_timoshenko_reference_has_the_euler_bernoulli_limit_and_first_order_correction():
    section = RectangularSection(0.002, 0.004)
    stiff = timoshenko(("clamped", "free"), section, 1e12, 3) / euler_bernoulli(
        CLAMPED_FREE, section)
    # A shear factor of 1e12 leaves the rotary inertia alone (the Rayleigh beam).
    x, w = np.polynomial.legendre.leggauss(100)
    x, w = (x + 1) / 2, w / 2
    ratio = timoshenko(("clamped", "free"), section, 5 / 6, 3) / euler_bernoulli(CLAMPED_FREE,
                                                                                  section)
    EI, kGA = STEEL.E * section.second_moments[1], 5 / 6 * G * section.area
    for n, beta_L in enumerate(CLAMPED_FREE):
        phi, slope, curvature, shear = cantilever_mode(beta_L, x)
        rotary = section.second_moments[1] / section.area * (w @ slope**2) / (w @ phi**2)
        assert stiff[n] - 1 == pytest.approx(-rotary / 2, rel=1e-4)  # omega^2: 1 - rotary
        # Rayleigh: omega^2 / omega_EB^2 = 1 - (shear energy + rotary inertia) to first order,
        # EI / kGA int (phi''')^2 / int (phi'')^2 + I / A int (phi')^2 / int phi^2; the rest
        # is O((h/L)^4), 3e-5 of the correction at h/L = 2e-3.
        first_order = -(EI / kGA * (w @ shear**2) / (w @ curvature**2) + rotary) / 2
        assert ratio[n] - 1 == pytest.approx(first_order, rel=1e-4)


def test_planar_cable_cantilever_converges_to_euler_bernoulli_at_fourth_order():
    section = RectangularSection(1e-3, 1e-3)  # L/h = 1e3
    exact = euler_bernoulli(CLAMPED_FREE, section)
    errors = []
    for n in (8, 16, 32):
        reduced = system_of(planar_cable(n, section), clamped=True)
        result = modal_analysis(reduced, reduced.q0, 3)
        assert result.method == "dense" and result.n_rigid == 0 and result.force_residual == 0.0
        np.testing.assert_allclose(result.frequencies, result.angular_frequencies / (2 * np.pi))
        errors.append(result.angular_frequencies / exact - 1)
    # Cubic Hermite, consistent mass: eigenvalue errors O(h^(2(p + 1 - m))) = O(h^4) (p = 3,
    # m = 2). Measured errors of omega at 8, 16, 32 elements: (2.08e-6, 8.00e-5, 6.08e-4),
    # (1.31e-7, 5.11e-6, 3.98e-5), (8.20e-9, 3.21e-7, 2.51e-6); orders 3.99, 3.97, 3.94 and
    # 4.00, 3.99, 3.98. The errors are positive (the Rayleigh-Ritz bound).
    assert np.all(np.array(errors) > 0)
    assert np.all((orders(errors) > 3.9) & (orders(errors) < 4.1))
    assert np.all(errors[-1] < [1e-8, 4e-7, 3e-6])


def test_beam_3243_cantilever_converges_to_timoshenko_not_to_euler_bernoulli():
    section = RectangularSection(0.01, 0.02)  # L/h = 100 in the x-y plane, stiffer along z
    k = section.shear_factors(0.0)[1]  # Cowper at nu = 0: 5/6, the factor of the ECM shear term
    exact = timoshenko(("clamped", "free"), section, k, 3)
    # Shear and rotary inertia lower omega by O((h/L)^2): 6.58e-5, 4.59e-4, 1.09e-3 here.
    correction = exact / euler_bernoulli(CLAMPED_FREE, section) - 1
    np.testing.assert_allclose(correction, [-6.58e-5, -4.59e-4, -1.093e-3], rtol=2e-3)
    omegas = []
    for n in (8, 16, 32):
        body = beam(n, section)
        reduced = system_of(body, clamped=True)
        result = modal_analysis(reduced, reduced.q0, 8)
        y = bending_y(reduced, body, result)  # the z modes (twice as stiff) interleave
        omegas.append(result.angular_frequencies[y][:3])
    errors = np.array(omegas) / exact - 1
    # Linear section gradients (shear-deformable): O(h^2). Measured errors (3.03e-3, 2.16e-2,
    # 5.30e-2), (7.57e-4, 5.31e-3, 1.27e-2), (1.89e-4, 1.32e-3, 3.16e-3); orders 2.00-2.06
    # and 2.00-2.01.
    assert np.all((orders(errors) > 1.95) & (orders(errors) < 2.1))
    # Richardson's extrapolation of 16 and 32 elements lands within 6e-8, 5e-6 and 3.4e-5 of
    # Timoshenko, well inside the correction that separates it from Euler-Bernoulli.
    extrapolated = omegas[2] + (omegas[2] - omegas[1]) / 3
    assert np.all(np.abs(extrapolated / exact - 1) < 0.05 * np.abs(correction))


def test_free_beams_have_zero_rigid_frequencies_and_free_free_bending():
    section = RectangularSection(0.01, 0.01)
    errors = []
    for n in (8, 16):
        reduced = system_of(planar_cable(n, section), clamped=False)
        result = modal_analysis(reduced, reduced.q0, 5)
        # Two translations and the rotation in the plane; their Rayleigh quotients are
        # round-off (measured <= 5e-19 of lambda_ref = max K_ii / M_ii, the first elastic one
        # 3e-6 and 7e-7 of it, ZERO_TOL = 1e-14): reported as exactly zero.
        assert result.n_rigid == 3 and np.all(result.frequencies[:3] == 0.0)
        assert np.all(result.rigid[:3]) and not np.any(result.rigid[3:])
        errors.append(result.angular_frequencies[3:] / euler_bernoulli(FREE_FREE[:2], section) - 1)
        M = reduced.mass_matrix()
        np.testing.assert_allclose(result.mode_shapes.T @ M @ result.mode_shapes, np.eye(5),
                                   atol=1e-12)
        assert result.residuals.max() < 1e-13
    # Measured: 8.07e-5, 5.24e-6 for beta L = 4.730041 (order 3.94), 5.84e-4, 3.93e-5 for the
    # next (3.89).
    assert np.all(orders(errors) > 3.8) and errors[-1][0] < 6e-6

    section = RectangularSection(0.01, 0.02)
    exact = timoshenko(("free", "free"), section, 5 / 6, 1)[0]  # 3.3e-4 below Euler-Bernoulli
    errors = []
    for n in (8, 16):
        body = beam(n, section)
        reduced = system_of(body, clamped=False)
        dense = modal_analysis(reduced, reduced.q0, 9)
        sparse = modal_analysis(reduced, reduced.q0, 9, method="sparse")
        for result in (dense, sparse):  # three translations, three rotations
            assert result.n_rigid == 6 and np.all(result.frequencies[:6] == 0.0)
        # The two solvers' quotients agree to round-off (measured 1.9e-13 at 8 elements).
        np.testing.assert_allclose(sparse.eigenvalues[6:], dense.eigenvalues[6:], rtol=1e-10)
        errors.append(dense.angular_frequencies[6:][bending_y(reduced, body, dense)[6:]][0]
                      / exact - 1)
    # O(h^2) like the cantilever: measured 7.94e-3 and 2.00e-3 (order 1.99).
    assert np.all(np.array(errors) > 0) and 1.9 < orders(errors)[0] < 2.1


def prestressed_cantilever(force, n_elements=8):
    """A planar cable cantilever (L/h = 100) at the equilibrium under an axial tip force."""
    section = RectangularSection(0.01, 0.01)
    cable = planar_cable(n_elements, section)
    reduced = system_of(cable, clamped=True, load=cable.point_force(1.0, (force, 0.0)))
    return reduced, solve_static(reduced)


def test_axial_prestress_enters_through_the_geometric_stiffness():
    section = RectangularSection(0.01, 0.01)
    EI, rho_A = STEEL.E * section.second_moments[1], STEEL.rho * section.area
    P_cr = np.pi**2 * EI / 4  # Euler load of the cantilever, L = 1
    omega0 = euler_bernoulli(CLAMPED_FREE[0], section)
    # Rayleigh: d(omega_1^2)/dP = int (phi')^2 / int rho A phi^2 with the unloaded mode (a
    # tension P > 0 stiffens): 0.92765 omega_1^2 / P_cr, so Galef's omega^2 = omega_0^2 (1 -
    # P / P_cr) is 7 % off in slope for a cantilever.
    x, w = np.polynomial.legendre.leggauss(100)
    phi, slope = cantilever_mode(CLAMPED_FREE[0], (x + 1) / 2)[:2]
    rayleigh = (w @ slope**2) / (rho_A * (w @ phi**2))
    lam = {}
    for a in (-0.999, -0.99, -0.01, 0.01, 1.0):
        reduced, state = prestressed_cantilever(a * P_cr)
        assert state.stability.stable
        result = modal_analysis(reduced, state.q, 2)
        assert result.force_residual < 1e-6 * P_cr and result.n_unstable == 0
        lam[a] = result.eigenvalues
    # Central difference through P = 0 (second order in P); measured 0.927624 against
    # 0.927649: the mesh (8 elements, O(h^4), 4e-6 in lambda) and the shortening P / EA.
    assert (lam[0.01][0] - lam[-0.01][0]) / (0.02 * P_cr) == pytest.approx(rayleigh, rel=1e-4)
    # Tension stiffens: lambda_1 (P_cr) = 1.875 lambda_1 (0), the first-order slope gives 1.93.
    assert lam[1.0][0] > 1.8 * omega0**2 and lam[1.0][1] > lam[0.01][1]
    # omega_1^2 -> 0 linearly at buckling: extrapolated from 0.99 and 0.999 P_cr it vanishes at
    # 1.0000205 P_cr, within P_cr / EA = 2.1e-5 (the extensible cable) and the mesh error
    # (O(h^4); 4e-6 in lambda_1 of the unloaded cantilever at 8 elements).
    lam_slope = (lam[-0.99][0] - lam[-0.999][0]) / (0.009 * P_cr)
    assert (0.999 * P_cr + lam[-0.999][0] / lam_slope) / P_cr == pytest.approx(1.0, abs=5e-5)
    # Beyond the Euler load the straight equilibrium is unstable: lambda_1 < 0, omega_1 < 0.
    reduced, state = prestressed_cantilever(-1.01 * P_cr)
    result = modal_analysis(reduced, state.q, 2)
    assert result.n_unstable == 1 and result.angular_frequencies[0] < 0
    assert result.angular_frequencies[0] == -np.sqrt(-result.eigenvalues[0])


def test_modes_map_to_body_coordinates_and_export_to_vtu(tmp_path):
    section = RectangularSection(0.01, 0.02)
    body = beam(4, section)
    P = 3 * STEEL.E * section.second_moments[1] * 0.1  # tip deflection 0.1 L (linear estimate)
    reduced = system_of(body, clamped=True, load=body.point_force(1.0, (0.0, -P, 0.0)))
    state = solve_static(reduced)
    result = modal_analysis(reduced, state.q, 3)
    de = mode_coordinates(reduced, result, 0)
    np.testing.assert_allclose(de, reduced.T @ result.mode_shapes[:, 0], atol=1e-12)
    assert np.all(de[:12] == 0.0)  # the clamp
    written = write_modes(reduced, result, tmp_path, modes=[0, 2], fraction=0.1)
    assert [(i, k, path.name) for i, _, k, path in written] == [
        (0, 0, "mode_000_body0.vtu"), (2, 0, "mode_002_body0.vtu")]
    assert written[1][1] == result.frequencies[2]
    e = state.e
    write_vtu(body, e, tmp_path / "state.vtu")
    static = meshio.read(tmp_path / "state.vtu").point_data["displacement"]
    corner = (1.0, (section.height / 2, section.width / 2))  # a tip corner of the section
    for i, _, _, path in written:
        mesh = meshio.read(path)
        mode = mesh.point_data["mode"]
        state_points = mesh.points - mode
        size = np.linalg.norm(state_points.max(axis=0) - state_points.min(axis=0))
        # The drawing of a beam is linear in e, so the largest point displacement of the mode
        # is exactly 0.1 times the diagonal of the drawn state's bounding box ...
        unit = volume_mesh(body, e + mode_coordinates(reduced, result, i))[0] - state_points
        a = 0.1 * size / np.linalg.norm(unit, axis=1).max()
        np.testing.assert_allclose(mode, a * unit, atol=1e-12 * size)
        # ... and the tip corner moves by a S(x) de, the element's own placement.
        tip = np.flatnonzero(np.linalg.norm(state_points - body.position(e, *corner), axis=1)
                             < 1e-12)
        assert tip.size == 1
        de = mode_coordinates(reduced, result, i, amplitude=a)
        np.testing.assert_allclose(mode[tip[0]], body.position(e + de, *corner)
                                   - body.position(e, *corner), atol=1e-12 * size)
        # displacement is from the reference e0, as write_vtu writes it: the static deflection
        # (the write_vtu drawing of the state) plus the mode.
        np.testing.assert_allclose(mesh.point_data["displacement"] - mode, static,
                                   atol=1e-12 * size)


def test_solids_and_cables_export_and_undrawn_bodies_are_skipped(tmp_path):
    mesh = MeshHex.init_tensor(np.linspace(0, 0.4, 5), np.linspace(0, 0.05, 2),
                               np.linspace(0, 0.1, 2))
    solid = SolidBody(mesh, STEEL, ElementVector(ElementHex1()), intorder=2)
    reduced = system_of(solid, clamped=False)
    result = modal_analysis(reduced, reduced.q0, 7)
    assert result.n_rigid == 6 and result.frequencies[6] > 0
    (i, _, k, path), = write_modes(reduced, result, tmp_path, modes=[6], name="solid")
    read = meshio.read(path)
    assert read.cells[0].type == "hexahedron" and read.points.shape == (mesh.p.shape[1], 3)
    np.testing.assert_allclose(read.point_data["mode"], read.point_data["displacement"], atol=1e-15)

    cable = planar_cable(4, RectangularSection(0.01, 0.01))
    system = System()
    system.add(cable)
    hub = system.add(RigidBody(1.0, np.eye(3), position=(-1.0, 0.0, 0.0)))
    system.fix(cable, np.arange(cable.node_size))
    system.fix(hub, np.arange(12))  # its orthonormality rows become trivial and are dropped
    reduced = system.reduce()
    assert reduced.n_constraints == 0
    result = modal_analysis(reduced, reduced.q0, 2)
    written = write_modes(reduced, result, tmp_path, fraction=0.05)
    assert [(i, k) for i, _, k, _ in written] == [(0, 0), (1, 0)]  # the rigid body has no drawing
    size = np.sqrt(1.0 + 2 * 0.01**2)  # the bounding box of the drawn cable, 1 x 0.01 x 0.01
    for *_, path in written:
        mode = meshio.read(path).point_data["mode"]
        # A cable draws its section on the unit tangent, so the scaling holds to first order in
        # the fraction: measured 2.4e-4 and 2.7e-3 off at 0.05 (4.7e-5 and 5.7e-4 at 0.01).
        assert np.linalg.norm(mode, axis=1).max() == pytest.approx(0.05 * size, rel=5e-3)


def test_bad_input_is_refused():
    section = RectangularSection(0.01, 0.01)
    reduced = system_of(planar_cable(2, section), clamped=True)
    n = reduced.n_coordinates
    with pytest.raises(TypeError, match="^problem: expected a DynamicProblem with n_coordinates"):
        modal_analysis(object(), np.zeros(3), 1)
    system = System()
    system.add(RigidBody(1.0, np.eye(3)))  # orthonormality: six rows kept with multipliers
    rigid = system.reduce()
    free = modal_analysis(rigid, rigid.q0, 6)  # on the orthonormality's tangent space
    assert free.n_rigid == 6 and np.all(free.residuals == 0.0)
    with pytest.raises(ValueError, match=r"^method: expected 'auto' or 'dense' for a problem "
                                         r"with constraints kept with multipliers"):
        modal_analysis(rigid, rigid.q0, 1, method="sparse")
    with pytest.raises(ValueError, match=rf"^q: expected shape \({n},\), got \(3,\)"):
        modal_analysis(reduced, np.zeros(3), 1)
    with pytest.raises(TypeError, match="^q: expected an array of numbers, got str"):
        modal_analysis(reduced, "q0", 1)
    bad = reduced.q0.copy()
    bad[0] = np.nan
    with pytest.raises(ValueError, match="^q: expected finite coordinates, got 1 non-finite"):
        modal_analysis(reduced, bad, 1)
    with pytest.raises(ValueError, match=r"^n_modes: expected an integer >= 1, got 0"):
        modal_analysis(reduced, reduced.q0, 0)
    with pytest.raises(TypeError, match=r"^n_modes: expected an integer, got float"):
        modal_analysis(reduced, reduced.q0, 2.0)
    with pytest.raises(ValueError, match=rf"^n_modes: expected an integer <= {n} for a problem "
                                         rf"with {n} coordinates, got {n + 1}"):
        modal_analysis(reduced, reduced.q0, n + 1)
    with pytest.raises(ValueError, match=rf"^n_modes: expected an integer < {n} \(the sparse "
                                         rf"method\)"):
        modal_analysis(reduced, reduced.q0, n, method="sparse")
    with pytest.raises(ValueError, match="^method: expected one of"):
        modal_analysis(reduced, reduced.q0, 1, method="lanczos")
    with pytest.raises(ValueError, match="^shift: expected a finite negative number"):
        modal_analysis(reduced, reduced.q0, 1, method="sparse", shift=1.0)
    with pytest.raises(ValueError, match=r"^zero_tol: expected a finite number in \[0, 1\]"):
        modal_analysis(reduced, reduced.q0, 1, zero_tol=-1e-3)
    with pytest.raises(ValueError, match=r"^t: expected a finite number"):
        modal_analysis(reduced, reduced.q0, 1, t=np.inf)
    result = modal_analysis(reduced, reduced.q0, 2)
    assert isinstance(result, ModalResult)
    with pytest.raises(ValueError, match="assignment destination is read-only"):
        result.mode_shapes[0, 0] = 1.0
    with pytest.raises(TypeError, match="^result: expected a ModalResult of modal_analysis"):
        mode_coordinates(reduced, object(), 0)
    with pytest.raises(ValueError, match=r"^index: expected a mode index in \[0, 2\), got 2"):
        mode_coordinates(reduced, result, 2)
    other = system_of(planar_cable(3, section), clamped=True)
    with pytest.raises(ValueError, match=f"^reduced: expected the system of the result, with {n} "):
        mode_coordinates(other, result, 0)
    with pytest.raises(ValueError, match=r"^fraction: expected a finite number in \(0, inf\)"):
        write_modes(reduced, result, "unused", fraction=0.0)

    class Follower:
        """A hand-written problem whose tangent is not symmetric (a follower force)."""
        n_coordinates, n_constraints = 2, 0

        def mass_matrix(self):
            return np.eye(2)

        def forces(self, q, v, t):
            return np.zeros(2), np.array([[2.0, 1.0], [0.0, 2.0]]), None
    with pytest.raises(ValueError, match=r"^problem: expected a symmetric tangent K \(a "
                                         r"conservative system\), got max \|K - K\^T\| / max "
                                         r"\|K\| = 0.5"):
        modal_analysis(Follower(), np.zeros(2), 1)


def hanging_box(eliminate):
    """A box (length 1 along its x) pinned at its end to the origin, hanging along -y: the pin
    eliminated or kept, the orthonormality always kept with multipliers."""
    from ancf_fem.model.bodies.rigid_body import RigidBody
    mass, length, width = 2.0, 1.0, 0.1
    inertia = mass / 12 * np.diag([2 * width**2, length**2 + width**2, length**2 + width**2])
    down = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # a1 = -e_y
    box = RigidBody(mass, inertia, centre_of_mass=(length / 2, 0.0, 0.0), orientation=down)
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(box)
    system.spherical((box, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), name="pin", eliminate=eliminate)
    return box, system.reduce()


@pytest.mark.parametrize("eliminate", [True, False], ids=["pin eliminated", "pin kept"])
def test_modes_on_the_constraints_of_a_rigid_pendulum(eliminate):
    """Modes on the tangent space of the kept constraints: the hanging box swings about the two
    horizontal axes at omega^2 = m g c / J_O (J_O about the pin) and turns freely about its
    own vertical axis (a rigid mode); the multipliers' Hessian carries the orthonormality."""
    box, reduced = hanging_box(eliminate)
    result = modal_analysis(reduced, reduced.q0, 3)
    m, c, g = box.mass, 0.5, 9.81
    I_C = box.inertia  # about the centre, in the body frame (x the long axis)
    expected = sorted(m * g * c / (I_C[k, k] + m * c**2) for k in (1, 2))
    assert result.n_rigid == 1 and result.force_residual < 1e-12 * m * g
    np.testing.assert_allclose(result.eigenvalues[1:], expected, rtol=1e-10)
    assert abs(result.eigenvalues[0]) < 1e-12 * expected[0]
    M = reduced.mass_matrix()
    np.testing.assert_allclose(result.mode_shapes.T @ (M @ result.mode_shapes), np.eye(3),
                               atol=1e-12)
    _, C_q = reduced.constraints(reduced.q0, 0.0)
    assert np.abs(C_q @ result.mode_shapes).max() < 1e-12  # on the tangent space
    with pytest.raises(ValueError, match="n_modes: expected an integer <= 3"):
        modal_analysis(reduced, reduced.q0, 4)
