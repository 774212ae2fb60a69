"""Strains and stresses at material points (ancf_fem.model.output.results) for every kind of body."""

import numpy as np
import pytest
from skfem import MeshHex, MeshLine1

from ancf_fem import (Beam, Cable, Material, PlanarBeam, RectangularSection, SolidBody,
                      straight_beam, straight_planar_beam)
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.output.results import BeamPoints, cauchy_stress, material_point, von_mises

from conftest import ELEMENTS, rotation

STRETCH = 1.2
MATERIAL = Material(E=2e11, nu=0.0, rho=7850.0, thermal_expansion=1e-5)
SECTION = RectangularSection(0.05, 0.03)
MESH = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 4))


def stretched(body, factor=STRETCH, rotate=None):
    """Every position scaled along x by ``factor`` (gradient r_x1 too), then rotated by ``rotate``."""
    nodal = body.e0.reshape(-1, len(body.nodal_vectors), body.dim).copy()
    nodal[:, 0, 0] *= factor
    if "r_x1" in body.nodal_vectors:
        nodal[:, body.nodal_vectors.index("r_x1"), 0] *= factor
    if rotate is not None:
        nodal = nodal @ rotate.T
    return nodal.ravel()


def beams():
    return {**{element: Beam(MESH, straight_beam(MESH, element=ELEMENTS[element]), SECTION,
                             MATERIAL, element=ELEMENTS[element]) for element in ELEMENTS},
            "2232": PlanarBeam(MESH, straight_planar_beam(MESH), SECTION, MATERIAL)}


BEAMS = beams()


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_uniaxial_stretch_gives_the_exact_strain_and_stresses(name):
    """nu = 0, r = (l x1, x2, x3): E11 = (l^2 - 1)/2, S11 = E E11, sigma11 = l S11 (F S F^T / l)."""
    body = BEAMS[name]
    point = (0.01, 0.005) if body.dim == 3 else 0.01
    result = material_point(body, stretched(body), 0.55, point)
    E11 = (STRETCH**2 - 1) / 2
    expected = np.zeros((body.dim, body.dim))
    expected[0, 0] = E11
    np.testing.assert_allclose(result["strain"], expected, atol=1e-14)
    np.testing.assert_allclose(result["stress"], MATERIAL.E * expected, atol=1e-14 * MATERIAL.E)
    np.testing.assert_allclose(result["cauchy"], MATERIAL.E * STRETCH * expected,
                               atol=1e-14 * MATERIAL.E)
    assert result["von_mises"] == pytest.approx(MATERIAL.E * STRETCH * E11, rel=1e-13)


@pytest.mark.parametrize("name", ["3243", "3333"])
def test_a_rigid_rotation_turns_cauchy_and_keeps_the_material_stresses(name):
    body = BEAMS[name]
    R = rotation([0.3, -0.5, 0.2, 0.7])
    plain, turned = (material_point(body, stretched(body, rotate=rotate), 0.4, (-0.02, 0.01))
                     for rotate in (None, R))
    for key in ("strain", "stress"):
        np.testing.assert_allclose(turned[key], plain[key], atol=1e-12 * np.abs(plain[key]).max())
    np.testing.assert_allclose(turned["cauchy"], R @ plain["cauchy"] @ R.T,
                               atol=1e-12 * np.abs(plain["cauchy"]).max())
    assert turned["von_mises"] == pytest.approx(plain["von_mises"], rel=1e-12)


def test_ecm_stress_at_a_point_carries_the_centre_poisson_term():
    """nu = 0.3, uniform stretch of the centreline with the section unchanged: the ECM stress
    at any section point is the isotropic law's, S22 = lambda E11 from the centre term."""
    material = Material(E=2e11, nu=0.3, rho=7850.0)
    body = Beam(MESH, straight_beam(MESH), SECTION, material)
    result = material_point(body, stretched(body), 0.3, (0.02, -0.01))
    E11 = (STRETCH**2 - 1) / 2
    lam = material.E * 0.3 / (1.3 * 0.4)
    assert result["stress"][1, 1] == pytest.approx(lam * E11, rel=1e-12)
    assert result["stress"][0, 0] == pytest.approx((lam + material.E / 1.3) * E11, rel=1e-12)


def test_heated_free_body_is_stress_free_at_its_thermal_stretch():
    body = Beam(MESH, straight_beam(MESH), SECTION, MATERIAL)
    body.set_temperature_change(200.0)
    stretch = np.sqrt(1 + 2 * 1e-5 * 200.0)
    result = material_point(body, body.e0 * stretch, 0.7, (0.0, 0.01))
    np.testing.assert_allclose(result["strain"], 2e-3 * np.eye(3), atol=1e-15)
    assert np.abs(result["stress"]).max() < 1e-15 * MATERIAL.E
    body.set_temperature_change(0.0)


def test_solid_stresses_at_a_reference_position():
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    body = SolidBody(mesh, MATERIAL)
    e = body.e0.copy()
    e[0::3] *= STRETCH  # x components of every nodal position (DOFs xyz-interleaved)
    result = material_point(body, e, (0.6, 0.1, 0.03))
    E11 = (STRETCH**2 - 1) / 2
    assert result["strain"][0, 0] == pytest.approx(E11, rel=1e-12)
    assert result["stress"][0, 0] == pytest.approx(MATERIAL.E * E11, rel=1e-12)
    assert result["cauchy"][0, 0] == pytest.approx(MATERIAL.E * E11 * STRETCH, rel=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_cable_fibre_stress_of_stretch_and_bending(dim):
    """A cable on a circle of curvature k (arc length kept): fibre strain -y k; stretched: eps."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 9))
    d = np.eye(dim)[0]
    cable = Cable(mesh, cable_coordinates(mesh, lambda x: (np.outer(d, x),
                                                            np.outer(d, np.ones_like(x)))),
                  RectangularSection(0.03, 0.03), MATERIAL)
    k = 0.5
    arc = cable_coordinates(mesh, lambda x: (
        np.vstack([np.sin(k * x), (1 - np.cos(k * x))] + [0 * x] * (dim - 2)) / k,
        np.vstack([np.cos(k * x), np.sin(k * x)] + [0 * x] * (dim - 2))))
    y = 0.01
    offset = y if dim == 2 else (0.0, y, 0.0)
    result = material_point(cable, arc, 0.0, offset)  # at s = 0 the normal is +y
    # r'' of the cubic Hermite interpolant at an element end errs by (h k)^2 / 12 = 3.3e-4
    # relative (h k = 1/16; measured 3.25e-4); |r'| = 1 there exactly.
    assert result["axial_strain"] == pytest.approx(-y * k, rel=5e-4)
    assert result["stress"] == pytest.approx(-MATERIAL.E * y * k, rel=5e-4)
    stretched_cable = cable.e0 * 1.01
    assert material_point(cable, stretched_cable, 0.5)["axial_strain"] == pytest.approx(0.01,
                                                                                       rel=1e-12)


def test_a_rigidly_rotated_curved_3d_cable_has_no_fibre_strain():
    """The fibre strain uses the curvature change of the bending energy, objective in 3D."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 9))
    k = 0.5
    arc = cable_coordinates(mesh, lambda x: (
        np.vstack([np.sin(k * x), (1 - np.cos(k * x)), 0 * x]) / k,
        np.vstack([np.cos(k * x), np.sin(k * x), 0 * x])))
    cable = Cable(mesh, arc, RectangularSection(0.03, 0.03), MATERIAL)
    R = rotation(np.array([0.8, 0.3, -0.4, 0.2]))
    turned = (arc.reshape(-1, 3) @ R.T).ravel()
    for s in (0.0, 0.45, 1.0):
        fibre = material_point(cable, turned, s, R @ (0.0, 0.01, 0.0))["axial_strain"]
        assert abs(fibre) < 1e-13


def test_a_temperature_per_element_or_by_position_is_read_in_the_element_of_the_point():
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    body = SolidBody(mesh, Material(E=2e11, nu=0.25, rho=7850.0, thermal_expansion=1e-5))
    lam = 2e11 * 0.25 / (1.25 * 0.5)  # E nu / ((1 + nu)(1 - 2 nu))
    mu = 2e11 / 2.5
    for change, dT in ((np.array([10.0, 30.0]), 30.0), (lambda X: 40.0 * X[0], 40.0 * 0.75)):
        body.set_temperature_change(change)
        stress = material_point(body, body.e0, (0.75, 0.1, 0.05))["stress"]
        # held at e0, E_m = -alpha dT I: S = -(3 lambda + 2 mu) alpha dT I
        np.testing.assert_allclose(stress, -(3 * lam + 2 * mu) * 1e-5 * dT * np.eye(3),
                                   rtol=1e-12)


def test_von_mises_and_cauchy_helpers():
    tau = 3.0
    shear = np.zeros((3, 3, 1))
    shear[0, 1, 0] = shear[1, 0, 0] = tau
    assert von_mises(shear)[0] == pytest.approx(np.sqrt(3) * tau, rel=1e-15)
    plane = np.array([[[2.0], [0.0]], [[0.0], [-1.0]]])
    assert von_mises(plane)[0] == pytest.approx(np.sqrt(4 + 2 + 1), rel=1e-15)
    F = np.diag([2.0, 1.0, 1.0])[:, :, None]
    S = np.diag([1.0, 0.0, 0.0])[:, :, None]
    assert cauchy_stress(F, S)[0, 0, 0] == pytest.approx(2.0, rel=1e-15)
    with pytest.raises(TypeError, match="body: expected a Beam, PlanarBeam, Plate, Brick, Cable "
                                        "or SolidBody"):
        material_point(object(), None, 0.0)


def test_material_point_refuses_extra_point_arguments():
    body = BEAMS["3243"]
    with pytest.raises(TypeError, match=r"^where: expected s and at most one section point or "
                                        r"offset, got 3 values$"):
        material_point(body, body.e0, 0.5, (0.0, 0.0), (0.0, 0.0))
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 2), np.linspace(0, 0.2, 2), np.linspace(0, 0.1, 2))
    solid = SolidBody(mesh, MATERIAL)
    with pytest.raises(TypeError, match=r"^where: expected the reference position X of a solid, "
                                        r"got 2 values$"):
        material_point(solid, solid.e0, (0.5, 0.1, 0.05), 1.0)
    with pytest.raises(ValueError, match=r"^elements: expected indices in \[0, 3\), got values in "
                                         r"\[3, 3\]$"):
        BeamPoints(body, np.zeros((3, 1)), [3])


def test_points_read_the_temperature_change_of_each_state():
    """The bases are built once, the thermal strain is read at every evaluation: a free body at
    its thermal stretch sqrt(1 + 2 alpha dT) is stress-free once heated (dT a function of X)."""
    body = Beam(MESH, straight_beam(MESH), SECTION, MATERIAL)
    points = BeamPoints(body, np.array([[0.3, 0.8], [0.02, -0.01], [0.0, 0.01]]))
    stretched_e = body.e0 * np.sqrt(1 + 2 * 1e-5 * 200.0)
    assert np.abs(points.fields(stretched_e)["stress"]).max() > 1e-3 * MATERIAL.E
    body.set_temperature_change(lambda X: np.full(X.shape[1:], 200.0))
    assert np.abs(points.fields(stretched_e)["stress"]).max() < 1e-15 * MATERIAL.E
    body.set_temperature_change(0.0)
