"""Distributed line loads and the force couple of Shabana (2023), eq. 15."""

import numpy as np
import pytest
from skfem import ElementHex2, ElementVector, MeshHex, MeshLine1, asm

from ancf_fem import Beam, Cable, Material, RectangularSection, SolidBody, forms, straight_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers.static import solve_static

from conftest import ELEMENTS, curved
import test_element_2232 as planar

MATERIAL = Material(E=2.1e11, nu=0.0, rho=7850.0)
SECTION = RectangularSection(0.01, 0.01)  # L/h = 100
EI = MATERIAL.E * SECTION.second_moments[1]


def beam(n_elements):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    return Beam(mesh, straight_beam(mesh), SECTION, MATERIAL)


def cable(n_elements, dim):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    d = np.eye(dim)[0]
    return Cable(mesh, cable_coordinates(mesh, lambda x: (np.outer(d, x),
                                                          np.outer(d, np.ones_like(x)))),
                 SECTION, MATERIAL)


BODIES = {"beam": lambda n: beam(n), "planar cable": lambda n: cable(n, 2),
          "3D cable": lambda n: cable(n, 3)}


@pytest.mark.parametrize("name", sorted(BODIES))
def test_line_load_resultant(name):
    body = BODIES[name](3)
    q = np.array([0.3, -2.0, 0.7])[:body.dim]
    Q = body.line_load(q).reshape(body.n_nodes, -1, body.dim)
    # int q . S dx: the position entries carry the resultant q L (S sums to 1 on positions).
    np.testing.assert_allclose(Q[:, 0].sum(axis=0), q * 1.0, rtol=1e-13)


def uniform_load_deflection(body):
    """Tip deflection / (q L^4 / (8 EI)) of the cantilever under a small uniform load."""
    q = -1e-4 * 8 * EI  # q L^4 / (8 EI) = -1e-4 L: the linear regime (nonlinear terms 1e-8)
    load = body.line_load(np.r_[0.0, q, np.zeros(body.dim - 2)])
    free = (free_coordinates(body, clamp(body, 0)) if isinstance(body, Beam)
            else np.arange(2 * body.dim, body.n_dofs))
    result = solve_static(body.internal_force_and_tangent, body.e0, free, load)
    return body.position(result.e, 1.0)[1] / (q / (8 * EI))


@pytest.mark.parametrize("dim", [2, 3])
def test_uniform_load_on_a_cable_gives_the_linear_deflection(dim):
    # Cubic Hermite elements are nodally exact for the linear Euler-Bernoulli beam, so only
    # the nonlinear terms remain, O(deflection^2) = 1e-8 relative (measured -8.0e-9).
    assert uniform_load_deflection(cable(8, dim)) == pytest.approx(1.0, rel=3e-8)


def test_uniform_load_on_a_beam_converges_to_the_linear_deflection():
    errors = [abs(uniform_load_deflection(beam(n)) - 1) for n in (8, 16)]
    # The 3243's section gradients are linear, so its curvature is constant per element:
    # measured 5.1e-3 and 1.2e-3 (order 2.07; 2.5e-4 at 32 elements).
    assert errors[1] < 2e-3 and np.log2(errors[0] / errors[1]) > 1.8


def test_force_couple_at_a_node_is_eq_15():
    body = beam(2)
    x3, force = 0.004, np.array([1.0, -2.0, 0.5])
    Q = body.force_couple(0.5, force, (0.0, x3)).reshape(body.n_nodes, 4, 3)
    expected = np.zeros_like(Q)
    expected[1, 3] = 2 * x3 * force  # node 1 (s = 0.5): 2 x3 F on r_x3, nothing else
    np.testing.assert_allclose(Q, expected, atol=1e-15)


def test_a_couple_of_dead_forces_does_not_roll_the_beam_up():
    body = beam(16)
    x2 = 0.004
    moment = 2 * np.pi * EI  # the moment that closes the circle (lambda = 1), initially
    couple = body.force_couple(1.0, (-moment / (2 * x2), 0.0, 0.0), (x2, 0.0))
    free = free_coordinates(body, clamp(body, 0))
    result = solve_static(body.internal_force_and_tangent, body.e0, free, couple)
    tangent = result.e.reshape(-1, 4, 3)[-1, 1]
    # The forces keep their direction along x while the tip section turns, so their moment
    # M cos(theta) vanishes at a quarter turn: the tip stops short of pi/2, far from the
    # closed circle that the generalized moment gives (tests/test_moments.py).
    assert 0 < np.arctan2(tangent[1], tangent[0]) < np.pi / 2
    assert np.linalg.norm(body.position(result.e, 1.0)) > 0.5



def _curved_bodies():
    """A curved 3243 and 3333 beam, a curved planar beam and a distorted Hex2 solid."""
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    mesh = MeshHex(mesh.p + 0.02 * np.sin(7 * mesh.p[[1, 2, 0]]), mesh.t)
    return {"3243": curved(), "3333": curved(element=ELEMENTS["3333"]), "2232": planar.curved(),
            "hex2": SolidBody(mesh, MATERIAL, element=ElementVector(ElementHex2()))}


@pytest.mark.parametrize("name", ["3243", "3333", "2232", "hex2"])
def test_gravity_from_the_scalar_mass_is_the_gravity_form(name):
    """(M_s c) (x) g with the unit field c equals forms.gravity on the vector basis of the mass
    rule: both are exact for the same integrand, so they differ by the round-off of the sums."""
    body = _curved_bodies()[name]
    dim = getattr(body, "dim", 3)
    g = np.array([0.3, -9.81, 1.2 if dim == 3 else 0.0])
    basis, density = ((body.basis, body.material.rho) if name == "hex2" else
                      (body._basis(body._mass_quadrature()), body.mass_density))
    expected = asm(forms.gravity(density, g[:dim]), basis)
    assert np.abs(body.gravity(g) - expected).max() < 1e-13 * np.abs(expected).max()


@pytest.mark.parametrize("name", ["3243", "3333", "2232"])
def test_line_load_from_the_scalar_matrix_is_the_distributed_force_form(name):
    """(M_l c) (x) q equals forms.distributed_force on the vector basis of the centreline rule."""
    body = _curved_bodies()[name]
    q = np.array([1.5, -2.0, 0.7])[:body.dim]
    expected = asm(forms.distributed_force(q), body._basis(body._line_quadrature()))
    assert np.abs(body.line_load(q) - expected).max() < 1e-13 * np.abs(expected).max()
