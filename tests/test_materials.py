"""The Neo-Hookean law and thermal strain: law-level checks and the battery on every continuum body."""

import warnings

import numpy as np
import pytest
from skfem import MeshHex, MeshLine1, asm

from ancf_fem import (Beam, Cable, Material, PlanarBeam, RectangularSection, SolidBody, forms,
                      straight_beam, straight_planar_beam)
from ancf_fem.elements import cable_coordinates
from ancf_fem.errors import ConvergenceError, PoissonLockingWarning
from ancf_fem.forms.materials import NeoHookean
from ancf_fem.forms.strain import from_voigt, to_voigt
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers.static import solve_static

from conftest import (ELEMENTS, SECTION, central_differences, curved, deformed, rigidly_moved,
                      rotation, straight)

RNG = np.random.default_rng(11)
HEATED = Material(E=2.1e11, nu=0.3, rho=7850.0, thermal_expansion=1.2e-5)


def engineering_half(dim):
    """Factors turning Voigt strains (engineering shear) into tensor components."""
    return np.array([1.0, 1.0, 0.5]) if dim == 2 else np.array([1.0, 1.0, 1.0, 0.5, 0.5, 0.5])


def random_strain(dim, size=0.3):
    F = np.eye(dim) + size * RNG.standard_normal((dim, dim))
    if np.linalg.det(F) < 0:
        F[:, 0] *= -1
    return 0.5 * (F.T @ F - np.eye(dim))


@pytest.mark.parametrize("plane_stress", [False, True])
def test_neo_hookean_stress_is_the_energy_gradient_and_moduli_its_derivative(plane_stress):
    law = NeoHookean(1e3, 0.3, plane_stress=plane_stress)
    d, half = law.dim, engineering_half(law.dim)
    E = random_strain(d)
    strain = to_voigt(E[:, :, None])[:, 0]
    S = to_voigt(law.stress(E[:, :, None]))[:, 0] * half  # tensor components in Voigt order

    def energy(v):
        return law.energy_density(from_voigt((v * half)[:, None]))[0]
    # W is smooth (|E| ~ 0.3, |S| ~ 1e3): central differences err by h^2 W''' ~ 1e-9 |S|.
    np.testing.assert_allclose(central_differences(energy, strain), S * half / half,
                               atol=1e-7 * np.abs(S).max())
    values, D = law.voigt_stress_and_moduli(strain[None])
    np.testing.assert_allclose(values[0], to_voigt(law.stress(E[:, :, None]))[:, 0] * half, rtol=1e-14)
    moduli = central_differences(lambda v: law.voigt_stress_and_moduli(v[None])[0][0], strain)
    np.testing.assert_allclose(moduli, D[0], atol=1e-7 * np.abs(D).max())
    dE = random_strain(d)
    np.testing.assert_allclose(
        law.linearized_stress(E[:, :, None], dE[:, :, None]),
        (law.stress((E + 1e-6 * dE)[:, :, None]) - law.stress((E - 1e-6 * dE)[:, :, None])) / 2e-6,
        atol=1e-6 * np.abs(D).max())


@pytest.mark.parametrize("plane_stress", [False, True])
def test_neo_hookean_is_svk_at_small_strain_and_free_of_stress_at_rest(plane_stress):
    law = NeoHookean(1e3, 0.3, plane_stress=plane_stress)
    svk = forms.st_venant_kirchhoff(1e3, 0.3, plane_stress=plane_stress)
    d = law.dim
    assert np.abs(law.stress(np.zeros((d, d, 1)))).max() == 0
    E = 1e-7 * random_strain(d)[:, :, None]
    # The difference is second order in the strain: ~1e-7 relative here.
    np.testing.assert_allclose(law.stress(E), svk.stress(E), atol=1e-6 * np.abs(svk.stress(E)).max())


def test_plane_stress_neo_hookean_is_the_3d_law_with_zero_normal_stress():
    """C33 = c solves S33 = 0 of the 3D law at C = diag(C_2, c)."""
    planar, full = NeoHookean(1e3, 0.3, plane_stress=True), NeoHookean(1e3, 0.3)
    E2 = random_strain(2)
    _, ln_J, _, c = planar._state(E2)
    E3 = np.zeros((3, 3))
    E3[:2, :2], E3[2, 2] = E2, (c - 1) / 2
    S3 = full.stress(E3[:, :, None])[:, :, 0]
    assert abs(S3[2, 2]) < 1e-12 * np.abs(S3).max()
    np.testing.assert_allclose(planar.stress(E2[:, :, None])[:, :, 0], S3[:2, :2], rtol=1e-12)


def test_neo_hookean_resists_compression_where_svk_softens():
    """Uniaxial stress (lateral faces free): the nominal stress P11 of both laws against the stretch.

    At nu = 0, St. Venant-Kirchhoff's P11 = E (l^2 - 1) l / 2 has its compressive extreme
    -E / (3 sqrt 3) at l = 1/sqrt(3) and returns to 0 at l = 0; Neo-Hookean's
    P11 = mu (l - 1/l) = E (l^2 - 1) / (2 l), i.e. exactly P_SVK / l^2, keeps falling towards
    -inf: at l = 0.2 it is -2.4 E against -0.096 E, at l = 2 it is 0.75 E against 3 E.
    """
    laws = {"svk": forms.st_venant_kirchhoff(1.0, 0.0), "neo-hookean": NeoHookean(1.0, 0.0)}
    stretches = np.array([0.2, 0.4, 1 / np.sqrt(3), 0.8, 0.99, 1.01, 1.5, 2.0])
    nominal = {}
    for name, law in laws.items():
        E = np.zeros((3, 3, stretches.size))
        E[0, 0] = (stretches**2 - 1) / 2  # nu = 0: no lateral contraction in either law
        nominal[name] = stretches * law.stress(E)[0, 0]
    assert nominal["svk"][2] == pytest.approx(-1 / (3 * np.sqrt(3)), rel=1e-12)
    assert nominal["svk"][0] > nominal["svk"][1] > nominal["svk"][2]  # softening below 1/sqrt 3
    assert np.all(np.diff(nominal["neo-hookean"]) > 0)
    assert nominal["neo-hookean"][0] < 2 * nominal["svk"][2]
    np.testing.assert_allclose(nominal["neo-hookean"], nominal["svk"] / stretches**2, rtol=1e-12)


# --- Neo-Hookean on every continuum body ------------------------------------------------------

def solid(material=Material(E=1e7, nu=0.3, rho=1000.0), **keywords):
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    return SolidBody(mesh, material, **keywords)


def planar(n_elements=3, material=HEATED, **keywords):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    return PlanarBeam(mesh, straight_planar_beam(mesh, direction=(1.0, 0.5)), SECTION, material,
                      **keywords)


def neo_hookean_bodies():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PoissonLockingWarning)
        bodies = {f"{element} {shape}": build(element=ELEMENTS[element], elasticity="neo-hookean",
                                              transverse="gauss")
                  for element in ELEMENTS for shape, build in (("straight", straight),
                                                               ("curved", curved))}
        bodies["2232"] = planar(elasticity="neo-hookean", transverse="gauss")
    bodies["solid"] = solid(law="neo-hookean")
    return bodies


NEO_HOOKEAN = neo_hookean_bodies()


def perturbed(body, seed=0):
    if isinstance(body, (SolidBody, PlanarBeam)):
        return body.e0 + 0.005 * np.random.default_rng(seed).standard_normal(body.n_dofs)
    return deformed(body, seed=seed)


@pytest.mark.parametrize("name", sorted(NEO_HOOKEAN))
def test_neo_hookean_tangent_energy_and_forms(name):
    body = NEO_HOOKEAN[name]
    e = perturbed(body)
    f, K = body.internal_force_and_tangent(e)
    K = K.toarray()
    # f is smooth in e: truncation h^2 f''' ~ 1e-12 |K|, round-off eps |f| / h ~ 1e-10 |K|.
    np.testing.assert_allclose(central_differences(body.internal_force, e), K,
                               atol=1e-7 * np.abs(K).max())
    np.testing.assert_allclose(central_differences(body.strain_energy, e), f,
                               atol=1e-7 * np.abs(f).max())
    assert np.abs(K - K.T).max() < 1e-12 * np.abs(K).max()
    if isinstance(body, SolidBody):
        forms_f = asm(forms.internal_force(body.law), body.basis,
                      position=body.basis.interpolate(e))
        forms_K = asm(forms.tangent(body.law), body.basis, position=body.basis.interpolate(e))
    else:
        forms_f, forms_K = body.assemble_forms(e)
    np.testing.assert_allclose(forms_f, f, atol=1e-12 * np.abs(f).max())
    assert abs(forms_K - K).max() < 1e-12 * np.abs(K).max()


@pytest.mark.parametrize("name", [n for n in sorted(NEO_HOOKEAN) if n[:4] in ("3243", "3333")])
def test_neo_hookean_rigid_motion_is_stress_free(name):
    body = NEO_HOOKEAN[name]
    for seed in range(3):
        e = rigidly_moved(body, rotation(RNG.standard_normal(4)), RNG.standard_normal(3))
        # Strains at the round-off level (1e-15) give forces ~1e-15 E A / l (as for SVK).
        assert np.abs(body.internal_force(e)).max() < 1e-12 * body.material.E * body.section.area
        # W = mu (tr C - 3)/2 - mu ln J + ... cancels only to first order: round-off of C (1e-16)
        # leaves W ~ 1e-16 mu, not 1e-32 mu as a quadratic energy does (length <= pi/2).
        assert abs(body.strain_energy(e)) < 1e-14 * body.material.E * body.section.area * 2


def small_load_tip_ratio(build, **model):
    """Tip deflection under P = 1e-4 EI / L^2 (L/h = 50, 16 elements) over P L^3 / (3 EI)."""
    section = RectangularSection(0.02, 0.02)
    material = Material(E=1e9, nu=0.3, rho=1.0)
    EI = material.E * section.second_moments[1]
    mesh = MeshLine1.init_tensor(np.linspace(0, 1.0, 17))
    body = build(mesh, section, material, **model)
    load = np.zeros(body.dim)
    load[1] = -1e-4 * EI
    result = solve_static(body.internal_force_and_tangent, body.e0,
                          free_coordinates(body, clamp(body, 0)), body.point_force(1.0, load))
    return -body.position(result.e, 1.0)[1] / (1e-4 / 3)


def beam_3d(mesh, section, material, **model):
    return Beam(mesh, straight_beam(mesh), section, material, **model)


def beam_2d(mesh, section, material, **model):
    return PlanarBeam(mesh, straight_planar_beam(mesh), section, material, **model)


@pytest.mark.parametrize("build, locked", [(beam_3d, 1.3 * 0.4 / 0.7), (beam_2d, 1 - 0.3**2)])
def test_neo_hookean_beams_lock_like_plain_svk_and_say_so(build, locked):
    """nu = 0.3: the full law on a section that cannot contract; measured ratios 0.743 / 0.910,
    equal to plain SVK's (the laws agree at small strain), while ECM gives 1 within the
    discretization and shear terms (5e-3)."""
    with pytest.warns(PoissonLockingWarning, match="locks in bending"):
        neo = small_load_tip_ratio(build, elasticity="neo-hookean", transverse="gauss")
    svk = small_load_tip_ratio(build, elasticity="svk", transverse="gauss")
    assert neo == pytest.approx(svk, rel=1e-6)
    assert neo == pytest.approx(locked, rel=1e-2)
    assert small_load_tip_ratio(build) == pytest.approx(1.0, rel=5e-3)


def test_neo_hookean_options_are_checked():
    with pytest.raises(ValueError, match="transverse: 'nodal' integrates the transverse strains"):
        straight(elasticity="neo-hookean")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # nu = 0: no warning
        straight(elasticity="neo-hookean", transverse="gauss",
                 material=Material(E=2.1e11, nu=0.0, rho=7850.0))
    body = NEO_HOOKEAN["3243 straight"]
    with pytest.raises(ValueError, match="previous: the discrete gradient"):
        body.discrete_gradient_force_and_tangent(body.e0, deformed(body))
    with pytest.raises(ValueError, match="law: the discrete gradient"):
        forms.discrete_gradient_force(NeoHookean(1.0, 0.3))
    with pytest.raises(ValueError, match="nu: expected a number in"):
        NeoHookean(1.0, 0.5)
    with pytest.raises(ValueError, match="law: expected one of"):
        solid(law="mooney")


# --- thermal strain ---------------------------------------------------------------------------

THETA = HEATED.thermal_expansion * 150.0  # alpha_T dT = 1.8e-3


def free_expansion(body, stretch):
    """The reference state scaled by ``stretch`` about the origin: every nodal vector times it."""
    return body.e0 * stretch


def heated_bodies():
    bodies = {f"{element} {model}": straight(element=ELEMENTS[element], material=HEATED,
                                             **keywords)
              for element in ELEMENTS
              for model, keywords in (("ecm", {}), ("svk", {"elasticity": "svk",
                                                            "transverse": "gauss"}))}
    bodies["2232 ecm"] = planar()
    bodies["solid svk"] = solid(HEATED)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PoissonLockingWarning)
        bodies["3243 neo-hookean"] = straight(material=HEATED, elasticity="neo-hookean",
                                              transverse="gauss")
        bodies["solid neo-hookean"] = solid(HEATED, law="neo-hookean")
    return bodies


HEATED_BODIES = heated_bodies()


@pytest.mark.parametrize("name", sorted(HEATED_BODIES))
def test_free_thermal_expansion_is_the_green_lagrange_stretch(name):
    """Heated by dT, a free body is stress-free at the stretch sqrt(1 + 2 theta), not 1 + theta."""
    body = HEATED_BODIES[name]
    body.set_temperature_change(150.0)
    scale = body.material.E * (body.section.area if hasattr(body, "section") else 1.0)
    force = body.internal_force(free_expansion(body, np.sqrt(1 + 2 * THETA)))
    # Strains cancel to round-off (1e-16) in stresses ~ E theta: forces ~1e-16 E A / l.
    assert np.abs(force).max() < 1e-12 * scale
    linear = body.internal_force(free_expansion(body, 1 + THETA))
    assert np.abs(linear).max() > 1e-3 * THETA**2 * scale  # off by theta^2 / 2 in the strain
    body.set_temperature_change(0.0)
    assert np.abs(body.internal_force(body.e0)).max() < 1e-12 * scale


@pytest.mark.parametrize("name", [n for n in sorted(HEATED_BODIES) if not n.startswith("solid")])
def test_thermal_strain_in_the_forms_equals_the_fast_path(name):
    body = HEATED_BODIES[name]
    body.set_temperature_change(lambda X: 100.0 + 50.0 * X[0])  # a field along the axis
    e = perturbed(body)
    f, K = body.internal_force_and_tangent(e)
    forms_f, forms_K = body.assemble_forms(e)
    np.testing.assert_allclose(forms_f, f, atol=1e-12 * np.abs(f).max())
    assert abs(forms_K - K).max() < 1e-12 * abs(K).max()
    np.testing.assert_allclose(central_differences(body.strain_energy, e), f,
                               atol=1e-7 * np.abs(f).max())
    body.set_temperature_change(0.0)


def test_thermal_strain_keeps_the_discrete_gradient_exact():
    body = straight(material=HEATED)
    body.set_temperature_change(np.array([100.0, 200.0, 300.0]))  # one value per element
    e_n, e = deformed(body, seed=1), deformed(body, seed=2)
    f = body.discrete_gradient_force_and_tangent(e_n, e)[0]
    change = body.strain_energy(e) - body.strain_energy(e_n)
    scale = body.strain_energy(e) + body.strain_energy(e_n) + np.abs(f * (e - e_n)).sum()
    assert abs(change - f @ (e - e_n)) < 1e-12 * scale


@pytest.mark.parametrize("loop", ["python", "compiled"])
def test_a_temperature_change_applied_at_once_is_named_and_its_ramp_converges(loop):
    """A cantilever (nu = 0) heated to a free Green strain theta = alpha_T dT = 1: from e0,
    where its mechanical strain -1 is far beyond the SVK compression limit -1/3, Newton meets
    only inverted states. The load factor scales only f_ext (none here), so the solver fails
    at load level 0; it says that the start is out of equilibrium and how to ramp the cause.
    Ramped as it says, the solve converges to a stable equilibrium, and to one: ramps of 5
    and 10 parts agree to 1e-12 of the length (Newton's tolerance). (With nu = 0.3 the clamped
    root section, held at its reference size, is compressed beyond the limit across the beam:
    the ramp ends on an unstable equilibrium, which the result's stability reports.)"""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 4))
    body = Beam(mesh, straight_beam(mesh), SECTION,
                Material(E=2.1e11, nu=0.0, rho=7850.0, thermal_expansion=1e-3))
    free = free_coordinates(body, clamp(body, 0))
    no_load = np.zeros(body.n_dofs)
    body.set_temperature_change(1000.0)
    with pytest.raises(ConvergenceError, match=r"beyond load level 0: .*; e_start is not in "
                       r"equilibrium at load level 0 \(\|\|f_int\(e_start\)\|\| = .* on the "
                       r"free coordinates, \|\|f_ext\|\| = 0\): a cause that the load factor does "
                       r"not scale, such as a temperature change"):
        solve_static(body.internal_force_and_tangent, body.e0, free, no_load, loop=loop)

    def ramped(parts):
        e = body.e0
        for part in range(1, parts + 1):
            body.set_temperature_change(1000.0 * part / parts)
            result = solve_static(body.internal_force_and_tangent, e, free, no_load, loop=loop)
            e = result.e
        assert result.stability.negative == 0
        return e
    assert np.abs(ramped(5) - ramped(10)).max() < 1e-12


def cable(axial, dim=2):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    d = np.eye(dim)[0]
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    return Cable(mesh, e0, RectangularSection(0.01, 0.01), HEATED, axial=axial)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("axial, stretch", [("engineering", 1 + THETA),
                                            ("green", np.sqrt(1 + 2 * THETA))])
def test_heated_cable_expands_by_its_measure_and_pushes_on_its_clamps(axial, stretch, dim):
    """Free: stress-free at 1 + theta (engineering) or sqrt(1 + 2 theta) (Green). Held at both
    ends at e0 (eps = 0): the end reactions are the axial force EA theta."""
    body = cable(axial, dim)
    body.set_temperature_change(150.0)
    EA = HEATED.E * body.section.area
    np.testing.assert_allclose(body.internal_force(free_expansion(body, stretch)), 0.0,
                               atol=1e-12 * EA)
    np.testing.assert_allclose(body.assemble_forms(free_expansion(body, stretch))[0], 0.0,
                               atol=1e-12 * EA)
    f = body.internal_force(body.e0)
    # f = int EA (-theta) d eps: -EA theta (-1) at the first node's r.x, -EA theta at the last.
    assert f[0] == pytest.approx(EA * THETA, rel=1e-12)
    assert f[-2 * dim] == pytest.approx(-EA * THETA, rel=1e-12)


def test_temperature_change_is_checked():
    body = straight(material=HEATED)
    with pytest.raises(ValueError, match=r"change: expected a number, one value per element \(shape \(3,\)\)"):
        body.set_temperature_change(np.ones(4))
    with pytest.raises(ValueError, match="change: expected dT"):
        body.set_temperature_change(lambda X: X[0, :, :1])
    with pytest.raises(ValueError, match="change: expected finite"):
        body.set_temperature_change(np.nan)
    with pytest.raises(ValueError, match="thermal_expansion: expected a finite number"):
        Material(E=1.0, nu=0.0, rho=1.0, thermal_expansion=np.inf)


def uniaxial_nominal_stress(law, stretch):
    """P11 of homogeneous uniaxial stress: the lateral stretch solves S22 = S33 = 0 (brentq)."""
    from scipy.optimize import brentq

    def strain(c):
        return np.diag([(stretch**2 - 1) / 2, (c - 1) / 2, (c - 1) / 2])[:, :, None]
    c = brentq(lambda c: law.stress(strain(c))[1, 1, 0], 1e-6, 10.0, xtol=1e-15, rtol=1e-15)
    return stretch * law.stress(strain(c))[0, 0, 0]


@pytest.mark.parametrize("law", ["svk", "neo-hookean"])
def test_solid_bar_in_uniaxial_stress_matches_the_homogeneous_solution(law):
    """Hex2 bar 1 x 0.2 x 0.1 (the solid() of this module), nu = 0.3, end faces moved to x = 0 and x = l, symmetry planes
    y = 0 and z = 0 held: the Hex2 field represents the homogeneous state exactly, so the end
    force over the area is P11(l) to the Newton residual tolerance 1e-8 (measured 5e-15).

    Measured P11 / E: SVK -0.1875, -0.144, 0.352, 3.0 and Neo-Hookean -0.935, -0.240, 0.213,
    0.647 at l = 0.5, 0.8, 1.25, 2: the same slope at l = 1, then Neo-Hookean is 5 times
    stiffer at half the length and 4.6 times softer at twice the length.
    """
    material = Material(E=1e7, nu=0.3, rho=1000.0)
    body = solid(material, law=law)
    X, n = body.basis.doflocs, body.n_dofs
    component = np.arange(n) % 3
    ends = (component == 0) & (np.isclose(X[0], 0) | np.isclose(X[0], 1))
    held = ends | ((component == 1) & np.isclose(X[1], 0)) | ((component == 2) & np.isclose(X[2], 0))
    far_end = (component == 0) & np.isclose(X[0], 1)
    for stretch in (0.5, 2.0):
        e = body.e0.copy()
        e[0::3] *= stretch  # the ends at 0 and l, a homogeneous first guess
        result = solve_static(body.internal_force_and_tangent, e, np.flatnonzero(~held),
                              np.zeros(n))
        force = body.internal_force(result.e)[far_end].sum()
        area = 0.2 * 0.1
        assert force / area == pytest.approx(uniaxial_nominal_stress(body.law, stretch), rel=1e-8)
