"""The fast path works from the scalar element alone; the vector bases are built on first use.

The bodies' vector bases (``ElementVector``: the values and gradients of all d n
vector functions at every point) are what limited the mesh size; the structured
assembler evaluates the scalar gradients itself, chunk by chunk of elements.
"""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from skfem import ElementHex2, ElementVector, MeshHex

from ancf_fem import Material, SolidBody
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.model import assembly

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
def small_chunks(monkeypatch):
    """Chunks of 2 elements, so that 5 elements take three chunks (one partial)."""
    monkeypatch.setattr(assembly, "CHUNK", 2)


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
def test_fast_path_builds_no_vector_basis(name, vector_basis_calls):
    """Construction, force, tangent, energy, discrete gradient, heating (and the ANCF mass) use the
    scalar element only; ``basis`` (and a beam's ``terms``) are built on first use, once."""
    build, state = BODIES[name]
    body = build()
    e, previous = state(body, seed=1), state(body, seed=2)
    body.internal_force_and_tangent(e)
    body.internal_force(e)
    body.strain_energy(e)
    body.set_temperature_change(lambda X: 20.0 + 10.0 * X[0])
    if name != "hex2":  # a solid's mass uses its vector basis
        body.mass_matrix()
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
def test_scalar_gradients_are_those_of_the_vector_basis(name, small_chunks):
    """Chunk by chunk, the gradients and weights of every term are the vector basis' bit for bit."""
    body = BODIES[name][0]()
    terms = ([(body.law, body.basis, None)] if name == "hex2" else body.terms)
    for (law, basis, frame), term in zip(terms, body.assembler.terms, strict=True):
        np.testing.assert_array_equal(term.G, vector_gradients(law, basis, frame))
        np.testing.assert_array_equal(term.dx[..., 0, 0], basis.dx)


@pytest.mark.parametrize("name", ["3243", "3243-torsion", "3333", "2232"])
def test_chunked_fast_path_reproduces_form_assembly(name, small_chunks):
    """Over several chunks, also heated and with the discrete gradient, the fast path is the
    stock form assembly of the lazily built terms; the force alone is the same bit for bit."""
    build, state = BODIES[name]
    beam = build()
    beam.set_temperature_change(lambda X: 20.0 + 10.0 * X[0])
    e, previous = state(beam, seed=1), state(beam, seed=2)
    for fast, stock in ((beam.internal_force_and_tangent(e), beam.assemble_forms(e)),
                        (beam.discrete_gradient_force_and_tangent(previous, e),
                         beam.assemble_forms(e, previous))):
        assert np.abs(fast[0] - stock[0]).max() < 1e-12 * np.abs(stock[0]).max()
        assert abs(fast[1] - stock[1]).max() < 1e-12 * abs(stock[1]).max()
    np.testing.assert_array_equal(beam.internal_force(e), beam.internal_force_and_tangent(e)[0])


def test_chunked_strain_energy_is_the_unchunked_one(monkeypatch):
    beam = curved(n_elements=5)
    e = deformed(beam)
    whole = beam.strain_energy(e)
    monkeypatch.setattr(assembly, "CHUNK", 2)
    assert beam.strain_energy(e) == pytest.approx(whole, rel=1e-14)


@pytest.mark.parametrize("name", ["3333", "hex2"])
def test_scatter_sums_element_matrices_like_coo(name, small_chunks):
    """The fixed pattern and the chunked positions sum element matrices as scipy's COO -> CSR does
    (the 3333's middle nodes and a 3D mesh: not a chain of consecutive DOFs)."""
    dofs = BODIES[name][0]().dofs.element_dofs
    n_local, n_elements = dofs.shape
    n_dofs = dofs.max() + 1
    scatter = assembly.ElementScatter(dofs, n_dofs)
    K = np.random.default_rng(0).standard_normal((n_elements, n_local, n_local))
    rows = np.repeat(dofs.T, n_local, axis=1).ravel()
    cols = np.tile(dofs.T, (1, n_local)).ravel()
    expected = coo_matrix((K.ravel(), (rows, cols)), shape=(n_dofs, n_dofs)).toarray()
    np.testing.assert_allclose(scatter.matrix(K).toarray(), expected, rtol=1e-14, atol=1e-14)
    f = K[:, 0]
    np.testing.assert_allclose(scatter.vector(f), np.bincount(dofs.T.ravel(), f.ravel()),
                               rtol=1e-14, atol=1e-14)


def test_inadmissible_state_names_the_element_of_the_mesh(small_chunks):
    """The element of a collapsed state is named by its index in the mesh, not in its chunk."""
    beam = straight(n_elements=5)
    e = beam.e0.reshape(beam.n_nodes, 4, 3).copy()
    e[4, 3] *= -1  # r_x3 of node 4 turned over: det F < 0 near it, in elements 3 and 4
    with pytest.raises(InadmissibleStateError, match="<= 0 in element 3 at"):
        beam.internal_force_and_tangent(e.ravel())


def test_solid_reference_is_the_nodal_positions():
    """e0 is X at every node (the vertices exactly), the L2 projection of X -> X to round-off."""
    body = solid()
    np.testing.assert_array_equal(body.e0[body.dofs.nodal_dofs], body.mesh.p)
    projected = body.basis.project(lambda x: x)
    assert np.abs(body.e0 - projected).max() < 1e-14
    assert isinstance(body.element.elem, ElementHex2)
