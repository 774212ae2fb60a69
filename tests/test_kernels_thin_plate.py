"""The compiled thin-plate kernels (ancf_fem.kernels.thin_plate, called by ThinPlateAssembler)
against the forms of forms/thin_plate.py.

References: scikit-fem's stock assembly of the forms (``ThinPlate.assemble_forms`` and
``ThinPlate.form_assembler.strain_energy``) on random deformed states of a flat and a cylindrical
plate, and the forms' numpy point functions (energy_density, energy_gradient, energy_hessian) on
random jets.
"""

from pathlib import Path

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem.errors import InadmissibleStateError
from ancf_fem.forms import thin_plate as plate_forms
from ancf_fem.kernels import thin_plate as kernels
from ancf_fem.model.assembly.thin_plate import covariant_stiffness, scalar_jets
from ancf_fem.model.bodies.thin_plate import ThinPlate, thin_plate_coordinates
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.material import Material
from ancf_fem.model.surfaces import cylinder

from conftest import rotation, run_without_jit
from test_forms_thin_plate import random_reference, random_state

MATERIAL = Material(E=1.0e7, nu=0.3, rho=2.0)
H = 0.05
# The kernels sum the same products as the forms in another order: measured at most 4e-16 of the
# largest entry (force, tangent, energy) and 9e-16 per point, so 1e-12 is round-off.
TOLERANCE = 1e-12


def plate(curved, n=(2, 2)):
    """A 1 x 0.6 plate of n elements, flat or rolled onto a cylinder of radius 0.8."""
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, n[0] + 1), np.linspace(0.0, 0.6, n[1] + 1))
    e0 = cylinder(mesh, 0.8) if curved else flat_coordinates(mesh)
    return ThinPlate(mesh, thin_plate_coordinates(e0), H, MATERIAL)


def deformed(body, seed, size=0.05):
    """A large, non-rigid state: a random rigid motion of e0 plus noise of ``size``."""
    rng = np.random.default_rng(seed)
    vectors = body.e0.reshape(-1, 3, 3) @ rotation(rng.standard_normal(4)).T
    vectors[:, 0] += rng.standard_normal(3)
    return vectors.ravel() + size * rng.standard_normal(body.n_dofs)


def relative(a, b):
    """max |a - b| / max |b| (sparse or dense)."""
    a, b = (x.toarray() if hasattr(x, "toarray") else np.asarray(x) for x in (a, b))
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_force_tangent_and_energy_reproduce_the_stock_assembly_of_the_forms(curved):
    """Measured (flat, cylinder, three states each) at most 4e-16 (force), 3e-16 (tangent) and
    4e-16 (energy) relative."""
    body = plate(curved)
    for seed in range(3):
        e = deformed(body, seed)
        f_forms, K_forms = body.assemble_forms(e)
        f, K = body.internal_force_and_tangent(e)
        assert relative(f, f_forms) < TOLERANCE
        assert relative(K, K_forms) < TOLERANCE
        np.testing.assert_array_equal(body.internal_force(e), f)
        U_forms = body.form_assembler.strain_energy(e)
        assert abs(body.strain_energy(e) - U_forms) < TOLERANCE * U_forms
        # The element matrices are built from one triangle and mirrored: exactly symmetric (the
        # global matrix to the round-off of scipy's summation order of the duplicates).
        local = body.assembler.element_terms(e, True)[2]
        np.testing.assert_array_equal(local, np.swapaxes(local, 1, 2))
        assert abs(K - K.T).max() < 1e-15 * abs(K).max()


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_reference_state_is_stress_free(curved):
    """At e0: the forms' linear stiffness (measured 1.5e-16), no force and no energy (measured
    exactly 0; the bounds allow the round-off of eps and kappa)."""
    body = plate(curved)
    f_forms, K_forms = body.assemble_forms(body.e0)
    f, K = body.internal_force_and_tangent(body.e0)
    assert relative(K, K_forms) < TOLERANCE
    scale = abs(K_forms).max()
    assert np.abs(f).max() < 1e-13 * scale
    assert body.strain_energy(body.e0) < 1e-26 * scale


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
def test_the_scalar_tables_are_the_jets_of_the_vector_functions(curved):
    """The kernels read N (t, q, 5, 12) of the scalar functions: the jet B (15) of vector
    function 3 k + c is N[:, k] in component c and zero elsewhere (B = N (x) I_3), exactly."""
    basis = body_basis = plate(curved).form_assembler.terms[0][0]
    N = scalar_jets(body_basis)
    for i, phi in enumerate(basis.basis):
        B = plate_forms.surface_jet(phi[0].grad, phi[0].hess).reshape(N.shape[:2] + (5, 3))
        expected = np.zeros_like(B)
        expected[..., i % 3] = N[..., i // 3]
        np.testing.assert_array_equal(B, expected)


def point_kernel(jet, reference_jet):
    """(W, dW/dy, d2W/dy2) of the kernel's point function at jets (n, 15)."""
    n = len(jet)
    jets, references = jet.reshape(n, 1, 15), np.ascontiguousarray(reference_jet.reshape(n, 1, 15))
    measures = np.empty((n, 1, 6))
    assert kernels.reference_measures(references, measures)[0] == kernels.ADMISSIBLE
    W, g, Hessian = np.empty((n, 1)), np.empty((n, 1, 15)), np.empty((n, 1, 15, 15))
    status = kernels.jet_derivatives(np.ascontiguousarray(jets), measures,
                                     covariant_stiffness(references, MATERIAL.E, MATERIAL.nu), H,
                                     W, g, Hessian)
    assert status[0] == kernels.ADMISSIBLE
    return W[:, 0], g[:, 0], Hessian[:, 0]


def pointwise_relative(a, b):
    """max over points of max |a - b| / max |b| of the point."""
    axes = tuple(range(1, b.ndim))
    return float(np.max(np.max(np.abs(a - b), axis=axes) / np.max(np.abs(b), axis=axes)))


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "curved"])
def test_point_function_reproduces_the_forms_on_random_jets(curved):
    """Skew, non-arc-length references (curved or not) and large random states (forms' tests):
    measured per point at most 9e-16 (W: eps.A eps against e^T C e of the local strains),
    4e-16 (gradient) and 8e-16 (Hessian) of the point's largest entry."""
    rng = np.random.default_rng(11)
    reference = random_reference(rng, curved=curved)
    jet = random_state(rng, reference)
    W, g, Hessian = point_kernel(jet, reference)
    law = (H, MATERIAL.E, MATERIAL.nu)
    W_forms = plate_forms.energy_density(jet, reference, *law)
    assert np.max(np.abs(W - W_forms) / np.abs(W_forms)) < TOLERANCE
    assert pointwise_relative(g, plate_forms.energy_gradient(jet, reference, *law)) < TOLERANCE
    H_forms = plate_forms.energy_hessian(jet, reference, *law)
    assert pointwise_relative(Hessian, H_forms) < TOLERANCE
    np.testing.assert_array_equal(Hessian, np.swapaxes(Hessian, -1, -2))


def test_collapsed_and_nan_states_are_inadmissible():
    """r_x1 x r_x2 = 0 or NaN at a point (the forms give NaN): the first such point is reported."""
    body = plate(False)
    assembler = body.assembler
    message = (r"^e: not an admissible state: \|r_x1 x r_x2\| = {} in element {} at quadrature "
               r"point 0 ")
    zeros = np.zeros(body.n_dofs)
    nan_in_last_node = body.e0.copy()
    nan_in_last_node[-1] = np.nan  # the last node is in the last element only
    last = body.mesh.t.shape[1] - 1
    assert np.all(np.isin(body.assembler.dofs[:, :last], body.n_dofs - 1, invert=True))
    for call in (assembler.internal_force, assembler.internal_force_and_tangent,
                 assembler.strain_energy):
        with pytest.raises(InadmissibleStateError, match=message.format(0, 0)):
            call(zeros)
        with pytest.raises(InadmissibleStateError, match=message.format("nan", last)):
            call(nan_in_last_node)
    with pytest.raises(ValueError, match=rf"^e: expected a vector of shape \({body.n_dofs},\)"):
        assembler.internal_force(zeros[:-1])


def test_kernels_run_as_plain_python():
    """NUMBA_DISABLE_JIT=1 runs the same functions as Python over numpy arrays."""
    script = (
        "import sys; sys.path[:0] = [{tests!r}]\n"
        "from test_kernels_thin_plate import plate, deformed, relative\n"
        "body = plate(True, n=(1, 1))\n"
        "e = deformed(body, 0)\n"
        "(f, K), (f_forms, K_forms) = body.internal_force_and_tangent(e), body.assemble_forms(e)\n"
        "assert max(relative(f, f_forms), relative(K, K_forms)) < 1e-12\n"
        "U, U_forms = body.strain_energy(e), body.form_assembler.strain_energy(e)\n"
        "assert abs(U - U_forms) < 1e-12 * U_forms\n"
        "print('ok')\n").format(tests=str(Path(__file__).parent))
    assert run_without_jit(script, timeout=300).strip() == "ok"
