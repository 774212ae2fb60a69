"""The thin plate 3433 as a body (ancf_fem.model.bodies.thin_plate): the jet assembler against the
forms, rigid motions, mass, and the simply supported plate's frequencies against Kirchhoff."""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem.model.bodies.thin_plate import ThinPlate, thin_plate_coordinates
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.material import Material
from ancf_fem.model.surfaces import cylinder
from ancf_fem.studies.plate_frequencies import PLATE_MATERIAL, kirchhoff_frequency
from conftest import assert_rigidly_strain_free
from conftest import simply_supported_frequency as lowest_frequency

MATERIAL = Material(E=1.0e7, nu=0.3, rho=2.0)


def thin_plate(curved=False, n=(2, 1)):
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, n[0] + 1), np.linspace(0.0, 0.6, n[1] + 1))
    e0 = cylinder(mesh, 0.8) if curved else flat_coordinates(mesh)
    return ThinPlate(mesh, thin_plate_coordinates(e0), 0.05, MATERIAL)


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_the_jet_assembler_reproduces_the_forms(curved):
    """The stock assembly of forms.thin_plate is the definition; measured 4e-16 and 6e-16 (force,
    tangent) on a random state of 1e-2 perturbations: both sum the same products in another
    order, so the bound is round-off (1e-12)."""
    plate = thin_plate(curved)
    e = plate.e0 + 1e-2 * np.random.default_rng(1).standard_normal(plate.n_dofs)
    f, K = plate.internal_force_and_tangent(e)
    f_forms, K_forms = plate.assemble_forms(e)
    assert np.abs(f - f_forms).max() <= 1e-12 * np.abs(f_forms).max()
    assert abs(K - K_forms).max() <= 1e-12 * abs(K_forms).max()
    assert plate.strain_energy(e) == pytest.approx(plate.form_assembler.strain_energy(e),
                                                   rel=1e-12)


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_rigid_motions_are_stress_free_and_the_only_zero_modes(curved):
    """e0 moved rigidly (every nodal vector rotated, positions also translated) has no strain:
    force and energy are round-off on the scale E h (measured |f| 1.5e-16 E h, U 1.3e-31 E h
    per unit area; bounds 1e-14 and 1e-28); the tangent at e0 has exactly six zero eigenvalues
    (below 1e-10 of the largest; round-off is 1e-16 of it, the smallest elastic one 1e-5 here)
    and none negative."""
    assert_rigidly_strain_free(thin_plate(curved), 1e-14, 1e-28)


def test_gravity_carries_the_weight_of_the_reference_area():
    """Flat: the resultant of gravity on the positions is rho h A g to round-off (the mass rule
    is exact on flat elements). Cylinder: the interpolated area converges at O(l^4) (measured
    on the 3443's identical mid-surface, tests/test_surfaces.py): 2 x 1 elements of a 0.6 /
    0.8 rad arc are 1e-4 from R phi L (the bound 1e-3)."""
    g = np.array([0.0, 0.0, -9.81])
    for curved, tolerance in ((False, 1e-13), (True, 1e-3)):
        plate = thin_plate(curved)
        force = plate.gravity(g).reshape(-1, 3, 3)[:, 0].sum(axis=0)
        weight = MATERIAL.rho * 0.05 * 0.6 * 1.0 * g
        np.testing.assert_allclose(force, weight, rtol=0, atol=tolerance * np.abs(weight).max())


def simply_supported_frequency(n, slenderness):
    """The lowest frequency of the simply supported unit square (Kirchhoff support,
    conftest.SIMPLE_SUPPORT: w = 0 and the displacement along the edge held, hence the edge's
    slope and stretch along it: on x1 = const the y, z of r and r_x2, on x2 = const the x, z of r
    and r_x1; the normal slope is free)."""
    mesh = MeshQuad.init_tensor(*(np.linspace(0.0, 1.0, n + 1),) * 2)
    return lowest_frequency(ThinPlate(mesh, thin_plate_coordinates(flat_coordinates(mesh)),
                                      1.0 / slenderness, PLATE_MATERIAL))


def test_the_thin_plate_converges_to_kirchhoff_without_shear_locking():
    """Measured errors against omega_11 of Kirchhoff on 2, 4, 8 elements per side: -8.70e-2,
    -2.99e-2, -8.12e-3 (orders 1.54, 1.88, then 1.97 at 16: the non-conforming Adini converges
    from below at O(l^2)), the same relative errors at a/h = 100 and 10 (the energy is
    membrane plus bending: nothing depends on l / h, so no shear locking; the 3443 is 65 % high
    at a/h = 100 on 4 x 4). Bounds: the measured values with 10 % margins."""
    errors = []
    for n in (2, 4, 8):
        thin = simply_supported_frequency(n, 100.0)
        thick = simply_supported_frequency(n, 10.0)
        kirchhoff = kirchhoff_frequency(1, 1, 1.0, 0.01, PLATE_MATERIAL)
        errors.append(thin / kirchhoff - 1)
        assert thick / kirchhoff_frequency(1, 1, 1.0, 0.1, PLATE_MATERIAL) - 1 == pytest.approx(
            errors[-1], rel=1e-8)
    assert -0.096 < errors[0] < errors[1] < errors[2] < 0
    assert errors[2] > -8.9e-3
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert 1.7 < orders[1] < 2.1


def test_refusals_and_errors():
    plate = thin_plate()
    with pytest.raises(ValueError, match="the energy-conserving scheme needs a discrete gradient "
                                         "of the strain energy, and the thin plate's has none"):
        plate.discrete_gradient_force_and_tangent(plate.e0, plate.e0)
    mesh = MeshQuad()
    e0 = thin_plate_coordinates(flat_coordinates(mesh))
    with pytest.raises(ValueError, match="thickness: expected"):
        ThinPlate(mesh, e0, 0.0, MATERIAL)
    parallel = e0.reshape(-1, 3, 3).copy()
    parallel[1, 2] = parallel[1, 1]
    with pytest.raises(ValueError, match="parallel or zero at node 1"):
        ThinPlate(mesh, parallel.ravel(), 0.01, MATERIAL)
    with pytest.raises(ValueError, match=r"e0: expected a vector of shape \(36,\)"):
        ThinPlate(mesh, e0[:-1], 0.01, MATERIAL)
    with pytest.raises(ValueError, match="e0: expected the 3443 coordinates, 12 per node"):
        thin_plate_coordinates(np.zeros(13))
    with pytest.raises(TypeError, match="line_load: a ThinPlate has no centreline"):
        plate.line_load((0.0, 0.0, 1.0))
    t, xi = plate.locate((0.75, 0.3))
    assert t in range(2) and np.allclose(plate.mesh.p[:, plate.mesh.t[0, t]] + xi * (0.5, 0.6),
                                         (0.75, 0.3))


def test_surface_loads_act_on_the_thin_plate():
    """The edge functions of the 3433 are the 3443's (cubic Hermite along the edge), so a dead
    edge load has the same entries on r and r_x1, r_x2 (to round-off); a follower pressure on a
    flat plate has the resultant p A (the edge moment: tests/test_thin_plate_moment.py)."""
    from ancf_fem import Plate
    from ancf_fem.model.loads.surface_loads import edge_load, pressure
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, 0.6, 3))
    thin = ThinPlate(mesh, thin_plate_coordinates(flat_coordinates(mesh)), 0.05, MATERIAL)
    thick = Plate(mesh, flat_coordinates(mesh), 0.05, MATERIAL)
    q = np.array([0.3, -0.2, 4.0])
    np.testing.assert_allclose(edge_load(thin, q, x1=1.0).reshape(-1, 3, 3),
                               edge_load(thick, q, x1=1.0).reshape(-1, 4, 3)[:, :3],
                               rtol=0, atol=1e-15)
    Q, K = pressure(thin, 2.5)(thin.e0)
    np.testing.assert_allclose(Q.reshape(-1, 3, 3)[:, 0].sum(axis=0), (0.0, 0.0, 2.5 * 0.6),
                               rtol=0, atol=1e-14)


def test_the_sze_strip_under_end_shear():
    """Problem 3.1 (k = 4, ancf_fem.studies.plate_strip) with the thin plate: measured errors / L
    against the elastica 7.12e-3, 6.72e-4 on 4, 8 elements (the 3443, thickness strain at the
    nodes: 3.59e-2, 2.33e-3), then 3.7e-5 on 16, and a limit 5.5e-5 L from the elastica at
    order 3.6 (the series to 64). Bounds: the measured values with 10 % margins."""
    from ancf_fem.studies.plate_strip import tip_shear_series
    rows, _ = tip_shear_series((4, 8), element="3433")
    assert [row["element"] for row in rows] == ["plate 3433"] * 2
    assert rows[0]["error"] < 7.9e-3 and rows[1]["error"] < 7.4e-4
    assert rows[1]["n_dofs"] == 9 * 2 * 9
