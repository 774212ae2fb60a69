"""The compiled cable kernels (ancf_fem.kernels.cable, called by CableAssembler) against the cable forms.

Reference: scikit-fem's stock assembly of the forms of ancf_fem.forms.cable (``Cable.form_assembler``
and the Kelvin-Voigt forms ``axial_damping_force`` / ``bending_damping_force`` on the two rules).
"""

from pathlib import Path

import numpy as np
import pytest
from skfem import asm

from ancf_fem import Material, RectangularSection
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.forms.cable import axial_damping_force, bending_damping_force
from ancf_fem.kernels import cable as kernels
from ancf_fem.model.bodies.cable import Cable

from conftest import central_differences, rotation, run_without_jit
from test_cable_elements import MEASURES, arc_cable, rigidly_moved, straight_cable

MATERIAL = Material(E=2.07e11, nu=0.3, rho=7850.0, thermal_expansion=1.2e-5)
SQUARE = RectangularSection(0.1, 0.1)
EA, EI = MATERIAL.E * SQUARE.area, MATERIAL.E * SQUARE.second_moments[1]
ALPHA = 0.02
# Four elements of length 1/4 for the straight references; a quarter circle of radius 0.8 and two
# nearly straight arcs (length 1) with |kappa_0| h either side of STRAIGHT_TOLERANCE in 3D (the
# first is taken as straight, the second is not).
REFERENCES = {
    "straight": lambda dim: straight_cable(dim, 4, origin=0.3, direction=(1.0, 2.0, -0.5)),
    "curved": lambda dim: arc_cable(dim, 4),
    "round-off curved": lambda dim: arc_cable(dim, 4, radius=1e9, angle=1e-9),
    "slightly curved": lambda dim: arc_cable(dim, 4, radius=1e6, angle=1e-6),
}
# Same sums in another order (and reciprocals instead of divisions): measured at most 6e-16 of the
# largest entry (force, tangent, energy, damping force).
TOLERANCE = 1e-12


def cable(dim, reference="curved", axial="engineering", curvature="elastica", heated=False):
    """A 4-element cable; ``heated``: dT = 300 x_1 + 100 (theta up to 1e-2, varying along each element)."""
    body = Cable(*REFERENCES[reference](dim), SQUARE, MATERIAL, axial=axial, curvature=curvature)
    if heated:
        body.set_temperature_change(lambda X: 300.0 * X[0] + 100.0)
    return body


def deformed(body, seed):
    """A large, non-rigid state: a random rigid motion plus noise of 5 % of the length."""
    rng = np.random.default_rng(seed)
    dim = body.dim
    R = rotation(rng.standard_normal(4) if dim == 3 else [1.0, 0.0, 0.0, rng.standard_normal()])
    e = rigidly_moved(body.e0, dim, R[:dim, :dim], rng.standard_normal(dim))
    return e + 0.05 * rng.standard_normal(e.size)


def relative(a, b):
    """max |a - b| / max |b| (sparse or dense)."""
    a, b = (x.toarray() if hasattr(x, "toarray") else np.asarray(x) for x in (a, b))
    return np.abs(a - b).max() / np.abs(b).max()


def damping_forms(body, e, edot):
    """f_d of the Kelvin-Voigt forms on the cable's two rules."""
    (axial, _, _), (bending, _, _) = body.form_assembler.terms
    return sum(asm(form, basis, position=basis.interpolate(e), velocity=basis.interpolate(edot))
               for form, basis in ((axial_damping_force(EA, ALPHA, body.axial), axial),
                                   (bending_damping_force(EI, ALPHA, body.curvature), bending)))


@pytest.mark.parametrize("heated", [False, True], ids=["cold", "heated"])
@pytest.mark.parametrize("axial, curvature", MEASURES)
@pytest.mark.parametrize("reference", sorted(REFERENCES))
@pytest.mark.parametrize("dim", [2, 3])
def test_force_tangent_and_energy_reproduce_the_forms(dim, reference, axial, curvature, heated):
    body = cable(dim, reference, axial, curvature, heated)
    for seed in range(2):
        e = deformed(body, seed)
        f_forms, K_forms = body.assemble_forms(e)
        f, K = body.internal_force_and_tangent(e)
        assert relative(f, f_forms) < TOLERANCE
        assert relative(K, K_forms) < TOLERANCE
        np.testing.assert_array_equal(body.internal_force(e), f)
        U_forms = body.form_assembler.strain_energy(e)
        assert abs(body.strain_energy(e) - U_forms) < TOLERANCE * U_forms


@pytest.mark.parametrize("reference", sorted(REFERENCES))
@pytest.mark.parametrize("dim", [2, 3])
def test_reference_state_is_stress_free(dim, reference):
    """At e0: the linear stiffness of the forms, and no force (up to the round-off of EA eps)
    but for the round-off curved reference in 3D, which the forms and the kernels take as
    straight: its curvature 1e-9 carries the moment EI kappa_0 (measured 0.29 N at most)."""
    body = cable(dim, reference)
    f_forms, K_forms = body.assemble_forms(body.e0)
    f, K = body.internal_force_and_tangent(body.e0)
    assert relative(K, K_forms) < TOLERANCE
    assert np.abs(f - f_forms).max() < 1e-13 * EA
    if not (dim == 3 and reference == "round-off curved"):
        assert np.abs(f).max() < 1e-13 * EA
        assert body.strain_energy(body.e0) < 1e-24 * EA


@pytest.mark.parametrize("axial, curvature", MEASURES)
@pytest.mark.parametrize("dim", [2, 3])
def test_tangent_is_the_symmetric_derivative_of_the_force(dim, axial, curvature):
    body = cable(dim, "curved", axial, curvature, heated=True)
    e = deformed(body, 3)
    K = body.internal_force_and_tangent(e)[1].toarray()
    # f is smooth in e of size 1: truncation h^2 |f'''| / 6 ~ 1e-12 |K|, round-off eps |f| / h ~
    # 1e-10 |K| (|f| ~ |K| here): 1e-7 leaves a margin of 1e3 and fails on any wrong term.
    K_fd = central_differences(body.internal_force, e, h=1e-6)
    assert np.abs(K - K_fd).max() < 1e-7 * np.abs(K).max()
    # The kernels add the upper triangle of each element matrix to both halves: exactly symmetric.
    np.testing.assert_array_equal(K, K.T)


@pytest.mark.parametrize("axial, curvature", MEASURES)
@pytest.mark.parametrize("reference", ["straight", "curved"])
def test_damping_force_reproduces_the_forms_and_its_jacobians_their_derivatives(
        reference, axial, curvature):
    body = cable(2, reference, axial, curvature)
    rng = np.random.default_rng(5)
    e, edot = deformed(body, 4), rng.standard_normal(body.n_dofs)
    f, K, C = body.assembler.damping_forces(e, edot, ALPHA)
    assert relative(f, damping_forms(body, e, edot)) < TOLERANCE
    np.testing.assert_array_equal(body.assembler.damping_force(e, edot, ALPHA), f)
    K, C = K.toarray(), C.toarray()
    # f_d is linear in e': central differences are exact but for round-off eps |f| / h (h = 1).
    C_fd = central_differences(lambda v: body.assembler.damping_force(e, v, ALPHA), edot, h=1.0)
    assert np.abs(C - C_fd).max() < 1e-13 * np.abs(C).max()
    np.testing.assert_array_equal(C, C.T)
    # Smooth in e (as the force, tangent test above): truncation 1e-12, round-off 1e-10 of |K|.
    K_fd = central_differences(lambda x: body.assembler.damping_force(x, edot, ALPHA), e, h=1e-6)
    assert np.abs(K - K_fd).max() < 1e-7 * np.abs(K).max()


def test_damping_of_a_3d_cable_is_refused():
    body = cable(3)
    for call in (body.assembler.damping_force, body.assembler.damping_forces):
        with pytest.raises(ValueError, match="^damping: Kelvin-Voigt damping of a 3D cable"):
            call(body.e0, body.e0, ALPHA)


def test_planar_rigid_velocities_are_not_damped():
    """A planar cable's eps and kappa do not change under a rigid velocity field at any state."""
    body = cable(2)
    e = deformed(body, 6)
    scale = np.abs(body.assembler.damping_force(e, np.ones(body.n_dofs), ALPHA)).max()
    nodal = e.reshape(-1, 2)
    rigid = 1.7 * np.column_stack([-nodal[:, 1], nodal[:, 0]])  # omega e3 x v of every vector
    rigid[0::2] += (0.3, -2.0)  # the translation moves the positions only
    # Round-off of eps' = t . r' and kappa' (sums of terms of size |v|): measured 2e-16 of scale.
    assert np.abs(body.assembler.damping_force(e, rigid.ravel(), ALPHA)).max() < 1e-12 * scale


@pytest.mark.parametrize("dim", [2, 3])
def test_kernels_add_into_the_global_arrays(dim):
    """Two calls into one f and data give twice one call: the kernels add (bodies can share arrays)."""
    body = cable(dim, heated=True)
    assembler, e = body.assembler, deformed(body, 7)
    f, K = assembler.internal_force_and_tangent(e)
    forces = kernels.FORCES[dim]
    pattern = assembler.pattern
    f_twice, data_twice = np.zeros(body.n_dofs), pattern.zeros()
    for _ in range(2):
        forces(True, *assembler.force_arguments(e, f_twice, data_twice))
    # Each entry sums at most two element contributions per call: adding the four in another
    # order errs by a few eps of the largest (measured 1.5e-16 of the largest entry).
    assert relative(f_twice, 2 * f) < 1e-14
    assert relative(data_twice, 2 * K.data) < 1e-14


@pytest.mark.parametrize("dim", [2, 3])
def test_collapsed_and_nan_states_are_inadmissible(dim):
    """r' = 0 or NaN at a point: the measures divide by |r'| (the forms give NaN); the first such
    point is reported, the axial rule before the bending rule of each element."""
    body = cable(dim)
    assembler = body.assembler
    message = r"^e: not an admissible state: \|r'\|\^2 = {} in element {} at quadrature point 0 "
    zeros = np.zeros(body.n_dofs)
    calls = [assembler.internal_force, assembler.internal_force_and_tangent,
             assembler.strain_energy]
    if dim == 2:
        calls += [lambda x: assembler.damping_force(x, zeros, ALPHA),
                  lambda x: assembler.damping_forces(x, zeros, ALPHA)]
    nan_in_last_node = body.e0.copy()
    nan_in_last_node[-1] = np.nan  # only the last element holds the last node
    for call in calls:
        with pytest.raises(InadmissibleStateError, match=message.format(0, 0)):
            call(zeros)
        with pytest.raises(InadmissibleStateError, match=message.format("nan", 3)):
            call(nan_in_last_node)


def test_thermal_strain_is_checked():
    assembler = cable(2).assembler
    with pytest.raises(ValueError, match=r"^theta: expected a number or an array of shape \(4, 3\)"):
        assembler.set_thermal_strain(np.zeros(4))
    with pytest.raises(ValueError, match="^theta: expected finite thermal strains"):
        assembler.set_thermal_strain(np.inf)


def test_kernels_run_as_plain_python():
    """NUMBA_DISABLE_JIT=1 runs the same functions as Python over numpy arrays."""
    script = (
        "import sys; sys.path[:0] = [{tests!r}]\n"
        "import numpy as np\n"
        "from test_kernels_cable import cable, damping_forms, deformed, relative, ALPHA\n"
        "for dim in (2, 3):\n"
        "    body = cable(dim, 'curved', 'green', 'geometric', heated=True)\n"
        "    e = deformed(body, 0)\n"
        "    (f, K), (f_forms, K_forms) = body.internal_force_and_tangent(e), body.assemble_forms(e)\n"
        "    assert max(relative(f, f_forms), relative(K, K_forms)) < 1e-12\n"
        "    if dim == 2:\n"
        "        f_d = body.assembler.damping_forces(e, e - body.e0, ALPHA)[0]\n"
        "        assert relative(f_d, damping_forms(body, e, e - body.e0)) < 1e-12\n"
        "print('ok')\n").format(tests=str(Path(__file__).parent))
    assert run_without_jit(script, timeout=120).strip() == "ok"
