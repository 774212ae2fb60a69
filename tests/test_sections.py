"""Cross-sections beyond the rectangle: closed forms, polygon and mesh sections, and beams made of them.

The closed forms (circle, tube, ellipse) are checked against the Saint-Venant
solver of :mod:`ancf_fem.model.sections.warping` (P2 triangles), the solver
against the closed forms and Cowper's shear factors; the rules against the
exact integrals of monomials; the shear centre of a thin channel against the
thin-walled formula; and beams of the new sections against the beam theory.
Tolerances follow from the numerics: quadrature exactness (round-off), the
mesh convergence order (measured errors in each docstring), or the geometric
error of a polygon inscribed in a curve, O(h^2).
"""

from math import gamma

import numpy as np
import pytest
from skfem import MeshLine1, MeshQuad, MeshTri, MeshTri2

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.sections.circle import (CircularSection, EllipticalSection,
                                            HollowCircularSection, ellipse_shear_factor,
                                            tube_shear_factor)
from ancf_fem.model.sections.mesh_section import MeshSection
from ancf_fem.model.sections.polygon import PolygonSection
from ancf_fem.model.sections.rectangle import timoshenko_shear_factor
from ancf_fem.model.sections.triangles import signed_areas

from test_torsion import linear_solution, tip_torque, tip_twist

STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)
NUS = (0.0, 0.3, 0.5)


# --- shapes -------------------------------------------------------------------------------


def rectangle(height, width, angle=0.0, shift=(0.0, 0.0)):
    """Corners (4, 2) of a height x width rectangle (height along X), turned by ``angle``, moved by ``shift``."""
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * np.array([height, width]) / 2
    c, s = np.cos(angle), np.sin(angle)
    return corners @ np.array([[c, s], [-s, c]]) + shift


def channel(b, h, t):
    """A channel of flange width b (from the web's mid-line), web height h (between the flange
    mid-lines) and thickness t; web mid-line on X = 0, symmetric about the X axis, flanges towards +X."""
    return np.array([(-t / 2, -h / 2 - t / 2), (b, -h / 2 - t / 2), (b, -h / 2 + t / 2),
                     (t / 2, -h / 2 + t / 2), (t / 2, h / 2 - t / 2), (b, h / 2 - t / 2),
                     (b, h / 2 + t / 2), (-t / 2, h / 2 + t / 2)])


#: An unequal angle: legs 30 x 6 along X and 6 x 20 along Y (mm), as the union of two rectangles.
ANGLE = np.array([(0, 0), (30, 0), (30, 6), (6, 6), (6, 20), (0, 20)]) * 1e-3
ANGLE_PARTS = [((0, 30e-3), (0, 6e-3)), ((0, 6e-3), (6e-3, 20e-3))]


def disk_mesh(k, a=1.0, b=None):
    """scikit-fem's disk refined k times (4 * 2^k boundary edges), scaled to semi-axes (a, b)."""
    mesh = MeshTri.init_circle(k)
    return MeshTri(mesh.p * np.array([[a], [a if b is None else b]]), mesh.t)


def annulus_mesh(inner, outer, n_around):
    """A structured annulus: n_around edges on each circle, n_around / 16 layers of quads split in two."""
    n_layers = n_around // 16
    r, t = np.meshgrid(np.linspace(inner, outer, n_layers + 1),
                       2 * np.pi * np.arange(n_around) / n_around, indexing="ij")
    points = np.array([(r * np.cos(t)).ravel(), (r * np.sin(t)).ravel()])
    i, k = (index.ravel() for index in np.meshgrid(np.arange(n_layers), np.arange(n_around),
                                                   indexing="ij"))
    inner, outer = i * n_around, (i + 1) * n_around
    ahead = (k + 1) % n_around
    triangles = np.hstack([[inner + k, outer + k, outer + ahead],
                           [inner + k, outer + ahead, inner + ahead]])
    return MeshTri(points, triangles)


def orders(errors):
    """Observed orders log2(e_k / e_k+1) of errors at halved mesh sizes."""
    errors = np.abs(errors)
    return np.log2(errors[:-1] / errors[1:])


# --- closed forms -------------------------------------------------------------------------


def test_closed_form_properties():
    r, ro, ri, a, b = 0.01, 0.01, 0.007, 0.02, 0.01
    circle, tube, ellipse = CircularSection(r), HollowCircularSection(ro, ri), EllipticalSection(a, b)
    assert circle.area == pytest.approx(np.pi * r**2, rel=1e-15)
    assert circle.second_moments == pytest.approx((np.pi * r**4 / 4,) * 2, rel=1e-15)
    assert circle.torsion_constant == pytest.approx(np.pi * r**4 / 2, rel=1e-15)
    assert tube.area == pytest.approx(np.pi * (ro**2 - ri**2), rel=1e-15)
    assert tube.second_moments == pytest.approx((np.pi * (ro**4 - ri**4) / 4,) * 2, rel=1e-15)
    assert tube.torsion_constant == pytest.approx(np.pi * (ro**4 - ri**4) / 2, rel=1e-15)
    assert ellipse.area == pytest.approx(np.pi * a * b, rel=1e-15)
    assert ellipse.second_moments == pytest.approx((np.pi * a * b**3 / 4, np.pi * a**3 * b / 4),
                                                   rel=1e-15)
    assert ellipse.torsion_constant == pytest.approx(np.pi * a**3 * b**3 / (a**2 + b**2), rel=1e-15)
    for nu in NUS:
        assert circle.shear_factors(nu) == pytest.approx((6 * (1 + nu) / (7 + 6 * nu),) * 2,
                                                         rel=1e-15)
        m2 = (ri / ro)**2
        k = 6 * (1 + nu) * (1 + m2)**2 / ((7 + 6 * nu) * (1 + m2)**2 + (20 + 12 * nu) * m2)
        assert tube.shear_factors(nu) == pytest.approx((k, k), rel=1e-15)
        assert tube_shear_factor(nu, 1.0) == pytest.approx(2 * (1 + nu) / (4 + 3 * nu), rel=1e-15)
        assert ellipse_shear_factor(nu, 1.0) == pytest.approx(circle.shear_factors(nu)[0], rel=1e-15)
    for section in (circle, tube, ellipse):
        assert section.shear_centre == (0.0, 0.0)
        assert section.torsion_constant <= sum(section.second_moments) * (1 + 1e-15)


def test_rectangle_torsion_constant_converges_at_order_four():
    """P2 warping J of a rectangle polygon against the series of RectangularSection.

    Refinements 2 to 5 of the two-triangle mesh (h = side / 4 ... side / 32):
    square 3.71e-3, 3.17e-4, 2.51e-5, 1.90e-6 (orders 3.55, 3.66, 3.72);
    4:1 1.46e-2, 1.84e-3, 1.66e-4, 1.34e-5 (orders 2.99, 3.47, 3.63): the
    order tends to 4 from below (the corners' r^2 log r terms). J_h >= J
    (Galerkin). Cowper's 10 (1 + nu) / (12 + 11 nu): 2.1e-6, and
    1.8e-7 / 2.3e-6 (k2 / k3) for the 4:1 rectangle at refinement 4.
    """
    for height, width, last in ((0.01, 0.01, 2.5e-6), (0.04, 0.01, 1.6e-5)):
        exact = RectangularSection(height, width)
        sections = [PolygonSection(rectangle(height, width), refinements=k) for k in (2, 3, 4, 5)]
        errors = np.array([s.torsion_constant / exact.torsion_constant - 1 for s in sections])
        assert np.all(errors > 0) and errors[-1] < last
        observed = orders(errors)
        assert np.all(np.diff(observed) > 0) and 3.4 < observed[-1] < 4.1
        for nu in NUS:
            assert sections[2].shear_factors(nu) == pytest.approx(
                (timoshenko_shear_factor(nu),) * 2, rel=3e-6)


@pytest.mark.parametrize("name", ["circle", "tube", "ellipse"])
def test_closed_forms_against_the_mesh_solver(name):
    """J and Cowper's shear factors of the closed forms against the P2 solver on inscribed polygons.

    The polygon's geometric error dominates J: with 32, 64, 128 boundary
    edges J is low by 1.28e-2, 3.21e-3, 8.03e-4 (order 2.0) for all three,
    twice the area's deficit to O(h^4) (6.41e-3, 1.61e-3, 4.02e-4: J ~ I_p
    for these nearly warping-free shapes). The shear factors are ratios of the polygon's own
    moments and converge at order 4: 2.3e-5, 1.5e-6, 9.4e-8 (circle,
    nu = 0.3), 8.5e-5, 5.5e-6, 3.5e-7 (tube, r_i / r_o = 0.7), at most
    3.0e-5, 2.0e-6, 1.3e-7 (ellipse 2:1, both directions): this checks
    Cowper's ellipse formula, with the force along the semi-axis m times
    the other, at m = 2 and 1/2.
    """
    section, meshes = {
        "circle": (CircularSection(0.01), [disk_mesh(k, 0.01) for k in (3, 4, 5)]),
        "tube": (HollowCircularSection(0.01, 0.007),
                 [annulus_mesh(0.007, 0.01, n) for n in (32, 64, 128)]),
        "ellipse": (EllipticalSection(0.02, 0.01), [disk_mesh(k, 0.02, 0.01) for k in (3, 4, 5)]),
    }[name]
    solved = [MeshSection(mesh) for mesh in meshes]
    J_errors = np.array([s.torsion_constant / section.torsion_constant - 1 for s in solved])
    area_errors = np.array([s.area / section.area - 1 for s in solved])
    assert np.all(J_errors < 0) and abs(J_errors[-1]) < 8.1e-4
    np.testing.assert_allclose(orders(J_errors), 2.0, atol=0.01)
    ratios = J_errors / area_errors  # 1.9923, 1.9981, 1.9995: 2 + O(h^2)
    assert abs(ratios[-1] - 2) < 1e-3 and np.all(orders(ratios - 2) > 1.9)
    k_errors = np.array([[np.array(s.shear_factors(nu)) / section.shear_factors(nu) - 1
                          for nu in NUS] for s in solved])
    assert np.abs(k_errors[-1]).max() < 4e-7
    assert np.all(orders(np.abs(k_errors).max(axis=(1, 2))) > 3.8)


# --- quadrature ---------------------------------------------------------------------------


def elliptic_moment(a, b, m, p, q):
    """int x2^p x3^q dA over the elliptic annulus m <= (x2/a)^2 + (x3/b)^2 <= 1 (m the radius ratio)."""
    if p % 2 or q % 2:
        return 0.0
    angular = 2 * gamma((p + 1) / 2) * gamma((q + 1) / 2) / gamma((p + q + 2) / 2)
    return a**(p + 1) * b**(q + 1) * angular * (1 - m**(p + q + 2)) / (p + q + 2)


@pytest.mark.parametrize("section, shape", [
    (CircularSection(0.3), (0.3, 0.3, 0.0)), (HollowCircularSection(0.3, 0.2), (0.3, 0.3, 2 / 3)),
    (EllipticalSection(0.4, 0.1), (0.4, 0.1, 0.0))])
def test_polar_rule_is_exact_to_degree_2n_minus_1(section, shape):
    """2 n ceil(n / 2) points: every monomial of total degree <= 2 n - 1 to round-off; degree 2 n is not."""
    a, b, m = shape
    for n in range(1, 6):
        points, weights = section.quadrature(n)
        assert points.shape == (2, 2 * n * ((n + 1) // 2)) and np.all(weights > 0)

        def error(d):
            return max(abs(weights @ (points[0]**p * points[1]**(d - p)) - elliptic_moment(
                a, b, m, p, d - p)) for p in range(d + 1)) / max(a, b)**(d + 2)
        assert max(error(d) for d in range(2 * n)) < 1e-14
        assert error(2 * n) > 1e-5
        for p in range(2 * n):
            assert section.section_point(points[:, p]) is not None


def rectangle_moment(x_range, y_range, p, q):
    (x0, x1), (y0, y1) = x_range, y_range
    return (x1**(p + 1) - x0**(p + 1)) / (p + 1) * (y1**(q + 1) - y0**(q + 1)) / (q + 1)


def test_polygon_rule_is_exact_to_degree_2n_minus_1():
    """The conical product rule on the angle's triangles against the monomials of its two rectangles.

    The rule is in section coordinates; mapped back to the input coordinates
    (X = c + R x) it must integrate X^p Y^q exactly. Degree 2 n is not exact.
    """
    section = PolygonSection(ANGLE, refinements=0)
    c, s = np.cos(section.principal_angle), np.sin(section.principal_angle)
    scale = 30e-3
    for n in range(1, 5):
        x, w = section.quadrature(n)
        assert x.shape[1] == 4 * n * n and np.all(w > 0)  # 4 triangles, n^2 points each
        X = section.centroid[:, None] + np.array([[c, -s], [s, c]]) @ x

        def error(d):
            return max(abs(w @ (X[0]**p * X[1]**(d - p)) - sum(
                rectangle_moment(*part, p, d - p) for part in ANGLE_PARTS)) for p in range(d + 1)
            ) / scale**(d + 2)
        assert max(error(d) for d in range(2 * n)) < 1e-14
        assert error(2 * n) > 1e-8  # measured 3.3e-7 at n = 4


# --- geometry: principal axes, shear centre -------------------------------------------------


def test_principal_axes_of_rotated_rectangles():
    """x2 is the principal axis nearest to X: a rectangle turned by 0.3 keeps its height on x2, one
    turned by 1.0 (> pi / 4) has its width on x2 (angle 1.0 - pi / 2) and its moments swapped."""
    exact = RectangularSection(0.04, 0.01)
    for angle, expected, moments in ((0.3, 0.3, exact.second_moments),
                                     (1.0, 1.0 - np.pi / 2, exact.second_moments[::-1])):
        section = PolygonSection(rectangle(0.04, 0.01, angle, (1.0, 2.0)), refinements=2)
        assert section.principal_angle == pytest.approx(expected, abs=1e-14)
        np.testing.assert_allclose(section.centroid, (1.0, 2.0), rtol=1e-14)
        assert section.area == pytest.approx(exact.area, rel=1e-13)
        np.testing.assert_allclose(section.second_moments, moments, rtol=1e-12)
        assert section.to_section((1.0, 2.0)) == pytest.approx((0.0, 0.0), abs=1e-15)


def test_principal_axes_of_an_angle_section():
    """The angle's centroid, centroidal moments and principal angle by the parallel-axis theorem over
    its two rectangles; a copy turned by 0.2 has the angle + 0.2 and the same section properties."""
    areas, centres, own = [], [], []
    for (x0, x1), (y0, y1) in ANGLE_PARTS:
        w, h = x1 - x0, y1 - y0
        areas.append(w * h)
        centres.append(((x0 + x1) / 2, (y0 + y1) / 2))
        own.append((w * h**3 / 12, h * w**3 / 12))
    areas, centres, own = np.array(areas), np.array(centres), np.array(own)
    centroid = areas @ centres / areas.sum()
    d = centres - centroid
    I2 = np.sum(own[:, 0] + areas * d[:, 1]**2)  # int Y^2 dA about the centroid
    I3 = np.sum(own[:, 1] + areas * d[:, 0]**2)
    I23 = np.sum(areas * d[:, 0] * d[:, 1])
    theta = 0.5 * np.arctan2(2 * I23, I3 - I2)
    section = PolygonSection(ANGLE, refinements=3)
    np.testing.assert_allclose(section.centroid, centroid, rtol=1e-13)
    np.testing.assert_allclose(section.centroidal_moments, (I2, I3, I23), rtol=1e-12)
    assert section.principal_angle == pytest.approx(theta, abs=1e-13) and theta < 0
    mean, radius = (I2 + I3) / 2, np.hypot((I3 - I2) / 2, I23)
    np.testing.assert_allclose(section.second_moments, (mean - radius, mean + radius), rtol=1e-12)
    c, s = np.cos(0.2), np.sin(0.2)
    turned = PolygonSection(ANGLE @ np.array([[c, s], [-s, c]]), refinements=3)
    assert turned.principal_angle == pytest.approx(theta + 0.2, abs=1e-13)
    np.testing.assert_allclose(turned.second_moments, section.second_moments, rtol=1e-12)
    # The refined meshes differ (the triangulations turn with the polygon): J and the shear
    # centre agree to the mesh error.
    assert turned.torsion_constant == pytest.approx(section.torsion_constant, rel=1e-3)
    np.testing.assert_allclose(turned.shear_centre, section.shear_centre, atol=1e-5 * 30e-3)


def test_shear_centre_of_a_thin_channel():
    """Trefftz's shear centre against the thin-walled e = 3 b^2 / (6 b + h) behind the web's mid-line.

    b = h = 1: e = 3/7. Measured at refinements 4: relative errors 3.79e-3
    (t = 0.04) and 9.83e-4 (t = 0.02): O((t / b)^2), 2.4 (t / b)^2, the
    formula (mid-line dimensions) is exact to first order in t. The
    symmetry puts x3 of the shear centre on the axis (to the mesh error,
    the triangulation is not symmetric).
    """
    b = h = 1.0
    e = 3 * b**2 / (6 * b + h)
    errors = []
    for t in (0.04, 0.02):
        section = PolygonSection(channel(b, h, t), refinements=4)
        assert section.principal_angle == 0.0
        x2, x3 = section.shear_centre
        errors.append(-(section.centroid[0] + x2) / e - 1)
        assert abs(errors[-1]) < 3 * (t / b)**2
        assert abs(x3) < 1e-6 * b
    assert orders(errors)[0] == pytest.approx(2.0, abs=0.1)


def test_shear_centre_of_symmetric_sections_is_the_centroid():
    """A rectangle (its refined two-triangle mesh is point-symmetric: round-off), a disk mesh
    (symmetric: round-off) and an I-section (its triangulation is not: the mesh error)."""
    rotated = PolygonSection(rectangle(0.04, 0.01, 0.3), refinements=3)
    assert np.abs(rotated.shear_centre).max() < 1e-14 * 0.04
    assert np.abs(MeshSection(disk_mesh(3, 0.01)).shear_centre).max() < 1e-14 * 0.01
    flange, web, t = 0.1, 0.2, 0.01
    I = np.array([(-flange / 2, -web / 2), (flange / 2, -web / 2), (flange / 2, -web / 2 + t),
                  (t / 2, -web / 2 + t), (t / 2, web / 2 - t), (flange / 2, web / 2 - t),
                  (flange / 2, web / 2), (-flange / 2, web / 2), (-flange / 2, web / 2 - t),
                  (-t / 2, web / 2 - t), (-t / 2, -web / 2 + t), (-flange / 2, -web / 2 + t)])
    section = PolygonSection(I, refinements=3)
    assert np.abs(section.shear_centre).max() < 1e-6 * web


# --- the section protocol -----------------------------------------------------------------


SECTIONS = {
    "circle": CircularSection(0.01), "tube": HollowCircularSection(0.01, 0.009),
    "ellipse": EllipticalSection(0.02, 0.01), "angle": PolygonSection(ANGLE, refinements=2),
    "disk mesh": MeshSection(disk_mesh(2, 0.01)),
}


@pytest.mark.parametrize("name", sorted(SECTIONS))
def test_slope_rule_sees_only_the_squared_slope_along_its_axis(name):
    section = SECTIONS[name]
    I2, I3 = section.second_moments
    rng = np.random.default_rng(7)
    for axis, inertia in ((2, I3), (3, I2)):
        points, weights = section.slope_rule(axis)
        for f0, f2, f3 in rng.standard_normal((4, 3)):
            f = f0 + f2 * points[0] + f3 * points[1]
            assert weights @ f**2 == pytest.approx(inertia * (f2 if axis == 2 else f3)**2, rel=1e-12)
    points, weights = section.centre()
    assert np.array_equal(points, np.zeros((2, 1))) and weights == pytest.approx([section.area])
    with pytest.raises(ValueError, match=r"^axis: expected 2 \(x2\) or 3 \(x3\), got 1$"):
        section.slope_rule(1)


@pytest.mark.parametrize("name", sorted(SECTIONS))
def test_drawing_covers_the_section_counter_clockwise(name):
    """Cells counter-clockwise in (x2, x3); the polygons cover their area exactly, the curved
    sections an inscribed 32-gon (area sin(2 pi / 32) / (2 pi / 32) = 0.99359 of theirs)."""
    section = SECTIONS[name]
    points, cells = section.drawing()
    area = 0.0
    for kind, connectivity in cells:
        corners = {"triangle": 3, "quad": 4}[kind]
        assert connectivity.shape[1] == corners
        for first in range(1, corners - 1):  # fan of each cell
            triangles = connectivity[:, [0, first, first + 1]].T
            areas = signed_areas(points, triangles)
            assert np.all(areas > 0)
            area += areas.sum()
    inscribed = 1.0 if isinstance(section, MeshSection) else np.sin(np.pi / 16) / (np.pi / 16)
    assert area == pytest.approx(inscribed * section.area, rel=1e-12)


def test_section_points_inside_and_outside():
    tube, angle = SECTIONS["tube"], SECTIONS["angle"]
    assert tube.section_point((0.0, -0.0095)) == pytest.approx((0.0, -0.0095))
    with pytest.raises(ValueError, match=r"^section_point: expected \(x2, x3\) with 0.81 <= "
                                         r"\(x2 / 0.01\)\^2 \+ \(x3 / 0.01\)\^2 <= 1, got \(0, 0\)$"):
        tube.section_point((0.0, 0.0))
    corner = angle.to_section(ANGLE[3])  # the re-entrant corner, on the boundary
    assert angle.section_point(corner) == pytest.approx(corner)
    with pytest.raises(ValueError, match=r"^section_point: expected \(x2, x3\) in the section "
                                         r"\(the union of its triangles\), got "):
        angle.section_point(angle.to_section((0.02, 0.015)))  # in the notch


# --- beams of the new sections --------------------------------------------------------------


def cantilever(section, n_elements=16, length=1.0):
    """A straight cantilever along x, r_x2 = y, r_x3 = z (as tests/test_torsion.py's strip)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, length, n_elements + 1))
    return Beam(mesh, straight_beam(mesh), section, STEEL)


@pytest.mark.parametrize("section, tolerance", [
    (CircularSection(0.01), 1e-11), (HollowCircularSection(0.01, 0.008), 1e-11),
    (EllipticalSection(0.02, 0.01), 3e-4)])
def test_tip_torque_twists_closed_form_sections_by_saint_venant(section, tolerance):
    """16 elements, tip torque T (test_torsion.py's docstring), linear: T L / (G J) with the default.

    Measured 1 - 8e-14 (circle) and 1 + 9e-13 (tube): k3 I2 = k2 I3, so
    nothing couples the twist to the section's distortion (as for a square);
    the 2:1 ellipse 1 + 2.06e-4 (the 4:1 strip of test_torsion.py: 1.7e-4).
    """
    beam = cantilever(section)
    assert beam.torsion == "saint-venant"
    T = 1.0
    twist = tip_twist(beam, linear_solution(beam, tip_torque(beam, T)))
    expected = T / (STEEL.shear_modulus * section.torsion_constant)
    assert twist / expected == pytest.approx(1.0, abs=tolerance)


def test_angle_section_beam_converges_to_the_beam_theory():
    """The angle (principal axes turned by -0.38 from its legs), L = 0.6 (L / h = 20), tip forces
    along x2 and x3 through the centroid plus a tip torque, 8, 16, 32 elements.

    Deflection against Timoshenko's P L^3 / (3 E I) + P L / (k G A) with the
    mesh section's I and Cowper k: errors -3.9e-3, -9.8e-4, -2.5e-4 (along
    x3) and -3.9e-3, -1.0e-3, -2.6e-4 (x2), orders 1.96 to 2.00. Twist
    against T L / (G J) with the mesh J: +4.6e-5, 9.1e-5, 1.8e-4, growing as
    the elements get shorter, as the strip's in tests/test_torsion.py.
    """
    section = PolygonSection(ANGLE)
    assert section.principal_angle == pytest.approx(-0.3818, abs=1e-4)
    length, P, T = 0.6, 1.0, 0.01
    E, G, A = STEEL.E, STEEL.shear_modulus, section.area
    (I2, I3), (k2, k3) = section.second_moments, section.shear_factors(STEEL.nu)
    for direction, inertia, k in (((0.0, 0.0, 1.0), I2, k2), ((0.0, 1.0, 0.0), I3, k3)):
        reference = P * length**3 / (3 * E * inertia) + P * length / (k * G * A)
        deflections, twists = [], []
        for n_elements in (8, 16, 32):
            beam = cantilever(section, n_elements, length)
            assert beam.torsion == "saint-venant"
            e = linear_solution(beam, beam.point_force(length, direction) + tip_torque(beam, T))
            moved = beam.position(e, length) - beam.position(beam.e0, length)
            deflections.append(moved @ direction / reference - 1)
            twists.append(tip_twist(beam, e) * G * section.torsion_constant / (T * length) - 1)
        assert np.all((orders(deflections) > 1.9) & (orders(deflections) < 2.1))
        assert abs(deflections[-1]) < 3e-4
        assert np.all(np.abs(twists) < 2.5e-4)


def test_channel_model_does_not_twist_under_a_load_through_the_centroid():
    """A channel cantilever (b = h = 20 mm, t = 2 mm, 16 elements, L = 1) under a tip force along x3
    (parallel to the web) through the centroid.

    The model's twist is zero to round-off (measured 2.4e-15 of the twist
    below): its section field is linear and its shear resultant acts at the
    centroid. The real beam twists by T L / (G J) with the torque
    T = -x2_s F of the force about the shear centre x_s (behind the web:
    x2_s = -15.0 mm from the centroid, which is 6.65 mm in front of the
    web's mid-line; the thin-walled formula puts it 8.57 mm behind the
    mid-line, the mesh 8.37 mm, 2.3 (t / b)^2 off): 0.115 rad here. Adding
    that torque to the model's load gives that twist (1 + 4.0e-6, the
    model's error in pure torsion) and the same deflection (to 2e-16).
    """
    section = PolygonSection(channel(0.02, 0.02, 0.002), refinements=3)
    x2_s, x3_s = section.shear_centre
    assert x2_s < -section.centroid[0] and abs(x3_s) < 1e-5 * 0.02  # 3.5e-8: the mesh error
    beam, F, length = cantilever(section), 100.0, 1.0
    force = beam.point_force(length, (0.0, 0.0, F))
    bent = linear_solution(beam, force)
    missed = -x2_s * F * length / (beam.material.shear_modulus * section.torsion_constant)
    assert abs(tip_twist(beam, bent)) < 1e-12 * missed
    twisted = linear_solution(beam, force + tip_torque(beam, -x2_s * F))
    assert tip_twist(beam, twisted) == pytest.approx(missed, rel=1e-4)
    assert beam.position(twisted, length)[2] == pytest.approx(beam.position(bent, length)[2],
                                                              rel=1e-9)


def test_a_3d_cable_takes_a_circular_section():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    d = np.eye(3)[0]
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    cable = Cable(mesh, e0, CircularSection(0.01), STEEL)
    assert cable.n_dofs == 30
    with pytest.raises(ValueError, match=r"^section: expected I2 = I3 for a 3D cable"):
        Cable(mesh, e0, EllipticalSection(0.02, 0.01), STEEL)


# --- errors -------------------------------------------------------------------------------


@pytest.mark.parametrize("build, error, message", [
    (lambda: CircularSection(-0.01), ValueError,
     r"^radius: expected a finite number in \(0, inf\), got -0.01$"),
    (lambda: CircularSection("1"), TypeError, r"^radius: expected a real number, got str '1'$"),
    (lambda: HollowCircularSection(0.01, 0.01), ValueError,
     r"^inner_radius: expected a number below outer_radius = 0.01, got 0.01$"),
    (lambda: HollowCircularSection(0.01, 0.02), ValueError,
     r"^inner_radius: expected a number below outer_radius = 0.01, got 0.02$"),
    (lambda: HollowCircularSection(0.01, 0.0), ValueError,
     r"^inner_radius: expected a finite number in \(0, inf\), got 0.0$"),
    (lambda: EllipticalSection(0.02, np.inf), ValueError,
     r"^semi_axis_3: expected a finite number in \(0, inf\), got inf$"),
    (lambda: PolygonSection([(0, 0), (1, 1), (1, 0), (0, 1)]), ValueError,
     r"^vertices: expected a simple polygon, got edges 0 \(\[0.0, 0.0\] to \[1.0, 1.0\]\) and 2 "
     r"\(\[1.0, 0.0\] to \[0.0, 1.0\]\) that meet$"),
    (lambda: PolygonSection(rectangle(1.0, 1.0)[::-1]), ValueError,
     r"^vertices: expected counter-clockwise corners \(positive signed area\), got a clockwise "
     r"polygon \(signed area -1\); reverse them$"),
    (lambda: PolygonSection(np.vstack([rectangle(1.0, 1.0), [(-0.5, -0.5)]])), ValueError,
     r"^vertices: expected distinct consecutive corners \(do not repeat the first at the end\), "
     r"got corner 0 equal to corner 4, \[-0.5, -0.5\]$"),
    (lambda: PolygonSection([(0, 0), (2, 0), (1, 0), (1, 1)]), ValueError,
     r"^vertices: expected a simple polygon, got edges 0 and 1 that fold back onto each other at "
     r"corner 1, \[2.0, 0.0\]$"),
    (lambda: PolygonSection([(0, 0), (1, 0)]), ValueError,
     r"^vertices: expected an \(n, 2\) array of corners \(X, Y\) with n >= 3, got shape \(2, 2\)$"),
    (lambda: MeshSection(MeshQuad()), TypeError,
     r"^mesh: expected a skfem.MeshTri \(straight-sided triangles\), got MeshQuad1$"),
    (lambda: MeshSection(MeshTri2.init_circle()), TypeError,
     r"^mesh: expected a skfem.MeshTri \(straight-sided triangles\), got MeshTri2$"),
    (lambda: MeshSection(MeshTri(np.array([[0, 1, 0, 3, 4, 3], [0, 0, 1, 0, 0, 1.0]]),
                                 np.array([[0, 3], [1, 4], [2, 5]]))), ValueError,
     r"^mesh: expected one connected section, got 2 separate pieces$"),
    (lambda: MeshSection(MeshTri(), refinements=-1), ValueError,
     r"^refinements: expected an integer >= 0, got -1$"),
])
def test_bad_input_is_named(build, error, message):
    with pytest.raises(error, match=message):
        build()
