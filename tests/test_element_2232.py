"""ElementBeamANCF2232 and PlanarBeam: the element test battery of DESIGN.md for the planar beam."""

import sys
from pathlib import Path

import numpy as np
import pytest
from skfem import ElementVector, MeshLine1

from ancf_fem import (Beam, ElementBeamANCF2232, Material, PlanarBeam, RectangularSection, System,
                      curved_planar_beam, forms, straight_beam, straight_planar_beam)
from ancf_fem.elastica import elastica_tip_load
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.forms.materials import LinearElasticLaw, plane_stress_voigt
from ancf_fem.forms.strain import from_voigt, to_voigt, voigt_pairs
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers.static import solve_static

from conftest import central_differences

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))
import cantilever  # noqa: E402

SECTION = RectangularSection(height=0.05, width=0.03)
STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)
STEEL_NU0 = Material(E=2.1e11, nu=0.0, rho=7850.0)
#: Every elastic model of the planar beam, named in full as in conftest.MODELS.
MODELS = {
    "svk": {"elasticity": "svk", "transverse": "gauss"},
    "ecm": {"elasticity": "ecm", "shear_factor": 0.8, "transverse": "gauss"},
    "svk-nodal": {"elasticity": "svk", "material": STEEL_NU0, "transverse": "nodal"},
    "ecm-nodal": {"elasticity": "ecm", "shear_factor": 0.8, "transverse": "nodal"},
}


def straight(n_elements=3, material=STEEL, **kwargs):
    """A straight planar beam of length 1 along a skew direction."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    e0 = straight_planar_beam(mesh, origin=(0.1, -0.2), direction=(1.0, 2.0))
    return PlanarBeam(mesh, e0, SECTION, material, **kwargs)


def arc(mesh, radius=1.0):
    """e0 of the arc of ``radius`` from the origin along +x, bending towards +y."""
    phi = mesh.p[0] / radius
    return curved_planar_beam(mesh, np.column_stack([radius * np.sin(phi), radius * (1 - np.cos(phi))]),
                              np.column_stack([np.cos(phi), np.sin(phi)]))


def curved(n_elements=3, material=STEEL, **kwargs):
    """A quarter circle of radius 1."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, np.pi / 2, n_elements + 1))
    return PlanarBeam(mesh, arc(mesh), SECTION, material, **kwargs)


BUILDS = {"straight": straight, "curved": curved}
BEAMS = {(geometry, model): build(**MODELS[model])
         for geometry, build in BUILDS.items() for model in MODELS}
CASES = sorted(BEAMS)


def rotation(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def rigidly_moved(beam, angle, c):
    """Coordinates after the rigid motion x -> R x + c: positions move, gradients rotate (6 per node)."""
    nodal = beam.e0.reshape(-1, 3, 2) @ rotation(angle).T
    nodal[:, 0] += c
    return nodal.ravel()


def deformed(beam, amplitude=0.02, seed=0):
    """A large, smooth, non-rigid state: a rigid motion plus random nodal perturbations."""
    rng = np.random.default_rng(seed)
    e = rigidly_moved(beam, rng.uniform(-np.pi, np.pi), rng.standard_normal(2))
    return e + amplitude * rng.standard_normal(beam.n_dofs)


# The element ---------------------------------------------------------------------------------

def test_shape_functions_interpolate_nodal_coordinates():
    """r, r_x1, r_x2 at xi = 0 and 1 are the nodal vectors of e (Shabana (2023), eq. 3 without x3)."""
    element, lengths = ElementBeamANCF2232(), np.array([0.7])
    e = np.random.default_rng(1).standard_normal(12)
    for node, xi in enumerate((0.0, 1.0)):
        X = np.array([[xi], [0.0]])
        value = sum(element.shape_function(i, X, lengths)[0][0, 0] * e[2 * i:2 * i + 2]
                    for i in range(6))
        derivatives = sum(np.outer(e[2 * i:2 * i + 2], element.shape_function(i, X, lengths)[1][:, 0, 0])
                          for i in range(6))
        nodal = e[6 * node:6 * node + 6].reshape(3, 2)
        np.testing.assert_allclose(value, nodal[0], atol=1e-14)
        # d/dxi = l d/dx1; d/dx2 directly.
        np.testing.assert_allclose(derivatives / [lengths[0], 1], nodal[1:].T, atol=1e-14)


def test_shape_function_derivatives_match_finite_differences():
    element, lengths = ElementBeamANCF2232(), np.array([0.7, 1.3])
    X, h = np.array([[0.3, 0.8], [-0.02, 0.01]]), 1e-6
    for i in range(6):
        derivatives = element.shape_function(i, X, lengths)[1]
        for k in range(2):
            step = np.zeros((2, 1))
            step[k] = h
            difference = (element.shape_function(i, X + step, lengths)[0]
                          - element.shape_function(i, X - step, lengths)[0]) / (2 * h)
            # cubic in xi: central differences err by h^2 |s'''| / 6 < 1e-11
            np.testing.assert_allclose(derivatives[k], difference, atol=1e-9)


def test_dof_order_is_ancf_order():
    """ElementVector(ElementBeamANCF2232(), 2) numbers node k as [r, r_x1, r_x2] at 6 k."""
    beam = straight()
    for node in range(beam.n_nodes):
        dofs = beam.basis.get_dofs(nodes=np.array([node]))
        order = [dofs.nodal[f"{n}^{c}"][0] for n in ("u", "u_x1", "u_x2") for c in (1, 2)]
        assert order == list(range(6 * node, 6 * node + 6))
    assert beam.dof_label(9) == "node 1 r_x1.y"


# Rigid motions, tangent, energy, symmetry ------------------------------------------------------

# Strains at round-off (~1e-15 for O(1) coordinates and translations up to 50) leave forces of
# ~1e-15 E A / l: allow 1e-12 E A.
STRAIN_TOL = 1e-13


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("angle, translation", [(0.3, (1.0, -2.0)), (2.5, (-40.0, 30.0)),
                                                (-3.0, (5.0, 0.0)), (np.pi, (0.0, 50.0))])
def test_rigid_motion_gives_zero_strain_and_force(case, angle, translation):
    beam = BEAMS[case]
    e = rigidly_moved(beam, angle, np.array(translation))
    for _, basis, _ in beam.terms:
        assert np.abs(forms.green_lagrange(basis.interpolate(e).grad)).max() < STRAIN_TOL
    scale = beam.material.E * beam.section.area
    assert np.abs(beam.internal_force(e)).max() < 1e-12 * scale
    assert np.abs(beam.assemble_forms(e)[0]).max() < 1e-12 * scale
    assert abs(beam.strain_energy(e)) < 1e-20 * scale


@pytest.mark.parametrize("case", CASES)
def test_tangent_matches_central_differences(case):
    beam = BEAMS[case]
    e = deformed(beam)
    K = beam.internal_force_and_tangent(e)[1].toarray()
    # f is a cubic polynomial in e: the central difference errs by h^2 f'''/6
    # (~1e-12 |K| for h = 1e-6) plus round-off eps |f| / h (~1e-10 |K|).
    np.testing.assert_allclose(central_differences(beam.internal_force, e), K,
                               atol=1e-7 * np.abs(K).max())


@pytest.mark.parametrize("case", CASES)
def test_internal_force_is_energy_gradient(case):
    beam = BEAMS[case]
    e = deformed(beam)
    f = beam.internal_force(e)
    # U is quartic in e: the central difference errs by h^2 U'''/6 plus eps |U| / h.
    np.testing.assert_allclose(central_differences(beam.strain_energy, e), f,
                               atol=1e-7 * np.abs(f).max())


@pytest.mark.parametrize("case", CASES)
def test_tangent_is_symmetric(case):
    K = BEAMS[case].internal_force_and_tangent(deformed(BEAMS[case]))[1].toarray()
    assert np.abs(K - K.T).max() < 1e-13 * np.abs(K).max()


@pytest.mark.parametrize("case", CASES)
def test_clamped_reference_tangent_is_positive_definite(case):
    """No zero-energy or indefinite modes, also with the split rules."""
    beam = BEAMS[case]
    K = beam.internal_force_and_tangent(beam.e0)[1].toarray()
    free = free_coordinates(beam, clamp(beam, 0))
    eigenvalues = np.linalg.eigvalsh(K[np.ix_(free, free)])
    # Measured condition numbers below 1e6 for these stubby beams: a margin of 1e4.
    assert eigenvalues.min() > 1e-10 * eigenvalues.max()


@pytest.mark.parametrize("case", CASES)
def test_fast_path_reproduces_form_assembly(case):
    beam = BEAMS[case]
    e = deformed(beam, seed=5)
    f_stock, K_stock = beam.assemble_forms(e)
    f_fast, K_fast = beam.internal_force_and_tangent(e)
    assert np.abs(f_fast - f_stock).max() < 1e-12 * np.abs(f_stock).max()
    assert abs(K_fast - K_stock).max() < 1e-12 * abs(K_stock).max()
    previous = deformed(beam, seed=6)
    f_stock, K_stock = beam.assemble_forms(e, previous)
    f_fast, K_fast = beam.discrete_gradient_force_and_tangent(previous, e)
    assert np.abs(f_fast - f_stock).max() < 1e-12 * np.abs(f_stock).max()
    assert abs(K_fast - K_stock).max() < 1e-12 * abs(K_stock).max()


@pytest.mark.parametrize("case", CASES)
def test_discrete_gradient_is_exact(case):
    """U(e) - U(e_n) = f(e_n, e) . (e - e_n) for the quadratic energies (Simo and Tarnow 1992)."""
    beam = BEAMS[case]
    e, previous = deformed(beam, seed=1), deformed(beam, seed=2)
    f = beam.discrete_gradient_force_and_tangent(previous, e)[0]
    change = beam.strain_energy(e) - beam.strain_energy(previous)
    assert f @ (e - previous) == pytest.approx(change, rel=1e-12)


# Mass, gravity, patch test -------------------------------------------------------------------

def test_mass_and_gravity_are_exact_on_a_straight_beam():
    """4 x 2 points integrate rho S^T S (degree 6 x 2) exactly: mass rho b h L in x and y, and
    gravity gives each element end rho A g l / 2 on r and -+ rho A g l^2 / 12 on r_x1."""
    beam = straight(n_elements=4)
    M = beam.mass_matrix()
    mass = beam.material.rho * SECTION.area * 1.0
    for component in range(2):
        translation = np.zeros(beam.n_dofs)
        translation[component::6] = 1.0
        assert translation @ M @ translation == pytest.approx(mass, rel=1e-13)
    g = np.array([3.0, -9.81])
    q = beam.gravity((*g, 0.0)).reshape(-1, 3, 2)
    l, rho_a = 0.25, beam.material.rho * SECTION.area
    expected = np.zeros_like(q)
    expected[:, 0] = rho_a * g * l * np.array([0.5, 1, 1, 1, 0.5])[:, None]
    expected[0, 1], expected[-1, 1] = rho_a * g * l**2 / 12, -rho_a * g * l**2 / 12
    expected[:, 2] = 0.0  # int x2 dA = 0
    np.testing.assert_allclose(q, expected, atol=1e-13 * rho_a)


def test_curved_mass_converges_to_density_times_arc_volume():
    """r_x2 is interpolated linearly, so |r_x2| < 1 inside an element of an arc and the
    volume is short by O(h^2): measured -2.3e-2, -5.7e-3, -1.4e-3, order 2.00."""
    errors = []
    for n in (3, 6, 12):
        beam = curved(n)
        translation = np.zeros(beam.n_dofs)
        translation[0::6] = 1.0
        exact = beam.material.rho * SECTION.area * np.pi / 2
        errors.append(abs(translation @ beam.mass_matrix() @ translation - exact) / exact)
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert np.all(np.abs(orders - 2) < 0.05), orders


@pytest.mark.parametrize("model", sorted(MODELS))
def test_uniform_stretch_patch(model):
    """A uniaxial stress state is represented exactly: stretch 1 + eps along the axis and the
    free transverse contraction E22 = -nu E11 of plane stress, so S = diag(E E11, 0), and the
    only nodal forces are the end forces -+ E E11 (1 + eps) A along the axis."""
    kwargs = {k: v for k, v in MODELS[model].items() if k != "material"}
    material = MODELS[model].get("material", STEEL)
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 4))
    beam = PlanarBeam(mesh, straight_planar_beam(mesh), SECTION, material, **kwargs)
    eps = 0.2
    E11 = ((1 + eps) ** 2 - 1) / 2
    E22 = -material.nu * E11
    nodal = beam.e0.reshape(-1, 3, 2).copy()
    nodal[:, 0, 0] *= 1 + eps                   # positions x -> (1 + eps) x
    nodal[:, 1, 0] *= 1 + eps                   # r_x1 = (1 + eps, 0)
    nodal[:, 2, 1] *= np.sqrt(1 + 2 * E22)      # r_x2 = (0, sqrt(1 + 2 E22))
    e = nodal.ravel()
    for _, basis, _ in beam.terms:
        E = forms.green_lagrange(basis.interpolate(e).grad)
        expected = np.diag([E11, E22])
        assert np.abs(E - expected[:, :, None, None]).max() < 1e-14
    force = material.E * E11 * (1 + eps) * SECTION.area
    f = beam.internal_force(e).reshape(-1, 3, 2)
    reference = np.zeros_like(f)
    reference[0, 0, 0], reference[-1, 0, 0] = -force, force
    # Shear factors only scale shear terms, which vanish here.
    np.testing.assert_allclose(f, reference, atol=1e-11 * force)


# Static cases --------------------------------------------------------------------------------

LENGTH = 1.0


def small_load_tip(n_elements, nu, section=RectangularSection(0.02, 0.02), **model):
    """Tip deflection under P = 1e-4 EI/L^2, with the Euler-Bernoulli and shear parts of Timoshenko's."""
    material = Material(E=1e9, nu=nu, rho=1.0)
    EI = material.E * section.second_moments[1]
    P = 1e-4 * EI / LENGTH**2
    mesh = MeshLine1.init_tensor(np.linspace(0, LENGTH, n_elements + 1))
    beam = PlanarBeam(mesh, straight_planar_beam(mesh), section, material, **model)
    result = solve_static(beam.internal_force_and_tangent, beam.e0,
                          free_coordinates(beam, clamp(beam, 0)), beam.point_force(LENGTH, (0.0, -P)))
    k = section.shear_factors(nu)[1]
    bending, shear = P * LENGTH**3 / (3 * EI), P * LENGTH / (k * material.shear_modulus * section.area)
    return -beam.position(result.e, LENGTH)[1], bending, shear


@pytest.mark.parametrize("nu", [0.0, 0.3])
@pytest.mark.parametrize("transverse", ["nodal", "gauss"])
def test_small_load_cantilever_matches_timoshenko(nu, transverse):
    """Tip deflection P L^3 / (3 E I) + P L / (k G A) (plane stress: E is Young's modulus).

    r_x2 is linear in an element, so the curvature is constant per element:
    the bending part is the midpoint rule of int M (L - x) / (E I) dx, short
    by exactly 1 / (4 n^2) of itself (measured -0.2500, -0.0625, -1.5625e-2,
    -3.909e-3 of the total at 1, 2, 4, 8 elements: order 2.00). With that
    known error removed, what remains is the shear part's O(h): the clamp
    fixes r_x1 and so forbids the shear slope P / (k G A) of the centreline
    at the root in the first element, measured shear / (8 n) (1.8e-6 of the
    total at 16 elements, L/h = 50, shear 2.4e-4 of the total); the
    geometric nonlinearity at P = 1e-4 EI/L^2 is ~1e-8. The tolerance is
    twice that boundary term.
    """
    n = 16
    tip, bending, shear = small_load_tip(n, nu, transverse=transverse)
    timoshenko = bending + shear
    assert tip == pytest.approx(timoshenko, rel=1.01 / (4 * n**2))
    midpoint = bending * (1 - 1 / (4 * n**2)) + shear
    assert tip == pytest.approx(midpoint, rel=shear / (4 * n * timoshenko))
    errors = [abs(small_load_tip(m, nu, transverse=transverse)[0] - timoshenko) / timoshenko
              for m in (4, 8)] + [abs(tip - timoshenko) / timoshenko]
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert np.all(np.abs(orders - 2) < 0.01), orders


def test_plane_stress_svk_locks_by_one_minus_nu_squared_and_ecm_does_not():
    """r_x2 does not vary across the height, so E22 cannot follow -nu E11 in bending: the
    plane-stress SVK law bends with E / (1 - nu^2), the deflection is x (1 - nu^2) = 0.91
    (measured 0.9091 at nu = 0.3, 16 elements; the discretization error is 1e-3, shear
    2e-4); the ECM split bends with E (as :func:`test_small_load_cantilever_matches_timoshenko`)."""
    nu = 0.3
    tip, bending, shear = small_load_tip(16, nu, elasticity="svk", transverse="gauss")
    assert tip / (bending + shear) == pytest.approx(1 - nu**2, rel=2e-3)


def test_small_load_agrees_with_the_3243_in_a_plane():
    """The 3243 bending in its x1-x2 plane under the same load (nu = 0.3, ECM): the linear
    responses agree to 3.5e-10 (measured); the models differ only in the section's transverse
    kinematics, which the linear in-plane bending of a symmetric section does not excite."""
    nu, n, section = 0.3, 16, RectangularSection(0.01, 0.01)
    material = Material(E=2.1e11, nu=nu, rho=7850.0)
    P = 1e-4 * material.E * section.second_moments[1]
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, n + 1))
    planar = PlanarBeam(mesh, straight_planar_beam(mesh), section, material)
    beam = Beam(mesh, straight_beam(mesh), section, material)
    tips = []
    for body, force in ((planar, (0.0, -P)), (beam, (0.0, -P, 0.0))):
        result = solve_static(body.internal_force_and_tangent, body.e0,
                              free_coordinates(body, clamp(body, 0)), body.point_force(1.0, force))
        tips.append(body.position(result.e, 1.0)[:2] - [1.0, 0.0])
    assert np.linalg.norm(tips[0] - tips[1]) < 1e-8 * np.linalg.norm(tips[1])


def planar_cantilever(n_elements, transverse="nodal", k=3.0):
    """The k = 3 cantilever of demos/cantilever.py (L = 1, h = b = 0.01, nu = 0) with the 2232."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, cantilever.LENGTH, n_elements + 1))
    beam = PlanarBeam(mesh, straight_planar_beam(mesh), cantilever.SECTION, cantilever.MATERIAL,
                      transverse=transverse)
    load = k * cantilever.MATERIAL.E * cantilever.SECTION.second_moments[1] / cantilever.LENGTH**2
    result = solve_static(beam.internal_force_and_tangent, beam.e0,
                          free_coordinates(beam, clamp(beam, 0)),
                          beam.point_force(cantilever.LENGTH, (0.0, -load)))
    return beam.position(result.e, cantilever.LENGTH)


@pytest.mark.parametrize("transverse", ["nodal", "gauss"])
def test_large_deflection_reproduces_the_3243_at_nu_zero(transverse):
    """At nu = 0 the 3243 bending in a plane keeps r_x3 = e_z and the laws are diagonal, so its
    strain energy is that of the 2232: the tips agree to round-off (measured 1e-15 L)."""
    for n in (4, 8):
        tip_3243 = cantilever.solve_cantilever(3.0, n, transverse)[2]
        assert np.abs(planar_cantilever(n, transverse) - tip_3243[:2]).max() < 1e-12
        assert abs(tip_3243[2]) < 1e-15


def test_large_deflection_against_elastica_and_convergence_order():
    """k = 3, L/h = 100, nu = 0: tip error against the elastica and observed orders.

    Against the elastica, measured 1.9e-1, 1.7e-2, 2.0e-3, 6.7e-4, 2.2e-4, 1.1e-4 L at
    2 ... 64 elements with nodal E22, levelling off at the model difference of the
    extensible, shear-deformable rod (7.7e-5 L at 256); with Gauss-integrated E22 the
    element locks under large rotations: 7.9e-3 L at 16 elements, 12 times more. Against a
    256-element solution the nodal variant converges at O(h^2) (constant curvature per
    element): orders 2.01 (16 -> 32) and 2.09 (32 -> 64, raised by the reference's own
    error).
    """
    exact = elastica_tip_load(3.0)
    elastica = cantilever.LENGTH * np.array([1 - exact.tip_shortening, -exact.tip_deflection])
    tips = {n: planar_cantilever(n) for n in (16, 32, 64, 256)}
    nodal = np.linalg.norm(tips[16] - elastica)
    assert nodal < 1e-3 * cantilever.LENGTH
    assert np.linalg.norm(planar_cantilever(16, "gauss") - elastica) > 5 * nodal
    errors = np.array([np.linalg.norm(tips[n] - tips[256]) for n in (16, 32, 64)])
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(orders - 2) < 0.25), orders


# The body in a system, loads and points ------------------------------------------------------

def test_point_force_and_position_use_the_shape_functions():
    beam = straight(n_elements=2)
    force, x2 = np.array([1.0, -2.0]), 0.02
    q = beam.point_force(0.75, force, x2)
    lengths = beam.mapping.lengths[[1]]
    expected = np.zeros(beam.n_dofs)
    e = deformed(beam)
    position = np.zeros(2)
    for i in range(6):
        s = ElementBeamANCF2232().shape_function(i, np.array([[0.5], [x2]]), lengths)[0][0, 0]
        dofs = beam.dofs.element_dofs[2 * i:2 * i + 2, 1]
        expected[dofs] += s * force
        position += s * e[dofs]
    np.testing.assert_allclose(q, expected, atol=1e-15)
    np.testing.assert_allclose(beam.position(e, 0.75, x2), position, atol=1e-14)
    d = np.array([1.0, 2.0]) / np.sqrt(5)
    np.testing.assert_allclose(beam.position(beam.e0, 0.75, x2),
                               [0.1, -0.2] + 0.75 * d + x2 * np.array([-d[1], d[0]]), atol=1e-15)


def test_planar_beam_is_a_system_body():
    """Gravity and mass through a System; a clamped planar beam under its own weight sags
    by the uniform-load value q L^4 / (8 E I) + q L^2 / (2 k G A) (plane stress, ECM).

    With constant curvature per element the bending part is short by 1 / (3 n^2) of itself
    (measured 0.3337, 0.3341, 0.3349 / n^2 at 4, 8, 16 elements, the drift being the shear
    term's root boundary layer of :func:`test_small_load_cantilever_matches_timoshenko`)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 17))
    section, material = RectangularSection(0.02, 0.02), Material(E=1e9, nu=0.3, rho=1.0)
    beam = PlanarBeam(mesh, straight_planar_beam(mesh), section, material)
    g = 1e-5 * material.E * section.second_moments[1] / (material.rho * section.area)
    system = System(gravity=(0.0, -g, 0.0))
    system.add(beam)
    np.testing.assert_array_equal(system.gravity_force(), beam.gravity((0.0, -g, 0.0)))
    assert abs(system.mass_matrix() - beam.mass_matrix()).max() == 0.0
    result = solve_static(system.internal_force_and_tangent, system.e0,
                          free_coordinates(beam, clamp(beam, 0)), system.gravity_force())
    q = material.rho * section.area * g
    k = section.shear_factors(material.nu)[1]
    bending = q / (8 * material.E * section.second_moments[1])
    shear = q / (2 * k * material.shear_modulus * section.area)
    n = mesh.t.shape[1]
    assert -beam.position(result.e, 1.0)[1] == pytest.approx(bending + shear, rel=1.01 / (3 * n**2))


# Strains and laws in the plane ---------------------------------------------------------------

def test_planar_strain_and_voigt_round_trip():
    F = np.array([[1.1, 0.2], [-0.3, 0.9]])[:, :, None]
    E = forms.green_lagrange(F)
    np.testing.assert_allclose(E[..., 0], (F[..., 0].T @ F[..., 0] - np.eye(2)) / 2, atol=1e-16)
    v = to_voigt(E)
    np.testing.assert_allclose(v[:, 0], [E[0, 0, 0], E[1, 1, 0], 2 * E[0, 1, 0]])
    np.testing.assert_allclose(from_voigt(np.array([1.0, 2.0, 3.0])), [[1.0, 3.0], [3.0, 2.0]])
    assert voigt_pairs(2) == ((0, 0), (1, 1), (0, 1))


def test_plane_stress_law_and_planar_ecm_sum():
    """S22 = 0 under E22 = -nu E11 (uniaxial plane stress); with k = 1 the ECM parts sum to it."""
    E, nu = 2.0, 0.3
    law = forms.st_venant_kirchhoff(E, nu, plane_stress=True)
    S = law.stress(np.diag([1.0, -nu])[:, :, None])
    np.testing.assert_allclose(S[..., 0], [[E, 0.0], [0.0, 0.0]], atol=1e-15)
    full, centre = forms.planar_enhanced_continuum(E, nu, 1.0)
    np.testing.assert_allclose(full.voigt + centre.voigt, plane_stress_voigt(E, nu), atol=1e-15)
    assert full.dim == centre.dim == 2


# Bad input -----------------------------------------------------------------------------------

MESH = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
E0 = straight_planar_beam(MESH)


@pytest.mark.parametrize("arguments, error, words", [
    ({"mesh": "mesh"}, TypeError, "mesh: expected a skfem.MeshLine1"),
    ({"section": 0.01}, TypeError, "section: expected an ancf_fem.RectangularSection"),
    ({"material": None}, TypeError, "material: expected an ancf_fem.Material"),
    ({"elasticity": "neo-hooke"}, ValueError, "elasticity: expected one of"),
    ({"transverse": "lobatto"}, ValueError, "transverse: expected one of"),
    ({"elasticity": "svk"}, ValueError, "transverse: 'nodal' needs the transverse strains decoupled"),
    ({"elasticity": "svk", "transverse": "gauss", "shear_factor": 0.8}, ValueError,
     "shear_factor: only used with elasticity='ecm'"),
    ({"shear_factor": -1.0}, ValueError, "shear_factor: expected a finite number in (0, inf)"),
    ({"e0": E0[:-1]}, ValueError, "e0: expected a vector of shape (18,)"),
    ({"e0": E0 * np.tile([1, 1, 1.1, 1.1, 1, 1], 3)}, ValueError,
     "e0: expected unit gradients r_x1, r_x2 at every node"),
    ({"e0": E0 * np.tile([2, 2, 1, 1, 1, 1], 3)}, ValueError,
     "e0: the reference centreline of element 0 is 1 long but the mesh gives the element length 0.5"),
    ({"e0": E0 * np.tile([1, 1, 1, 1, -1, -1], 3)}, ValueError,
     "e0: the reference Jacobian dX/d(x1, x2) is singular or inverted"),
    ({"n_axial": 2}, ValueError, "leaves 2 zero- or negative-energy mode(s) per element besides the 3 rigid"),
    ({"n_section": 1}, ValueError, "the ElementBeamANCF2232 needs n_axial >= 3 and n_section >= 2"),
    ({"geometry_tolerance": 0.0}, ValueError, "geometry_tolerance: expected a finite number"),
])
def test_bad_arguments_are_named(arguments, error, words):
    given = {"mesh": MESH, "e0": E0, "section": SECTION, "material": STEEL, **arguments}
    with pytest.raises(error) as caught:
        PlanarBeam(**given)
    assert words in str(caught.value)


def test_bad_loads_points_and_states_are_named():
    beam = straight()
    with pytest.raises(ValueError, match=r"force: expected shape \(2,\), got shape \(3,\)"):
        beam.point_force(1.0, (0.0, 1.0, 0.0))
    with pytest.raises(ValueError, match="g: expected no z component for a planar body"):
        beam.gravity((0.0, 0.0, -9.81))
    with pytest.raises(ValueError, match=r"section_point: expected x2 with \|x2\| <= 0.025, got 0.03"):
        beam.position(beam.e0, 0.5, 0.03)
    collapsed = beam.e0.reshape(-1, 3, 2).copy()
    collapsed[:, 2] *= -1  # r_x2 turned by 180 degrees: det F = -1
    collapsed = collapsed.ravel()
    with pytest.raises(InadmissibleStateError, match="det F = -1 <= 0"):
        beam.internal_force_and_tangent(collapsed)


def test_bad_laws_are_named():
    with pytest.raises(ValueError, match=r"voigt: expected a 3 x 3 \(planar\) or 6 x 6 \(3D\) Voigt"):
        LinearElasticLaw(np.eye(4))
    with pytest.raises(ValueError, match=r"E: expected a strain of shape \(2, 2, ...\)"):
        forms.st_venant_kirchhoff(1.0, 0.3, plane_stress=True).stress(np.zeros((3, 3, 1)))
    with pytest.raises(ValueError, match="dim: expected 2 or 3"):
        voigt_pairs(4)
    from ancf_fem.model.assembly.continuum import ContinuumAssembler
    beam = straight()
    with pytest.raises(ValueError, match="law: expected a law for 2D strains on this 2D body"):
        ContinuumAssembler(beam.dofs.element_dofs, beam.n_dofs, beam.mapping.nodal,
                           beam.mapping.lengths, [(forms.st_venant_kirchhoff(1.0, 0.3),
                                                   beam.rules[0][1], beam.scalar_element)])


def test_vector_element_is_the_planar_body_element():
    """The body's element is ElementVector(ElementBeamANCF2232(), dim=2): 12 coordinates."""
    beam = straight(n_elements=1)
    assert isinstance(beam.element, ElementVector) and beam.element.dim == 2
    assert beam.n_dofs == 12 and beam.node_size == 6


def test_direction_rows_give_the_image_of_a_reference_direction():
    """J J0^-1 d at a node: for d = r0_x1 the current r_x1, for any d the same combination."""
    beam = curved(2)
    e = deformed(beam)
    nodal = e.reshape(-1, 3, 2)
    reference = beam.e0.reshape(-1, 3, 2)[1]
    np.testing.assert_allclose(beam.direction_rows(1, reference[1]) @ e, nodal[1, 1], atol=1e-15)
    d = 0.3 * reference[1] - 0.7 * reference[2]
    np.testing.assert_allclose(beam.direction_rows(1, d) @ e, 0.3 * nodal[1, 1] - 0.7 * nodal[1, 2],
                               atol=1e-15)
    with pytest.raises(ValueError, match="direction: expected"):
        beam.direction_rows(1, (1.0, 0.0, 0.0))
