"""ElementBeamANCF3243: single-element reference values and scikit-fem integration."""

import numpy as np
import pytest
from skfem import CellBasis, ElementVector, MeshLine1, condense, solve

from ancf_fem import (Beam, ElementBeamANCF3243, Material, RectangularSection,
                      straight_beam, timoshenko_shear_factor)
from ancf_fem.model.system.supports import clamp
from ancf_fem.quadrature import beam_quadrature

from conftest import DATA


def chrono(name):
    return np.loadtxt(DATA / f"UT_ANCFBeam_3243_{name}.txt")


@pytest.fixture(scope="module")
def chrono_beam():
    """The Chrono unit-test element: steel, L = 1, 0.1 x 0.1, ECM, k = 10(1+nu)/(12+11nu),
    transverse strains on the full Gauss rule, the element's own torsion (the textbook ECM element)."""
    mesh = MeshLine1()
    k = timoshenko_shear_factor(0.3)
    return Beam(mesh, straight_beam(mesh), RectangularSection(0.1, 0.1),
                Material(E=210e9, nu=0.3, rho=7850.0), elasticity="ecm", shear_factors=(k, k),
                transverse="gauss", torsion="element")


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_mass_matrix_matches_reference(chrono_beam):
    # Polynomial integrand integrated exactly: round-off only.
    M = chrono_beam.mass_matrix().toarray()
    assert relative_error(M, np.kron(chrono("MassMatrix"), np.eye(3))) < 1e-12
    assert M[0, 0] == pytest.approx(29.157142857, rel=1e-10)


def test_gravity_matches_reference(chrono_beam):
    g = chrono_beam.gravity((0.0, 0.0, -9.80665))
    assert relative_error(g, chrono("Grav")) < 1e-12
    assert g[2::12].sum() == pytest.approx(-769.82203, rel=1e-8)


def small_displacement(beam):
    e = beam.e0.copy()
    e[12 + 2] += 0.001  # node B moved by 1 mm in z
    return e


@pytest.mark.parametrize("path", ["fast", "forms"])
def test_ecm_internal_force_and_tangent_match_reference(chrono_beam, path):
    # Chrono's force is Q = -(our residual); its Jacobian K = -dQ/de is our tangent.
    assemble = {"fast": chrono_beam.internal_force_and_tangent,
                "forms": chrono_beam.assemble_forms}[path]
    f, K = assemble(small_displacement(chrono_beam))
    assert relative_error(-f, chrono("IntFrcSmallDispNoVel")) < 1e-6
    assert relative_error(K.toarray(), chrono("JacSmallDispNoVelNoDamping")) < 1e-6
    K0 = assemble(chrono_beam.e0)[1]
    assert relative_error(K0.toarray(), chrono("JacNoDispNoVelNoDamping")) < 1e-6


def test_plain_svk_does_not_match_ecm_reference(chrono_beam):
    mesh = chrono_beam.mesh
    plain = Beam(mesh, chrono_beam.e0, chrono_beam.section, chrono_beam.material,
                 elasticity="svk", transverse="gauss")
    K = plain.internal_force_and_tangent(plain.e0)[1].toarray()
    assert relative_error(K, chrono("JacNoDispNoVelNoDamping")) > 1e-2


def test_shape_functions_interpolate_nodal_coordinates():
    """r, r_x1, r_x2, r_x3 at xi = 0 and 1 are the nodal vectors of e (Shabana (2023), eq. 3)."""
    mesh = MeshLine1.init_tensor(np.array([0.0, 0.7]))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.1, 0.1), Material(1.0, 0.0, 1.0))
    e = np.random.default_rng(1).standard_normal(24)
    element, lengths = ElementBeamANCF3243(), beam.mapping.lengths
    for node, xi in enumerate((0.0, 1.0)):
        X = np.array([[xi], [0.0], [0.0]])
        value = sum(element.shape_function(i, X, lengths)[0][0, 0] * e[3 * i:3 * i + 3]
                    for i in range(8))
        derivatives = sum(np.outer(e[3 * i:3 * i + 3], element.shape_function(i, X, lengths)[1][:, 0, 0])
                          for i in range(8))
        nodal = e[12 * node:12 * node + 12].reshape(4, 3)
        np.testing.assert_allclose(value, nodal[0], atol=1e-14)
        # d/dxi = l d/dx1; d/dx2 and d/dx3 directly.
        np.testing.assert_allclose(derivatives / [lengths[0], 1, 1], nodal[1:].T, atol=1e-14)


def test_dof_order_is_ancf_order():
    """ElementVector(ElementBeamANCF3243(), 3) numbers node k as [r, r_x1, r_x2, r_x3] at 12 k."""
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, 4))
    basis = CellBasis(mesh, ElementVector(ElementBeamANCF3243(), dim=3),
                      mapping=Beam(mesh, straight_beam(mesh), RectangularSection(1, 1),
                                   Material(1.0, 0.0, 1.0)).mapping,
                      quadrature=beam_quadrature(RectangularSection(1, 1)))
    for node in range(4):
        dofs = basis.get_dofs(nodes=np.array([node]))
        names = ["u", "u_x1", "u_x2", "u_x3"]
        order = [dofs.nodal[f"{n}^{c}"][0] for n in names for c in (1, 2, 3)]
        assert order == list(range(12 * node, 12 * node + 12))


def test_scikit_fem_condense_and_solve_give_linear_cantilever():
    """Tangent at e0 with scikit-fem's condense/solve: tip deflection P L^3/(3EI) + shear."""
    n, L, h = 16, 1.0, 0.02
    mesh = MeshLine1.init_tensor(np.linspace(0, L, n + 1))
    section, material = RectangularSection(h, h), Material(E=1e9, nu=0.0, rho=1.0)
    beam = Beam(mesh, straight_beam(mesh), section, material)
    K = beam.internal_force_and_tangent(beam.e0)[1]
    P = 1.0
    f = beam.point_force(L, (0.0, -P, 0.0))
    u = solve(*condense(K, f, D=clamp(beam, 0)))
    EI = material.E * section.second_moments[1]
    k3 = section.shear_factors(material.nu)[1]  # default ECM shear factor of 2 E12
    shear = P * L / (k3 * material.shear_modulus * section.area)
    assert -beam.position(beam.e0 + u, L)[1] == pytest.approx(P * L**3 / (3 * EI) + shear, rel=2e-3)


def test_point_force_equals_shape_function_transpose():
    """S(x_P)^T F from the point basis equals the shape functions evaluated by hand."""
    mesh = MeshLine1.init_tensor(np.array([0.0, 0.4, 1.0]))
    section = RectangularSection(0.1, 0.2)
    beam = Beam(mesh, straight_beam(mesh), section, Material(1.0, 0.0, 1.0))
    force = np.array([1.0, -2.0, 3.0])
    q = beam.point_force(0.7, force, section_point=(0.03, -0.04))
    xi, lengths = 0.5, beam.mapping.lengths[[1]]
    X = np.array([[xi], [0.03], [-0.04]])
    expected = np.zeros(beam.n_dofs)
    for i in range(8):
        s = ElementBeamANCF3243().shape_function(i, X, lengths)[0][0, 0]
        dofs = beam.dofs.element_dofs[3 * i:3 * i + 3, 1]
        expected[dofs] += s * force
    np.testing.assert_allclose(q, expected, atol=1e-15)
