"""Curved plates through e0 (ancf_fem.model.surfaces) and the reference-geometry checks of Plate and Brick.

The round-off scale of the reference state: at e = e0 the kernels form F = J J0^-1 with J = J0,
so the Green-Lagrange strain is the round-off of J0 J0^-1 - I, a few eps cond(J0) (cond(J0) <=
1 / sin(hole) = 3.4 on the hemisphere below, 1 on the cylinder), and the force is the stiffness
times a displacement of that relative size. Its scale is |K0 e0|: e0 taken as a displacement is
u = X, grad u = I, the force of a unit strain. So |f(e0)| / |K0 e0| is the equivalent strain of
the round-off (measured 2.6e-17 to 5.6e-17). A rigid motion e = Q e0 + c makes J = Q J0 to
round-off (measured 1.6e-16 to 3.0e-16). The bound 1e-14 leaves a factor 30 over both, and its
square bounds the energy relative to e0 . K0 e0, twice the energy of the unit strain (measured
3e-32 to 6e-32).
"""

import numpy as np
import pytest
from skfem import MeshHex, MeshQuad

from ancf_fem import Brick, Material, Plate, System
from ancf_fem.model.bodies.plate_brick import gauss_rule, product_rule
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.surfaces import cylinder, hemisphere, sphere, surface_coordinates
from ancf_fem.solvers import solve_static

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)
R, H = 0.5, 0.01
HOLE = 0.3  # the hemisphere's polar hole, radians from the pole


def cylinder_map(x):
    """The exact cylinder of :func:`cylinder`, written independently."""
    return np.array([x[0], R * np.sin(x[1] / R), R - R * np.cos(x[1] / R)])


def sphere_map(x):
    """The exact sphere of :func:`sphere` (x1 = R longitude, x2 = R latitude)."""
    lam, beta = x / R
    return R * np.array([np.cos(beta) * np.cos(lam), np.cos(beta) * np.sin(lam), np.sin(beta)])


def saddle_map(x):
    """A hyperbolic paraboloid over the parameters, z = x1 x2 / 2."""
    return np.array([x[0], x[1], x[0] * x[1] / 2])


def saddle(x):
    one, zero = np.ones_like(x[0]), np.zeros_like(x[0])
    return saddle_map(x), np.array([one, zero, x[1] / 2]), np.array([zero, one, x[0] / 2])


def cylinder_segment():
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, np.pi / 2 * R, 4))
    return mesh, cylinder(mesh, R)


def hemisphere_cap():
    return hemisphere(R, HOLE, 8, 3)


def saddle_patch():
    mesh = MeshQuad.init_tensor(np.linspace(-0.5, 0.5, 4), np.linspace(-0.5, 0.5, 4))
    return mesh, surface_coordinates(mesh, saddle)


SHELLS = {"cylinder": (cylinder_segment, cylinder_map), "hemisphere": (hemisphere_cap, sphere_map),
          "saddle": (saddle_patch, saddle_map)}


def nodal(e0):
    """e0 as (node, [r, r_x1, r_x2, r_x3], xyz)."""
    return np.asarray(e0).reshape(-1, 4, 3)


@pytest.mark.parametrize("name", list(SHELLS))
def test_the_builders_give_the_exact_points_tangents_and_normal(name):
    """r on the surface, r_x1 and r_x2 its partial derivatives (central differences of the exact
    map, step 1e-5: truncation (1e-5)^2 / 6 |r'''| plus round-off eps |r| / 1e-5, both below
    1e-10), r_x3 the unit normal, right-handed."""
    build, exact = SHELLS[name]
    mesh, e0 = build()
    J, x, h = nodal(e0), mesh.p, 1e-5
    np.testing.assert_allclose(J[:, 0].T, exact(x), atol=1e-15)
    for j in range(2):
        step = h * np.eye(2)[:, j:j + 1]
        difference = (exact(x + step) - exact(x - step)) / (2 * h)
        np.testing.assert_allclose(J[:, 1 + j].T, difference, atol=1e-9)
    n = J[:, 3]
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-15)
    assert np.abs(np.einsum("ni,ni->n", n, J[:, 1])).max() < 1e-15
    assert np.abs(np.einsum("ni,ni->n", n, J[:, 2])).max() < 1e-15
    assert np.all(np.linalg.det(J[:, 1:]) > 0)
    if name == "hemisphere":  # outward, and |r_x1| = cos(latitude): x1 is not an arc length
        np.testing.assert_allclose(n, J[:, 0] / R, atol=1e-15)
        np.testing.assert_allclose(np.linalg.norm(J[:, 1], axis=1), np.cos(x[1] / R), atol=1e-15)


def rotation(axis, angle):
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.cross(np.eye(3), k)
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("name", list(SHELLS))
def test_a_curved_plate_is_stress_free_in_its_reference_and_under_rigid_motions(name):
    """|f| / |K0 e0| at e0 and at Q e0 + c is the round-off strain (module docstring)."""
    mesh, e0 = SHELLS[name][0]()
    plate = Plate(mesh, e0, H, STEEL)
    f, K0 = plate.internal_force_and_tangent(plate.e0)
    scale = np.abs(K0 @ plate.e0).max()
    assert np.abs(f).max() < 1e-14 * scale
    Q, c = rotation((1.0, -2.0, 0.5), 1.0), np.array([0.3, -0.2, 0.7])
    moved = nodal(plate.e0) @ Q.T
    moved[:, 0] += c
    assert np.abs(plate.internal_force(moved.ravel())).max() < 1e-14 * scale
    assert abs(plate.strain_energy(moved.ravel())) < 1e-28 * plate.e0 @ K0 @ plate.e0  # (1e-14)^2


def test_a_sphere_mesh_reaching_the_pole_is_refused():
    """x2 = R latitude up to pi R / 2: r_x1 = cos(latitude) (...) = 0 there, det J0 = 0."""
    mesh = MeshQuad.init_tensor(np.linspace(0.0, np.pi * R, 5), np.linspace(0.0, np.pi / 2 * R, 4))
    with pytest.raises(ValueError, match="off the poles.*r_x1 = 0 and det J0 = 0.*polar hole"):
        sphere(mesh, R)
    with pytest.raises(ValueError, match=r"hole_angle: expected an angle in \(0, pi / 2\)"):
        hemisphere(R, np.pi / 2, 8, 2)

    def collapsing(x):  # the same sphere without the check: r_x1 = 6e-17 at the pole
        r = sphere_map(x)
        lam, beta = x / R
        along = np.cos(beta) * np.array([-np.sin(lam), np.cos(lam), 0 * lam])
        return r, along, np.array([-np.sin(beta) * np.cos(lam), -np.sin(beta) * np.sin(lam),
                                   np.cos(beta)])

    with pytest.raises(ValueError, match="surface: the tangents r_x1, r_x2 are parallel or vanish"):
        surface_coordinates(mesh, collapsing)


def interpolation_errors(plate, distance, area):
    """Relative errors of the interpolated reference of ``plate``: the largest of |distance(r) - R|
    at interior points of every element (the centre, the edge mid-points and two others), the
    mid-surface area int |r_x1 x r_x2| (Gauss 8 x 8 per element) and the volume (the mass rule's,
    through the gravity force) against the exact ``area`` and ``area`` h."""
    X = np.array([[0.5, 0.5, 0.0], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.25, 0.25, 0.0],
                  [0.8, 0.3, 0.0]]).T
    radius = np.abs(distance(plate.positions(plate.e0, X)) - R).max() / R
    points, weights = product_rule(gauss_rule(8), gauss_rule(8))
    DF = plate.mapping.evaluate(plate.mapping.nodal, points)[1]
    mid_surface = np.linalg.norm(np.cross(DF[:, 0], DF[:, 1], axis=0), axis=0) @ weights
    volume = -plate.gravity((0.0, 0.0, -1.0))[2::12].sum() / STEEL.rho
    return radius, abs(mid_surface.sum() / area - 1), abs(volume / (area * H) - 1)


def test_the_surface_function_and_the_mesh_are_checked():
    mesh = cylinder_segment()[0]
    with pytest.raises(ValueError, match=r"surface: expected \(r, r_x1, r_x2\), three finite "
                                         r"arrays of shape \(3, 12\), got \[\(3, 12\), \(3, 12\)\]"):
        surface_coordinates(mesh, lambda x: saddle(x)[:2])
    with pytest.raises(ValueError, match="got ndarray"):
        surface_coordinates(mesh, lambda x: saddle(x)[0])
    with pytest.raises(TypeError, match="mesh: expected a skfem.MeshQuad in the parameter space"):
        cylinder(MeshHex(), R)


def test_the_interpolated_cylinder_and_sphere_converge_at_the_fourth_order():
    """The cubic Hermite position is O(h^4): the radius and the mid-surface area (measured rates
    3.9 to 4.0). The transverse gradient is bilinear: between nodes whose normals differ by the
    angle theta its length dips to cos(theta / 2), so the thickness, and the volume, are short
    by about theta^2 / 12 on average: O(h^2) (measured 1.95 to 2.04). The exact volume is taken
    as area x h, which leaves out the sphere's own (h / R)^2 / 12 = 3e-5: it bends the rate at
    32 elements (2.14), so the series stops at 16."""
    errors = {"cylinder": [], "sphere": []}
    for n in (4, 8, 16):
        mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, np.pi * R, n + 1))
        errors["cylinder"].append(interpolation_errors(
            Plate(mesh, cylinder(mesh, R), H, STEEL), lambda r: np.hypot(r[1], r[2] - R),
            np.pi * R))
        mesh = MeshQuad.init_tensor(np.linspace(0.0, np.pi / 2 * R, n + 1),
                                    np.linspace(0.0, (np.pi / 2 - HOLE) * R, n + 1))
        errors["sphere"].append(interpolation_errors(
            Plate(mesh, sphere(mesh, R), H, STEEL), lambda r: np.linalg.norm(r, axis=0),
            np.pi / 2 * R**2 * np.cos(HOLE)))
    for name, values in errors.items():
        values = np.array(values)  # (mesh, [radius, mid-surface, volume])
        rates = np.log2(values[:-1] / values[1:])
        assert np.all(rates[:, :2] > 3.8) and np.all(np.abs(rates[:, 2] - 2) < 0.1), (
            name, values, rates)
        assert values[-1, 0] < 1e-5


def test_the_parameters_need_not_be_arc_lengths_but_the_gradients_must_be_their_derivatives():
    """The same hemisphere in angles (x = (longitude, latitude), |r_x1| = R cos(latitude),
    |r_x2| = R) is accepted and stress-free; unit-speed gradients on that angle mesh are the
    derivatives for another mesh and are refused (the edge check: the interpolated edge is R
    times the trapezoid of the nodal speeds, here 0.508 of it)."""
    mesh, e0 = hemisphere_cap()
    angles = MeshQuad(mesh.p / R, mesh.t)

    def in_angles(x):
        lam, beta = x
        return (sphere_map(R * x), R * np.cos(beta) * np.array([-np.sin(lam), np.cos(lam), 0 * lam]),
                R * np.array([-np.sin(beta) * np.cos(lam), -np.sin(beta) * np.sin(lam),
                              np.cos(beta)]))

    plate = Plate(angles, surface_coordinates(angles, in_angles), H, STEEL)
    f, K0 = plate.internal_force_and_tangent(plate.e0)
    assert np.abs(f).max() < 1e-14 * np.abs(K0 @ plate.e0).max()
    with pytest.raises(ValueError, match=r"relative mismatch 0.492 > geometry_tolerance 0.01\): "
                                         "the nodal gradients must be the derivatives dr/dx"):
        Plate(angles, e0, H, STEEL)


def test_the_edge_check_is_the_beams_arc_length_check_for_arc_length_parameters():
    """A quarter circle on one element: the interpolated edge is 7.7e-3 shorter than its
    parameter length, as a beam's (the docs of Beam's geometry_tolerance); the default 1e-2
    passes it."""
    mesh = MeshQuad.init_tensor(np.array([0.0, 1.0]), np.array([0.0, np.pi / 2 * R]))
    Plate(mesh, cylinder(mesh, R), H, STEEL)
    with pytest.raises(ValueError, match="relative mismatch 0.00768 > geometry_tolerance 0.005"):
        Plate(mesh, cylinder(mesh, R), H, STEEL, geometry_tolerance=5e-3)


def test_r_x3_must_be_the_unit_normal_at_the_nodes():
    """Flipped (left-handed), stretched, tilted: refused; within 1e-6 (GRADIENT_TOLERANCE): kept."""
    mesh, e0 = cylinder_segment()
    for change, size in ((lambda n: -n, "2"), (lambda n: 1.01 * n, "0.01"),
                         (lambda n: n + [1e-3, 0.0, 0.0], "0.001")):
        J = nodal(e0).copy()
        J[5, 3] = change(J[5, 3])
        with pytest.raises(ValueError, match=rf"r_x3 = \(r_x1 x r_x2\) / \|r_x1 x r_x2\|.*"
                                             rf"\|r_x3 - n\| = {size} > 1e-06 at node 5"):
            Plate(mesh, J.ravel(), H, STEEL)
    J = nodal(e0).copy()
    J[5, 3] *= 1 + 1e-7
    Plate(mesh, J.ravel(), H, STEEL)


def test_a_jacobian_inverted_between_the_nodes_is_refused(monkeypatch):
    """Regular, right-handed nodal frames whose interpolant folds: r_x1 = (-3, 0, 0) at the node
    (1, 0) (normal -z there) against +x at (0, 0). The edge check is relaxed to reach J0; with
    batches of 10 points the message counts the points from the batch's first."""
    mesh = MeshQuad()
    J = nodal(flat_coordinates(mesh)).copy()
    J[1, 1], J[1, 3] = (-3.0, 0.0, 0.0), (0.0, 0.0, -1.0)
    with pytest.raises(ValueError, match="singular or inverted.*in element 0.*right-handed "
                                         r"\(checked at the elastic rule\)"):
        Plate(mesh, J.ravel(), H, STEEL, geometry_tolerance=1e3)
    monkeypatch.setattr("ancf_fem.model.bodies.plate_brick.CHECK_BATCH", 10)
    with pytest.raises(ValueError, match=r"\(checked at the elastic rule, local points counted "
                                         r"from [1-9]\d*\)"):
        Plate(mesh, J.ravel(), H, STEEL, geometry_tolerance=1e3)


def test_a_brick_is_checked_on_its_twelve_edges_and_its_jacobian():
    mesh = MeshHex()
    J = nodal(flat_coordinates(mesh)).copy()
    Brick(mesh, J.ravel(), STEEL)
    stretched = J.copy()
    stretched[:, 3] *= 2  # r_x3 = 2 e_z on a unit edge
    with pytest.raises(ValueError, match="along x3 is 1 long.*gives 2 .*relative mismatch 0.5"):
        Brick(mesh, stretched.ravel(), STEEL)
    left = J.copy()
    left[:, 3] *= -1
    left[:, 0, 2] *= -1  # the mirror image z -> -z: consistent edges, a left-handed J0
    with pytest.raises(ValueError, match="singular or inverted"):
        Brick(mesh, left.ravel(), STEEL)


def test_a_closed_tube_tied_at_its_seam_stays_closed_under_a_load():
    """x2 in [0, 2 pi R]: the seam's nodes pairwise tied by rigid connections (equal r and
    gradients); one end clamped, a point load at the other: the two sides of the seam move
    as one (to the solver's tolerance)."""
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, 2 * np.pi * R, 9))
    plate = Plate(mesh, cylinder(mesh, R), H, STEEL)
    system = System()
    system.add(plate)
    x1, x2 = mesh.p
    for i in np.flatnonzero(x2 == 0):
        system.rigid_connection((plate, int(i)), (plate, int(np.flatnonzero(
            (x2 == x2.max()) & (x1 == x1[i]))[0])))
    for i in np.flatnonzero((x1 == 0) & (x2 < x2.max())):
        system.clamp(plate, int(i))
    system.add_load(plate.point_force((1.0, np.pi * R), (0.0, 0.0, -1e5)))
    view = solve_static(system).body(plate)
    np.testing.assert_allclose(view.position((1.0, 0.0)), view.position((1.0, 2 * np.pi * R)),
                               atol=1e-12)
    assert view.position((1.0, np.pi * R))[2] < plate.position(plate.e0, (1.0, np.pi * R))[2]
