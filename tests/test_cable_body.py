"""The cable as a body: statics, mass and gravity, a planar pendulum in a System, and bad input."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.solvers import EnergyConserving, Scheme, integrate
from ancf_fem.solvers.static import solve_static

STEEL = Material(E=2.07e11, nu=0.3, rho=7850.0)
SQUARE = RectangularSection(0.1, 0.1)
# docs/benchmarks.rst sec. 1, extensible variant: L = 2, k = 3, |r'| - 1 and the elastica curvature.
LENGTH, ELASTICA_TIP = 2.0, np.array([-0.508537304326, -1.207239854549])


def straight_cable(dim, n_elements, section=SQUARE, length=LENGTH, **options):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    d = np.eye(dim)[0]
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    return Cable(mesh, e0, section, STEEL, **options)


@pytest.mark.parametrize("dim", [2, 3])
def test_cantilever_through_the_body_matches_the_extensible_elastica(dim):
    cable = straight_cable(dim, 16)
    EI = STEEL.E * SQUARE.second_moments[1]
    load = cable.point_force(LENGTH, np.r_[0.0, -3 * EI / LENGTH**2, np.zeros(dim - 2)])
    free = np.arange(2 * dim, cable.n_dofs)  # clamp: r and r_x of node 0
    result = solve_static(cable.internal_force_and_tangent, cable.e0, free, load)
    tip = cable.position(result.e, LENGTH)[:2] - (LENGTH, 0.0)
    # tests/test_cable_elements.py measures 8.0e-7 m at 16 elements (O(h^4)).
    assert np.linalg.norm(tip - ELASTICA_TIP) < 1e-6


@pytest.mark.parametrize("dim", [2, 3])
def test_mass_and_gravity_are_exact(dim):
    cable = straight_cable(dim, 3)
    m = STEEL.rho * SQUARE.area * LENGTH
    translation = np.zeros(cable.n_dofs)
    translation[0::2 * dim] = 1.0  # r_1 of every node: a rigid translation along x
    assert translation @ cable.mass_matrix() @ translation == pytest.approx(m, rel=1e-14)
    q = cable.gravity((0.0, -9.81, 0.0)).reshape(-1, 2, dim)
    np.testing.assert_allclose(q[:, 0].sum(axis=0), np.r_[0.0, -9.81 * m, np.zeros(dim - 2)],
                               atol=1e-12 * 9.81 * m)


def planar_pendulum(n_elements=4):
    """A planar steel cable pinned at the origin, released from the horizontal under gravity."""
    cable = straight_cable(2, n_elements, RectangularSection(0.01, 0.01), length=1.0)
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(cable)
    system.spherical((cable, 0), (0.0, 0.0), name="pin")
    return cable, system.reduce()


def test_planar_cable_swings_as_a_body_of_a_system():
    cable, reduced = planar_pendulum()
    assert (reduced.report["coordinates"], reduced.report["independent_coordinates"]) == (20, 18)
    q0, v0 = reduced.initial_state()
    result = integrate(reduced, q0, v0, 0.2, 2e-3, scheme=Scheme.generalized_alpha(0.8),
                       progress=False)
    assert result.success
    e = reduced.coordinates(result.q[-1], 0.2)
    np.testing.assert_array_equal(cable.position(e, 0.0), 0.0)  # the eliminated pin, exactly
    tip = cable.position(e, 1.0)
    # A stiff rod (EI = 172 N m^2 for 0.785 kg/m) falls nearly like a rigid one over the first
    # 0.2 s: theta'' = (3 g / 2 L) cos theta gives 0.293454 rad; measured 0.293403 (the bending
    # and the O(h^2) error of the step).
    rigid = solve_ivp(lambda t, y: (y[1], 1.5 * 9.81 * np.cos(y[0])), (0.0, 0.2), (0.0, 0.0),
                      rtol=1e-12, atol=1e-14).y[0, -1]
    assert np.arctan2(-tip[1], tip[0]) == pytest.approx(rigid, abs=2e-4)
    assert np.linalg.norm(tip) == pytest.approx(1.0, abs=1e-4)
    energy = sum(result.energies.values())
    m_g_L = STEEL.rho * 1e-4 * 9.81
    # Released at rest with the pin as datum: E(0) = 0; generalized-alpha loses a little.
    assert abs(energy[0]) < 1e-15 and np.abs(energy).max() < 1e-3 * m_g_L


def test_energy_conserving_scheme_refuses_a_cable():
    _, reduced = planar_pendulum(2)
    with pytest.raises(ValueError, match="^scheme: the energy-conserving scheme needs a discrete "
                                         "gradient of the strain energy, and the cable's has none"):
        integrate(reduced, *reduced.initial_state(), 0.1, 1e-2, scheme=EnergyConserving(),
                  progress=False)


def test_bad_cables_are_refused():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    e0 = straight_cable(2, 2, length=1.0).e0
    with pytest.raises(ValueError, match=r"^section: expected I2 = I3 for a 3D cable"):
        straight_cable(3, 2, RectangularSection(0.02, 0.01))
    with pytest.raises(ValueError, match=r"^e0: expected \[r, r_x\] with 2 or 3 components per "
                                         r"node, 12 or 18 values, got 11"):
        Cable(mesh, e0[:11], SQUARE, STEEL)
    stretched = e0.reshape(3, 2, 2).copy()
    stretched[1, 1] *= 1.1
    with pytest.raises(ValueError, match=r"^e0: expected unit tangents r_x .* got \|r_x\| = 1.1 "
                                         r"at node 1"):
        Cable(mesh, stretched.ravel(), SQUARE, STEEL)
    with pytest.raises(ValueError, match="^axial: expected one of"):
        Cable(mesh, e0, SQUARE, STEEL, axial="log")
    with pytest.raises(ValueError, match="^curvature: expected one of"):
        Cable(mesh, e0, SQUARE, STEEL, curvature="mean")
    with pytest.raises(TypeError, match="^section: expected a cross-section"):
        Cable(mesh, e0, 0.01, STEEL)
    cable = Cable(mesh, e0, SQUARE, STEEL)
    with pytest.raises(ValueError, match=r"^g: expected no z component for a planar body"):
        cable.gravity((0.0, 0.0, -9.81))
    with pytest.raises(ValueError, match=r"^force: expected shape \(2,\)"):
        cable.point_force(1.0, (0.0, 1.0, 0.0))
    system = System()
    system.add(cable)
    beam_mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    beam = system.add(Beam(beam_mesh, straight_beam(beam_mesh), SQUARE, STEEL))
    with pytest.raises(ValueError, match="^b: expected a point of a body with the dimension of "
                                         "a.s .* \\(a planar body cannot be joined to a 3D one\\)"):
        system.spherical((cable, -1), (beam, 0))
    with pytest.raises(ValueError, match=r"^b: expected shape \(2,\), got shape \(3,\)"):
        system.spherical((cable, 0), (0.0, 0.0, 0.0))


def test_clamps_work_on_cables_and_planar_bodies():
    """clamp and clamp_position read the body's Dofs, whatever the dimension."""
    from ancf_fem.model.system.supports import clamp, clamp_position
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    cable = Cable(mesh, cable_coordinates(mesh, lambda x: (np.vstack([x, 0 * x]),
                                                            np.vstack([1 + 0 * x, 0 * x]))),
                  RectangularSection(0.01, 0.01), Material(E=1.0, nu=0.0, rho=1.0))
    np.testing.assert_array_equal(clamp(cable, 1), [4, 5, 6, 7])
    np.testing.assert_array_equal(clamp_position(cable, at=1.0), [8, 9])
    system = System()
    system.add(cable)
    system.clamp(cable, 0)
    assert system.reduce().n_coordinates == cable.n_dofs - 4
