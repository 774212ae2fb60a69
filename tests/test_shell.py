"""The shell 3423 as a body (ancf_fem.model.bodies.shell): the compiled kernel against the numpy
definition, rigid motions and zero-energy modes, the simply supported plate without shear locking
(and the plain strains' locking), the face, and the errors."""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem import Material, Shell, System, flat_coordinates, shell_coordinates
from ancf_fem.model.loads.surface_loads import edge_load
from ancf_fem.model.surfaces import cylinder
from ancf_fem.solvers.static import solve_static
from ancf_fem.studies.plate_frequencies import PLATE_MATERIAL, mindlin_reference
from ancf_fem.studies.plate_strip import edge_nodes
from conftest import assert_rigidly_strain_free
from conftest import simply_supported_frequency as lowest_frequency

MATERIAL = Material(E=1.0e7, nu=0.3, rho=2.0)


def shell(curved=False, n=(2, 1), **options):
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, n[0] + 1), np.linspace(0.0, 0.6, n[1] + 1))
    e0 = cylinder(mesh, 0.8) if curved else flat_coordinates(mesh)
    return Shell(mesh, shell_coordinates(e0), 0.05, MATERIAL, **options)


@pytest.mark.parametrize("elasticity", ["ecm", "svk"])
@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_the_kernel_reproduces_the_definition(curved, elasticity):
    """Energy, force and tangent of the compiled kernel against forms.assumed_strain on a random
    state of 5e-2 perturbations: the same sums in another order, so round-off (1e-12)."""
    body = shell(curved, elasticity=elasticity)
    e = body.e0 + 5e-2 * np.random.default_rng(2).standard_normal(body.n_dofs)
    f, K = body.internal_force_and_tangent(e)
    energy, f_ref, K_ref = body.assembler.reference_forces(e)
    assert np.abs(f - f_ref).max() <= 1e-12 * np.abs(f_ref).max()
    assert abs(K - K_ref).max() <= 1e-12 * abs(K_ref).max()
    assert np.array_equal(body.internal_force(e), f)
    assert body.strain_energy(e) == pytest.approx(energy, rel=1e-12)


@pytest.mark.parametrize("strains", ["assumed", "plain"])
@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_rigid_motions_are_stress_free_and_the_only_zero_modes(curved, strains):
    """e0 moved rigidly has no strain: force and energy are round-off on the scale E h (measured
    at most 4.6e-16 and 1.7e-30; bounds 1e-14 and 1e-28, as the thin plate's); the tangent at
    e0 has exactly six zero eigenvalues and none negative: the 2 x 2 rule of the assumed strains
    opens no zero-energy mode (conftest.assert_rigidly_strain_free)."""
    assert_rigidly_strain_free(shell(curved, n=(2, 2), strains=strains), 1e-14, 1e-28)


def test_small_strains_far_from_the_origin_keep_their_digits():
    """The strain is computed from the displacement (forms.assumed_strain._strain), so a shell
    moved 1e3 of its size away from the origin has exactly no force at e0, and a displacement
    of 1e-8 gives the force of the shell at the origin to the round-off of representing e0 + u
    at 1e3, eps |x| / |u| = 2.2e-5 (measured 1.1e-6). A difference of the current and the
    reference metrics would leave eps |x|^2 of the metric: 2 % of the strain here (measured on
    the same state with numpy), 150 % at 1e4."""
    near = shell(True)
    far_e0 = near.e0.reshape(-1, 2, 3).copy()
    far_e0[:, 0] += 1e3
    far = Shell(near.mesh, far_e0.ravel(), near.thickness, MATERIAL)
    np.testing.assert_array_equal(far.internal_force(far.e0), 0.0)
    u = 1e-8 * np.random.default_rng(8).standard_normal(near.n_dofs)
    f_near, f_far = near.internal_force(near.e0 + u), far.internal_force(far.e0 + u)
    assert np.abs(f_far - f_near).max() <= 2.2e-5 * np.abs(f_near).max()


def simply_supported_frequency(n, slenderness, **options):
    """The lowest frequency of the simply supported unit square of n x n shells (hard support,
    conftest.SIMPLE_SUPPORT: on x1 = const the y, z of r and the y of r_x3, on x2 = const the x,
    z of r and the x of r_x3)."""
    mesh = MeshQuad.init_tensor(*(np.linspace(0.0, 1.0, n + 1),) * 2)
    return lowest_frequency(Shell(mesh, shell_coordinates(flat_coordinates(mesh)),
                                  1.0 / slenderness, PLATE_MATERIAL, **options))


def test_no_shear_locking_of_the_simply_supported_plate():
    """omega_11 against Mindlin on 4 and 8 elements per side. Measured relative errors at a/h =
    100: 7.25e-2, 1.75e-2 (order 2.05; 4.36e-3 at 16, order 2.00: the bilinear element
    converges from above at O(l^2)); at a/h = 1000 the same to 5e-4 (7.25e-2, 1.74e-2): the
    assumed shear strains carry no l / h. The plain strains lock: 53 times too stiff at a/h =
    1000 on 8 x 8. Bounds: the measured values with 10 % margins."""
    errors = {}
    for slenderness in (100.0, 1000.0):
        mindlin = mindlin_reference(1, 1, 1.0, 1.0 / slenderness, PLATE_MATERIAL)
        errors[slenderness] = [simply_supported_frequency(n, slenderness) / mindlin - 1
                               for n in (4, 8)]
    thin, thinner = np.array(errors[100.0]), np.array(errors[1000.0])
    assert 0 < thin[1] < 0.0193 and 0 < thin[0] < 0.08
    assert 1.85 < np.log2(thin[0] / thin[1]) < 2.25
    assert np.all(np.abs(thinner - thin) < 5e-4)
    plain = simply_supported_frequency(8, 1000.0, strains="plain")
    assert plain / mindlin_reference(1, 1, 1.0, 1e-3, PLATE_MATERIAL) > 40


def in_plane_tip_deflection(n_elements, **options):
    """The in-plane tip deflection of a cantilever strip 10 x 1 x 0.1 (nu = 0) of n x 1 shells,
    face-clamped at x1 = 0, under an end shear P along y, over Timoshenko's P L^3 / 3 EI +
    P L / (k G A) (k = 5/6; the plane-stress continuum's own answer is within 0.2 % of it)."""
    material = Material(E=1.0e7, nu=0.0, rho=1.0)
    length, width, h, P = 10.0, 1.0, 0.1, 1e-3
    mesh = MeshQuad.init_tensor(np.linspace(0.0, length, n_elements + 1), np.linspace(0.0, width, 2))
    body = Shell(mesh, shell_coordinates(flat_coordinates(mesh)), h, material, **options)
    system = System()
    system.add(body)
    system.clamp(body, body.face(x1=0.0))
    system.add_load(edge_load(body, (0.0, P / width, 0.0), x1=length), body)
    tip = solve_static(system).body(body).position((length, width / 2))[1] - width / 2
    EI, GA = material.E * h * width**3 / 12, material.E / 2 * width * h
    return tip / (P * length**3 / (3 * EI) + P * length / (5 / 6 * GA))


def test_the_enhanced_strains_relieve_in_plane_bending_locking():
    """Measured: with the enhanced membrane strains 0.9835, 0.9951 of the beam on 4 and 8
    elements (0.9988 on 32); without them the bilinear membrane shears parasitically in in-plane
    bending, 0.242 and 0.561 (0.953 still on 32). Bounds: the measured values with margins of
    0.3 % (enhanced) and 5 % (not)."""
    enhanced = [in_plane_tip_deflection(n) for n in (4, 8)]
    assert 0.980 < enhanced[0] < enhanced[1] < 0.998
    compatible = [in_plane_tip_deflection(n, enhanced=False) for n in (4, 8)]
    assert 0.23 < compatible[0] < 0.26 and 0.53 < compatible[1] < 0.59


def test_the_discrete_gradient_is_exact():
    """U(e) - U(e_n) = f(e_n, e) . (e - e_n) to round-off (1e-12 of U), and at e_n = e the force."""
    body = shell(True)
    rng = np.random.default_rng(5)
    previous = body.e0 + 1e-2 * rng.standard_normal(body.n_dofs)
    e = previous + 1e-2 * rng.standard_normal(body.n_dofs)
    f, _ = body.discrete_gradient_force_and_tangent(previous, e)
    jump = body.strain_energy(e) - body.strain_energy(previous)
    assert abs(jump - f @ (e - previous)) <= 1e-12 * body.strain_energy(e)
    np.testing.assert_allclose(body.discrete_gradient_force_and_tangent(e, e)[0],
                               body.internal_force(e), rtol=0,
                               atol=1e-13 * np.abs(body.internal_force(e)).max())


def test_the_face_holds_r_and_the_director():
    """An edge x1 = 0 through the thickness: r and r_x3 of its nodes (both lie in the face)."""
    body = shell(n=(2, 2))
    face = body.face(x1=0.0)
    nodes = edge_nodes(body, 0, 0.0)
    assert np.array_equal(np.sort(face.nodes), np.sort(nodes))
    assert np.array_equal(face.dofs, np.sort((6 * nodes[:, None] + np.arange(6)).ravel()))
    np.testing.assert_array_equal(face.positions, body.e0.reshape(-1, 2, 3)[face.nodes, 0].T)


def test_errors_name_the_argument():
    mesh = MeshQuad()
    e0 = shell_coordinates(flat_coordinates(mesh))
    with pytest.raises(ValueError, match="thickness: expected"):
        Shell(mesh, e0, 0.0, MATERIAL)
    with pytest.raises(ValueError, match="elasticity: expected one of"):
        Shell(mesh, e0, 0.01, MATERIAL, elasticity="linear")
    with pytest.raises(ValueError, match="strains: expected one of"):
        Shell(mesh, e0, 0.01, MATERIAL, strains="mitc")
    long = e0.reshape(-1, 2, 3).copy()
    long[2, 1] *= 1.01
    with pytest.raises(ValueError, match="expected a unit director r_x3 at every node, got "
                                         r"\|r_x3\| = 1.01 at node 2"):
        Shell(mesh, long.ravel(), 0.01, MATERIAL)
    with pytest.raises(ValueError, match=r"e0: expected a vector of shape \(24,\)"):
        Shell(mesh, e0[:-1], 0.01, MATERIAL)
    with pytest.raises(ValueError, match="e0: expected the 3443 coordinates, 12 per node"):
        shell_coordinates(np.zeros(13))
    with pytest.raises(TypeError, match="enhanced: expected True or False, got str"):
        Shell(mesh, e0, 0.01, MATERIAL, enhanced="yes")
    with pytest.raises(ValueError, match="director_tolerance: expected"):
        Shell(mesh, e0, 0.01, MATERIAL, director_tolerance=-1.0)
    with pytest.raises(ValueError, match=r"e: expected a vector of shape \(24,\)"):
        Shell(mesh, e0, 0.01, MATERIAL).assembler.internal_force(e0[:-1])
