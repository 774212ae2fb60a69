"""Form-level tests of the elastic forms on straight and curved 3243 and 3333 beams."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from skfem import CellBasis, asm

from ancf_fem import forms
from ancf_fem.quadrature import mass_quadrature

from conftest import (ELEMENTS, MODELS, central_differences, curved, deformed, rigidly_moved,
                      rotation, straight)
import test_element_2232 as planar

BEAMS = {f"{element} {name} {model}": build(element=ELEMENTS[element], **kwargs)
         for element in ELEMENTS for name, build in (("straight", straight), ("curved", curved))
         for model, kwargs in MODELS.items()}
each_element = pytest.mark.parametrize("element", sorted(ELEMENTS))
# Internal forces are sums of stresses ~ E |E| times gradients ~ 1/l; with
# strains at the round-off level (~1e-15 for O(1) coordinates) a rigid state
# leaves forces ~ 1e-15 E A / l: allow 1e-12 E A (n = 3 elements, l >= 1/3).
STRAIN_TOL = 1e-13

quaternions = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 1e-3)
translations = st.lists(st.floats(-10, 10), min_size=3, max_size=3)


@pytest.mark.parametrize("name", sorted(BEAMS))
@settings(max_examples=100, deadline=None)
@given(quaternion=quaternions, translation=translations)
def test_rigid_motion_gives_zero_strain_and_force(name, quaternion, translation):
    beam = BEAMS[name]
    e = rigidly_moved(beam, rotation(quaternion), np.array(translation))
    F = beam.basis.interpolate(e).grad
    assert np.abs(forms.green_lagrange(F)).max() < STRAIN_TOL
    scale = beam.material.E * beam.section.area
    assert np.abs(beam.internal_force(e)).max() < 1e-12 * scale
    f_forms = sum(asm(forms.internal_force(law), basis, position=basis.interpolate(e), frame=frame)
                  for law, basis, frame in beam.terms)
    assert np.abs(f_forms).max() < 1e-12 * scale
    assert abs(beam.strain_energy(e)) < 1e-20 * scale


@each_element
@pytest.mark.parametrize("build", [straight, curved])
@pytest.mark.parametrize("model", sorted(MODELS))
def test_tangent_matches_central_differences(element, build, model):
    beam = build(element=ELEMENTS[element], **MODELS[model])
    e = deformed(beam)
    K = beam.internal_force_and_tangent(e)[1].toarray()
    # f is a cubic polynomial in e: the central difference errs by h^2 f'''/6
    # (~1e-12 |K| for h = 1e-6) plus round-off eps |f| / h (~1e-10 |K|).
    np.testing.assert_allclose(central_differences(beam.internal_force, e), K,
                               atol=1e-7 * np.abs(K).max())


@each_element
@pytest.mark.parametrize("build", [straight, curved])
def test_internal_force_is_energy_gradient(element, build):
    beam = build(element=ELEMENTS[element])
    e = deformed(beam)
    f = beam.internal_force(e)
    # U is quartic in e: the central difference errs by h^2 U'''/6 plus eps |U| / h.
    np.testing.assert_allclose(central_differences(beam.strain_energy, e), f,
                               atol=1e-7 * np.abs(f).max())


@each_element
@pytest.mark.parametrize("build", [straight, curved])
@pytest.mark.parametrize("model", sorted(MODELS))
def test_tangent_is_symmetric(element, build, model):
    beam = build(element=ELEMENTS[element], **MODELS[model])
    K = beam.internal_force_and_tangent(deformed(beam))[1].toarray()
    assert np.abs(K - K.T).max() < 1e-13 * np.abs(K).max()


@each_element
@pytest.mark.parametrize("build", [straight, curved])
@pytest.mark.parametrize("model", sorted(MODELS))
def test_clamped_reference_tangent_is_positive_definite(element, build, model):
    """No zero-energy or indefinite modes, also with split integration rules."""
    from ancf_fem.model.system.supports import clamp
    beam = build(element=ELEMENTS[element], **MODELS[model])
    K = beam.internal_force_and_tangent(beam.e0)[1].toarray()
    free = beam.basis.complement_dofs(clamp(beam, 0))
    eigenvalues = np.linalg.eigvalsh(K[np.ix_(free, free)])
    # Measured condition numbers ~1e6 for these stubby beams: a margin of 1e4.
    assert eigenvalues.min() > 1e-10 * eigenvalues.max()


def translational_mass(beam):
    """u^T M u for the unit x translation u (r_x = 1 at every node)."""
    ones = np.zeros(beam.n_dofs)
    ones[0::len(beam.nodal_vectors) * 3] = 1.0
    return ones @ beam.mass_matrix() @ ones


@each_element
def test_total_mass_is_density_times_volume(element):
    # Straight reference: det J0 = 1 and the 4 x 2 x 2 rule is exact.
    beam = straight(element=ELEMENTS[element])
    volume = beam.section.area * 1.0
    assert translational_mass(beam) == pytest.approx(beam.material.rho * volume, rel=1e-12)


def test_curved_mass_converges_to_density_times_arc_volume():
    """On an arc the 3243 interpolates the section axes linearly between nodes,
    so |r_x2| < 1 inside an element and the represented volume is short by
    O(h^2): the mass converges to rho A R theta with observed order 2."""
    errors = []
    for n in (3, 6, 12):
        beam = curved(n)
        exact = beam.material.rho * beam.section.area * np.pi / 2
        errors.append(abs(translational_mass(beam) - exact) / exact)
    orders = np.log2(np.array(errors[:-1]) / errors[1:])
    assert np.all(np.abs(orders - 2) < 0.1), orders


@each_element
@pytest.mark.parametrize("model", sorted(MODELS))
def test_uniform_stretch_patch(element, model):
    """A uniform axial stretch 1 + eps (nu = 0, sections unchanged) is represented
    exactly: E11 = ((1 + eps)^2 - 1)/2 everywhere, and the only nodal forces are
    the end forces -+ E E11 (1 + eps) A along the axis."""
    from skfem import MeshLine1
    from ancf_fem import Beam, straight_beam
    from conftest import SECTION, STEEL_NU0
    kwargs = {k: v for k, v in MODELS[model].items() if k != "material"}
    element = ELEMENTS[element]
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 4))
    beam = Beam(mesh, straight_beam(mesh, element=element), SECTION, STEEL_NU0, element=element,
                **kwargs)
    eps = 0.2
    nodal = beam.e0.reshape(-1, len(beam.nodal_vectors), 3).copy()
    nodal[:, 0, 0] *= 1 + eps  # positions x -> (1 + eps) x
    if "r_x1" in beam.nodal_vectors:
        nodal[:, 1, 0] *= 1 + eps  # r_x1 = (1 + eps, 0, 0)
    e = nodal.ravel()
    E = forms.green_lagrange(beam.basis.interpolate(e).grad)
    expected = np.zeros((3, 3))
    expected[0, 0] = ((1 + eps) ** 2 - 1) / 2
    assert np.abs(E - expected[:, :, None, None]).max() < 1e-14
    force = STEEL_NU0.E * expected[0, 0] * (1 + eps) * SECTION.area
    f = beam.internal_force(e).reshape(-1, len(beam.nodal_vectors), 3)
    reference = np.zeros_like(f)
    reference[0, 0, 0], reference[mesh.p.shape[1] - 1, 0, 0] = -force, force
    # Shear factors only scale shear terms, which vanish here.
    np.testing.assert_allclose(f, reference, atol=1e-12 * force)


MASS_BODIES = {**{element: lambda element=element: curved(element=ELEMENTS[element])
                  for element in ELEMENTS}, "2232": planar.curved}


@pytest.mark.parametrize("name", sorted(MASS_BODIES))
def test_scalar_mass_kron_equals_vector_mass_form(name):
    """kron(M_scalar, I_d) is the mass form assembled on the vector basis (curved reference)."""
    beam = MASS_BODIES[name]()
    vector_basis = CellBasis(beam.mesh, beam.element, mapping=beam.mapping,
                             quadrature=mass_quadrature(beam.section), dofs=beam.dofs)
    M = asm(forms.mass(beam.material.rho), vector_basis)
    # Same integrals, summed in another order: round-off.
    assert abs(beam.mass_matrix() - M).max() < 1e-14 * abs(M).max()
