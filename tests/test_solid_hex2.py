"""The same elastic forms on a scikit-fem Lagrange solid, ElementVector(ElementHex2())."""

import numpy as np
import pytest
from skfem import Basis, ElementHex2, ElementVector, MeshHex, asm

from ancf_fem import forms

from conftest import rotation

LAW = forms.st_venant_kirchhoff(E=1.0e3, nu=0.3)


@pytest.fixture(scope="module")
def solid():
    mesh = MeshHex.init_tensor(np.linspace(0, 2, 3), np.linspace(0, 1, 2), np.linspace(0, 0.5, 2))
    return Basis(mesh, ElementVector(ElementHex2()), intorder=4)


def internal_force(basis, e):
    return asm(forms.internal_force(LAW), basis, position=basis.interpolate(e))


def test_rigid_motion_gives_zero_force(solid):
    R, c = rotation([0.3, -0.5, 0.8, 0.1]), np.array([1.0, -2.0, 0.5])
    e = solid.project(lambda x: np.einsum('ij,j...->i...', R, x) + c[:, None, None])
    F = solid.interpolate(e).grad
    # Position field X -> R X + c is quadratic-exact in Hex2: strain is round-off.
    assert np.abs(forms.green_lagrange(F)).max() < 1e-13
    assert np.abs(internal_force(solid, e)).max() < 1e-12 * LAW.voigt.max()
    stretched = solid.project(lambda x: x * np.array([1.1, 1.0, 1.0])[:, None, None])
    assert np.abs(internal_force(solid, stretched)).max() > 1e-3 * LAW.voigt.max()


def test_tangent_matches_central_differences(solid):
    e0 = solid.project(lambda x: x)
    e = e0 + 0.05 * np.random.default_rng(2).standard_normal(solid.N)
    K = asm(forms.tangent(LAW), solid, position=solid.interpolate(e)).toarray()
    h = 1e-6  # f is cubic in e: error h^2 f'''/6 plus round-off eps |f| / h
    rng = np.random.default_rng(3)
    for j in rng.choice(solid.N, 12, replace=False):
        step = np.zeros(solid.N)
        step[j] = h
        column = (internal_force(solid, e + step) - internal_force(solid, e - step)) / (2 * h)
        np.testing.assert_allclose(column, K[:, j], atol=1e-7 * np.abs(K).max())


def test_compiled_kernel_reproduces_forms_on_hex2(solid):
    """The kernels only need the element DOFs, the reference nodal positions and a rule: they
    also run on a bare Hex2 basis."""
    from ancf_fem.mapping import nodal_vectors
    from ancf_fem.model.assembly.continuum import ContinuumAssembler
    e0 = solid.project(lambda x: x)
    e = e0 + 0.05 * np.random.default_rng(4).standard_normal(solid.N)
    n_elements = solid.mesh.t.shape[1]
    assembler = ContinuumAssembler(solid.element_dofs, solid.N,
                                   nodal_vectors(e0, solid.element_dofs, 27), np.ones(n_elements),
                                   [(LAW, (solid.X, solid.W), solid.elem.elem)])
    f, K = assembler.internal_force_and_tangent(e)
    K_forms = asm(forms.tangent(LAW), solid, position=solid.interpolate(e))
    f_forms = internal_force(solid, e)
    assert np.abs(f - f_forms).max() < 1e-12 * np.abs(f_forms).max()
    assert abs(K - K_forms).max() < 1e-12 * abs(K_forms).max()
