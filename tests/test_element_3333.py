"""ElementBeamANCF3333: the Chrono single-element values, the three-node layout, beam theory.

The form battery (rigid motions, FD tangents, energy gradient, symmetry, mass,
uniform-stretch patch) runs for the 3333 in tests/test_forms.py.
"""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import (Beam, ElementCableANCF2222, Material, RectangularSection, straight_beam,
                      timoshenko_shear_factor)
from ancf_fem.elements import ElementBeamANCF3243, ElementBeamANCF3333
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.model.geometry import beam_points
from ancf_fem.model.loads.moments import nodal_moment
from ancf_fem.solvers.static import solve_static

from conftest import DATA, central_differences, curved, deformed, straight

ELEMENT = ElementBeamANCF3333()


def chrono(name):
    return np.loadtxt(DATA / f"UT_ANCFBeam_3333_{name}.txt")


@pytest.fixture(scope="module")
def chrono_beam():
    """The Chrono unit-test element: steel, L = 1, 0.1 x 0.1, ECM, k = 10(1+nu)/(12+11nu),
    transverse strains on the full Gauss rule, the element's own torsion; node C (the middle node) last."""
    mesh = MeshLine1()
    k = timoshenko_shear_factor(0.3)
    return Beam(mesh, straight_beam(mesh, element=ELEMENT), RectangularSection(0.1, 0.1),
                Material(E=210e9, nu=0.3, rho=7850.0), elasticity="ecm", shear_factors=(k, k),
                transverse="gauss", torsion="element", element=ELEMENT)


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_mass_and_gravity_match_reference(chrono_beam):
    # Polynomial integrands of degree 4 in xi, 2 per section axis, integrated exactly.
    M = chrono_beam.mass_matrix().toarray()
    assert relative_error(M, np.kron(chrono("MassMatrix"), np.eye(3))) < 1e-12
    assert relative_error(chrono_beam.gravity((0.0, 0.0, -9.80665)), chrono("Grav")) < 1e-12


@pytest.mark.parametrize("path", ["fast", "forms"])
def test_ecm_internal_force_and_tangent_match_reference(chrono_beam, path):
    # Chrono's force is Q = -(our residual), its Jacobian K = -dQ/de our tangent. The
    # 5 x 3 x 3 rule integrates the polynomial integrands exactly: measured 1.6e-14.
    assemble = {"fast": chrono_beam.internal_force_and_tangent,
                "forms": chrono_beam.assemble_forms}[path]
    e = chrono_beam.e0.copy()
    e[18 + 2] += 0.001  # node C, the middle node, moved by 1 mm in z
    f, K = assemble(e)
    assert relative_error(-f, chrono("IntFrcSmallDispNoVel")) < 1e-6
    assert relative_error(K.toarray(), chrono("JacSmallDispNoVelNoDamping")) < 1e-6
    K0 = assemble(chrono_beam.e0)[1]
    assert relative_error(K0.toarray(), chrono("JacNoDispNoVelNoDamping")) < 1e-6


def test_plain_svk_does_not_match_ecm_reference(chrono_beam):
    plain = Beam(chrono_beam.mesh, chrono_beam.e0, chrono_beam.section, chrono_beam.material,
                 elasticity="svk", transverse="gauss", element=ELEMENT)
    K = plain.internal_force_and_tangent(plain.e0)[1].toarray()
    assert relative_error(K, chrono("JacNoDispNoVelNoDamping")) > 1e-2


def test_middle_nodes_are_numbered_after_the_mesh_nodes():
    beam = straight(2, element=ELEMENT)
    assert beam.n_dofs == 9 * (3 + 2)
    points = beam_points(beam.mesh, ELEMENT)
    np.testing.assert_allclose(points, [0.0, 0.5, 1.0, 0.25, 0.75])
    nodal = beam.e0.reshape(-1, 3, 3)
    for k, s in enumerate(points):
        np.testing.assert_allclose(beam.position(beam.e0, s), nodal[k, 0], atol=1e-15)
    assert beam.dof_label(9 * 3 + 4) == "the middle node of element 0 r_x2.y"
    assert beam.dof_label(9 * 4 + 8) == "the middle node of element 1 r_x3.z"


def test_section_points_interpolate_the_nodal_gradients():
    """r(xi, x2, x3) = r + x2 r_x2 + x3 r_x3 at the three nodes of a deformed element."""
    beam = straight(1, element=ELEMENT)
    e = deformed(beam)
    nodal = e.reshape(-1, 3, 3)
    for k, s in enumerate(beam_points(beam.mesh, ELEMENT)):
        expected = nodal[k, 0] + 0.02 * nodal[k, 1] - 0.01 * nodal[k, 2]
        np.testing.assert_allclose(beam.position(e, s, (0.02, -0.01)), expected, atol=1e-15)


def test_curved_mass_converges_at_fourth_order():
    """The quadratic interpolation of the arc and its section axes: observed order 4
    (measured 3.99, 4.00 from 3 to 12 elements)."""
    errors = []
    for n in (3, 6, 12):
        beam = curved(n, element=ELEMENT)
        ones = np.zeros(beam.n_dofs)
        ones[0::9] = 1.0
        exact = beam.material.rho * beam.section.area * np.pi / 2
        errors.append(abs(ones @ beam.mass_matrix() @ ones - exact) / exact)
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert np.all(np.abs(orders - 4) < 0.1), orders


def test_rigid_body_modes_are_zero_stiffness_modes():
    beam = curved(2, element=ELEMENT)
    K = beam.internal_force_and_tangent(beam.e0)[1]
    modes = beam.rigid_body_modes()
    assert np.abs(K @ modes).max() < 1e-9 * abs(K).max()
    assert np.linalg.matrix_rank(modes) == 6


def cantilever_tip(n_elements, k, section, element=ELEMENT):
    """Tip of the clamped cantilever (L = 1, nu = 0) under the dead tip load P = k EI / L^2."""
    material = Material(E=2.1e11, nu=0.0, rho=7850.0)
    EI = material.E * section.second_moments[1]
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh, element=element), section, material, element=element)
    result = solve_static(beam.internal_force_and_tangent, beam.e0,
                          free_coordinates(beam, clamp(beam, 0)),
                          beam.point_force(1.0, (0.0, -k * EI, 0.0)))
    return beam.position(result.e, 1.0), k * EI, material


def test_small_load_converges_to_timoshenko_at_fourth_order():
    """L/h = 50, P = 1e-4 EI / L^2: tip against P L^3/(3 EI) + P L/(k G A).

    The clamp fixes r, r_x2, r_x3 of node 0 (the section, not the slope, as a
    Timoshenko clamp). Measured against the 256-element tip: 4.8e-7, 1.0e-7,
    1.5e-8, 1.4e-9, 9.8e-11 m at 4 to 64 elements (orders 2.3, 2.8, 3.4, 3.8:
    shear locking of the quadratic element on the coarse meshes, then O(h^4));
    the 64-element tip is 3e-6 relative from Timoshenko theory, whose difference to
    the converged continuum beam at nu = 0 is below that.
    """
    section = RectangularSection(0.02, 0.02)
    reference = cantilever_tip(256, 1e-4, section)[0]
    errors = [np.linalg.norm(cantilever_tip(n, 1e-4, section)[0] - reference) for n in (16, 32, 64)]
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert 3.2 < orders[0] and 3.6 < orders[1] < 4.2, orders
    tip, P, material = cantilever_tip(64, 1e-4, section)
    EI, GA = material.E * section.second_moments[1], material.E / 2 * section.area
    timoshenko = P / (3 * EI) + P / (section.shear_factors(0.0)[0] * GA)
    assert -tip[1] == pytest.approx(timoshenko, rel=1e-5)


def test_large_deflection_agrees_with_the_3243():
    """k = 3, L/h = 100: both elements converge to the same continuum beam.

    At 64 3333 elements the tip is 2.5e-5 L from its 256-element value; at 256
    elements the two elements' tips differ by 2.2e-6 L (the 3243's O(h^2) error),
    so about 9e-6 L at 128. Measured: 3.4e-5 L between 64 3333 and 128 3243 elements.
    """
    section = RectangularSection(0.01, 0.01)
    tip_3333 = cantilever_tip(64, 3.0, section)[0]
    tip_3243 = cantilever_tip(128, 3.0, section, ElementBeamANCF3243())[0]
    assert np.linalg.norm(tip_3333 - tip_3243) < 1e-4


def test_tip_moment_jacobian_matches_central_differences():
    """The moment reaches r_x1 through the three positions of the last element."""
    beam = straight(2, element=ELEMENT)
    load = nodal_moment(beam, -1, (0.3, -0.2, 1.0))
    e = deformed(beam)
    Q, dQ = load(e)
    np.testing.assert_allclose(central_differences(lambda x: load(x)[0], e), dQ.toarray(),
                               atol=1e-7 * np.abs(dQ).max())
    last = beam.dofs.element_dofs[:, -1]
    assert np.count_nonzero(Q) and np.all(Q[np.setdiff1d(np.arange(beam.n_dofs), last)] == 0)


def test_direction_rows_map_section_directions_and_refuse_the_axis():
    beam = straight(2, element=ELEMENT)
    e = deformed(beam)
    nodal = e.reshape(-1, 3, 3)
    r_x2 = beam.e0.reshape(-1, 3, 3)[1, 1]
    np.testing.assert_allclose(beam.direction_rows(1, r_x2) @ e, nodal[1, 1], atol=1e-14)
    with pytest.raises(ValueError, match="direction: the ElementBeamANCF3333 has no r_x1"):
        beam.direction_rows(1, (1.0, 2.0, -0.5))


def test_bad_input():
    mesh = MeshLine1()
    with pytest.raises(TypeError, match="element: expected a fully parameterized 3D beam"):
        Beam(mesh, straight_beam(mesh), RectangularSection(0.1, 0.1),
             Material(E=1.0, nu=0.0, rho=1.0), element=ElementCableANCF2222())
    with pytest.raises(ValueError, match=r"e0: expected a vector of shape \(27,\)"):
        Beam(mesh, straight_beam(mesh), RectangularSection(0.1, 0.1),
             Material(E=1.0, nu=0.0, rho=1.0), element=ELEMENT)
    e0 = straight_beam(mesh, element=ELEMENT)
    e0[18 + 3] = 2.0  # |r_x2| of the middle node
    with pytest.raises(ValueError, match="at the middle node of element 0"):
        Beam(mesh, e0, RectangularSection(0.1, 0.1), Material(E=1.0, nu=0.0, rho=1.0),
             element=ELEMENT)
    with pytest.raises(ValueError, match="the ElementBeamANCF3333 needs n_axial >= 2"):
        straight(element=ELEMENT, n_axial=1)


def test_revolute_pendulum_keeps_its_energy_with_the_energy_conserving_scheme():
    """A System body: a 3333 pendulum on a revolute joint about its section axis r_x3 = z
    (the direction rows of the section vectors), released horizontally under gravity."""
    from ancf_fem.model.system.system import System
    from ancf_fem.solvers import EnergyConserving, integrate
    from test_energy_conserving import energy_bound
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    beam = Beam(mesh, straight_beam(mesh, element=ELEMENT), RectangularSection(0.02, 0.02),
                Material(E=1e8, nu=0.3, rho=1000.0), element=ELEMENT)
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(beam)
    system.revolute((beam, 0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), name="pin")
    reduced = system.reduce()
    q0, v0 = reduced.initial_state()
    tol = 1e-10
    result = integrate(reduced, q0, v0, 0.2, 2e-3, scheme=EnergyConserving(), tol=tol,
                       progress=False)
    assert result.success
    energy = sum(result.energies.values())
    tip = beam.point_rows(-1) @ reduced.coordinates(result.q[-1], result.t[-1])
    assert tip[1] < -0.1 and abs(tip[2]) < 1e-12  # it swings down, in its plane
    # The step identity bounds the drift by the Newton residuals (module docstring of
    # test_energy_conserving); a revolute joint eliminated leaves no multiplier work.
    # Measured: drift 2.4e-15 J, bound 8.5e-10 J, kinetic energy up to 0.57 J.
    assert np.abs(energy - energy[0]).max() <= energy_bound(result, tol)
    assert result.energies["kinetic"].max() > 0.1
