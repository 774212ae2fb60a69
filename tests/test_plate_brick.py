"""The Plate (3443) and Brick (3843) bodies against Chrono's single-element reference matrices.

Chrono's elements (tests/data/UT_ANCFShell_3443_*, UT_ANCFBrick_3843_*): steel, a 1 x 1 plate
of thickness 0.01 and a unit cube, gradients along the global axes, the plain St. Venant-
Kirchhoff law; node B moved by 1 mm in z (the small-displacement files), or given 1 mm/s in z
with the Kelvin-Voigt coefficient alpha = 0.01 (the velocity files). Chrono's force is
Q = -(our residual), its Jacobian K = -dQ/de our tangent (R = -dQ/de' our damping matrix).

The default rules integrate the mass exactly and the elastic forms of an undistorted element
exactly (module docstring of ancf_fem.model.bodies.plate_brick): every level below is round-off
of sums of O(n_points) terms of the size of the largest entry.
"""

import numpy as np
import pytest
from skfem import MeshHex, MeshQuad

from ancf_fem import Material, System
from ancf_fem.solvers.static import solve_static
from ancf_fem.model.bodies.plate_brick import Brick, Plate
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.loads.damping import KelvinVoigt
from ancf_fem.solvers import integrate

from conftest import DATA

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)
#: Chrono's nodes A, B, C, ... by their corners of the unit square and cube.
CORNERS = {"Shell_3443": ((0, 0), (1, 0), (1, 1), (0, 1)),
           "Brick_3843": ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
                          (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1))}
ALPHA = 0.01


def plate():
    return Plate(MeshQuad(), flat_coordinates(MeshQuad()), 0.01, STEEL, elasticity="svk")


def brick():
    return Brick(MeshHex(), flat_coordinates(MeshHex()), STEEL)


BODIES = {"Shell_3443": plate, "Brick_3843": brick}


def chrono(code, name):
    return np.loadtxt(DATA / f"UT_ANCF{code}_{name}.txt")


def chrono_order(code, body):
    """Our coordinate index of each of Chrono's (node, vector, component) entries in its order."""
    p = body.mesh.p
    vertices = [int(np.flatnonzero(np.all(p.T == corner, axis=1))[0]) for corner in CORNERS[code]]
    return np.concatenate([body.node_size * v + np.arange(body.node_size) for v in vertices])


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.fixture(scope="module", params=list(BODIES))
def case(request):
    body = BODIES[request.param]()
    return request.param, body, chrono_order(request.param, body)


def moved(code, body, e):
    """e with Chrono's node B moved by +0.001 in z (or the same as a velocity)."""
    e = e.copy()
    e[chrono_order(code, body)[body.node_size + 2]] += 0.001
    return e


def test_mass_and_gravity_match_chrono(case):
    code, body, order = case
    M = body.mass_matrix().toarray()[np.ix_(order, order)]
    assert relative_error(M, np.kron(chrono(code, "MassMatrix"), np.eye(3))) < 1e-12
    g = body.gravity((0.0, 0.0, -9.80665))[order]
    assert relative_error(g, chrono(code, "Grav")) < 1e-12
    assert g[2::12].sum() == pytest.approx(-9.80665 * STEEL.rho * (
        0.01 if code == "Shell_3443" else 1.0), rel=1e-12)


def test_internal_force_and_tangents_match_chrono(case):
    code, body, order = case
    f, K = body.internal_force_and_tangent(moved(code, body, body.e0))
    assert relative_error(-f[order], chrono(code, "IntFrcSmallDispNoVel")) < 1e-12
    reference = chrono(code, "JacSmallDispNoVelNoDamping")
    assert relative_error(K.toarray()[np.ix_(order, order)], reference) < 1e-10
    K0 = body.internal_force_and_tangent(body.e0)[1].toarray()[np.ix_(order, order)]
    assert relative_error(K0, chrono(code, "JacNoDispNoVelNoDamping")) < 1e-10


def test_kelvin_voigt_damping_matches_chrono(case):
    code, body, order = case
    damping = KelvinVoigt(body, ALPHA)
    edot = moved(code, body, np.zeros(body.n_dofs))
    f_d, K_d, C = damping.forces(body.e0, edot)
    assert relative_error(-f_d[order], chrono(code, "IntFrcNoDispSmallVel")) < 1e-12
    n = body.n_dofs
    for name, e, rate in (("JacNoDispNoVelWithDamping", body.e0, np.zeros(n)),
                          ("JacNoDispSmallVelWithDamping", body.e0, edot),
                          ("JacSmallDispNoVelWithDamping", moved(code, body, body.e0), np.zeros(n))):
        reference = chrono(code, name)  # K stacked over R
        K = body.internal_force_and_tangent(e)[1] + damping.forces(e, rate)[1]
        R = damping.forces(e, rate)[2]
        assert relative_error(K.toarray()[np.ix_(order, order)], reference[:n]) < 1e-10, name
        assert relative_error(R.toarray()[np.ix_(order, order)], reference[n:]) < 1e-10, name


@pytest.mark.parametrize("make", [plate, brick, lambda: Plate(
    MeshQuad.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.5, 2)),
    flat_coordinates(MeshQuad.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.5, 2))), 0.05,
    STEEL, n_points=4, n_thickness=2)], ids=["plate", "brick", "plate-ecm"])
def test_the_compiled_kernels_reproduce_the_forms(make):
    """The stock scikit-fem assembly of the forms on the body's bases is the definition (the
    locking-relieved plate: its full and mid-surface terms, in the plate frame)."""
    from skfem import CellBasis
    from ancf_fem.model.assembly.reference import assemble_elastic_forms
    body = make()
    e = body.e0 + 1e-3 * np.random.default_rng(3).standard_normal(body.n_dofs)
    terms = []
    for law, rule in body.rules:
        basis = CellBasis(body.mesh, body.element, mapping=body.mapping, quadrature=rule,
                          dofs=body.dofs)
        terms.append((law, basis, {"frame": body.mapping.frame(basis.X)}))
    f_forms, K_forms = assemble_elastic_forms(terms, e, None)
    f, K = body.internal_force_and_tangent(e)
    assert relative_error(f, f_forms) < 1e-12
    assert relative_error(K.toarray(), K_forms.toarray()) < 1e-12


@pytest.mark.parametrize("make", [plate, brick])
def test_a_free_plate_or_brick_falls_as_g_t2_over_2(make):
    """Under gravity alone every material point falls by g t^2 / 2; generalized-alpha is exact
    for a constant acceleration, so the positions are exact to the Newton tolerance."""
    system = System(gravity=(0.0, 0.0, -9.81))
    body = system.add(make())
    reduced = system.reduce()
    result = integrate(reduced, *reduced.initial_state(), 0.1, 0.01, progress=False)
    drop = result.body(body).position((0.3, 0.6) if body.mesh.p.shape[0] == 2 else (0.3, 0.6, 0.2))
    start = drop[0]
    np.testing.assert_allclose(drop[:, 2] - start[2], -9.81 * result.t**2 / 2, atol=1e-12)
    np.testing.assert_allclose(drop[:, :2] - start[:2], 0.0, atol=1e-12)
    assert np.abs(result.energies["strain"]).max() < 1e-12


@pytest.mark.parametrize("make", [plate, brick])
def test_a_nodal_moment_does_the_work_of_a_small_rotation_and_has_its_jacobian(make):
    """Shabana (2023), eq. 19 at a plate or brick node: J = [r_x1, r_x2, r_x3] there."""
    from conftest import central_differences
    body = make()
    e = body.e0 + 1e-2 * np.random.default_rng(5).standard_normal(body.n_dofs)
    M = np.array([0.4, -1.0, 2.0])
    load = body.moment(2, M)
    Q, K = load(e)
    dtheta = np.array([1e-3, -2e-3, 1.5e-3])
    J = e[body.node_size * 2 + 3:body.node_size * 3].reshape(3, 3).T
    de = np.zeros(body.n_dofs)
    de[body.node_size * 2 + 3:body.node_size * 3] = np.cross(dtheta, J.T).ravel()
    assert Q @ de == pytest.approx(M @ dtheta, rel=1e-12)  # exact for the spin of eq. 17-18
    np.testing.assert_allclose(K.toarray(), central_differences(lambda x: load(x)[0], e),
                               atol=1e-7 * np.abs(K.toarray()).max())


def hexahedron_volumes(points, cells):
    """Volumes of hexahedra (VTK order) by five tetrahedra: exact for affine hexahedra."""
    a, b, c, d, e, f, g, h = (points[cells[:, i]] for i in range(8))
    return sum(np.einsum("ij,ij->i", np.cross(q - p, r - p), s - p) / 6 for p, q, r, s in
               ((a, b, d, e), (b, c, d, g), (b, e, f, g), (d, e, g, h), (b, d, e, g)))


@pytest.mark.parametrize("make", [plate, brick])
def test_the_drawing_fills_the_body_and_carries_its_material_fields(make, tmp_path):
    from ancf_fem.model.output.results import material_point
    from ancf_fem.model.output.series import SeriesWriter
    from ancf_fem.model.output.vtu import ParameterDrawing, deformed_mesh
    body = make()
    volume = 0.01 if isinstance(body, Plate) else 1.0
    drawn = deformed_mesh(body, body.e0, 2, fields=("displacement", "strain", "von_mises"))
    volumes = hexahedron_volumes(drawn.points, drawn.cells[0].data)
    assert volumes.min() > 0 and volumes.sum() == pytest.approx(volume, rel=1e-12)
    e = body.e0 + 1e-3 * np.random.default_rng(4).standard_normal(body.n_dofs)
    drawn = deformed_mesh(body, e, 2, fields=("strain",))
    # drawn point 7 of the one element (the unit square or cube: local = parameter coordinates)
    local = ParameterDrawing(body, 2).local[:, 7]
    point = (local[:2], local[2]) if isinstance(body, Plate) else (local,)
    np.testing.assert_allclose(drawn.point_data["strain"][7].reshape(3, 3),
                               material_point(body, e, *point)["strain"], atol=1e-14)
    system = System()
    system.add(body)
    reduced = system.reduce()
    SeriesWriter(reduced, tmp_path, fields=("displacement", "velocity", "stress"))(
        0.0, *reduced.initial_state())
    assert (tmp_path / "state_000000_body0.vtu").exists()


def test_a_node_of_a_plate_is_named_by_its_index_not_by_a_coordinate():
    system = System()
    body = system.add(plate())
    with pytest.raises(TypeError, match=r"at: expected None for a body on a 2D parameter mesh"):
        system.clamp(body, at=0.0)


def end_moment_rotation(elasticity, n_elements, nu=0.3, thickness_strain="auto"):
    """Tip rotation of a clamped strip (L = 1, b = 0.1, h = 0.01) under a small end moment about
    x2, over the beam theory's M L / (E I) (the strip's free long edges: uniaxial bending)."""
    L, b, h = 1.0, 0.1, 0.01
    material = Material(E=1e7, nu=nu, rho=1.0)
    EI = material.E * b * h**3 / 12
    mesh = MeshQuad.init_tensor(np.linspace(0, L, n_elements + 1), np.linspace(0, b, 2))
    body = Plate(mesh, flat_coordinates(mesh), h, material, elasticity=elasticity,
                 thickness_strain=thickness_strain)
    system = System()
    system.add(body)
    x1 = body.mesh.p[0]
    for node in np.flatnonzero(x1 == 0.0):
        system.clamp(body, int(node))
    M = 1e-4 * EI
    tip = np.flatnonzero(np.isclose(x1, L))
    result = solve_static(system, state_load=[(body, body.moment(int(k), (0.0, -M / 2, 0.0)))
                                               for k in tip])
    gradients = result.e.reshape(-1, 4, 3)[tip, 1]  # r_x1 at the tip nodes
    return np.mean(np.arctan2(gradients[:, 2], gradients[:, 0])) / (M * L / EI)


def test_the_plate_split_relieves_poisson_thickness_locking():
    """At nu = 0.3 the plain law's constant thickness strain locks bending: the strip is 11 %
    too stiff and stays so under refinement; the split's plane-stress bending gives the beam
    value up to the clamped root, where the plate cannot curve anticlastically (a stiffening of
    about nu^2 b / L = 0.9 %); at nu = 0 both are the same law (on the same rule: the default
    "ecm" integrates the thickness strain at the nodes)."""
    svk = [end_moment_rotation("svk", n) for n in (4, 8)]
    ecm = [end_moment_rotation("ecm", n) for n in (4, 8)]
    assert max(svk) < 0.9 and abs(svk[1] - svk[0]) < 0.01  # locked, not converging away
    assert min(ecm) > 0.98 and ecm[1] > ecm[0]
    assert end_moment_rotation("ecm", 4, nu=0.0, thickness_strain="gauss") == pytest.approx(
        end_moment_rotation("svk", 4, nu=0.0), rel=1e-10)
