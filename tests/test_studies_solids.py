"""The 3243 beam and the 3843 brick against Lagrange solids (ancf_fem.studies.cantilever_solids).

Slender bar (L/h = 20, nu = 0, k = P L^2 / (E I) = 3e-4, deflection 1e-4 L):
Timoshenko theory and 3D elasticity agree to O((h/L)^2) times a small factor
(the shear term itself is 1.5e-3 of the deflection; at nu = 0 the clamped face
has no transverse-strain boundary layer), measured: Hex2 40 x 2 x 2 is
-1.9e-5, 60 x 3 x 3 -3.2e-6 from Timoshenko (Hex2 converges like n^-4, so
its limit is within ~1e-6). The 3243 with ECM converges like n^-2 to
Timoshenko with Cowper's kappa (16 elements -9.9e-4, 32 -2.5e-4; Richardson
limit -3e-6); plain St. Venant-Kirchhoff has the shear stiffness G A
(kappa = 1), whose limit is lower by (1 - 5/6) 1.5e-3 = 2.5e-4 (16 elements
-1.2e-3). Geometric nonlinearity enters as (delta / L)^2 ~ 1e-8. The
tolerance 0.5 % is therefore 4x the largest of these errors at the meshes
used here.

Stubby bar (L/h = 4, nu = 0.3, small load): the difference is reported, with
only its sign and its growth from L/h = 20 asserted; see
:func:`test_stubby_bar_difference_is_reported`.

3843 brick: its meshes have the coordinates of the Hex2 meshes, its load and
face average are those of the solid, and its face clamp (r, r_x2, r_x3 of the
root nodes; r_x1, the gradient across the face, free) holds the root face as
the solid's clamp does; at equal coordinates it is closer to Timoshenko than
Hex2: see :func:`test_the_brick_at_equal_coordinates_is_closer_than_hex2`.
"""

import numpy as np
import pytest

from ancf_fem.studies.cantilever_solids import (CASES, Cantilever, beam_model, brick_divisions,
                                                brick_model, end_face_rows, meshes, solid_model,
                                                solve)

SLENDER = Cantilever(20.0, 0.0, 3e-4)
STUBBY = Cantilever(4.0, 0.3, 3e-4)


@pytest.fixture(scope="module")
def slender():
    """Solutions of the slender case: 3243 ECM-nodal and SVK on 16 elements, Hex2 40 x 2 x 2."""
    return {name: solve(SLENDER, model) for name, model in (
        ("ecm-nodal", beam_model(SLENDER, 16, "ecm-nodal")),
        ("svk", beam_model(SLENDER, 16, "svk")),
        ("hex2", solid_model(SLENDER, "hex2", (40, 2, 2))))}


def test_beam_traction_is_the_centre_point_force():
    """int_A S(L, x2, x3)^T t dA = S(L, 0, 0)^T (t A): the section field is linear, int x2 dA = 0."""
    model = beam_model(SLENDER, 4)
    beam, A = model.body, SLENDER.section.area
    load = model.load(SLENDER)
    resultant = SLENDER.traction * A
    np.testing.assert_allclose(resultant, [0.0, -SLENDER.force, 0.0], rtol=1e-15)
    centre = beam.point_force(SLENDER.length, resultant)
    assert np.abs(load - centre).max() <= 1e-14 * SLENDER.force
    end = beam.basis.get_dofs(nodes=np.array([beam.n_nodes - 1])).all()
    np.testing.assert_array_equal(np.flatnonzero(load), end[[1]])  # r_y of the end node only


def test_beam_face_average_is_the_centreline_displacement():
    """(1 / A) int_A (r(L, x2, x3) - X) dA = r(L) - X(L) for any state (linear section field)."""
    model = beam_model(SLENDER, 4)
    beam = model.body
    e = beam.e0 + 0.01 * np.random.default_rng(5).standard_normal(beam.n_dofs)
    expected = beam.position(e, SLENDER.length) - beam.position(beam.e0, SLENDER.length)
    np.testing.assert_allclose(model.end_displacement(e), expected, atol=1e-15)


@pytest.mark.parametrize("element", ["hex1", "hexs2", "hex2"])
def test_solid_traction_resultant_and_face_average(element):
    """sum of f_ext over each direction = t A (the shape functions sum to one); a translation averages to itself."""
    model = solid_model(STUBBY, element, (4, 2, 2))
    solid = model.body
    load = model.load(STUBBY)
    components = solid.basis.split_indices()  # the x, y, z coordinates of every node
    for i in range(3):
        assert abs(load[components[i]].sum() - STUBBY.traction[i] * STUBBY.section.area) <= \
            1e-13 * STUBBY.force
        shift = np.zeros(solid.n_dofs)
        shift[components[i]] = 1e-3
        np.testing.assert_allclose(model.end_displacement(solid.e0 + shift), 1e-3 * np.eye(3)[i],
                                   atol=1e-15)


def test_slender_bar_ancf_solid_and_timoshenko_agree(slender):
    """L/h = 20, nu = 0, small load: 3243 (ECM-nodal, SVK) and Hex2 within 0.5 % of each other and of Timoshenko."""
    timoshenko = SLENDER.timoshenko_deflection()
    deflections = {name: result.deflection for name, result in slender.items()}
    for name, delta in deflections.items():
        assert abs(delta / timoshenko - 1) < 5e-3, (name, delta / timoshenko - 1)
    values = np.array(list(deflections.values()))
    assert values.max() / values.min() - 1 < 5e-3, deflections
    for result in slender.values():
        assert result.newton_iterations <= 4  # a linear problem to (delta / L)^2 ~ 1e-8
        assert abs(result.end_displacement[2]) < 1e-9 * result.deflection  # no out-of-plane bending


def test_stubby_bar_difference_has_the_sign_and_order_of_theory():
    """nu = 0.3, small load: the solid is stiffer than the 3243, and more so in the stubby bar.

    The 3243 with ECM represents plane sections that may stretch and shear
    linearly and converges to Timoshenko with Cowper's kappa (32 elements:
    -2.5e-4 at L/h = 20). The solid's clamped face holds the transverse
    strains at zero where the bent bar contracts and expands by -nu eps11:
    within ~h of the face the material is stiffer (towards plane strain), a
    root effect whose share of the tip deflection scales like h / L
    (measured with Hex2 against Timoshenko: -3.3e-3 extrapolated at
    L/h = 20, -1.65e-2 at L/h = 4 on 24 x 6 x 6, -1.5e-2 extrapolated: 5x
    for 5x the h/L).
    The warping the clamp suppresses and the uniform (not parabolic) end
    traction add O((h / L)^2). So theory gives the sign (3243 above the
    solid) and the order (stubby difference ~5x the slender one), which is
    what is asserted; the values are those above.
    """
    differences = {}
    for case, beam_mesh, solid_mesh in ((STUBBY, 32, (16, 4, 4)),
                                        (Cantilever(20.0, 0.3, 3e-4), 32, (40, 2, 2))):
        beam = solve(case, beam_model(case, beam_mesh, "ecm-nodal"))
        solid = solve(case, solid_model(case, "hex2", solid_mesh))
        differences[case.slenderness] = beam.deflection / solid.deflection - 1
    assert 0 < differences[20.0] < differences[4.0]


def test_brick_traction_resultant_and_face_average_are_the_solids():
    """The 3843's end traction carries the Hex2's resultant t A on the nodal positions r (the
    value functions sum to one), nothing on r_x1 (not in the face's field); both average a
    translation to itself and the end face of the reference (e = 2 e0: u = X) to its centre
    (L, 0, 0); the 2 x 2 face rule is exact."""
    brick = brick_model(STUBBY, (4, 2, 2))
    solid = solid_model(STUBBY, "hex2", (4, 2, 2))
    positions = np.flatnonzero(np.repeat(brick.body.position_vectors, 3))
    load, solid_load = brick.load(STUBBY), solid.load(STUBBY)
    components = solid.body.basis.split_indices()
    for i in range(3):
        resultant = load[positions[i::3]].sum()
        assert abs(resultant - STUBBY.traction[i] * STUBBY.section.area) <= 1e-13 * STUBBY.force
        assert abs(resultant - solid_load[components[i]].sum()) <= 1e-13 * STUBBY.force
    across = (12 * np.arange(brick.body.n_nodes)[:, None] + np.arange(3, 6)).ravel()
    assert not load[across].any()  # r_x1: its functions vanish on the face x1 = L
    for model in (brick, solid):
        e0 = model.body.e0
        np.testing.assert_allclose(model.end_displacement(2 * e0), [STUBBY.length, 0.0, 0.0],
                                   atol=1e-15 * STUBBY.length)
    shift = np.zeros(brick.body.n_dofs)
    shift[positions[1::3]] = 1e-3
    np.testing.assert_allclose(brick.end_displacement(brick.body.e0 + shift), [0.0, 1e-3, 0.0],
                               atol=1e-15)
    exact = end_face_rows(brick.body, STUBBY.length, n_points=4) / STUBBY.section.area
    assert np.abs(brick.face - exact).max() <= 1e-15 * np.abs(exact).max()


def test_brick_clamp_holds_the_root_face_and_leaves_r_x1_free():
    """The face clamp ``brick.face(x1=0.0)``: r, r_x2 and r_x3 of the root nodes (the solid's
    clamp holds the face's positions; the in-face gradients are what the face's field depends
    on besides r), not r_x1, the gradient across the face, which the node clamp also fixed.
    With those at their reference values and any other coordinates, the face stays at its
    reference positions, and the material next to it does not."""
    model = brick_model(STUBBY, (4, 2, 2))
    brick = model.body
    root = np.flatnonzero(brick.mesh.p[0] == 0.0)
    assert root.size == 3 * 3
    fixed = np.setdiff1d(np.arange(brick.n_dofs), model.free)
    held = (12 * root[:, None] + np.array([0, 1, 2, 6, 7, 8, 9, 10, 11])).ravel()
    np.testing.assert_array_equal(fixed, np.sort(held))  # r, r_x2, r_x3; r_x1 (3, 4, 5) free
    e = brick.e0.copy()
    e[model.free] += 0.01 * np.random.default_rng(3).standard_normal(model.free.size)
    local = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.5, 0.2, 0.9],
                      [0.0, 0.0, 0.5, 1.0, 0.6]])  # (xi1, xi2, xi3) of points on xi1 = 0
    first = np.flatnonzero(brick.mesh.p[0, brick.mesh.t[0]] == 0.0)  # the root elements
    assert first.size == 2 * 2
    moved, reference = brick.positions(e, local), brick.positions(brick.e0, local)
    np.testing.assert_allclose(moved[:, first], reference[:, first], rtol=0.0, atol=1e-15)
    inside = local + np.array([[0.25], [0.0], [0.0]])
    moved, reference = brick.positions(e, inside), brick.positions(brick.e0, inside)
    assert np.abs(moved - reference)[:, first].max() > 1e-4 * STUBBY.height
    solid = solid_model(STUBBY, "hex2", (4, 2, 2))
    held = np.setdiff1d(np.arange(solid.body.n_dofs), solid.free)
    assert held.size == 3 * 5 * 5  # the Hex2's face nodes: positions only


def test_brick_meshes_have_the_coordinates_of_the_hex2_meshes():
    """Every 3843 mesh of the study is within 2 % of the coordinates of the Hex2 mesh it
    stands beside, with as many bricks across the section (12 per node, (n_x + 1)(n + 1)^2
    nodes; the Hex2 3 per node, (2 n L/h + 1)(2 n + 1)^2)."""
    assert brick_model(SLENDER, (22, 1, 1)).body.n_dofs == 12 * 23 * 2 * 2
    for case in CASES:
        runs = meshes(case)
        bricks = [args[0] for builder, args in runs if builder is brick_model]
        hex2 = [args[1] for builder, args in runs
                if builder is solid_model and args[0] == "hex2"]
        assert len(bricks) == len(hex2) == 3
        assert runs[-1] == (solid_model, ("hex2", hex2[-1]))  # the reference stays last
        for (nx, ny, nz), (mx, my, mz) in zip(bricks, hex2):
            assert (ny, nz) == (my, mz) and brick_divisions(case, my) == (nx, ny, nz)
            count = 12 * (nx + 1) * (ny + 1) * (nz + 1)
            assert abs(count / (3 * (2 * mx + 1) * (2 * my + 1) * (2 * mz + 1)) - 1) < 0.02


def test_the_brick_at_equal_coordinates_is_closer_than_hex2(slender):
    """L/h = 20, nu = 0, small load: the face-clamped 3843 on 22 x 1 x 1 and 55 x 2 x 2 against
    Hex2 20 x 1 x 1 and 40 x 2 x 2 at the same coordinates (1104 and 6048 against 1107, 6075).

    Measured against Timoshenko: 3843 -3.2e-6 and +2.0e-7, Hex2 -3.06e-4 and -1.94e-5. The 3D
    limit is itself about +1e-6 from Timoshenko (fitted through Hex2 20 x 1 x 1, 40 x 2 x 2 and
    60 x 3 x 3, order 3.9: +9.6e-7), so the 3843's errors are about -4.2e-6 and -8e-7, those of
    Hex2 -3.07e-4 and -2.0e-5 (in the study, against its finest Hex2 60 x 3 x 3, itself 4.2e-6
    below that limit: 3843 -3.3e-8, +3.4e-6, 92 x 3 x 3 +4.1e-6). Asserted: the 3843 within
    5e-6 of Timoshenko on 22 x 1 x 1 and 1e-6 on 55 x 2 x 2 (1.5 and 5 times the measured
    values of these deterministic linear solves; 1e-6 is the 3D limit's own distance), at least
    20 times closer than Hex2 at equal coordinates on both (measured 95 and 98), no
    out-of-plane bending, and the linear solve's Newton steps."""
    timoshenko = SLENDER.timoshenko_deflection()
    hex2 = {22: solve(SLENDER, solid_model(SLENDER, "hex2", (20, 1, 1))).deflection,
            55: slender["hex2"].deflection}
    for divisions, bound in (((22, 1, 1), 5e-6), ((55, 2, 2), 1e-6)):
        result = solve(SLENDER, brick_model(SLENDER, divisions))
        assert result.newton_iterations <= 4
        assert abs(result.end_displacement[2]) < 1e-9 * result.deflection
        error = result.deflection / timoshenko - 1
        solid = hex2[divisions[0]] / timoshenko - 1
        assert abs(error) < bound, (divisions, error)
        assert abs(error) < abs(solid) / 20, (divisions, error, solid)
