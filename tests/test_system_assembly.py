"""Bodies of one family in one kernel call: the system's forces and tangent equal the bodies' own."""

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import ElementHex1, ElementVector, MeshHex

from ancf_fem import Material, RigidBody, SolidBody, System
from ancf_fem.errors import InadmissibleStateError

from conftest import STEEL, curved, deformed, straight
import test_element_2232 as planar

HEATED = Material(E=2.1e11, nu=0.3, rho=7850.0, thermal_expansion=1.2e-5)


def chain_system():
    """Three straight links and a curved beam (the same laws and rules: one batch), a planar beam
    and a solid (their own batches), and a rigid body (evaluated on its own)."""
    system = System()
    links = [system.add(straight(n_elements=2, material=HEATED)) for _ in range(3)]
    system.add(RigidBody(2.0, np.diag([2.0, 2.5, 3.0])))
    system.add(curved(n_elements=2))
    system.add(planar.straight(n_elements=2))
    system.add(SolidBody(MeshHex.init_tensor(*[np.linspace(0.0, 0.1, 2)] * 3), STEEL,
                         element=ElementVector(ElementHex1())))
    return system, links


def state(system, seed=0):
    """Each body deformed on its own (a rigid body rotated and stretched a little)."""
    parts = []
    for body in system.bodies:
        if isinstance(body, RigidBody):
            parts.append(body.e0 + 1e-3 * np.random.default_rng(seed).standard_normal(12))
        elif isinstance(body, SolidBody):
            parts.append(body.e0 + 1e-3 * np.random.default_rng(seed).standard_normal(body.n_dofs))
        elif body.dim == 2:
            parts.append(planar.deformed(body, seed=seed))
        else:
            parts.append(deformed(body, seed=seed))
    return np.concatenate(parts)


def per_body(system, method, *states):
    """The bodies' own results, concatenated and block diagonal."""
    parts = [getattr(body, method)(*(x[system.block(body)] for x in states))
             for body in system.bodies]
    return np.concatenate([f for f, _ in parts]), sp.block_diag([K for _, K in parts])


def test_bodies_of_one_family_form_one_batch():
    """The batch key is the elastic terms (element, laws, rules), not the geometry or heating."""
    system, links = chain_system()
    assembly = system._assembly()
    assert sorted(members for members, _, _ in assembly.batches) == [[0, 1, 2, 4], [5], [6]]
    assert assembly.others == [3]  # the rigid body
    system.add(straight(n_elements=2, material=Material(E=1e9, nu=0.3, rho=1e3)))
    assert len(system._assembly().batches) == 4  # another modulus: a family of its own


@pytest.mark.parametrize("method", ["internal_force_and_tangent",
                                    "discrete_gradient_force_and_tangent"])
def test_batched_forces_and_tangents_are_the_bodies_own(method):
    """Every element is evaluated with the same arithmetic in the same order as in its body:
    the forces and tangents are equal bit for bit, also after a heating of one link."""
    system, links = chain_system()
    e, previous = state(system, 1), state(system, 2)
    states = (e,) if method == "internal_force_and_tangent" else (previous, e)
    for heat in (False, True):
        if heat:
            links[1].set_temperature_change(lambda X: 30.0 * X[0])
        f, K = getattr(system, method)(*states)
        f_bodies, K_bodies = per_body(system, method, *states)
        np.testing.assert_array_equal(f, f_bodies)
        np.testing.assert_array_equal(K.toarray(), K_bodies.toarray())
    np.testing.assert_array_equal(system.internal_force(e), np.concatenate(
        [body.internal_force(e[system.block(body)]) for body in system.bodies]))
    energy = sum(body.strain_energy(e[system.block(body)]) for body in system.bodies)
    assert system.strain_energy(e) == pytest.approx(energy, rel=1e-14)


def test_the_system_pattern_is_fixed():
    system, _ = chain_system()
    first = system.internal_force_and_tangent(state(system, 1))[1]
    second = system.internal_force_and_tangent(state(system, 2))[1]
    np.testing.assert_array_equal(first.indptr, second.indptr)
    np.testing.assert_array_equal(first.indices, second.indices)
    assert first.has_sorted_indices and second.has_sorted_indices


def test_an_inadmissible_link_is_named_in_its_batch():
    system, links = chain_system()
    e = state(system, 1)
    block = system.block(links[2])
    nodal = e[block].reshape(-1, 4, 3)
    nodal[2, 3] *= -1  # r_x3 of the last node turned over: element 1 of the third link
    e[block] = nodal.ravel()
    with pytest.raises(InadmissibleStateError, match="<= 0 in element 1 of body 2 at"):
        system.internal_force_and_tangent(e)


def test_a_body_whose_pattern_changes_is_refused():
    """A body evaluated on its own must keep the pattern of its first tangent."""
    system, _ = chain_system()
    rigid = system.bodies[3]
    e = state(system, 1)
    system.internal_force_and_tangent(e)
    rigid.internal_force_and_tangent = lambda e: (np.zeros(12), sp.identity(12, format="csr"))
    with pytest.raises(ValueError, match="^body 3: expected a tangent with the sparsity pattern"):
        system.internal_force_and_tangent(e)
