"""The compiled kernels work from the scalar element alone; the vector bases are built on first use.

The bodies' vector bases (``ElementVector``: the values and gradients of all d n
vector functions at every point) are what limited the mesh size; the kernels
rebuild the material gradients of the scalar functions at each point from the
reference nodal vectors, and the mass matrix and gravity come from the scalar
basis, chunk by chunk of elements.
"""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from skfem import ElementHex2, ElementVector, MeshHex

from ancf_fem import Material, SolidBody
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.kernels.pattern import Pattern

from conftest import ELEMENTS, curved, deformed, straight
import test_element_2232 as planar


#: steel that expands when heated (the thermal strains enter every term)
HEATED = Material(E=2.1e11, nu=0.3, rho=7850.0, thermal_expansion=1.2e-5)


def solid():
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 4), np.linspace(0, 0.2, 3), np.linspace(0, 0.1, 2))
    return SolidBody(mesh, HEATED)


def solid_state(body, seed=0):
    return body.e0 + 1e-3 * np.random.default_rng(seed).standard_normal(body.n_dofs)


#: name: (body builder, deformed state); every beam model with more than one term
BODIES = {
    "3243": (lambda: curved(n_elements=5, material=HEATED), deformed),
    "3243-torsion": (lambda: straight(n_elements=5, material=HEATED, torsion="saint-venant"),
                     deformed),
    "3243-svk": (lambda: straight(n_elements=5, material=HEATED, elasticity="svk",
                                  transverse="gauss"), deformed),
    "3333": (lambda: curved(n_elements=5, material=HEATED, element=ELEMENTS["3333"]), deformed),
    "2232": (lambda: planar.curved(n_elements=5, material=HEATED), planar.deformed),
    "hex2": (solid, solid_state),
}


@pytest.fixture
def vector_basis_calls(monkeypatch):
    """Counts the evaluations of vector basis functions (every vector basis build makes some)."""
    calls = []
    gbasis = ElementVector.gbasis

    def counted(self, *args, **kwargs):
        calls.append(type(self.elem).__name__)
        return gbasis(self, *args, **kwargs)

    monkeypatch.setattr(ElementVector, "gbasis", counted)
    return calls


@pytest.mark.parametrize("name", sorted(BODIES))
def test_kernels_build_no_vector_basis(name, vector_basis_calls):
    """Construction, force, tangent, energy, discrete gradient, heating, mass and gravity use the
    scalar element only; ``basis`` (and a beam's ``terms``) are built on first use, once."""
    build, state = BODIES[name]
    body = build()
    e, previous = state(body, seed=1), state(body, seed=2)
    body.internal_force_and_tangent(e)
    body.internal_force(e)
    body.strain_energy(e)
    body.set_temperature_change(lambda X: 20.0 + 10.0 * X[0])
    body.mass_matrix()
    body.gravity((0.0, -9.81, 0.0))
    body.discrete_gradient_force_and_tangent(previous, e)
    assert vector_basis_calls == []
    assert "basis" not in vars(body) and "terms" not in vars(body)
    basis = body.basis
    assert vector_basis_calls and body.basis is basis
    if name != "hex2":
        assert body.terms[0][1] is basis and len(body.terms) == len(body.rules)


def vector_gradients(law, basis, frame):
    """G (t, q, d, n_scalar) from a vector basis: vector function d i is s_i e_1, its gradient row 0
    is grad s_i (in the local frame for a local law)."""
    dim = basis.elem.dim
    G = np.stack([basis.basis[dim * i][0].grad[0] for i in range(basis.Nbfun // dim)])
    if law.local:
        G = np.einsum('ai...,na...->ni...', frame, G)
    return np.transpose(G, (2, 3, 1, 0))


@pytest.mark.parametrize("name", sorted(BODIES))
def test_kernel_gradients_are_those_of_the_vector_basis(name):
    """The material gradients and weights the kernels rebuild at each point of every term are the
    vector basis' to round-off: both invert a 2 x 2 or 3 x 3 reference Jacobian (by the adjugate
    here, by LAPACK there), a few ulps of entries of order 1 / (element size). A solid's kernel
    sums DF over its 27 Hex2 nodes, scikit-fem's map over the 8 vertices: with the cancellation
    in those sums (entries of dN up to 3 on a unit cube) the difference grows to about 60 ulps."""
    body = BODIES[name][0]()
    tolerance = 1e-13 if name == "hex2" else 1e-14
    terms = ([(body.law, body.basis, None)] if name == "hex2" else body.terms)
    assert len(terms) == len(body.assembler.terms)
    for k, (law, basis, frame) in enumerate(terms):
        G, dx = body.assembler.material_gradients(k)
        expected = vector_gradients(law, basis, frame)
        assert np.abs(G - expected).max() < tolerance * np.abs(expected).max()
        assert np.abs(dx - basis.dx).max() < tolerance * np.abs(basis.dx).max()


@pytest.mark.parametrize("name", ["3333", "hex2"])
def test_pattern_sums_element_matrices_like_coo(name):
    """The fixed pattern and its block offsets sum element matrices as scipy's COO -> CSR does
    (the 3333's middle nodes and a 3D mesh: not a chain of consecutive DOFs)."""
    dofs = BODIES[name][0]().dofs.element_dofs
    n_local, n_elements = dofs.shape
    n_dofs = dofs.max() + 1
    scatter = Pattern(dofs, n_dofs, 3)
    K = np.random.default_rng(0).standard_normal((n_elements, n_local, n_local))
    rows = np.repeat(dofs.T, n_local, axis=1).ravel()
    cols = np.tile(dofs.T, (1, n_local)).ravel()
    expected = coo_matrix((K.ravel(), (rows, cols)), shape=(n_dofs, n_dofs)).toarray()
    np.testing.assert_allclose(scatter.matrix(K).toarray(), expected, rtol=1e-14, atol=1e-14)
    f = K[:, 0]
    np.testing.assert_allclose(scatter.vector(f), np.bincount(dofs.T.ravel(), f.ravel()),
                               rtol=1e-14, atol=1e-14)


def test_pattern_refuses_components_on_scattered_dofs():
    """The block offsets need the d components of a scalar DOF on consecutive global DOFs."""
    dofs = np.arange(6)[:, None]
    with pytest.raises(ValueError, match="^element_dofs: expected a multiple of dim = 4"):
        Pattern(dofs, 6, 4)
    with pytest.raises(ValueError, match="^element_dofs: expected the components of each scalar"):
        Pattern(dofs[[0, 2, 1, 3, 4, 5]], 6, 3)


def test_inadmissible_state_names_the_element_of_the_mesh():
    """The worst point of a collapsed state is named by its element in the mesh and its point."""
    beam = straight(n_elements=5)
    e = beam.e0.reshape(beam.n_nodes, 4, 3).copy()
    e[4, 3] *= -1  # r_x3 of node 4 turned over: det F < 0 near it, in elements 3 and 4 only
    with pytest.raises(InadmissibleStateError, match="<= 0 in element [34] at quadrature point"):
        beam.internal_force_and_tangent(e.ravel())


def test_solid_reference_is_the_nodal_positions():
    """e0 is X at every node (the vertices exactly), the L2 projection of X -> X to round-off."""
    body = solid()
    np.testing.assert_array_equal(body.e0[body.dofs.nodal_dofs], body.mesh.p)
    projected = body.basis.project(lambda x: x)
    assert np.abs(body.e0 - projected).max() < 1e-14
    assert isinstance(body.element.elem, ElementHex2)
