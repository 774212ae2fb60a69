"""Generalized moments of fully parameterized ANCF elements (Shabana (2023), sec. 6.6, Shabana (2023), eqs. 16-19).

A moment is not a free vector on a flexible body: its generalized force
follows from the spin tensor of the position-gradient matrix
J = [r_x1 r_x2 r_x3] at the point where it acts, without a polar
decomposition. With a_l the rows of J^-1 (a_l . r_xm = delta_lm),

    omega = G e' = (1/2) sum_l a_l x r_xl'                      (Shabana (2023), eqs. 17-18)

which for a rigid rotation r_xl' = w x r_xl gives exactly omega = w, for any
invertible J (sum_l a_l x (w x r_xl) = 3 w - sum_l r_xl (a_l . w) = 2 w). The
virtual work M . delta pi = M . G delta e of a moment vector M gives the
generalized moment Q = G^T M (Shabana (2023), eq. 19): on r_xl it is (1/2) M x a_l.

Q depends on the state through J^-1, so it enters the static solver as a
``state_load`` with its Jacobian, and it is not the gradient of a potential
in general (its Jacobian is not symmetric). The moment vector is either dead
(``kind="dead"``: fixed in space) or a follower (``kind="follower"``: fixed
in the section, M = Q(J) Q(J0)^T M_ref with the orthonormal section frame Q
of :func:`section_frame`, Gram-Schmidt of r_x1, r_x2, so that a rigid rotation
R turns it into R M_ref, again without a polar decomposition). They differ
once the section turns about an axis other than M: for bending in a plane
with M normal to it the two are the same vector. :func:`moment_force` and
:func:`section_frame` take a batch of points (leading axes), and
:func:`gradient_moment` holds the dead-or-follower rule once for the nodal
moment here and the plate's distributed edge moment
(:func:`~ancf_fem.model.loads.surface_loads.edge_moment`).

A cable has only the tangent r' = r_x at a point: its rotation is
delta theta = r' x delta r' / |r'|^2 (the part normal to r'; a twist about
r' does no work on a cable), so a moment M gives Q = M x r' / |r'|^2 on r'
(:func:`tangent_moment`; in 2D, M is the scalar moment about the normal of
the plane and Q = M (-r'_2, r'_1) / |r'|^2, the gradient of -M theta).
"""

import numpy as np
import scipy.sparse as sp

from ...validation import index_array, positive_int, real, vector3
from ..bodies.fully_parameterized import FullyParameterizedBody
from ..bodies.cable import Cable
from ..system.supports import node_index
from ..system.rigid_modes import skew

#: Moment vectors: fixed in space, or carried by the section.
MOMENT_KINDS = ("dead", "follower")


def spin_matrix(J):
    """G of Shabana (2023), eq. 18 at a point with the gradient matrix J (3, 3): (3, 9) on (r_x1, r_x2, r_x3).

    delta pi = G delta(r_x1, r_x2, r_x3), G = (1/2) [skew(a_1) skew(a_2) skew(a_3)].
    """
    A = np.linalg.inv(J)
    return 0.5 * np.hstack([skew(a) for a in A])


def moment_force(J, M, dM=None):
    """Q = G^T M (Shabana (2023), eq. 19) on (r_x1, r_x2, r_x3) (9,) and its Jacobian dQ / d(r_x1, r_x2, r_x3) (9, 9).

    Q_l = (1/2) M x a_l; with dA = -A dJ A (A = J^-1, column n of J is r_xn),
    dQ_l,i / d(r_xn)_m = -(1/2) A[l, m] (M x a_n)_i. A moment vector that
    depends on J (a follower) passes its derivative ``dM`` (3, 3, 3),
    dM[k, m, n] = dM_k / dJ[m, n], which adds dQ_l / dM = -(1/2) skew(a_l).
    In the plane (J 2 x 2) M is the scalar moment about z and M x a_l =
    M (-a_l2, a_l1); Q is (4,) and its Jacobian (4, 4). Batched: J (..., d, d)
    with M (..., 3) or (3,) (in the plane (...,) or a scalar) and dM
    (..., 3, 3, 3) give Q (..., d^2) and the Jacobian (..., d^2, d^2).
    """
    J = np.asarray(J, dtype=float)
    A = np.linalg.inv(J)
    if J.shape[-2:] == (2, 2):
        moments = 0.5 * np.asarray(M)[..., None, None] * A @ np.array([[0.0, 1.0], [-1.0, 0.0]])
    else:
        moments = 0.5 * np.cross(np.asarray(M)[..., None, :], A)  # row l: (1/2) M x a_l
    jacobian = -np.einsum("...lm,...ni->...linm", A, moments)
    if dM is not None:
        jacobian -= 0.5 * np.einsum("...lik,...kmn->...linm", skew(A), dM)
    size = moments.shape[-1] ** 2
    return (moments.reshape(moments.shape[:-2] + (size,)),
            jacobian.reshape(jacobian.shape[:-4] + (size, size)))


def section_frame(J):
    """Orthonormal frame Q = [t, n, t x n] of J by Gram-Schmidt of r_x1, r_x2, and dQ/dJ.

    t = r_x1 / |r_x1|, n the unit part of r_x2 normal to t. Returns Q (3, 3)
    and dQ (3, 3, 3, 3) with dQ[i, j, m, c] = dQ_ij / dJ_mc (r_x3 does not enter).
    For J = R J0 with a rotation R, Q(J) = R Q(J0). Batched: J (..., 3, 3)
    gives Q (..., 3, 3) and dQ (..., 3, 3, 3, 3).
    """
    J = np.asarray(J, dtype=float)
    eye = np.eye(3)

    def unit(v):  # v / |v| and its derivative (1 - u u^T) / |v|
        length = np.linalg.norm(v, axis=-1)[..., None]
        u = v / length
        return u, (eye - u[..., :, None] * u[..., None, :]) / length[..., None]

    a, b = J[..., :, 0], J[..., :, 1]
    t, dt_da = unit(a)
    bt = np.sum(b * t, axis=-1)[..., None, None]
    n, dn_du = unit(b - bt[..., 0] * t)  # u = b - (b . t) t
    dn_da = dn_du @ -(t[..., :, None] * b[..., None, :] + bt * eye) @ dt_da
    dn_db = dn_du @ (eye - t[..., :, None] * t[..., None, :])
    dQ = np.zeros(J.shape[:-2] + (3, 3, 3, 3))
    dQ[..., :, 0, :, 0] = dt_da
    dQ[..., :, 1, :, 0], dQ[..., :, 1, :, 1] = dn_da, dn_db
    # d(t x n) = t x dn - n x dt
    dQ[..., :, 2, :, 0] = skew(t) @ dn_da - skew(n) @ dt_da
    dQ[..., :, 2, :, 1] = skew(t) @ dn_db
    return np.stack([t, n, np.cross(t, n)], axis=-1), dQ


def moment_kind(kind):
    """``kind`` if it is one of :data:`MOMENT_KINDS`, else ValueError naming it."""
    if not isinstance(kind, str) or kind not in MOMENT_KINDS:
        raise ValueError(f"kind: expected one of {MOMENT_KINDS}, got {kind!r}")
    return kind


def gradient_moment(moment, kind, J0):
    """The generalized moment on the gradient columns at points of reference gradients ``J0``.

    Returns ``law(J) -> (Q, dQ/dJ)`` of :func:`moment_force` (batched as
    it): for ``kind="dead"`` the vector ``moment`` fixed in space; for
    ``"follower"`` its components in the section frame of J0 carried by
    the section, M(J) = Q(J) Q(J0)^T ``moment`` (:func:`section_frame`),
    with dM/dJ = dQ(J) Q(J0)^T ``moment`` passed to :func:`moment_force`.
    ``J0`` (..., 3, 3) sets the points; in the plane (J0 (..., 2, 2),
    ``moment`` the scalar about z) only ``"dead"`` exists.
    """
    if moment_kind(kind) == "dead":
        return lambda J: moment_force(J, moment)
    section = np.einsum("...ji,j->...i", section_frame(J0)[0], moment)  # Q(J0)^T M

    def law(J):
        frame, dframe = section_frame(J)
        return moment_force(J, np.einsum("...ij,...j->...i", frame, section),
                            np.einsum("...ijmn,...j->...imn", dframe, section))
    return law


def nodal_moment(beam, node, moment, kind="dead"):
    """A moment vector at a node of a fully parameterized beam, as a ``state_load``.

    Returns ``load(e) -> (Q, dQ/de)`` with Q (n_dofs,) and dQ/de a sparse
    (n_dofs, n_dofs) matrix, for :func:`~ancf_fem.solvers.static.solve_static`
    (``state_load=``). J = [r_x1 r_x2 r_x3] at the node is linear in the
    coordinates of an element that holds it, J[:, c] = sum_i x_i ds_i/dx_c
    (x_i the nodal vectors, x_c the physical coordinates), so
    Q_i = sum_c (ds_i/dx_c) Q_c with Q_c the share of Shabana (2023), eq. 19 on column c.
    For the 3243 J is the nodal [r_x1 r_x2 r_x3] (the planar 2232: [r_x1 r_x2],
    ``moment`` the scalar about z); for the 3333, whose r_x1
    comes from the element's three positions (C0 between elements), it is
    taken in the element to the left of the node (the right one at node 0).
    ``kind``: ``"dead"`` (the vector ``moment`` fixed in space) or
    ``"follower"`` (``moment`` given in the reference state and carried by
    the section frame, M = Q(J) Q(J0)^T moment, module docstring).
    """
    if not isinstance(beam, FullyParameterizedBody):
        hint = ("a cable's node takes cable.moment(node, M)" if isinstance(beam, Cable) else
                "a rigid body takes body.moment(M)" if hasattr(beam, "orientation") else
                "apply a moment to it as a couple of point forces")
        raise TypeError(f"beam: expected a fully parameterized body (a Beam, PlanarBeam, Plate or "
                        f"Brick), got a {type(beam).__name__}: {hint}")
    dim = beam.dim
    M = vector3("moment", moment) if dim == 3 else real("moment", moment)
    moment_kind(kind)
    if dim == 2:
        kind = "dead"  # a moment about z turns with no section in the plane: both kinds agree
    k = node_index(beam, node, None)
    point = beam.mesh.p[:, k]
    t, xi = beam.locate(point[0] if point.size == 1 else point)
    extents = beam.mapping.element_lengths(np.array([t]))  # (1,) a beam's length, (1, k) sides
    element = beam.scalar_element
    X = beam._local_point(xi)  # the node on the centreline or mid-surface
    # local derivatives to parameter ones: xi_k = x_k / extent_k, the physical coordinates after
    scale = np.r_[np.ravel(extents), np.ones(dim - np.size(extents))]
    D = np.array([element.shape_function(i, X, extents)[1][:, 0, 0]
                  for i in range(element.n_shape_functions)]) / scale
    dofs = beam.dofs.element_dofs[:, t]  # ordered (shape function i, component a)
    rows, cols = np.repeat(dofs, dofs.size), np.tile(dofs, dofs.size)
    n = beam.n_dofs

    def gradient_matrix(e):
        return np.asarray(e)[dofs].reshape(-1, dim).T @ D

    law = gradient_moment(M, kind, gradient_matrix(beam.e0))

    def load(e):
        Q_columns, jacobian = law(gradient_matrix(e))
        Q = np.zeros(n)
        np.add.at(Q, dofs, (D @ Q_columns.reshape(dim, dim)).ravel())
        local = np.einsum("ic,cadb,jd->iajb", D, jacobian.reshape((dim,) * 4), D)
        return Q, sp.csr_matrix((local.ravel(), (rows, cols)), shape=(n, n))
    return load


def tangent_moment(gradient_dofs, n_dofs, moment):
    """A dead moment on a cable node's tangent r' (coordinates ``gradient_dofs``), as a ``state_load``.

    ``gradient_dofs``: the 2 (planar cable, ``moment`` a scalar about the
    plane's normal) or 3 (3D cable, ``moment`` a vector) coordinates of r' at
    the node among ``n_dofs``. Returns ``load(e) -> (Q, dQ/de)`` with
    Q = M x r' / |r'|^2 and dQ/dr' = skew(M) / |r'|^2 - 2 (M x r') r'^T / |r'|^4.
    """
    gradient_dofs = index_array("gradient_dofs", gradient_dofs, positive_int("n_dofs", n_dofs))
    if gradient_dofs.shape not in ((2,), (3,)):
        raise ValueError(f"gradient_dofs: expected the 2 or 3 coordinates of r', got shape "
                         f"{gradient_dofs.shape}")
    if gradient_dofs.size == 2:
        moment = float(moment)
        cross = np.array([[0.0, -moment], [moment, 0.0]])  # M e_3 x (.) in the plane
    else:
        cross = skew(vector3("moment", moment))
    rows, cols = np.repeat(gradient_dofs, gradient_dofs.size), np.tile(gradient_dofs,
                                                                        gradient_dofs.size)

    def load(e):
        t = np.asarray(e)[gradient_dofs]
        squared = t @ t
        Q_local = cross @ t / squared
        jacobian = cross / squared - 2 * np.outer(Q_local, t) / squared
        Q = np.zeros(n_dofs)
        Q[gradient_dofs] = Q_local
        return Q, sp.csr_matrix((jacobian.ravel(), (rows, cols)), shape=(n_dofs, n_dofs))
    return load
