"""Saint-Venant torsion correction of the locking-relieved (ECM) law.

The 3243 section field cannot warp, so its shear terms give a twist rate phi'
the stiffness G (k3 I2 + k2 I3) instead of G J (``torsion="element"``, the textbook
element). ``torsion="saint-venant"``, the default of the ECM law (``"auto"``),
scales the energy of the cross slopes of the shear strains (d 2E12 / dx3,
d 2E13 / dx2) by c = J / (k3 I2 + k2 I3), see
:func:`ancf_fem.forms.materials.torsion_correction`.

A tip torque T about the axis e1 is applied as the generalized forces
Q_x2 = (T / 2) e3 on r_x2 and Q_x3 = -(T / 2) e2 on r_x3 of the tip node: a
small rotation dtheta changes r_xk by dtheta x r_xk, so the virtual work is
dtheta . sum_k r_xk x Q_k = dtheta . (e2 x e3 - e3 x e2) T / 2 = T dtheta_1.
The equal split is the one of the Saint-Venant shear tractions tau on the end
face (Q_xk = int x_k tau dA, and with the Prandtl stress function both
int x2 tau_13 dA and -int x3 tau_12 dA equal int phi dA = T / 2); it does no
work on the in-plane shear distortion (dr_x2 = a e3, dr_x3 = a e2) of the
section. It is a self-equilibrated couple: no net force on r.
"""

import numpy as np
import pytest
from skfem import MeshLine1, asm, condense, solve

from ancf_fem import Beam, Material, RectangularSection, forms, straight_beam
from ancf_fem.elements import ElementBeamANCF3333
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers.static import solve_static
from ancf_fem.stability import inertia

from conftest import central_differences, curved, deformed, rigidly_moved, rotation, straight

STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)
STRIP = RectangularSection(height=0.04, width=0.01)  # 4:1
LENGTH = 1.0


def strip(n_elements=16, length=LENGTH, section=STRIP, material=STEEL, element=None, **model):
    """A straight cantilever along x, r_x2 = y (the long side), r_x3 = z."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    return Beam(mesh, straight_beam(mesh, element=element), section, material, element=element,
                **model)


def tip_section_dofs(beam):
    """Global indices of r_x2.z and r_x3.y at the tip node."""
    tip = beam.node_size * (beam.n_nodes - 1)
    return (tip + 3 * beam.nodal_vectors.index("r_x2") + 2,
            tip + 3 * beam.nodal_vectors.index("r_x3") + 1)


def tip_torque(beam, T):
    """Generalized forces of a torque T about x at the tip: (T/2) e3 on r_x2, -(T/2) e2 on r_x3."""
    f = np.zeros(beam.n_dofs)
    x2z, x3y = tip_section_dofs(beam)
    f[x2z], f[x3y] = T / 2, -T / 2
    return f


def linear_solution(beam, f):
    """e0 + u with K(e0) u = f, root clamped."""
    K = beam.internal_force_and_tangent(beam.e0)[1]
    return beam.e0 + solve(*condense(K, f, D=clamp(beam, 0)))


def tip_twist(beam, e):
    """Small rotation of the tip section about x: (dr_x2.z - dr_x3.y) / 2 (linear solutions)."""
    x2z, x3y = tip_section_dofs(beam)
    u = e - beam.e0
    return 0.5 * (u[x2z] - u[x3y])


def twist_ratio(beam, T=1.0):
    """Linear tip twist over the Saint-Venant T L / (G J)."""
    L = beam.mesh.p[0].max()
    G, J = beam.material.shear_modulus, beam.section.torsion_constant
    return tip_twist(beam, linear_solution(beam, tip_torque(beam, T))) / (T * L / (G * J))


def element_torsion_factor(section, shear_factors):
    """J / (k3 I2 + k2 I3): the twist of the uncorrected element over T L / (G J)."""
    (k2, k3), (I2, I3) = shear_factors, section.second_moments
    return section.torsion_constant / (k3 * I2 + k2 * I3)


# --- the section: Saint-Venant J and the slope rule ---------------------------------------


def prandtl_double_series(a, b, n_terms=1001):
    """J of an a x b rectangle from the double sine series of the Prandtl stress function.

    laplace(phi) = -2, phi = 0 on the boundary, J = 2 int phi dA =
    sum_{m, n odd} 256 a b / (pi^6 m^2 n^2 (m^2 / a^2 + n^2 / b^2)); the tail
    beyond n_terms odd indices per direction is O(1 / n_terms^3).
    """
    k = np.arange(1, 2 * n_terms, 2, dtype=float)
    m, n = k[:, None], k[None, :]
    return np.sum(256 * a * b / (np.pi**6 * m**2 * n**2 * (m**2 / a**2 + n**2 / b**2)))


@pytest.mark.parametrize("ratio, beta", [(1, 0.141), (2, 0.229), (4, 0.281), (10, 0.312)])
def test_torsion_constant_of_rectangles(ratio, beta):
    """J = beta a b^3: Timoshenko and Goodier's table (3 digits) and the Prandtl double series."""
    b = 0.01
    for section in (RectangularSection(ratio * b, b), RectangularSection(b, ratio * b)):
        J = section.torsion_constant
        assert J / (ratio * b * b**3) == pytest.approx(beta, abs=6e-4)
        assert J == pytest.approx(prandtl_double_series(ratio * b, b), rel=1e-6)


def test_torsion_constant_limits():
    """A square of side 2 a' gives 2.2492 a'^4 (docs/benchmarks.rst sec. 3 rounds it to 2.25 a'^4);
    a thin strip a b^3 / 3 (1 - 0.630 b / a) (the 1 - tanh terms vanish there)."""
    half = 0.00635
    assert RectangularSection(2 * half, 2 * half).torsion_constant == pytest.approx(
        2.2492 * half**4, rel=1e-4)
    a, b = 1.0, 1e-3
    thin = a * b**3 / 3 * (1 - 192 / np.pi**5 * (b / a) * 31 / 32 * 1.0369277551433699)
    assert RectangularSection(b, a).torsion_constant == pytest.approx(thin, rel=1e-14)
    section = RectangularSection(0.04, 0.01)
    assert section.torsion_constant < sum(section.second_moments)


@pytest.mark.parametrize("axis", [2, 3])
def test_slope_rule_sees_only_the_squared_slope_along_its_axis(axis):
    points, weights = STRIP.slope_rule(axis)
    rng = np.random.default_rng(axis)
    for f0, f2, f3 in rng.standard_normal((5, 3)):
        f = f0 + f2 * points[0] + f3 * points[1]
        I = STRIP.second_moments[1] if axis == 2 else STRIP.second_moments[0]  # int x_axis^2 dA
        assert weights @ f**2 == pytest.approx(I * (f2 if axis == 2 else f3)**2, rel=1e-13)
    assert np.all(np.abs(points) <= np.array([[STRIP.height], [STRIP.width]]) / 2)
    with pytest.raises(ValueError, match=r"^axis: expected 2 \(x2\) or 3 \(x3\), got 1$"):
        STRIP.slope_rule(1)


# --- the correction: twist, bending, shear ------------------------------------------------


@pytest.mark.parametrize("model", [{}, {"shear_factors": (1.0, 1.0)}, {"transverse": "gauss"}])
def test_strip_twists_by_saint_venant_with_the_correction(model):
    """4:1 strip, 16 elements, tip torque, linear: T L / (G J) within 1e-3 with the correction.

    Measured 1.00017 (ECM default), 1.00017 (k = 1), 1.00030 (transverse
    Gauss); the excess grows with the number of elements (1.00004 at 4,
    1.00069 at 64), where the elements get shorter than the section is high.
    Without the correction the twist is J / (k3 I2 + k2 I3) of it: measured
    0.23347 against 0.23329 (Cowper's k at nu = 0.3), 0.19840 against 0.19822
    (k = 1: the element is 5.04 times too stiff in torsion).
    """
    corrected = twist_ratio(strip(torsion="saint-venant", **model))
    assert corrected == pytest.approx(1.0, abs=1e-3)
    plain = strip(torsion="element", **model)
    k = model.get("shear_factors", STRIP.shear_factors(STEEL.nu))
    assert twist_ratio(plain) == pytest.approx(element_torsion_factor(STRIP, k), rel=2e-3)


def test_the_3333_strip_twists_by_saint_venant_with_the_correction():
    """The 3333's section field is linear in (x2, x3) too: the same correction applies.
    Measured 1.00052 with it and 0.23380 without (the 3243: 1.00017, 0.23347)."""
    element = ElementBeamANCF3333()
    assert twist_ratio(strip(torsion="saint-venant", element=element)) == pytest.approx(1.0, abs=1e-3)
    k = STRIP.shear_factors(STEEL.nu)
    assert twist_ratio(strip(torsion="element", element=element)) == pytest.approx(element_torsion_factor(STRIP, k),
                                                                rel=3e-3)


def test_square_twist_of_the_princeton_beam():
    """docs/benchmarks.rst sec. 3: aluminium, L = 0.508, square 0.5 in, Mx = 10 N m: 5.151679e-2 rad.

    The table uses J = 2.25 a^4; the series gives 2.2492 a^4, so T L / (G J)
    is 3.41e-4 larger. With the correction (20 elements) the twist is
    T L / (G J) to 3e-11 (a square has k3 I2 = k2 I3, so nothing couples the
    twist to the section distortion); without it the element is stiffer by
    1 / 0.9912 (J / (k (I2 + I3)) with Cowper's k at nu = 0.33), measured
    0.99123 of the corrected twist.
    """
    section = RectangularSection(0.0127, 0.0127)
    aluminium = Material(E=71.7e9, nu=0.33, rho=2810.0)
    L, T = 0.508, 10.0
    twists = [tip_twist(beam, linear_solution(beam, tip_torque(beam, T)))
              for beam in (strip(20, L, section, aluminium, torsion=torsion)
                           for torsion in ("saint-venant", "element"))]
    assert twists[0] == pytest.approx(T * L / (aluminium.shear_modulus * section.torsion_constant),
                                      rel=1e-8)
    assert twists[0] == pytest.approx(5.151679e-2, rel=5e-4)
    factor = element_torsion_factor(section, section.shear_factors(aluminium.nu))
    assert factor == pytest.approx(0.9912, abs=1e-4)
    assert twists[1] / twists[0] == pytest.approx(factor, rel=1e-8)


@pytest.mark.parametrize("length, n_elements", [(1.0, 16), (0.2, 16), (0.05, 8)])
@pytest.mark.parametrize("direction", [(0.0, 1.0, 0.0), (0.0, 0.0, 1.0)])
def test_bending_and_transverse_shear_do_not_change(length, n_elements, direction):
    """Tip deflection under a tip force, L/h = 25, 5 and 1.25 (shear-dominated).

    In bending about a symmetry axis the cross slopes r_x3'.r_x2 and
    r_x2'.r_x3 vanish, so the correction stores nothing: measured relative
    changes 3e-28 (L/h = 25), 1e-13 (5), 3e-14 (1.25), round-off of the solve.
    """
    tips = []
    for torsion in ("element", "saint-venant"):
        beam = strip(n_elements, length, torsion=torsion)
        e = linear_solution(beam, beam.point_force(length, direction))
        tips.append(beam.position(e, length) - beam.position(beam.e0, length))
    assert np.abs(tips[1] - tips[0]).max() < 1e-11 * np.abs(tips[0]).max()


def test_lateral_torsional_buckling_of_a_strip_needs_the_correction():
    """The coupled bending-torsion case: a 4:1 cantilever strip under a tip load in its stiff plane.

    Prandtl's critical load 4.013 sqrt(E I2 G J) / L^2 (Timoshenko and Gere,
    Theory of Elastic Stability, sec. 6.4) is 3198 N; the prebuckling
    deflection raises it to first order by 1 / sqrt((1 - I2/I3)(1 - GJ/(E I3)))
    to 3445 N (Trahair, Flexural-Torsional Buckling of Structures, 1993).
    Bisected on the stability of the equilibrium (16 elements): 3540 N with the
    correction (1.028 times the latter; 3523 N at 64 elements), 9927 N
    without it, 2.8 times too high.
    """
    E, G = STEEL.E, STEEL.shear_modulus
    (I2, I3), J = STRIP.second_moments, STRIP.torsion_constant
    critical = 4.013 * np.sqrt(E * I2 * G * J) / LENGTH**2
    critical /= np.sqrt((1 - I2 / I3) * (1 - G * J / (E * I3)))

    def unstable(beam, P):
        result = solve_static(beam.internal_force_and_tangent, beam.e0,
                              free_coordinates(beam, clamp(beam, 0)),
                              beam.point_force(LENGTH, (0.0, -P, 0.0)))
        return result.stability.negative > 0

    corrected, plain = strip(torsion="saint-venant"), strip(torsion="element")
    assert not unstable(corrected, 1.0 * critical) and unstable(corrected, 1.05 * critical)
    assert not unstable(plain, 2.5 * critical)


@pytest.mark.parametrize("model, expected", [
    ({}, "saint-venant"), ({"transverse": "gauss"}, "saint-venant"),
    ({"element": ElementBeamANCF3333()}, "saint-venant"),
    ({"elasticity": "svk", "transverse": "gauss"}, "element"),
    pytest.param({"elasticity": "neo-hookean", "transverse": "gauss"}, "element",
                 marks=pytest.mark.filterwarnings("ignore::ancf_fem.errors.PoissonLockingWarning"))])
def test_the_default_corrects_torsion_wherever_the_law_supports_it(model, expected):
    """``torsion="auto"``: the correction with the ECM law (the only law it is defined for)."""
    beam = strip(2, **model)
    assert beam.torsion == expected
    named = strip(2, torsion=expected, **model)
    e = deformed(beam, amplitude=1e-3)
    f, K = beam.internal_force_and_tangent(e)
    f_named, K_named = named.internal_force_and_tangent(e)
    assert np.array_equal(f, f_named) and abs(K - K_named).max() == 0


def test_combined_bending_and_torsion_converges_to_the_beam_theory_only_with_the_default():
    """Cantilever strip, L/h = 5, tip force P e3 at the section edge x2 = h/2: bending plus a torque P h/2.

    The load point moves by w = P L^3 / (3 E I2) + P L / (k3 G A) + (P h/2) L (h/2) / (G J)
    (Timoshenko bending, Saint-Venant twist; the twist's share of w is 2.26 %).
    The default converges to it at the observed order 2 (measured errors
    -3.8e-3, -9.6e-4, -2.4e-4 at 8, 16, 32 elements). The element's own
    torsion converges, at the same order, to w less (1 - J / (k3 I2 + k2 I3))
    of the twist share: -1.73 % here (its twist is 0.233 of Saint-Venant's),
    the limit extrapolated from 16 and 32 elements at order 2.
    """
    length, h, P = 0.2, STRIP.height, 1.0
    E, G, A = STEEL.E, STEEL.shear_modulus, STRIP.area
    (I2, _), J = STRIP.second_moments, STRIP.torsion_constant
    k3 = STRIP.shear_factors(STEEL.nu)[1]
    twist_share = (P * h / 2) * length * (h / 2) / (G * J)
    reference = P * length**3 / (3 * E * I2) + P * length / (k3 * G * A) + twist_share

    def errors(torsion):
        out = []
        for n_elements in (8, 16, 32):
            beam = strip(n_elements, length, torsion=torsion)
            e = linear_solution(beam, beam.point_force(length, (0.0, 0.0, P), (h / 2, 0.0)))
            moved = beam.position(e, length, (h / 2, 0.0)) - beam.position(beam.e0, length, (h / 2, 0.0))
            out.append(moved[2] / reference - 1)
        return np.array(out)

    default = errors("auto")
    orders = np.log2(default[:-1] / default[1:])
    assert np.all((orders > 1.9) & (orders < 2.1)) and abs(default[-1]) < 3e-4
    element = errors("element")
    limit = element[2] + (element[2] - element[1]) / 3
    deficit = (1 - element_torsion_factor(STRIP, STRIP.shear_factors(STEEL.nu))) * twist_share
    assert limit == pytest.approx(-deficit / reference, rel=1e-3)
    assert abs(element[-1]) > 50 * abs(default[-1])


# --- energy structure ---------------------------------------------------------------------


BEAMS = {name: build(torsion="saint-venant", **model)
         for name, build, model in (("straight", straight, {}), ("curved", curved, {}),
                                    ("straight gauss", straight, {"transverse": "gauss"}),
                                    ("curved k", curved, {"shear_factors": (0.8, 0.9)}),
                                    ("straight 3x2x2", straight, {"n_axial": 3, "n_section": 2}))}


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_rigid_motions_stay_stress_free(name):
    beam = BEAMS[name]
    scale = beam.material.E * beam.section.area
    rng = np.random.default_rng(3)
    for _ in range(5):
        e = rigidly_moved(beam, rotation(rng.standard_normal(4)), 10 * rng.standard_normal(3))
        assert np.abs(beam.internal_force(e)).max() < 1e-12 * scale
        f_forms = beam.assemble_forms(e)[0]
        assert np.abs(f_forms).max() < 1e-12 * scale
        assert abs(beam.strain_energy(e)) < 1e-20 * scale


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_tangent_matches_central_differences_and_is_symmetric(name):
    beam = BEAMS[name]
    e = deformed(beam)
    K = beam.internal_force_and_tangent(e)[1].toarray()
    np.testing.assert_allclose(central_differences(beam.internal_force, e), K,
                               atol=1e-7 * np.abs(K).max())
    assert np.abs(K - K.T).max() < 1e-13 * np.abs(K).max()


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_force_is_energy_gradient_and_fast_path_reproduces_forms(name):
    beam = BEAMS[name]
    e = deformed(beam)
    f, K = beam.internal_force_and_tangent(e)
    np.testing.assert_allclose(central_differences(beam.strain_energy, e), f,
                               atol=1e-7 * np.abs(f).max())
    f_forms, K_forms = beam.assemble_forms(e)
    assert np.abs(f_forms - f).max() < 1e-12 * np.abs(f).max()
    assert abs(K_forms - K).max() < 1e-12 * abs(K).max()
    U_forms = sum(asm(forms.strain_energy(law), basis, position=basis.interpolate(e), frame=frame)
                  for law, basis, frame in beam.terms)
    assert U_forms == pytest.approx(beam.strain_energy(e), rel=1e-12)


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_clamped_reference_tangent_is_positive_definite(name):
    """With c > 0 the corrected energy is c times the cross-slope energy (every accepted rule,
    n_section >= 2, integrates the slope energies exactly): the element keeps its six
    rigid-body modes and gains no negative one."""
    beam = BEAMS[name]
    element = inertia(beam.assembler.element_tangent(beam.e0, 0))
    assert (element.negative, element.zero) == (0, 6)
    K = beam.internal_force_and_tangent(beam.e0)[1].toarray()
    free = free_coordinates(beam, clamp(beam, 0))
    assert np.linalg.eigvalsh(K[np.ix_(free, free)])[0] > 0


def test_the_correction_is_two_extra_terms_of_the_ecm_model():
    plain, corrected = strip(4, torsion="element"), strip(4, torsion="saint-venant")
    assert len(corrected.terms) == len(plain.terms) + 2
    c = element_torsion_factor(STRIP, STRIP.shear_factors(STEEL.nu))
    G, (k2, k3) = STEEL.shear_modulus, STRIP.shear_factors(STEEL.nu)
    plain_laws = [law.voigt for law, _, _ in plain.terms]
    along_x2, along_x3 = (law.voigt for law, _, _ in corrected.terms
                          if not any(np.array_equal(law.voigt, D) for D in plain_laws))
    assert along_x2[4, 4] == pytest.approx((c - 1) * k2 * G) and np.count_nonzero(along_x2) == 1
    assert along_x3[5, 5] == pytest.approx((c - 1) * k3 * G) and np.count_nonzero(along_x3) == 1


# --- validation ---------------------------------------------------------------------------


def test_torsion_option_is_validated():
    with pytest.raises(ValueError, match=r"^torsion: expected one of \('auto', 'saint-venant', "
                                         r"'element'\), got 'warping'$"):
        strip(2, torsion="warping")
    with pytest.raises(ValueError, match=r"^torsion: expected one of .*, got None; None, the "
                                         r"element's own stiffness before, is now named 'element'$"):
        strip(2, torsion=None)
    with pytest.raises(ValueError, match=r"^torsion: 'saint-venant' is only used with "
                                         r"elasticity='ecm', got elasticity='svk'; pass "
                                         r"torsion='element' or 'auto'$"):
        strip(2, torsion="saint-venant", elasticity="svk", transverse="gauss")
    class PlainSection:  # a section without a torsion constant
        area, quadrature, section_point = STRIP.area, STRIP.quadrature, STRIP.section_point
        centre, shear_factors = STRIP.centre, STRIP.shear_factors

    with pytest.raises(TypeError, match=r"^section: expected a cross-section with torsion_constant"):
        strip(2, section=PlainSection(), torsion="saint-venant")
    assert strip(2, section=PlainSection()).torsion == "element"
    with pytest.raises(ValueError, match=r"^J: expected a finite number in \(0, inf\), got -1.0$"):
        forms.materials.torsion_correction(1.0, 0.3, -1.0, (1.0, 1.0))


def test_a_section_without_what_the_law_needs_is_named():
    class BareSection:  # what every law needs, but no ECM centre rule and no shear factors
        area, quadrature, section_point = STRIP.area, STRIP.quadrature, STRIP.section_point

    with pytest.raises(TypeError, match=r"^section: expected a cross-section such as "
                                        r"RectangularSection, got BareSection without centre, "
                                        r"shear_factors$"):
        strip(2, section=BareSection())
    with pytest.raises(TypeError, match=r"without centre$"):
        strip(2, section=BareSection(), shear_factors=(1.0, 1.0))
    assert strip(2, section=BareSection(), elasticity="svk", transverse="gauss").torsion == "element"
