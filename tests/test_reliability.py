"""No silent wrong answers: ill-posed supports, inadmissible and unstable states, bad geometry.

Each test names the error type and the argument (or the flag and its value)
that a user meets.
"""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, circular_arc, curved_beam, straight_beam
from ancf_fem.model.system.supports import clamp, clamp_position, free_coordinates
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.model.output.vtu import write_vtu
from ancf_fem.stability import inertia
from ancf_fem.solvers.static import (ConvergenceError, UnconstrainedModesError,
                             UnstableEquilibriumError, solve_static)

SECTION = RectangularSection(0.01, 0.01)
STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)
EA = STEEL.E * SECTION.area
EI = STEEL.E * SECTION.second_moments[1]
EULER = np.pi**2 * EI / 4  # first buckling load of a cantilever of length 1


def beam_along_x(n_elements=4, **kwargs):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    return Beam(mesh, straight_beam(mesh), SECTION, STEEL, **kwargs)


class Counting:
    """An assemble callback that counts its calls."""

    def __init__(self, assemble):
        self.assemble, self.calls = assemble, 0

    def __call__(self, e):
        self.calls += 1
        return self.assemble(e)


# 1. Supports that leave rigid-body modes -----------------------------------------------

@pytest.mark.parametrize("load", [
    lambda b: b.point_force(1.0, (1e3, 0, 0)) + b.point_force(0.0, (-1e3, 0, 0)),  # balanced
    lambda b: b.point_force(1.0, (0, -100.0, 0)),  # unbalanced
])
def test_no_supports_are_reported_before_iterating(load):
    beam = beam_along_x()
    assemble = Counting(beam.internal_force_and_tangent)
    with pytest.raises(UnconstrainedModesError, match=r"^free: .* leave 6 \(6 rigid-body motions: "
                       r"translation in every direction, rotation about every axis\)") as info:
        solve_static(assemble, beam.e0, free_coordinates(beam), load(beam),
                     describe_modes=beam.describe_modes)
    assert assemble.calls == 1
    modes = info.value.modes
    assert modes.shape == (beam.n_dofs, 6)
    # The six modes span the rigid-body motions.
    R = beam.rigid_body_modes()
    assert np.linalg.norm(R - modes @ (modes.T @ R)) < 1e-8 * np.linalg.norm(R)


def test_modes_are_named_by_coordinates_without_a_description():
    beam = beam_along_x()
    with pytest.raises(UnconstrainedModesError, match=r"leave 6 \(largest at coordinates \["):
        solve_static(beam.internal_force_and_tangent, beam.e0, free_coordinates(beam),
                     beam.point_force(1.0, (0, -100.0, 0)))


def test_pinned_pinned_beam_names_the_free_twist():
    beam = beam_along_x()
    free = free_coordinates(beam, clamp_position(beam, 0), clamp_position(beam, at=1.0))
    with pytest.raises(UnconstrainedModesError, match=r"leave 1 \(1 rigid-body motion: rotation "
                       r"about the axis along \(-?1, 0, 0\) through \(0, 0, 0\)\)"):
        solve_static(beam.internal_force_and_tangent, beam.e0, free,
                     beam.point_force(0.5, (0, -3 * EI, 0)), describe_modes=beam.describe_modes)


def test_a_single_pin_leaves_the_rotations_about_it():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    beam = Beam(mesh, straight_beam(mesh, origin=(0.2, -0.1, 0.3)), SECTION, STEEL)
    free = free_coordinates(beam, clamp_position(beam, 0))
    with pytest.raises(UnconstrainedModesError, match=r"3 rigid-body motions: rotation about every "
                       r"axis through \(0.2, -0.1, 0.3\)"):
        solve_static(beam.internal_force_and_tangent, beam.e0, free,
                     beam.point_force(1.0, (0, -1.0, 0)), describe_modes=beam.describe_modes)


def test_a_deforming_mode_is_named_by_its_largest_coordinate():
    beam = beam_along_x()
    mode = np.zeros((beam.n_dofs, 1))
    mode[12 * 2 + 7] = 1.0  # node 2, r_x2, y component
    assert beam.describe_modes(mode) == "a mode that deforms the beam, largest at node 2 r_x2.y"


# 2. Inadmissible states ------------------------------------------------------------------

def test_displacement_instead_of_coordinates_is_refused():
    beam = beam_along_x()
    with pytest.raises(ValueError, match=r"^e_start: expected absolute coordinates .* e0 \+ u"):
        solve_static(beam.internal_force_and_tangent, np.zeros(beam.n_dofs),
                     free_coordinates(beam, clamp(beam, 0)), beam.point_force(1.0, (0, -1.0, 0)))


def test_inverted_state_raises_in_the_model():
    beam = beam_along_x()
    e = beam.e0.reshape(-1, 4, 3).copy()
    e[:, 3] *= -1  # r_x3 flipped everywhere: det F = -1
    with pytest.raises(InadmissibleStateError, match=r"^e: not an admissible state: det F = -1 <= 0"):
        beam.internal_force(e.ravel())


@pytest.mark.parametrize("nu", [0.0, 0.3])
def test_compression_beyond_the_limit_load_finds_no_inverted_beam(nu):
    """The uniaxial SVK force E A l (l^2 - 1) / 2 is at least -E A / (3 sqrt 3) = -0.19 E A:
    0.5 E A has no admissible equilibrium. With nu = 0 Newton used to converge to an
    inverted beam (det = -1.32 on 4 elements); now such iterates are cut back and the
    error names the limit, which bounds the load level reached. With nu = 0.3 Newton
    stalls at the limit point itself; the clamp, which keeps the root section from
    contracting, raises it above the uniaxial value (measured by 1.3e-4)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    beam = Beam(mesh, straight_beam(mesh), SECTION, Material(E=STEEL.E, nu=nu, rho=STEEL.rho))
    match = r"inadmissible states: .* at most E / \(3 sqrt 3\)" if nu == 0 else r"stalled"
    with pytest.raises(ConvergenceError, match=match) as info:
        solve_static(beam.internal_force_and_tangent, beam.e0,
                     free_coordinates(beam, clamp(beam, 0)), beam.point_force(1.0, (-0.5 * EA, 0, 0)))
    reached = info.value.load_level * 0.5 * 3 * np.sqrt(3)  # in units of the uniaxial limit
    assert 0.0 < reached < 1.0 if nu == 0 else reached == pytest.approx(1.0, abs=1e-3)


# 3. Stability of the converged state -------------------------------------------------------

def axial_compression(factor, lateral=0.0, **options):
    beam = beam_along_x(8)
    return beam, solve_static(beam.internal_force_and_tangent, beam.e0,
                              free_coordinates(beam, clamp(beam, 0)),
                              beam.point_force(1.0, (-factor * EULER, lateral * EULER, 0.0)),
                              **options)


@pytest.mark.parametrize("factor, negative", [(0.5, 0), (5.0, 2), (10.0, 4)])
def test_straight_column_inertia_counts_the_buckling_modes(factor, negative):
    """Cantilever buckling loads are (2n - 1)^2 P_E: 1, 9, 25 P_E, in each of the two
    planes of the square section. Above P_E the straight state has one negative
    eigenvalue per plane, above 9 P_E two (shear and axial strain shift them by 1e-4)."""
    beam, result = axial_compression(factor)
    assert (result.stability.negative, result.stability.zero) == (negative, 0)
    assert result.stability.stable == (negative == 0)
    K = beam.internal_force_and_tangent(result.e)[1]
    free = free_coordinates(beam, clamp(beam, 0))
    assert inertia(K[free][:, free], method="sparse").negative == negative


def test_unstable_branch_is_flagged_and_can_be_refused():
    # Ten times the Euler load with a small lateral force: load stepping follows the
    # nearly straight branch, which is unstable.
    _, result = axial_compression(10.0, lateral=1e-3)
    assert result.stability.negative >= 1
    with pytest.raises(UnstableEquilibriumError, match=r"is unstable: the free tangent has \d+ "
                       r"negative") as info:
        axial_compression(10.0, lateral=1e-3, require_stable=True)
    assert info.value.result.stability.negative == result.stability.negative


# 4. Reference geometry against the mesh ----------------------------------------------------

def test_points_spaced_unlike_the_mesh_are_refused():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 9))
    x = np.linspace(0.0, 2.0, 9)  # twice the mesh arc length
    e0 = curved_beam(mesh, np.column_stack([x, 0 * x, 0 * x]), [1.0, 0, 0], [0, 1.0, 0])
    with pytest.raises(ValueError, match=r"^e0: the reference centreline of element \d is 0.25 long "
                       r"but the mesh gives the element length 0.125"):
        Beam(mesh, e0, SECTION, STEEL)


@pytest.mark.parametrize("vector, scale, name", [(2, 0.0, "r_x2"), (3, 2.0, "r_x3"), (1, 1.1, "r_x1")])
def test_non_unit_nodal_gradients_are_refused(vector, scale, name):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    e0 = straight_beam(mesh).reshape(-1, 4, 3)
    e0[2, vector] *= scale
    with pytest.raises(ValueError, match=rf"^e0: expected unit gradients .* got \|{name}\| = "
                       rf"{scale:g} at node 2"):
        Beam(mesh, e0.ravel(), SECTION, STEEL, elasticity="svk", transverse="gauss")


def test_coarse_arc_within_the_geometry_tolerance():
    # A quarter circle on one element: its cubic centreline is 7.7e-3 longer than the arc.
    mesh, e0 = circular_arc(1.0, np.pi / 2, 1)
    Beam(mesh, e0, SECTION, STEEL)
    with pytest.raises(ValueError, match=r"mismatch 0.00768 > geometry_tolerance 0.001"):
        Beam(mesh, e0, SECTION, STEEL, geometry_tolerance=1e-3)


# 5. Defaults that do not lock --------------------------------------------------------------

def test_default_model_is_ecm_with_nodal_transverse_strains_and_section_shear_factors():
    default = beam_along_x()
    named = beam_along_x(elasticity="ecm", transverse="nodal",
                         shear_factors=SECTION.shear_factors(STEEL.nu))
    e = default.e0 + 1e-3 * np.random.default_rng(0).standard_normal(default.n_dofs)
    assert abs(default.internal_force_and_tangent(e)[1]
               - named.internal_force_and_tangent(e)[1]).max() == 0.0
    textbook = beam_along_x(elasticity="svk", transverse="gauss")
    assert abs(textbook.internal_force_and_tangent(e)[1]
               - named.internal_force_and_tangent(e)[1]).max() > 1e-3 * abs(
        named.internal_force_and_tangent(e)[1]).max()


# 6. Accepted nonsense ------------------------------------------------------------------------

def test_overlapping_elements_are_refused():
    mesh = MeshLine1(np.array([[0.0, 1.0, 0.5, 1.5]]), np.array([[0, 2], [1, 3]]))
    with pytest.raises(ValueError, match=r"^mesh: elements 0 and 1 overlap in parameter space"):
        Beam(mesh, straight_beam(mesh), SECTION, STEEL)


@pytest.mark.parametrize("point, match", [
    ((0.006, 0.0), r"expected \(x2, x3\) with \|x2\| <= 0.005 and \|x3\| <= 0.005, got \(0.006, 0\)$"),
    ((0.0, 0.0, 1.0), r"expected shape \(2,\)"),
    ((np.nan, 0.0), r"expected finite entries"),
    ("centre", r"expected an array of numbers"),
])
def test_bad_section_points_are_named(point, match):
    beam = beam_along_x()
    error = TypeError if isinstance(point, str) else ValueError
    with pytest.raises(error, match=rf"^section_point: {match}"):
        beam.position(beam.e0, 1.0, point)
    with pytest.raises(error, match=r"^section_point: "):
        beam.point_force(1.0, (0, 1.0, 0), point)


def test_corner_of_the_section_is_a_valid_point():
    beam = beam_along_x()
    np.testing.assert_allclose(beam.position(beam.e0, 1.0, (0.005, -0.005)), [1, 0.005, -0.005])


@pytest.mark.parametrize("height, width", [(1e-200, 1e-200), (1e-120, 1.0), (1e200, 1e200)])
def test_sections_whose_properties_under_or_overflow_are_refused(height, width):
    with pytest.raises(ValueError, match=r"^height, width: expected a section whose area and "
                       r"second moments are positive finite"):
        RectangularSection(height, width)


def test_vtu_export_refuses_non_finite_coordinates(tmp_path):
    beam = beam_along_x()
    e = beam.e0.copy()
    e[20] = np.nan
    with pytest.raises(ValueError, match=r"^e: expected finite coordinates, got 1 non-finite"):
        write_vtu(beam, e, tmp_path / "beam.vtu")
    assert not (tmp_path / "beam.vtu").exists()


# 7. State: the beam owns its reference coordinates -------------------------------------------

def test_beam_copies_e0_and_exposes_it_read_only():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 5))
    e0 = straight_beam(mesh)
    beam = Beam(mesh, e0, SECTION, STEEL)
    e0[0] = 99.0
    assert beam.e0[0] == 0.0 and beam.e0 is not e0
    with pytest.raises(ValueError, match="read-only"):
        beam.e0[0] = 1.0
    assert np.abs(beam.internal_force(beam.e0)).max() < 1e-12 * EA


# 8. Types -------------------------------------------------------------------------------------

@pytest.mark.parametrize("change, error, match", [
    ({"section": None}, TypeError, r"^section: expected a cross-section .* got NoneType"),
    ({"section": {"height": 0.01}}, TypeError, r"^section: expected a cross-section .* got dict"),
    ({"material": {"E": 1.0}}, TypeError, r"^material: expected an ancf_fem.Material, got dict"),
    ({"section": STEEL, "material": SECTION}, TypeError, r"^section: .* got Material"),
    ({"mesh": "mesh"}, TypeError, r"^mesh: expected a skfem.MeshLine1, got str"),
    ({"e0": None}, TypeError, r"^e0: expected an array of numbers, got NoneType"),
    ({"shear_factors": (0.8, 0.8, 0.8)}, ValueError, r"^shear_factors: expected a pair .* got 3"),
    ({"shear_factors": 0.8}, TypeError, r"^shear_factors: expected a pair of numbers .* got float"),
    ({"shear_factors": ("0.8", 0.8)}, TypeError, r"^shear_factors\[0\]: expected a real number"),
])
def test_wrong_types_are_named(change, error, match):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    args = {"mesh": mesh, "e0": straight_beam(mesh), "section": SECTION, "material": STEEL} | change
    with pytest.raises(error, match=match):
        Beam(**args)


def test_numpy_scalars_are_numbers():
    material = Material(E=np.float32(2.1e11), nu=np.float32(0.3), rho=np.int64(7850))
    section = RectangularSection(np.float64(0.01), np.float32(0.01))
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    beam = Beam(mesh, straight_beam(mesh), section, material,
                shear_factors=np.array([0.8, 0.9], dtype=np.float32))
    assert beam.position(beam.e0, np.float32(0.5))[0] == pytest.approx(0.5)
    assert clamp(beam, np.int64(2)).tolist() == clamp(beam, 2).tolist()


def test_axial_coordinate_must_be_a_number_within_round_off_of_the_beam():
    beam = beam_along_x()
    with pytest.raises(TypeError, match=r"^s: expected a real number, got str"):
        beam.position(beam.e0, "1.0")
    end = np.nextafter(1.0, 2.0)  # 1 + 2.2e-16, e.g. a sum of element lengths
    np.testing.assert_array_equal(beam.position(beam.e0, end), beam.position(beam.e0, 1.0))
    np.testing.assert_array_equal(beam.position(beam.e0, -1e-17), beam.position(beam.e0, 0.0))
    with pytest.raises(ValueError, match=r"^s: expected an axial coordinate in \[0.0, 1.0\]"):
        beam.position(beam.e0, 1.0 + 1e-9)


@pytest.mark.parametrize("bad, error, match", [
    ({"nu": "0.3"}, TypeError, r"^nu: expected a real number"),
    ({"E": None}, TypeError, r"^E: expected a real number"),
    ({"nu": 0.5}, ValueError, r"^nu: expected a finite number in \(-1, 0.5\)"),
])
def test_material_types(bad, error, match):
    with pytest.raises(error, match=match):
        Material(**({"E": 1.0, "nu": 0.3, "rho": 1.0} | bad))


# 9. Under-integration ---------------------------------------------------------------------------

@pytest.mark.parametrize("n_axial, n_section, extra", [(1, 1, 9), (2, 3, 3), (5, 1, 3), (1, 3, 6)])
def test_rules_that_leave_zero_energy_modes_are_refused(n_axial, n_section, extra):
    with pytest.raises(ValueError, match=rf"^n_axial, n_section: .* leaves {extra} zero- or negative-energy "
                       r"mode\(s\) per element besides the 6 rigid-body motions"):
        beam_along_x(n_axial=n_axial, n_section=n_section)


def test_smallest_full_rank_rule_works():
    """3 x 2 x 2 is not exact on the elastic forms but leaves no spurious mode: in the
    small-load (linear) regime of a straight beam it gives the default rule's tip (measured
    equal to 1e-10) and Euler-Bernoulli within the 8-element discretization error (0.4 %)."""
    tips = []
    for rule in ({"n_axial": 3, "n_section": 2}, {}):
        beam = beam_along_x(8, **rule)
        result = solve_static(beam.internal_force_and_tangent, beam.e0,
                              free_coordinates(beam, clamp(beam, 0)),
                              beam.point_force(1.0, (0.0, -1e-4 * EI, 0.0)))
        tips.append(-beam.position(result.e, 1.0)[1])
    assert tips[0] == pytest.approx(tips[1], rel=1e-8)
    assert tips[0] == pytest.approx(1e-4 / 3, rel=1e-2)


# 10. Supports and free coordinates --------------------------------------------------------------

def test_free_coordinates_of_overlapping_supports():
    beam = beam_along_x()
    free = free_coordinates(beam, clamp(beam, 0), clamp_position(beam, 0), clamp_position(beam, -1))
    expected = np.setdiff1d(np.arange(beam.n_dofs), np.r_[np.arange(12), beam.n_dofs - 12 + np.arange(3)])
    np.testing.assert_array_equal(free, expected)
    np.testing.assert_array_equal(free_coordinates(beam), np.arange(beam.n_dofs))


def test_free_coordinates_rejects_bad_supports():
    beam = beam_along_x()
    with pytest.raises(ValueError, match=r"^supports\[1\]: expected DOF indices in \[0, 60\)"):
        free_coordinates(beam, clamp(beam, 0), np.array([60]))
    with pytest.raises(TypeError, match=r"^supports\[0\]: expected a 1D array of DOF indices"):
        free_coordinates(beam, np.array([0.5]))


def test_clamp_by_node_coordinate():
    beam = beam_along_x()
    np.testing.assert_array_equal(clamp(beam, at=1.0), clamp(beam, -1))
    np.testing.assert_array_equal(clamp_position(beam, at=0.25), clamp_position(beam, 1))
    with pytest.raises(ValueError, match=r"^at: expected the coordinate of a mesh node .*\(nearest "
                       r"node 1 at 0.25\)"):
        clamp(beam, at=0.3)
    with pytest.raises(TypeError, match=r"^node, at: expected exactly one"):
        clamp(beam, 0, at=0.0)


def test_write_vtu_takes_the_model_first(tmp_path):
    beam = beam_along_x()
    with pytest.raises(TypeError, match=r"^body: expected a Beam, PlanarBeam, Cable, SolidBody, "
                                        r"Plate or Brick, got PosixPath"):
        write_vtu(tmp_path / "beam.vtu", beam, beam.e0)


# 11. Bounded mapping cache ------------------------------------------------------------------------

def test_sampling_positions_does_not_grow_the_mapping_cache():
    beam = beam_along_x()
    for s in np.linspace(0.0, 1.0, 1000):
        beam.position(beam.e0, s)
    assert len(beam.mapping._cache) <= beam.mapping.CACHE_SIZE
    # The bases' own rules are evaluated again on demand after eviction: still exact.
    assert np.abs(beam.internal_force(beam.e0)).max() < 1e-12 * EA


def test_the_mapping_does_not_keep_large_point_sets():
    """Arrays of more than CACHE_BYTES (the construction's checks on every element) are computed
    and returned, not kept; small sets are."""
    beam = beam_along_x()
    beam.mapping._cache.clear()
    n = beam.mapping.CACHE_BYTES // (19 * 8 * beam.mesh.t.shape[1]) + 1  # 19 doubles a point
    X = np.vstack([np.linspace(0.0, 1.0, n), np.zeros((2, n))])
    DF = beam.mapping.DF(X)
    assert DF.shape[-1] == n and len(beam.mapping._cache) == 0
    beam.mapping.DF(X[:, :3])
    assert len(beam.mapping._cache) == 1
