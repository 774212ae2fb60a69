"""ANCF cables 2222 (planar) and 3223 (spatial) with the forms of ancf_fem.forms.cable: the element battery.

The cables are assembled with scikit-fem directly, one basis per term with the rules of
``cable_quadrature``, and the statics are driven by ``solve_static`` through small helpers.
"""

from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from skfem import CellBasis, ElementLineP2, ElementVector, MeshLine1, MeshTri, asm
from skfem.element import DiscreteField

from ancf_fem import forms
from ancf_fem.elastica import elastica_tip_load
from ancf_fem.elements.cable_ancf_2222 import ElementCableANCF2222
from ancf_fem.elements.cable_ancf_3223 import ElementCableANCF3223
from ancf_fem.elements.hermite_cubic import (ElementLineHermiteCubic, cable_coordinates,
                                             cable_quadrature)
from ancf_fem.forms import cable
from ancf_fem.quadrature import axial_gauss
from ancf_fem.solvers.static import solve_static

from conftest import central_differences, rotation

ELEMENTS = {2: ElementCableANCF2222, 3: ElementCableANCF3223}
MEASURES = [(axial, bending) for axial in cable.AXIAL_STRAINS for bending in cable.CURVATURES]

# docs/benchmarks.rst sec. 1, extensible variant: L = 2, b = h = 0.1, E = 2.07e11, k = 3.
LENGTH, YOUNG, K_LOAD = 2.0, 2.07e11, 3.0
ELASTICA_TIP = np.array([-0.508537304326, -1.207239854549])  # eps = |r'| - 1, elastica curvature
GEOMETRIC_TIP = np.array([-0.508923, -1.208400])  # geometric curvature, 6 digits


def gauss(n_points):
    xi, w = axial_gauss(n_points)
    return xi[None], w


def straight_cable(dim, n_elements, length=1.0, origin=0.0, direction=(1.0, 0.0, 0.0)):
    """Mesh and e0 of a straight cable along ``direction`` (its first ``dim`` entries)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    d = np.asarray(direction[:dim], dtype=float)
    d /= np.linalg.norm(d)
    start = np.broadcast_to(np.asarray(origin, dtype=float), (dim,))[:, None]
    return mesh, cable_coordinates(mesh, lambda x: (start + np.outer(d, x),
                                                    np.outer(d, np.ones_like(x))))


def arc_cable(dim, n_elements, radius=0.8, angle=np.pi / 2):
    """Mesh and e0 of a circular arc in the xy plane, starting at the origin along x."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, radius * angle, n_elements + 1))

    def centreline(x):
        r, t = np.zeros((dim, x.size)), np.zeros((dim, x.size))
        r[0], r[1] = radius * np.sin(x / radius), radius * (1 - np.cos(x / radius))
        t[0], t[1] = np.cos(x / radius), np.sin(x / radius)
        return r, t
    return mesh, cable_coordinates(mesh, centreline)


class Cable:
    """Strain energy, internal force and tangent of a cable, each term on its own basis."""

    def __init__(self, mesh, e0, dim, EA, EI, axial="engineering", curvature="elastica",
                 axial_rule=None):
        element = ELEMENTS[dim]()
        self.e0 = e0
        axial_basis = CellBasis(mesh, element, quadrature=axial_rule or cable_quadrature("axial"))
        bending_basis = CellBasis(mesh, element, quadrature=cable_quadrature("bending"))
        self.terms = [
            (axial_basis, axial_basis.interpolate(e0),
             {"energy": cable.axial_strain_energy(EA, axial), "force": cable.axial_internal_force(EA, axial),
              "tangent": cable.axial_tangent(EA, axial)}),
            (bending_basis, bending_basis.interpolate(e0),
             {"energy": cable.bending_strain_energy(EI, curvature),
              "force": cable.bending_internal_force(EI, curvature),
              "tangent": cable.bending_tangent(EI, curvature)})]

    def _sum(self, kind, e):
        return sum(asm(forms_of[kind], basis, position=basis.interpolate(e), reference=reference)
                   for basis, reference, forms_of in self.terms)

    def energy(self, e):
        return self._sum("energy", e)

    def force(self, e):
        return self._sum("force", e)

    def force_and_tangent(self, e):
        return self._sum("force", e), self._sum("tangent", e)


def tip_dofs(dim, n_elements):
    return 2 * dim * n_elements + np.arange(dim)


def solve_cantilever(dim, n_elements, load, EA, EI, length=LENGTH, clamp="gradient", **kwargs):
    """Tip displacement of a cantilever along x under the dead tip force ``load``.

    ``clamp="gradient"`` fixes r and r_x of node 0; ``"direction"`` fixes r and the
    components of r_x normal to the axis, leaving the root stretch |r_x| free.
    ``kwargs`` go to :class:`Cable` and, for ``divergence_factor``, to solve_static.
    """
    solver = {key: kwargs.pop(key) for key in ("divergence_factor",) if key in kwargs}
    mesh, e0 = straight_cable(dim, n_elements, length)
    model = Cable(mesh, e0, dim, EA, EI, **kwargs)
    fixed = np.arange(2 * dim) if clamp == "gradient" else np.r_[np.arange(dim), dim + np.arange(1, dim)]
    f_ext = np.zeros(e0.size)
    f_ext[tip_dofs(dim, n_elements)] = load
    result = solve_static(model.force_and_tangent, e0, np.setdiff1d(np.arange(e0.size), fixed),
                          f_ext, **solver)
    return result.e[tip_dofs(dim, n_elements)] - e0[tip_dofs(dim, n_elements)]


def benchmark_tip(n_elements, dim=2, height=0.1, **kwargs):
    """docs/benchmarks.rst sec. 1 at k = 3: tip displacement of a square section of side ``height``."""
    EA, EI = YOUNG * height**2, YOUNG * height**4 / 12
    load = np.zeros(dim)
    load[1] = -K_LOAD * EI / LENGTH**2
    return solve_cantilever(dim, n_elements, load, EA, EI, **kwargs)[:2]


def observed_orders(errors):
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


# --- element ---------------------------------------------------------------------------------


@pytest.mark.parametrize("dim", [2, 3])
def test_cable_is_the_vector_hermite_element_in_ancf_order(dim):
    """ElementVector(Hermite, dim) numbers node k as [r, r_x] (xyz inside) at 2 dim k."""
    element = ELEMENTS[dim]()
    assert isinstance(element.elem, ElementLineHermiteCubic) and element.dim == dim
    basis = CellBasis(MeshLine1.init_tensor(np.linspace(0, 1, 4)), element,
                      quadrature=cable_quadrature("mass"))
    assert basis.N == 2 * dim * 4
    for node in range(4):
        nodal = basis.get_dofs(nodes=np.array([node])).nodal
        order = [nodal[f"{name}^{c}"][0] for name in ("u", "u_x") for c in range(1, dim + 1)]
        assert order == list(range(2 * dim * node, 2 * dim * (node + 1)))


@pytest.mark.parametrize("dim", [2, 3])
def test_cubic_centreline_is_reproduced_with_its_derivatives(dim):
    """Nodal [r, r_x] of a cubic curve: value, grad and hess are exact everywhere (uneven mesh)."""
    rng = np.random.default_rng(dim)
    coefficients = rng.standard_normal((dim, 4))
    curve = [np.polynomial.Polynomial(c) for c in coefficients]
    mesh = MeshLine1.init_tensor(np.array([0.0, 0.3, 0.45, 1.1]))
    x = mesh.p[0]
    e = np.stack([np.array([p(x) for p in curve]).T,
                  np.array([p.deriv()(x) for p in curve]).T], axis=1).ravel()
    basis = CellBasis(mesh, ELEMENTS[dim](), quadrature=gauss(5))
    field = basis.interpolate(e)
    points = basis.global_coordinates()[0]  # the parameter x at every quadrature point
    for values, order in ((np.asarray(field), 0), (field.grad[:, 0], 1), (field.hess[:, 0, 0], 2)):
        exact = np.array([p.deriv(order)(points) if order else p(points) for p in curve])
        np.testing.assert_allclose(values, exact, atol=1e-12)


# --- mass and gravity --------------------------------------------------------------------------


@pytest.mark.parametrize("dim", [2, 3])
def test_mass_matrix_is_exact(dim):
    """M = rho A int S^T S dx = kron(rho A l/420 [[156, 22l, 54, -13l], ...], I) per element."""
    rho_A = 2.5
    mesh = MeshLine1.init_tensor(np.array([0.0, 0.4, 1.0, 1.7]))
    basis = CellBasis(mesh, ELEMENTS[dim](), quadrature=cable_quadrature("mass"))
    M = asm(forms.mass(rho_A), basis).toarray()
    expected = np.zeros((2 * len(mesh.p[0]), 2 * len(mesh.p[0])))
    for k, l in enumerate(np.diff(mesh.p[0])):
        block = rho_A * l / 420 * np.array([[156, 22 * l, 54, -13 * l],
                                             [22 * l, 4 * l**2, 13 * l, -3 * l**2],
                                             [54, 13 * l, 156, -22 * l],
                                             [-13 * l, -3 * l**2, -22 * l, 4 * l**2]])
        expected[2 * k:2 * k + 4, 2 * k:2 * k + 4] += block
    np.testing.assert_allclose(M, np.kron(expected, np.eye(dim)), atol=1e-14 * np.abs(M).max())
    translation = np.zeros(M.shape[0])
    translation[0::2 * dim] = 1.0
    assert translation @ M @ translation == pytest.approx(rho_A * 1.7, rel=1e-14)


@pytest.mark.parametrize("dim", [2, 3])
def test_gravity_force_is_exact(dim):
    """rho A g int s_i dx: rho A g l (1/2, l/12, 1/2, -l/12) per element."""
    rho_A, g = 3.0, np.array([0.5, -9.81, 2.0][:dim])
    mesh = MeshLine1.init_tensor(np.array([0.0, 0.4, 1.0, 1.7]))
    basis = CellBasis(mesh, ELEMENTS[dim](), quadrature=cable_quadrature("mass"))
    q = asm(forms.gravity(rho_A, g), basis)
    expected = np.zeros((len(mesh.p[0]), 2))
    for k, l in enumerate(np.diff(mesh.p[0])):
        expected[k] += rho_A * l * np.array([0.5, l / 12])
        expected[k + 1] += rho_A * l * np.array([0.5, -l / 12])
    np.testing.assert_allclose(q, np.kron(expected.ravel(), g), atol=1e-14 * np.abs(q).max())
    np.testing.assert_allclose(q.reshape(-1, 2, dim)[:, 0].sum(axis=0), rho_A * 1.7 * g, rtol=1e-14)


# --- rigid-body invariance ---------------------------------------------------------------------

REFERENCES = {"straight": lambda dim: straight_cable(dim, 3, origin=0.3, direction=(1.0, 2.0, -0.5)),
              "curved": lambda dim: arc_cable(dim, 3)}
EA_RIGID, EI_RIGID = 1e3, 1.0
# Round-off of r', r'' with positions up to ~10 and l = 1/3 leaves strains and curvatures
# ~1e-14: measured forces up to 1.5e-14 max(EA, EI) over 600 random motions; allow 1e-12.
RIGID_FORCE_TOL = 1e-12 * max(EA_RIGID, EI_RIGID)


@cache
def small_model(dim, reference, axial, bending):
    """A cable with EA = 1e3, EI = 1 on a reference of :data:`REFERENCES` (3 elements)."""
    return Cable(*REFERENCES[reference](dim), dim, EA_RIGID, EI_RIGID, axial, bending)


def rigidly_moved(e0, dim, R, c):
    """x -> R x + c: positions move with R and c, gradients rotate with R."""
    nodal = e0.reshape(-1, 2, dim) @ R.T
    nodal[:, 0] += c
    return nodal.ravel()


def assert_rigid_motion_is_free(dim, reference, R, c):
    for axial, bending in MEASURES:
        model = small_model(dim, reference, axial, bending)
        e = rigidly_moved(model.e0, dim, R, c)
        assert abs(model.energy(e)) < 1e-20 * EA_RIGID
        assert np.abs(model.force(e)).max() < RIGID_FORCE_TOL


@pytest.mark.parametrize("reference", sorted(REFERENCES))
@settings(max_examples=25, deadline=None)
@given(angle=st.floats(-np.pi, np.pi), translation=st.lists(st.floats(-10, 10), min_size=2, max_size=2))
def test_planar_rigid_motion_gives_zero_energy_and_force(reference, angle, translation):
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    assert_rigid_motion_is_free(2, reference, R, np.array(translation))


@pytest.mark.parametrize("reference", sorted(REFERENCES))
@settings(max_examples=25, deadline=None)
@given(quaternion=st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 1e-3), translation=st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_spatial_rigid_motion_gives_zero_energy_and_force(reference, quaternion, translation):
    assert_rigid_motion_is_free(3, reference, rotation(quaternion), np.array(translation))


# --- derivatives -----------------------------------------------------------------------------


def deformed_model(dim, reference, axial, bending, seed=0):
    """A small cable and a large, non-rigid state: a rigid motion plus noise."""
    model = small_model(dim, reference, axial, bending)
    rng = np.random.default_rng(seed)
    R = rotation(rng.standard_normal(4) if dim == 3 else [1.0, 0.0, 0.0, 0.7])[:dim, :dim]
    e = rigidly_moved(model.e0, dim, R, rng.standard_normal(dim))
    return model, e + 0.05 * rng.standard_normal(e.size)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("reference", sorted(REFERENCES))
@pytest.mark.parametrize("axial, bending", MEASURES)
def test_force_is_energy_gradient_and_tangent_is_force_derivative(dim, reference, axial, bending):
    # Central differences err by h^2 f'''/6 plus eps |f| / h: measured <= 1e-8 of the largest
    # entry (the geometric curvature divides by |r'|^3, which the noise makes small in places).
    model, e = deformed_model(dim, reference, axial, bending)
    f, K = model.force_and_tangent(e)
    K = K.toarray()
    np.testing.assert_allclose(central_differences(model.energy, e), f, atol=1e-7 * np.abs(f).max())
    np.testing.assert_allclose(central_differences(model.force, e), K, atol=1e-7 * np.abs(K).max())
    assert np.abs(K - K.T).max() < 1e-13 * np.abs(K).max()


@pytest.mark.parametrize("dim", [2, 3])
def test_free_cable_has_only_rigid_body_modes(dim):
    """The chosen rules leave no zero-energy mode; 2 axial Gauss points leave one more."""
    mesh, e0 = straight_cable(dim, 4)
    rigid = 3 if dim == 2 else 5  # a 3D cable has no rotation about its own axis
    for axial_rule, extra in ((None, 0), (gauss(2), 1)):
        K = Cable(mesh, e0, dim, 1e3, 1.0, axial_rule=axial_rule).force_and_tangent(e0)[1].toarray()
        eigenvalues = np.linalg.eigvalsh(K)
        assert np.sum(eigenvalues < 1e-9 * eigenvalues.max()) == rigid + extra


# --- patch tests ------------------------------------------------------------------------------


@pytest.mark.parametrize("dim", [2, 3])
def test_uniform_stretch_is_exact(dim):
    """r = lambda x d: eps = lambda - 1 or (lambda^2 - 1)/2 and kappa = 0 at every point; the
    only nodal forces are the end forces -+ N d, N = EA eps (engineering) or EA eps lambda (green)."""
    stretch, EA = 1.3, 7.0
    mesh, e0 = straight_cable(dim, 4, origin=0.2, direction=(1.0, 2.0, -0.5))
    nodal = e0.reshape(-1, 2, dim).copy()
    start = nodal[0, 0].copy()
    nodal[:, 0] = start + stretch * (nodal[:, 0] - start)
    nodal[:, 1] *= stretch
    e = nodal.ravel()
    direction = nodal[0, 1] / stretch
    for axial, eps, force in (("engineering", stretch - 1, EA * (stretch - 1)),
                              ("green", (stretch**2 - 1) / 2, EA * (stretch**2 - 1) / 2 * stretch)):
        model = Cable(mesh, e0, dim, EA, 1.0, axial=axial)
        for basis, *_ in model.terms:
            field = basis.interpolate(e)
            assert np.abs(cable.axial_strain(field, axial) - eps).max() < 1e-14
            for bending in cable.CURVATURES:
                assert np.abs(cable.curvature(field, bending)).max() < 1e-12
        expected = np.zeros_like(nodal)
        expected[0, 0], expected[-1, 0] = -force * direction, force * direction
        np.testing.assert_allclose(model.force(e).reshape(nodal.shape), expected, atol=1e-13 * force)


def stretched_arc_field(dim, radius, stretch, x):
    """Exact r', r'' of r = R (sin(lambda x/R), 1 - cos(lambda x/R)) in a tilted plane."""
    phi = stretch * x / radius
    tangent = stretch * np.array([np.cos(phi), np.sin(phi)])
    normal = stretch**2 / radius * np.array([-np.sin(phi), np.cos(phi)])
    plane = np.eye(dim)[:, :2] if dim == 2 else rotation([0.9, 0.3, -0.2, 0.4])[:, :2]
    grad, hess = plane @ tangent, plane @ normal
    return DiscreteField(value=np.zeros_like(grad), grad=grad[:, None, None], hess=hess[:, None, None, None])


@pytest.mark.parametrize("dim", [2, 3])
def test_curvature_measures_of_a_stretched_arc(dim):
    """An arc of radius R stretched by lambda: kappa = lambda/R ("elastica": the tangent turns
    by lambda/R per reference length) and 1/R ("geometric")."""
    radius, stretch = 0.7, 1.3
    field = stretched_arc_field(dim, radius, stretch, np.linspace(0.0, 2.0, 7))
    for measure, expected in (("elastica", stretch / radius), ("geometric", 1 / radius)):
        kappa = cable.curvature(field, measure)
        assert kappa.shape[0] == (1 if dim == 2 else 3)
        np.testing.assert_allclose(np.linalg.norm(kappa, axis=0), expected, rtol=1e-14)
        if dim == 2:
            assert np.all(kappa > 0)  # counter-clockwise: positive signed curvature


def test_interpolated_arc_curvature_converges_at_second_order():
    """The Hermite interpolant of an arc has r'' exact only to O(l^2): at the bending points the
    curvature converges at O(l^2) (measured errors 6.5e-2 ... 1.0e-3 for 2 ... 16 elements)."""
    radius, stretch = 0.7, 1.3
    errors = {measure: [] for measure in cable.CURVATURES}
    for n in (2, 4, 8, 16):
        mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n + 1))
        x = mesh.p[0]
        phi = stretch * x / radius
        e = np.stack([(radius * np.array([np.sin(phi), 1 - np.cos(phi)])).T,
                      (stretch * np.array([np.cos(phi), np.sin(phi)])).T], axis=1).ravel()
        field = CellBasis(mesh, ElementCableANCF2222(), quadrature=cable_quadrature("bending")).interpolate(e)
        for measure, exact in (("elastica", stretch / radius), ("geometric", 1 / radius)):
            errors[measure].append(np.abs(cable.curvature(field, measure) - exact).max())
    for measure, values in errors.items():
        assert np.all(np.abs(observed_orders(values) - 2) < 0.1), (measure, values)


# --- statics --------------------------------------------------------------------------------


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("axial", cable.AXIAL_STRAINS)
def test_small_load_cantilever_matches_beam_theory(dim, axial):
    """Tip load P = 1e-6 EI/L^2: v = P L^3/(3 EI) (a cubic, represented exactly); axial P L/(EA).

    Geometric nonlinearity changes v by O(k^2) = 1e-12; the green strain changes the axial
    elongation by 3/2 P/(EA) = 1.5e-6 relative (N = EA eps lambda). The axial case needs the
    direction clamp: fixing all of r_x at the root also fixes the root strain at 0, which
    shortens the elongation by the factor 1 - 1/(6 n) (measured for n = 1, 2, 4, 8 elements).
    """
    EA, EI, L, n = 1e4, 2.0, 1.5, 4
    P = 1e-6 * EI / L**2
    for component in range(1, dim):
        load = np.zeros(dim)
        load[component] = -P
        tip = solve_cantilever(dim, n, load, EA, EI, length=L, axial=axial)
        assert -tip[component] == pytest.approx(P * L**3 / (3 * EI), rel=1e-8)
    P = 1e-6 * EA
    tip = solve_cantilever(dim, n, np.eye(dim)[0] * P, EA, EI, length=L, axial=axial, clamp="direction")
    assert tip[0] == pytest.approx(P * L / EA, rel=1e-9 if axial == "engineering" else 2e-6)
    tip = solve_cantilever(dim, n, np.eye(dim)[0] * P, EA, EI, length=L, axial=axial)
    assert tip[0] == pytest.approx((1 - 1 / (6 * n)) * P * L / EA, rel=1e-9 if axial == "engineering" else 2e-6)


@pytest.fixture(scope="module")
def elastica_tips():
    """Benchmark tips (engineering strain, elastica curvature, clamped gradient), 2 ... 32 elements."""
    return {n: benchmark_tip(n) for n in (2, 4, 8, 16, 32)}


def test_large_deflection_converges_to_the_extensible_elastica_at_fourth_order(elastica_tips):
    """Measured tip errors / L: 1.5e-3, 1.0e-4, 6.4e-6, 4.0e-7, 2.6e-8; orders 3.86, 4.00, 3.98, 3.95.

    The tolerance 0.2 on the order covers the pre-asymptotic 2 -> 4 ratio (3.86); the
    reference is exact to 12 digits and Newton's residual tolerance moves the tip by < 1e-11 L.
    """
    errors = [np.linalg.norm(elastica_tips[n] - ELASTICA_TIP) / LENGTH for n in sorted(elastica_tips)]
    assert np.all(np.abs(observed_orders(errors) - 4) < 0.2), errors
    assert errors[3] < 5e-7 and errors[4] < 4e-8  # 16 and 32 elements


def test_geometric_curvature_converges_to_its_rod_with_a_direction_clamp():
    """With kappa = r' x r''/|r'|^3 bending adds -EI kappa^2/|r'| to the axial force, so the rod's
    root stretch is 1.00104, not 1. A clamp fixing the direction of r_x converges at O(h^4)
    (successive differences: orders 3.60, 3.89, 3.97, 3.99 over 2 ... 64 elements) to
    (-0.50892303, -1.20840021); clamping all of r_x forces |r_x| = 1 at the root, a boundary
    layer that only converges at O(h) (measured tip errors 5.3e-5, 2.5e-5, 1.2e-5 at 16, 32, 64).
    """
    tips = {n: benchmark_tip(n, curvature="geometric", clamp="direction") for n in (4, 8, 16, 32)}
    differences = [np.linalg.norm(tips[n] - tips[2 * n]) for n in (4, 8, 16)]
    assert np.all(np.abs(observed_orders(differences) - 4) < 0.2), differences
    # The reference has 6 digits: rounding leaves up to 7e-7.
    assert np.linalg.norm(tips[16] - GEOMETRIC_TIP) < 4e-6
    assert np.linalg.norm(tips[32] - GEOMETRIC_TIP) < 1e-6
    clamped = [np.linalg.norm(benchmark_tip(n, curvature="geometric") - GEOMETRIC_TIP) for n in (16, 32)]
    assert clamped[1] > 10 * np.linalg.norm(tips[32] - GEOMETRIC_TIP)
    assert 0.5 < observed_orders(clamped)[0] < 1.5


def test_spatial_cable_gives_the_planar_answer(elastica_tips):
    """The 3223 under the same load in the plane of x and any transverse direction."""
    EI = YOUNG * 0.1**4 / 12
    direction = np.array([0.0, -0.6, -0.8])
    tip = solve_cantilever(3, 16, K_LOAD * EI / LENGTH**2 * direction, YOUNG * 0.1**2, EI)
    planar = elastica_tips[16]
    np.testing.assert_allclose(tip, [planar[0], *(-planar[1] * direction[1:])], atol=1e-10)


# At L/h = 1e4 the first Newton iterate of absolute coordinates overshoots: the residual grows
# to ~1e6 times the load, which the default divergence_factor rejects (15 halvings, 151
# iterations); with 1e12 one load step converges in 8 iterations.
SLENDER = {"height": LENGTH / 1e4, "divergence_factor": 1e12}


def test_extreme_slenderness_does_not_lock_with_the_lobatto_axial_rule():
    """L/h = 1e4, k = 3, 16 elements against the inextensible elastica (model difference ~1e-8).

    Measured: 3.9e-7 L with the chosen rule (3.9e-7 L at L/h = 20 too: no locking); 4.6e-4 L
    with the full 5-point Gauss rule for the axial term, which locks: 1200 times the error,
    converging at O(h^2) (4.6e-4, 1.0e-4 at 16, 32 elements).
    """
    exact = elastica_tip_load(K_LOAD)
    reference = LENGTH * np.array([-exact.tip_shortening, -exact.tip_deflection])
    chosen = np.linalg.norm(benchmark_tip(16, **SLENDER) - reference) / LENGTH
    full = [np.linalg.norm(benchmark_tip(n, axial_rule=gauss(5), **SLENDER) - reference) / LENGTH
            for n in (16, 32)]
    assert chosen < 1e-6
    assert full[0] > 100 * chosen
    assert abs(observed_orders(full)[0] - 2) < 0.3


# --- bad input ------------------------------------------------------------------------------


def test_cable_coordinates_refuse_bad_input():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    ones = np.ones(3)
    with pytest.raises(ValueError, match="mesh: expected a MeshLine1"):
        cable_coordinates(MeshTri(), lambda x: (x, x))
    with pytest.raises(ValueError, match=r"centreline: expected r and r_x of shape \(2 or 3, 3\), got"):
        cable_coordinates(mesh, lambda x: (np.zeros((4, 3)), np.zeros((4, 3))))
    with pytest.raises(ValueError, match="centreline: expected r and r_x of shape"):
        cable_coordinates(mesh, lambda x: (np.zeros((2, 3)), np.zeros((3, 3))))
    with pytest.raises(ValueError, match="centreline: expected finite r and r_x"):
        cable_coordinates(mesh, lambda x: (np.full((2, 3), np.nan), np.outer([1, 0], ones)))
    with pytest.raises(ValueError, match=r"centreline: expected unit tangents .*, got \|r_x\| = 2.0 at node 0"):
        cable_coordinates(mesh, lambda x: (np.outer([1, 0], x), np.outer([2, 0], ones)))


def test_element_refuses_a_mesh_with_more_than_one_coordinate():
    mesh = MeshLine1(np.array([[0.0, 1.0, 2.0], [0.0, 0.5, 1.0]]), np.array([[0, 1], [1, 2]]))
    with pytest.raises(ValueError, match=r"mapping: expected dx/dxi of shape \(1, 1, ...\)"):
        CellBasis(mesh, ElementCableANCF2222(), quadrature=cable_quadrature("mass"))


@pytest.mark.parametrize("factory", [cable.axial_strain_energy, cable.axial_internal_force,
                                     cable.axial_tangent, cable.bending_strain_energy,
                                     cable.bending_internal_force, cable.bending_tangent])
def test_form_factories_refuse_bad_parameters(factory):
    name = "EA" if factory.__name__.startswith("axial") else "EI"
    for stiffness in (0.0, -1.0, np.nan, np.inf, "1", True):
        with pytest.raises(ValueError, match=f"{name}: expected a finite positive number, got"):
            factory(stiffness)
    options = cable.AXIAL_STRAINS if name == "EA" else tuple(cable.CURVATURES)
    expected = ", ".join(map(repr, options))
    for measure in ("Green", "curvature", None):
        with pytest.raises(ValueError, match=f"measure: expected one of {expected}, got {measure!r}"):
            factory(1.0, measure)


def test_strain_measures_refuse_unknown_names_and_fields():
    mesh, e0 = straight_cable(2, 2)
    field = CellBasis(mesh, ElementCableANCF2222(), quadrature=cable_quadrature("bending")).interpolate(e0)
    with pytest.raises(ValueError, match="measure: expected one of 'engineering', 'green', got 'elastica'"):
        cable.axial_strain(field, "elastica")
    with pytest.raises(ValueError, match="measure: expected one of 'elastica', 'geometric', got 'green'"):
        cable.curvature(field, "green")
    with pytest.raises(ValueError, match="field: expected the interpolated field of a 2D or 3D cable"):
        cable.curvature(np.zeros((2, 1, 1)))


def test_forms_refuse_fields_of_other_elements_and_missing_keywords():
    mesh, e0 = straight_cable(2, 2)
    basis = CellBasis(mesh, ElementCableANCF2222(), quadrature=cable_quadrature("bending"))
    field = basis.interpolate(e0)
    form = cable.bending_internal_force(1.0)
    with pytest.raises(ValueError, match="reference: expected the assembly keyword 'reference'"):
        asm(form, basis, position=field)
    for element, dofs, message in (
            (ElementVector(ElementLineHermiteCubic(), dim=4), 24, r"grad of shape \(4, 1, 2, 3\)"),
            (ElementLineHermiteCubic(), 6, r"grad of shape \(1, 2, 3\)"),
            (ElementVector(ElementLineP2(), dim=2), 10, r"grad of shape \(2, 1, 2, 3\) and no hess")):
        other = CellBasis(mesh, element, quadrature=cable_quadrature("bending"))
        with pytest.raises(ValueError, match="position: expected the interpolated field of a 2D or "
                                             "3D cable .*" + message):
            asm(form, basis, position=other.interpolate(np.ones(dofs)), reference=field)


def test_cable_quadrature_refuses_unknown_terms():
    with pytest.raises(ValueError, match="term: expected one of 'mass', 'axial', 'bending', got 'shear'"):
        cable_quadrature("shear")
