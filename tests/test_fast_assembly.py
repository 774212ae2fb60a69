"""The compiled kernels at large deformation on every beam model, and their fixed CSR pattern."""

import numpy as np
import pytest

from conftest import ELEMENTS, MODELS, curved, deformed, straight
import test_element_2232 as planar


@pytest.mark.parametrize("build", [straight, curved])
@pytest.mark.parametrize("model", sorted(MODELS))
def test_kernels_reproduce_form_assembly_at_large_deformation(build, model):
    """Nodal perturbations of 0.1 (a tenth of the beam's length) on every model of conftest's
    MODELS (svk-nodal too, which the pairwise design of test_kernels_continuum.py leaves out)."""
    beam = build(n_elements=4, **MODELS[model])
    e = deformed(beam, amplitude=0.1, seed=5)
    f_stock, K_stock = beam.assemble_forms(e)
    f_fast, K_fast = beam.internal_force_and_tangent(e)
    assert np.abs(f_fast - f_stock).max() < 1e-12 * np.abs(f_stock).max()
    assert abs(K_fast - K_stock).max() < 1e-12 * abs(K_stock).max()
    np.testing.assert_array_equal(beam.internal_force(e), f_fast)


SPARSITY_BODIES = {**{element: (lambda element=element: straight(element=ELEMENTS[element]), deformed)
                      for element in ELEMENTS},
                   "2232": (planar.straight, planar.deformed)}


@pytest.mark.parametrize("name", sorted(SPARSITY_BODIES))
def test_sparsity_pattern_is_fixed(name):
    """The CSR structure does not depend on the state (no eliminated zeros): every (i, j) pair of
    every element is stored (for the 2232, 6 x 6 blocks per node and 12 x 12 per element)."""
    build, perturb = SPARSITY_BODIES[name]
    beam = build()
    K0 = beam.internal_force_and_tangent(beam.e0)[1]
    K1 = beam.internal_force_and_tangent(perturb(beam))[1]
    np.testing.assert_array_equal(K0.indptr, K1.indptr)
    np.testing.assert_array_equal(K0.indices, K1.indices)
    assert K0.nnz == len(np.unique(beam.dofs.element_dofs.T[:, :, None] * beam.n_dofs
                                   + beam.dofs.element_dofs.T[:, None, :]))
