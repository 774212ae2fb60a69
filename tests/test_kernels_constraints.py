"""The compiled constraints (ancf_fem.kernels.constraints) against the reduced system's constraints.

Reference: :meth:`ReducedSystem.constraints` and ``constraint_hessian``, which evaluate each
constraint's own residual, Jacobian and Hessian (numpy) and reduce them by
:class:`ConstraintBlocks`. Both sum the same few products in other orders, so they agree to
round-off: 1e-14 relative to the largest magnitude involved.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.kernels.constraints import constraint_hessian, constraint_rows
from ancf_fem.model.system.nonlinear_constraints import QuadraticConstraint
from ancf_fem.model.bodies.rigid_body import RigidBody

TOL = 1e-14


def two_bodies_on_a_beam(eliminate):
    """A 3243 beam clamped at node 0 (eliminated); a rigid box pinned to its tip by a spherical
    joint (``eliminate``); a ball held at a distance from the box; the beam's middle node
    driven along x by b(t) with multipliers."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    system = System(gravity=(0.0, -9.81, 0.0))
    beam = system.add(Beam(mesh, straight_beam(mesh), RectangularSection(0.02, 0.02),
                           Material(1e7, 0.3, 1e3)))
    box = system.add(RigidBody(1.0, np.diag([0.1, 0.2, 0.25]), position=(1.0, 0.0, 0.0)))
    ball = system.add(RigidBody(0.5, 0.01 * np.eye(3), position=(1.5, 0.0, 0.0)))
    system.clamp(beam, 0)
    system.spherical((box, (0.0, 0.0, 0.0)), (beam, 2), name="tip", eliminate=eliminate)
    system.distance((ball, (0.0, 0.0, 0.0)), (box, (0.2, 0.0, 0.0)), name="string")
    system.prescribe(beam, [12], lambda t: (np.array([0.5 + 0.1 * np.sin(t)]),
                                                    np.array([0.1 * np.cos(t)]),
                                                    np.array([-0.1 * np.sin(t)])),
                     name="drive", eliminate=False)
    return system.reduce()


@pytest.fixture(params=[True, False], ids=["tip eliminated", "tip kept"])
def reduced(request):
    return two_bodies_on_a_beam(request.param)


def kernel_values(model, q, lam, t):
    """(C, C_q, Hessian term) of the compiled constraints of ``model`` at (q, lambda, t)."""
    model.at(t)
    constraints, rows, columns, _, _, hessian_positions = model.problem()[18:24]
    e = model.problem()[4:8]
    coordinates = sp.csr_matrix((e[2], e[1], e[0]), shape=(model.n_full, model.n)) @ q + e[3]
    C, J = np.zeros(model.m), np.zeros(model.constraints.n_values)
    constraint_rows(constraints, coordinates, C, J)
    H = np.zeros(model.constraints.n_hessian)
    constraint_hessian(constraints, lam, H)
    size = model.n + model.m
    values = np.zeros(model.indices.size)
    np.add.at(values, hessian_positions, H)
    hessian = sp.csr_matrix((values, model.indices, model.indptr), shape=(size, size))
    return C, sp.csr_matrix((J, (rows, columns)), shape=(model.m, model.n)), hessian[:model.n,
                                                                                   :model.n]


@pytest.mark.parametrize("t", [0.0, 0.7])
def test_kernel_equals_the_reduced_constraints_at_random_states(reduced, t):
    model, why = reduced.compiled_model()
    assert why == "" and model.m == reduced.n_constraints
    assert model.rheonomic is not None  # the drive's b(t)
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = reduced.q0 + 0.2 * rng.standard_normal(reduced.n_coordinates)
        lam = rng.standard_normal(reduced.n_constraints)
        C, C_q, H = kernel_values(model, q, lam, t)
        C_ref, C_q_ref = reduced.constraints(q, t)
        H_ref = reduced.constraint_hessian(q, lam, t)
        np.testing.assert_allclose(C, C_ref, rtol=0, atol=TOL * max(np.abs(q).max(), 1) ** 2)
        np.testing.assert_array_equal(C_q.indptr, C_q_ref.indptr)
        np.testing.assert_array_equal(C_q.indices, C_q_ref.indices)
        np.testing.assert_allclose(C_q.data, C_q_ref.data, rtol=0,
                                   atol=TOL * np.abs(C_q_ref.data).max())
        assert abs(H - H_ref).max() <= TOL * abs(H_ref).max()


def test_jacobian_pattern_is_fixed_and_equals_the_dense_product(reduced):
    """A coordinate at exactly zero keeps its entries (stored as zeros), so the iteration
    matrix keeps its pattern; the values are those of C_x T."""
    q = reduced.q0.copy()
    _, at_start = reduced.constraints(q, 0.0)
    q[:] = 0.0
    _, at_zero = reduced.constraints(q, 0.0)
    np.testing.assert_array_equal(at_start.indices, at_zero.indices)
    np.testing.assert_array_equal(at_start.indptr, at_zero.indptr)
    e = reduced.coordinates(reduced.q0, 0.0)
    rows = []
    for constraint, mask in reduced.kept_rows:
        J = np.zeros((int(mask.sum()), e.size))
        J[:, constraint.indices] = constraint.jacobian(e[constraint.indices], 0.0)[mask]
        rows.append(J)
    np.testing.assert_allclose(at_start.toarray(), np.vstack(rows) @ reduced.T.toarray(),
                               rtol=0, atol=TOL * np.abs(at_start.data).max())


def test_a_constraint_of_the_users_own_is_not_compiled():
    class Sphere(QuadraticConstraint):
        """|r|^2 = 1 as a subclass (it could redefine the residual): not trusted to be quadratic."""

    system = System(gravity=(0.0, -9.81, 0.0))
    ball = system.add(RigidBody(1.0, 0.01 * np.eye(3), position=(1.0, 0.0, 0.0)))
    H = np.zeros((1, 12, 12))
    H[0, :3, :3] = 2 * np.eye(3)
    system.add_constraint(Sphere(system.block(ball).start + np.arange(12), H, np.zeros((1, 12)),
                                 [-1.0], name="sphere"))
    model, why = system.reduce().compiled_model()
    assert model is None and "'sphere' (Sphere) has no compiled form" in why
