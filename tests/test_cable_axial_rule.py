"""The cable's axial rule (``Cable(axial_rule=...)``, ``cable_quadrature("axial", axial_rule)``).

The rules' points and weights by their degree of exactness, the validation, the compiled kernels
against the stock form assembly on each rule, the stretch patch test on each rule, and the
pendulum scene's choice of 5 Gauss points.
"""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem.elements import cable_coordinates, cable_quadrature
from ancf_fem.elements.hermite_cubic import AXIAL_RULES
from ancf_fem.forms.cable import AXIAL_STRAINS
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.studies.scenes import pendulum

from test_kernels_cable import (ALPHA, MATERIAL, REFERENCES, SQUARE, damping_forms, deformed,
                                relative)

#: Each rule's degree of exactness on [0, 1] and number of points.
DEGREES = {"lobatto3": 3, "gauss3": 5, "gauss5": 9}
POINTS = {"lobatto3": 3, "gauss3": 3, "gauss5": 5}
#: Same sums in another order (and reciprocals instead of divisions), as in test_kernels_cable:
#: measured at most 4.7e-16 of the largest entry on these rules (force, tangent, energy,
#: damping force).
TOLERANCE = 1e-12


def test_the_rules_are_the_named_rules():
    assert AXIAL_RULES == ("lobatto3", "gauss3", "gauss5")
    assert set(DEGREES) == set(AXIAL_RULES)
    for rule in AXIAL_RULES:
        X, W = cable_quadrature("axial", rule)
        assert X.shape == (1, POINTS[rule]) and W.shape == (POINTS[rule],)
        assert np.all((0 <= X) & (X <= 1)) and np.all(W > 0)
    X, W = cable_quadrature("axial", "lobatto3")
    np.testing.assert_array_equal(X, [[0.0, 0.5, 1.0]])  # Simpson: the nodes and the midpoint
    np.testing.assert_allclose(W, [1 / 6, 2 / 3, 1 / 6], rtol=1e-15)
    # The default is the Lobatto rule; the rule does not change the other terms.
    for a, b in zip(cable_quadrature("axial"), cable_quadrature("axial", "lobatto3")):
        np.testing.assert_array_equal(a, b)
    for term in ("mass", "bending"):
        for rule in AXIAL_RULES:
            for a, b in zip(cable_quadrature(term, rule), cable_quadrature(term)):
                np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("rule", AXIAL_RULES)
def test_each_rule_integrates_polynomials_to_its_degree(rule):
    """x^k on [0, 1] is 1 / (k + 1): exact (measured 4.4e-16 at most) up to the degree, wrong at
    the next one (Gauss with n points: degree 2 n - 1; the errors at degree + 1 are 8.3e-3
    (Simpson), -3.6e-4 (3 Gauss points) and -1.4e-6 (5 Gauss points))."""
    X, W = cable_quadrature("axial", rule)
    degree = DEGREES[rule]
    for k in range(degree + 1):
        assert W @ X[0] ** k == pytest.approx(1 / (k + 1), rel=1e-14, abs=0)
    assert abs(W @ X[0] ** (degree + 1) - 1 / (degree + 2)) > 1e-7


def test_the_axial_rule_is_validated():
    mesh, e0 = REFERENCES["straight"](2)
    message = r"^axial_rule: expected one of 'lobatto3', 'gauss3', 'gauss5', got {}$"
    for wrong, shown in (("gauss4", "'gauss4'"), ("Gauss5", "'Gauss5'"), (5, "5"),
                         (None, "None")):
        with pytest.raises(ValueError, match=message.format(shown)):
            Cable(mesh, e0, SQUARE, MATERIAL, axial_rule=wrong)
        for term in ("mass", "axial", "bending"):
            with pytest.raises(ValueError, match=message.format(shown)):
                cable_quadrature(term, wrong)
    assert Cable(mesh, e0, SQUARE, MATERIAL).axial_rule == "lobatto3"


@pytest.mark.parametrize("rule", AXIAL_RULES)
@pytest.mark.parametrize("reference", ["straight", "curved"])
@pytest.mark.parametrize("dim", [2, 3])
def test_compiled_assembly_reproduces_the_forms_on_each_rule(dim, reference, rule):
    """The kernels take their tables from the bases: on every rule force, tangent, energy (and the
    planar damping force) are the stock form assembly's to round-off, on a heated cable (a
    thermal strain varying along the elements) at a large random state."""
    mesh, e0 = REFERENCES[reference](dim)
    for axial in AXIAL_STRAINS:
        body = Cable(mesh, e0, SQUARE, MATERIAL, axial=axial, axial_rule=rule)
        body.set_temperature_change(lambda X: 300.0 * X[0] + 100.0)
        axial_basis, bending_basis = (basis for basis, _, _ in body.form_assembler.terms)
        assert axial_basis.X.shape == (1, POINTS[rule]) and bending_basis.X.shape == (1, 3)
        assert body.assembler.axial_dx.shape == (mesh.t.shape[1], POINTS[rule])
        e = deformed(body, 11)
        f_forms, K_forms = body.assemble_forms(e)
        f, K = body.internal_force_and_tangent(e)
        assert relative(f, f_forms) < TOLERANCE
        assert relative(K, K_forms) < TOLERANCE
        U_forms = body.form_assembler.strain_energy(e)
        assert abs(body.strain_energy(e) - U_forms) < TOLERANCE * U_forms
        if dim == 2:
            edot = np.random.default_rng(12).standard_normal(body.n_dofs)
            f_d = body.assembler.damping_forces(e, edot, ALPHA)[0]
            assert relative(f_d, damping_forms(body, e, edot)) < TOLERANCE


@pytest.mark.parametrize("rule", AXIAL_RULES)
@pytest.mark.parametrize("dim", [2, 3])
def test_uniform_stretch_has_the_exact_energy_and_end_forces_on_each_rule(dim, rule):
    """Patch test: a straight cable (unequal elements, a skew direction d) stretched uniformly by
    1 + s has r' = (1 + s) d everywhere (the Hermite functions interpolate linear fields exactly),
    so every rule with weights summing to 1 gives U = EA eps^2 L / 2 and the internal force is
    -+ N d at the two end positions, zero at the interior nodes and on every gradient, with
    N = EA eps for the engineering strain eps = s and N = EA eps (1 + s) for the Green strain
    eps = ((1 + s)^2 - 1) / 2 (dU/dr' = N d)."""
    length, stretch = 1.3, 0.37
    x = length * np.array([0.0, 0.1, 0.35, 0.5, 0.9, 1.0])
    mesh = MeshLine1.init_tensor(x)
    d = np.array([1.0, 2.0, -0.5][:dim])
    d /= np.linalg.norm(d)
    origin = np.array([0.3, -0.2, 0.1][:dim])
    e0 = cable_coordinates(mesh, lambda x: (origin[:, None] + np.outer(d, x),
                                            np.outer(d, np.ones_like(x))))
    nodal = e0.reshape(-1, 2, dim).copy()
    nodal[:, 0] = origin + (1 + stretch) * (nodal[:, 0] - origin)
    nodal[:, 1] *= 1 + stretch
    e = nodal.ravel()
    EA = MATERIAL.E * SQUARE.area
    for axial, eps, force in (("engineering", stretch, EA * stretch),
                              ("green", ((1 + stretch) ** 2 - 1) / 2,
                               EA * ((1 + stretch) ** 2 - 1) / 2 * (1 + stretch))):
        body = Cable(mesh, e0, SQUARE, MATERIAL, axial=axial, axial_rule=rule)
        exact = EA * eps**2 * length / 2
        # A constant integrand times weights summing to 1: round-off (measured 8.9e-16).
        assert body.strain_energy(e) == pytest.approx(exact, rel=1e-13)
        assert body.form_assembler.strain_energy(e) == pytest.approx(exact, rel=1e-13)
        expected = np.zeros_like(nodal)
        expected[0, 0], expected[-1, 0] = -force * d, force * d
        # Sums of element contributions of size N at the interior nodes: round-off (measured
        # 4.4e-15 N at most).
        np.testing.assert_allclose(body.internal_force(e), expected.ravel(), rtol=0,
                                   atol=1e-12 * force)


def test_the_pendulum_cable_has_five_gauss_points_axially():
    assert pendulum.CABLE_AXIAL_RULE == "gauss5"
    body, _ = pendulum.build(2, "2222")
    assert body.axial_rule == "gauss5"
    (axial_basis, _, _), (bending_basis, _, _) = body.form_assembler.terms
    np.testing.assert_array_equal(axial_basis.X, cable_quadrature("axial", "gauss5")[0])
    np.testing.assert_array_equal(bending_basis.X, cable_quadrature("bending")[0])
