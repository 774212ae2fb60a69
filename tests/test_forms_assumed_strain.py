"""The element-level definition of the shell 3423's assumed natural strains (forms/assumed_strain.py).

On a warped, skew two-element patch of 3423 elements (directors tilted off the normals) in a
random large deformation: the tying picks the covariant strains of the sampling points; the
force and tangent are the derivatives of the energy (central differences); the discrete
gradient is exact; with pointwise tying the energy, force and tangent are those of the plain
continuum kernel, whose stock forms are its definition (tests/test_kernels_continuum.py).
"""

from dataclasses import replace

import numpy as np
import pytest
from skfem import ElementVector, MeshQuad
from skfem.assembly import Dofs

from ancf_fem.elements import ElementShellANCF3423
from ancf_fem.forms import assumed_strain as ans
from ancf_fem.forms.materials import isotropic_voigt, st_venant_kirchhoff
from ancf_fem.mapping import MappingANCF, nodal_vectors, ordered_mesh
from ancf_fem.model.assembly.continuum import ContinuumAssembler
from ancf_fem.model.bodies.plate_brick import gauss_rule, product_rule
from conftest import central_differences

H, YOUNG, NU = 0.1, 3.0, 0.3
ELEMENT = ElementShellANCF3423()


def patch(rng):
    """(mapping, e0, dofs): two 3423 elements over [0, 2] x [0, 1], warped, with tilted directors."""
    mesh = ordered_mesh(MeshQuad.init_tensor(np.linspace(0, 2, 3), np.linspace(0, 1, 2)), ELEMENT)
    dofs = Dofs(mesh, ElementVector(ELEMENT, dim=3))
    p = mesh.p
    n_nodes = p.shape[1]
    position = np.vstack([p[0] + 0.2 * p[1], p[1], 0.3 * p[0] * p[1] - 0.1 * p[0] ** 2])
    position += 0.05 * rng.normal(size=position.shape)
    director = np.array([0.0, 0.0, 1.0])[:, None] + 0.15 * rng.normal(size=(3, n_nodes))
    director /= np.linalg.norm(director, axis=0)
    e0 = np.empty(dofs.N)
    e0[dofs.nodal_dofs[:3].T.ravel()] = position.T.ravel()
    e0[dofs.nodal_dofs[3:].T.ravel()] = director.T.ravel()
    return MappingANCF(mesh, ELEMENT, e0, dofs), e0, dofs


def rule(n_points=2, n_thickness=3):
    line = gauss_rule(n_points)
    return product_rule(line, line, gauss_rule(n_thickness, -H / 2, H / 2))


def term(mapping, X_W, tying=ans.shell_tying, D=None, enhanced=False):
    X, _ = X_W
    DF = np.moveaxis(mapping.DF(X), (0, 1), (2, 3))
    Q = np.moveaxis(mapping.frame(X), (0, 1), (2, 3))
    shell = ans.quadratic_strain_term(isotropic_voigt(YOUNG, NU) if D is None else D, ELEMENT,
                                      X_W, DF, Q, tying)
    if not enhanced:
        return shell
    centre = np.array([[0.5], [0.5], [0.0]])
    G = ans.membrane_enhancement(X, DF, mapping.DF(centre)[:, :, :, 0].transpose(2, 0, 1),
                                 mapping.frame(centre)[:, :, :, 0].transpose(2, 0, 1))
    return replace(shell, G=G)


def first(term):
    """The term of the first element alone."""
    return replace(term, A=term.A[:1], dx=term.dx[:1], G=term.G[:1])


def nodal(e, dofs):
    return nodal_vectors(e, dofs.element_dofs, ELEMENT.n_shape_functions)


@pytest.fixture(scope="module")
def state():
    """(mapping, e0, dofs, x0, x, e): a large rotation about z of the patch, then a perturbation
    (x the nodal vectors (t, 8, 3) of the global state e)."""
    rng = np.random.default_rng(7)
    mapping, e0, dofs = patch(rng)
    angle = 0.8
    R = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0],
                  [0, 0, 1]])
    e = (e0.reshape(-1, 3) @ R.T).ravel() + 0.08 * rng.normal(size=e0.shape)
    return mapping, e0, dofs, nodal(e0, dofs), nodal(e, dofs), e


def test_tying_takes_the_covariant_strains_of_the_sampling_points(state):
    """eps_13, eps_23 linear between edge midpoints, eps_33 bilinear from the corners, the rest
    at the point: each against the plain covariant strain evaluated at those points."""
    mapping, _, _, x0, x, _ = state
    X = np.array([[0.2, 0.7, 0.9], [0.4, 0.1, 0.8], [0.03, -0.02, 0.0]])
    identity = np.broadcast_to(np.eye(3), (x.shape[0], X.shape[1], 3, 3))

    def covariant(points):  # eps (t, q, 6) with tensor shears: A of M = I doubles them
        plain = ans.quadratic_strain_term(np.eye(6), ELEMENT, (points, np.ones(points.shape[1])),
                                          identity[:, :1].repeat(points.shape[1], 1),
                                          identity[:, :1].repeat(points.shape[1], 1),
                                          ans.pointwise_tying)
        return ans.strain(plain, x, x0) / np.array([1, 1, 1, 2, 2, 2])

    assumed = ans.quadratic_strain_term(np.eye(6), ELEMENT, (X, np.ones(3)), identity, identity)
    E = ans.strain(assumed, x, x0) / np.array([1, 1, 1, 2, 2, 2])
    at_point = covariant(X)
    for p, (xi1, xi2, z) in enumerate(X.T):
        edges = covariant(np.array([[0.5, 0.5, 0.0, 1.0], [0.0, 1.0, 0.5, 0.5], [z] * 4]))
        corners = covariant(np.array([[0, 1, 1, 0], [0, 0, 1, 1], [z] * 4], dtype=float))
        L = np.array([(1 - xi1) * (1 - xi2), xi1 * (1 - xi2), xi1 * xi2, (1 - xi1) * xi2])
        expected = at_point[:, p].copy()
        expected[:, 4] = (1 - xi2) * edges[:, 0, 4] + xi2 * edges[:, 1, 4]
        expected[:, 3] = (1 - xi1) * edges[:, 2, 3] + xi1 * edges[:, 3, 3]
        expected[:, 2] = corners[:, :, 2] @ L
        np.testing.assert_allclose(E[:, p], expected, rtol=0, atol=1e-14)
    assert np.abs(E[:, :, 3:5] - at_point[:, :, 3:5]).max() > 1e-3  # the tying changed them


def test_rigid_motions_are_strain_free(state):
    mapping, _, _, x0, _, _ = state
    rng = np.random.default_rng(3)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    R *= np.linalg.det(R)
    moved = x0 @ R.T
    moved[:, ::2] += rng.normal(size=3)  # translate the positions (functions 0, 2, 4, 6)
    np.testing.assert_allclose(ans.strain(term(mapping, rule()), moved, x0), 0.0, atol=1e-14)


@pytest.mark.parametrize("enhanced", [False, True], ids=["compatible", "enhanced"])
@pytest.mark.parametrize("tying", [ans.shell_tying, ans.pointwise_tying])
def test_force_and_tangent_are_the_derivatives_of_the_energy(state, tying, enhanced):
    """Central differences of step 1e-6 on O(1) coordinates: truncation ~1e-12 |U'''| and
    round-off ~1e-10 |U|, so 1e-7 relative to the largest entry."""
    mapping, _, _, x0, x, _ = state
    shell = term(mapping, rule(), tying, enhanced=enhanced)
    one = first(shell)
    f = ans.element_forces(shell, x, x0)[0].ravel()
    K = ans.element_tangents(shell, x, x0)[0]
    fd_force = central_differences(
        lambda flat: ans.strain_energy(one, flat.reshape(1, 8, 3), x0[:1]), x[0].ravel())
    fd_tangent = central_differences(
        lambda flat: ans.element_forces(one, flat.reshape(1, 8, 3), x0[:1]).ravel(), x[0].ravel())
    np.testing.assert_allclose(f, fd_force, rtol=0, atol=1e-7 * np.abs(f).max())
    np.testing.assert_allclose(K, fd_tangent, rtol=0, atol=1e-7 * np.abs(K).max())
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-13 * np.abs(K).max())


@pytest.mark.parametrize("enhanced", [False, True], ids=["compatible", "enhanced"])
def test_discrete_gradient_is_exact(state, enhanced):
    """U(x) - U(x_n) = f(x_n, x) . (x - x_n) to round-off; its tangent against differences."""
    mapping, _, _, x0, x, _ = state
    shell = term(mapping, rule(), enhanced=enhanced)
    rng = np.random.default_rng(11)
    previous = x + 0.1 * rng.normal(size=x.shape)
    f, K = ans.discrete_gradient(shell, previous, x, x0)
    jump = ans.strain_energy(shell, x, x0) - ans.strain_energy(shell, previous, x0)
    assert abs(jump - np.sum(f * (x - previous))) <= 1e-13 * ans.strain_energy(shell, x, x0)
    fd = central_differences(
        lambda flat: ans.discrete_gradient(first(shell), previous[:1], flat.reshape(1, 8, 3),
                                           x0[:1])[0].ravel(), x[0].ravel())
    np.testing.assert_allclose(K[0], fd, rtol=0, atol=1e-7 * np.abs(K[0]).max())


def test_the_condensed_energy_is_the_minimum_over_the_enhanced_parameters(state):
    """U = min over alpha of the uncondensed energy: equal at alpha* = -H^-1 r (to round-off),
    larger at alpha* plus any perturbation, and below the compatible energy (alpha = 0); the
    enhanced strains integrate to zero over each element (sum dx G = 0 on the symmetric Gauss
    rule: the patch test)."""
    mapping, _, _, x0, x, _ = state
    shell = term(mapping, rule(), enhanced=True)
    E = ans.strain(shell, x, x0)
    r = np.einsum("tq,tqvm,qvw,tqw->tm", shell.dx, shell.G, shell.D, E)
    alpha = -np.einsum("tmk,tk->tm", ans.condensation_inverse(shell), r)

    def uncondensed(a):
        total = E + np.einsum("tqvm,tm->tqv", shell.G, a)
        return 0.5 * np.einsum("tq,tqv,qvw,tqw->", shell.dx, total, shell.D, total)

    U = ans.strain_energy(shell, x, x0)
    assert U == pytest.approx(uncondensed(alpha), rel=1e-13)
    assert U < uncondensed(np.zeros_like(alpha)) == pytest.approx(
        ans.strain_energy(term(mapping, rule()), x, x0), rel=1e-13)
    rng = np.random.default_rng(4)
    for _ in range(5):
        assert uncondensed(alpha + 1e-3 * rng.normal(size=alpha.shape)) > U
    scale = np.einsum("tq,tqvm->tvm", shell.dx, np.abs(shell.G)).max()
    assert np.abs(np.einsum("tq,tqvm->tvm", shell.dx, shell.G)).max() <= 1e-14 * scale


def test_pointwise_tying_is_the_plain_continuum_strain(state):
    """Energy, force and tangent against the continuum kernel of the same law in the frame Q."""
    mapping, _, dofs, x0, x, e = state
    X_W = rule()
    law = st_venant_kirchhoff(YOUNG, NU, local=True)
    plain = ContinuumAssembler(dofs.element_dofs, dofs.N, mapping.nodal, mapping.lengths,
                               [(law, X_W, ELEMENT)])
    shell = term(mapping, X_W, ans.pointwise_tying, D=law.voigt)
    f, K = plain.internal_force_and_tangent(e)
    forces = np.zeros(dofs.N)
    np.add.at(forces, dofs.element_dofs.T.ravel(), ans.element_forces(shell, x, x0).ravel())
    assert ans.strain_energy(shell, x, x0) == pytest.approx(plain.strain_energy(e), rel=1e-13)
    np.testing.assert_allclose(forces, f, rtol=0, atol=1e-13 * np.abs(f).max())
    for t in range(2):
        np.testing.assert_allclose(ans.element_tangents(shell, x, x0)[t],
                                   plain.element_tangent(e, t),
                                   rtol=0, atol=1e-12 * np.abs(K).max())


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="X: expected local points"):
        ans.shell_tying(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="element: expected functions without extents"):
        from ancf_fem.elements import ElementPlateANCF3443
        ans.covariant_tables(ElementPlateANCF3443(), *ans.pointwise_tying(np.zeros((3, 1))))
