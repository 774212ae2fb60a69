"""Loads on a plate's mid-surface and edges: follower pressure (with its tangent), dead tractions,
edge moments.

The mid-surface of a :class:`~ancf_fem.model.bodies.plate_brick.Plate` is
r(x1, x2) = S(x1, x2, 0) e over the parameter mesh. A pressure p is a
follower load: it acts along the current normal on the current area,

    t da = p (r_x1 x r_x2) dx1 dx2,     Q(e) = int p S^T (r_x1 x r_x2) dx1 dx2,

positive towards the side of r_x3 (the normal of the parameterization,
r_x1 x r_x2). Q depends on the state, so it is a ``state_load``
``load(e) -> (Q, dQ/de)`` for :func:`~ancf_fem.solvers.static.solve_static`,
with d(a x b) = a x db - b x da:

    dQ/de = int p S^T (skew(r_x1) dr_x2/de - skew(r_x2) dr_x1/de) dx1 dx2,

not symmetric in general (a follower load has no potential unless the
boundary is held). A dead traction t per reference area and a dead load q
per reference length of an edge are constant generalized forces
int S^T t dA0 and int S^T q ds0, with dA0 = |R_x1 x R_x2| dx1 dx2 and
ds0 = |R_xk| dxk of the reference mid-surface R. Each is integrated with a
tensor Gauss rule on the mid-surface; the defaults (5 points per direction)
integrate the pressure exactly on a flat element (S cubic times a product
of two quadratic-by-cubic derivatives: degree 9 per direction), the dead
loads exactly on flat elements (degree 3). A moment m per reference length
of an edge (:func:`edge_moment`) does the work int m . delta pi ds0 with the
rotation delta pi of the gradient matrix at each point of the edge
(Shabana (2023), eqs. 17-19), dead or carried by the section; it is a
``state_load`` with its (non-symmetric) tangent as the pressure. On a
:class:`~ancf_fem.model.bodies.thin_plate.ThinPlate` (3433, no r_x3) the
gradient matrix is J_def = [r_x1 r_x2 n] of eq. 14 (:func:`unit_normal_column`,
:func:`tangent_plane_moment`); :func:`node_moment` is its nodal moment.
"""

import numpy as np
import scipy.sparse as sp

from ...validation import positive_int, real, vector3
from ..bodies.plate_brick import Plate, gauss_rule, product_rule
from ..bodies.thin_plate import ThinPlate
from ..system.rigid_modes import skew
from ..system.supports import node_index
from .moments import gradient_moment, moment_kind

#: Gauss points per direction of the mid-surface rules (module docstring).
SURFACE_POINTS = 5


def _plate(plate):
    """``plate`` if it is a Plate or a ThinPlate, else TypeError naming it."""
    if not isinstance(plate, (Plate, ThinPlate)):
        raise TypeError(f"plate: expected a Plate or ThinPlate, got {type(plate).__name__}")
    return plate


def _mid_surface(plate, rule, elements=None):
    """Values N (t, n, q), derivatives dN (t, k, n, q) of the scalar functions with respect to
    (x1, x2) and, for a Plate, x3 (k = 3) on the mid-surface points of ``rule`` ((2, q) local
    points, weights (q,)), the parameter weights a b w (t, q), and the elements' DOFs
    (n_local, t): the body's ``mid_surface_functions``."""
    elements = np.arange(plate.mesh.t.shape[1]) if elements is None else elements
    X, W = rule
    N, dN = plate.mid_surface_functions(X, elements)
    weights = np.prod(plate.element_extents(elements), axis=1)[:, None] * W[None]
    return N, dN, weights, plate.dofs.element_dofs[:, elements]


def _tangents(e, dofs, dN):
    """r_x1, r_x2 (t, 3, q) at the points from the element coordinates."""
    nodal = np.asarray(e)[dofs].T.reshape(dofs.shape[1], -1, 3)  # (t, n, 3)
    return np.einsum("tni,tnq->tiq", nodal, dN[:, 0]), np.einsum("tni,tnq->tiq", nodal, dN[:, 1])


def pressure(plate, p, n_points=SURFACE_POINTS):
    """The follower pressure ``p`` on the mid-surface as a ``state_load`` (module docstring)."""
    plate, p = _plate(plate), real("p", p)
    N, dN, weights, dofs = _mid_surface(plate, product_rule(*[gauss_rule(positive_int(
        "n_points", n_points))] * 2))
    n, size = plate.n_dofs, dofs.shape[0]
    rows, cols = np.repeat(dofs.T, size, axis=1).ravel(), np.tile(dofs.T, size).ravel()

    def load(e):
        r1, r2 = _tangents(e, dofs, dN)
        normal = np.cross(r1, r2, axis=1)  # (t, 3, q)
        local = np.einsum("tnq,tiq,tq->tni", N, normal, p * weights).reshape(len(weights), -1)
        Q = np.zeros(n)
        np.add.at(Q, dofs.T, local)
        # d(r1 x r2) = skew(r1) dr2 - skew(r2) dr1 with dr_k = sum_j dN_j,k de_j
        K = (np.einsum("tnq,tijq,tmq,tq->tnimj", N, skew_field(r1), dN[:, 1], p * weights)
             - np.einsum("tnq,tijq,tmq,tq->tnimj", N, skew_field(r2), dN[:, 0], p * weights))
        return Q, sp.csr_matrix((K.reshape(len(weights), size, size).ravel(), (rows, cols)),
                                shape=(n, n))
    return load


def skew_field(a):
    """skew(a) (t, 3, 3, q) of vectors a (t, 3, q): skew(a) b = a x b."""
    S = np.zeros((a.shape[0], 3, 3, a.shape[2]))
    S[:, 0, 1], S[:, 0, 2], S[:, 1, 2] = -a[:, 2], a[:, 1], -a[:, 0]
    S[:, 1, 0], S[:, 2, 0], S[:, 2, 1] = a[:, 2], -a[:, 1], a[:, 0]
    return S


def surface_traction(plate, traction, n_points=SURFACE_POINTS):
    """Generalized force int S^T t dA0 of a dead traction ``t`` per reference mid-surface area."""
    plate, t = _plate(plate), vector3("traction", traction)
    N, dN, weights, dofs = _mid_surface(plate, product_rule(*[gauss_rule(positive_int(
        "n_points", n_points))] * 2))
    R1, R2 = _tangents(plate.e0, dofs, dN)
    area = np.linalg.norm(np.cross(R1, R2, axis=1), axis=1) * weights  # dA0 (t, q)
    Q = np.zeros(plate.n_dofs)
    np.add.at(Q, dofs.T, np.einsum("tnq,i,tq->tni", N, t, area).reshape(len(area), -1))
    return Q


def _edge(plate, x1, x2, n_points):
    """The boundary edge x1 = ``x1`` or x2 = ``x2`` (one of them) of the parameter mesh under
    ``n_points`` Gauss points per element side: N (t, n, q) and dN (t, 3, n, q) of
    :func:`_mid_surface` at the points, ds0 = |R_xk| dx_k times the weights (t, q) and the DOFs
    (n_local, t) of its elements."""
    if (x1 is None) == (x2 is None):
        raise TypeError(f"x1, x2: expected exactly one edge coordinate, got x1={x1!r}, x2={x2!r}")
    axis, value = (0, real("x1", x1)) if x1 is not None else (1, real("x2", x2))
    name, low, extents = ("x1", "x2")[axis], plate.mesh.p[:, plate.mesh.t[0]], plate.element_extents()
    starts, ends = np.isclose(low[axis], value), np.isclose(low[axis] + extents[:, axis], value)
    if starts.any() == ends.any():
        raise ValueError(f"{name}: expected the coordinate of a boundary edge of the mesh, got "
                         f"{value!r}, " + ("a line between elements" if starts.any() else
                                           "no edge"))
    elements = np.flatnonzero(starts | ends)
    along, weights = gauss_rule(positive_int("n_points", n_points))
    X = np.empty((2, along.size))
    X[axis], X[1 - axis] = 0.0 if starts.any() else 1.0, along
    N, dN, _, dofs = _mid_surface(plate, (X, weights), elements)
    tangent = _tangents(plate.e0, dofs, dN)[1 - axis]  # R_xk along the edge, (t, 3, q)
    ds = np.linalg.norm(tangent, axis=1) * extents[elements, 1 - axis, None] * weights
    return N, dN, ds, dofs


def edge_load(plate, q, x1=None, x2=None, n_points=SURFACE_POINTS):
    """Generalized force int S^T q ds0 of a dead load ``q`` per reference length along the
    boundary edge x1 = ``x1`` or x2 = ``x2`` of the parameter mesh (one of them)."""
    plate, q = _plate(plate), vector3("q", q)
    N, _, ds, dofs = _edge(plate, x1, x2, n_points)
    Q = np.zeros(plate.n_dofs)
    np.add.at(Q, dofs.T, np.einsum("tnq,i,tq->tni", N, q, ds).reshape(ds.shape[0], -1))
    return Q


def edge_moment(plate, m, x1=None, x2=None, kind="dead", n_points=SURFACE_POINTS):
    """A moment ``m`` (3,) per reference length along a boundary edge, as a ``state_load``.

    ``plate`` a Plate (3443) or a ThinPlate (3433). The edge is x1 = ``x1``
    or x2 = ``x2`` (one of them) of the parameter mesh, as for
    :func:`edge_load`. At a point of the mid-surface on it the Plate's
    gradient matrix J = [r_x1 r_x2 r_x3] (r_x3 the interpolated director)
    is linear in the coordinates, J[:, c] = sum_k (dS_k / dx_c) e_k, and
    the rotation of the point is delta pi = G(J) delta(r_x1, r_x2, r_x3)
    (Shabana (2023), eqs. 17-18). The virtual work int m . delta pi ds0
    gives the generalized moment (Shabana (2023), eq. 19, per unit length)

        Q = int sum_c (dS / dx_c)^T Q_c(J) ds0,   Q_c = (1/2) m x a_c,

    a_c the rows of J^-1, with Q_c and its Jacobian those of
    :func:`~ancf_fem.model.loads.moments.moment_force` (the nodal moment's),
    ds0 = |R_xk| dx_k on the reference edge (int m ds0 = b m on an edge of
    reference length b: m is per reference length). A rigid rotation rate omega
    of the whole plate does the work int m . omega ds0 in any state (G(J)
    maps omega x J to omega for every regular J). ``kind``: ``"dead"`` (``m``
    fixed in space) or ``"follower"`` (``m`` given in the reference state,
    its components fixed in the section frame T of each point,
    m(J) = T(J) T(J0)^T m, T the Gram-Schmidt frame of r_x1, r_x2, as for
    :func:`~ancf_fem.model.loads.moments.nodal_moment`; both through
    :func:`~ancf_fem.model.loads.moments.gradient_moment`). The two are the
    same load while every point of the edge turns about m (cylindrical
    bending about m's axis), and differ once it turns about another axis.
    Returns ``load(e) -> (Q, dQ/de)`` (dQ/de sparse, not symmetric: no
    potential in general), for ``solve_static(system,
    state_load=[(plate, load)])``. On a ThinPlate J is J_def = [r_x1 r_x2 n]
    (Shabana (2023), eq. 14), n the unit normal, whose variation
    dn/d(r_x1, r_x2) carries the moment's share on the third column to the
    tangents (:func:`tangent_plane_moment`); the same rigid-rotation
    identity holds. On an n x 1 strip this line moment curls the 3433's
    end section (it acts on r_x1 along the edge, which the 3433 also
    interpolates from the edge nodes' r_x2), more the finer the elements
    along the strip; moments lumped on the edge nodes (:func:`node_moment`)
    do not (the strip's roll-up uses them,
    :func:`~ancf_fem.studies.plate_strip.end_moments`).

    Against nodal moments lumped on the edge's nodes (the hat-function
    shares of b m at each node, ``plate.moment``): both do the same work on
    cylindrical motions of a cylindrical state, but this load acts on
    r_x1 along the edge, which the 3443 interpolates from the neighbouring
    nodes' r_x2 too (it is not conforming), the lumped one on the nodal
    r_x1 alone, so the two differ on the other motions (on the 4 x 1 strip
    rolled up: 2.4e-5 L at the tip, tests/test_edge_moment.py).

    ``n_points`` Gauss points per element side, default 5 (the rule of the
    other loads here): on an undistorted flat element J0 is constant along
    the edge and the derivatives dS / dx_c there are at most cubic along it
    (r_x1's functions cubic, r_x2's quadratic, r_x3's linear), so at the
    reference state the force (degree 3) is exact from 2 points and the
    tangent (degree 6), hence the small-moment (linear) response, from 4.
    In a deformed state J^-1 makes the integrand rational, smooth while J
    is regular, and Gauss converges exponentially: on a state with 5 %
    random perturbations of every coordinate Q changes by 1.7e-4 (dead) and
    7.9e-4 (follower) of its largest entry from 4 points to 12, by 1.3e-5
    and 5.1e-5 from 5. The fifth point costs little: only the edge's
    elements are integrated (measured 4 ms per evaluation with the
    tangent on a 32-element edge, against 0.4 s for the internal force and
    tangent of the 32 x 32 plate).
    """
    plate, m, kind = _plate(plate), vector3("m", m), moment_kind(kind)
    _, dN, ds, dofs = _edge(plate, x1, x2, n_points)
    n, size, n_elements = plate.n_dofs, dofs.shape[0], dofs.shape[1]
    columns = dN.shape[1]  # the gradients: r_x1, r_x2 and, on a Plate, r_x3
    rows, cols = np.repeat(dofs.T, size, axis=1).ravel(), np.tile(dofs.T, size).ravel()

    def gradients(e):  # (t, q, 3, columns) at the edge points: [..., i, c] = (r_xc)_i
        return np.einsum("tni,tcnq->tqic", np.asarray(e)[dofs].T.reshape(n_elements, -1, 3), dN)

    law = (gradient_moment if columns == 3 else tangent_plane_moment)(m, kind,
                                                                      gradients(plate.e0))

    def load(e):
        # (t, q, 3 c) and (t, q, 3 c, 3 c), ordered (column, component)
        Q_columns, jacobian = law(gradients(e))
        Q_columns = Q_columns.reshape(n_elements, -1, columns, 3)
        local = np.einsum("tcnq,tqci,tq->tni", dN, Q_columns, ds).reshape(n_elements, -1)
        Q = np.zeros(n)
        np.add.at(Q, dofs.T, local)
        # optimize: pairwise contractions (BLAS), 13 times faster than the one loop over all
        K = np.einsum("tcnq,tqcidj,tdkq,tq->tnikj", dN,
                      jacobian.reshape(n_elements, -1, columns, 3, columns, 3), dN, ds,
                      optimize=True)
        return Q, sp.csr_matrix((K.reshape(n_elements, size, size).ravel(), (rows, cols)),
                                shape=(n, n))
    return load


def unit_normal_column(tangents):
    """J_def = [r_x1, r_x2, n] of the thin plate (Shabana (2023), eq. 14), dn/d(r_x1, r_x2) and
    the second derivatives of n.

    ``tangents`` (..., 3, 2) the columns r_x1, r_x2; n = c / |c| with
    c = r_x1 x r_x2, so dn = P dc / |c| (P = I - n n^T) and
    dc = C d(r_x1, r_x2), C = [-skew(r_x2), skew(r_x1)]. Returns J_def
    (..., 3, 3), D = dn / d(r_x1, r_x2) = P C / |c| (..., 3, 6), ordered
    (column, component) as :func:`~ancf_fem.model.loads.moments.moment_force`'s
    coordinates, and ``hessian(y)`` (y (..., 3)): the Hessian (..., 6, 6)
    of y . n at fixed y. In c it is -((n . y) P / |c| + n g^T + g n^T) / |c|
    with g = P y / |c| (its gradient), pulled back through C, plus the
    second derivative of c itself, d^2 (g . c) / dr_x1 dr_x2 = -skew(g).
    """
    a, b = tangents[..., :, 0], tangents[..., :, 1]
    c = np.cross(a, b)
    length = np.linalg.norm(c, axis=-1)[..., None]
    normal = c / length
    projector = np.eye(3) - normal[..., :, None] * normal[..., None, :]
    C = np.concatenate([-skew(b), skew(a)], axis=-1)  # dc / d(r_x1, r_x2), (..., 3, 6)

    def hessian(y):
        g = np.einsum("...ij,...j->...i", projector, y) / length
        in_c = -(np.sum(normal * y, axis=-1)[..., None, None] * projector / length[..., None]
                 + normal[..., :, None] * g[..., None, :]
                 + g[..., :, None] * normal[..., None, :]) / length[..., None]
        H = np.swapaxes(C, -1, -2) @ in_c @ C
        H[..., :3, 3:] -= skew(g)
        H[..., 3:, :3] += skew(g)
        return H
    return (np.concatenate([tangents, normal[..., :, None]], axis=-1),
            projector @ C / length[..., None], hessian)


def tangent_plane_moment(moment, kind, tangents0):
    """The generalized moment on (r_x1, r_x2) at thin-plate points: J_def, Shabana (2023), eq. 14.

    The 3433 has no r_x3: its third column of J is the unit normal n of
    :func:`unit_normal_column`, a function of r_x1 and r_x2. Eqs. 17-19
    with J_def give the rotation delta pi = G(J_def) delta(r_x1, r_x2, n)
    with delta n = D delta(r_x1, r_x2); n turns with the surface
    (n(R r_x1, R r_x2) = R n), so G(J_def) still maps every rigid rate
    omega x J_def to omega and the work of the moment on a rigid rotation
    is exact in any state, as on the 3443. (Holding n fixed instead would
    drop the tilt of the normal: a moment about a tangent would act only
    through a_1 x delta r_x1 + a_2 x delta r_x2, with half its work.) The
    moment on the three columns, (Q_12, Q_n) =
    :func:`~ancf_fem.model.loads.moments.gradient_moment`'s at J_def
    (``kind`` dead or follower, whose section frame is that of r_x1, r_x2
    alone), becomes Q = Q_12 + D^T Q_n on (r_x1, r_x2), and its Jacobian

        dQ/d(r_x1, r_x2) = K_11 + K_1n D + D^T K_n1 + D^T K_nn D + H(Q_n),

    K the 9 x 9 Jacobian on the columns, H the ``hessian`` of
    :func:`unit_normal_column`. ``tangents0`` (..., 3, 2) the reference
    tangents at the points. Returns ``law(tangents) -> (Q (..., 6),
    dQ (..., 6, 6))``.
    """
    law = gradient_moment(moment, kind, unit_normal_column(tangents0)[0])

    def reduced(tangents):
        J, D, hessian = unit_normal_column(tangents)
        Q, K = law(J)  # (..., 9), (..., 9, 9) on (r_x1, r_x2, n)
        y, DT = Q[..., 6:], np.swapaxes(D, -1, -2)
        return (Q[..., :6] + np.einsum("...ij,...j->...i", DT, y),
                K[..., :6, :6] + K[..., :6, 6:] @ D + DT @ K[..., 6:, :6]
                + DT @ K[..., 6:, 6:] @ D + hessian(y))
    return reduced


def node_moment(plate, node, moment, kind="dead"):
    """A moment vector ``moment`` (3,) at a node of a thin plate ``plate``, as a ``state_load``.

    The thin plate's counterpart of ``plate.moment`` on a fully
    parameterized body (:func:`~ancf_fem.model.loads.moments.nodal_moment`):
    the nodal r_x1, r_x2 are coordinates, so J_def = [r_x1 r_x2 n]
    (Shabana (2023), eq. 14) at the node acts on them alone, through
    :func:`tangent_plane_moment` (``kind`` dead or follower). Moments lumped
    on the nodes of an edge do not touch the neighbouring nodes, where the
    distributed :func:`edge_moment` acts on r_x1 along the edge, which the
    3433 interpolates from the edge nodes' r_x2 too: under a uniform line
    moment on an n x 1 strip that curls the end section (measured: r_x2
    tilts by 2.7e-3 at 0.05 of the roll-up moment on 16 elements, linearly
    in the moment) more the finer the elements along it. Returns
    ``load(e) -> (Q, dQ/de)``.
    """
    if not isinstance(plate, ThinPlate):
        raise TypeError(f"plate: expected a ThinPlate (a Plate takes plate.moment(node, M)), got "
                        f"{type(plate).__name__}")
    moment, k = vector3("moment", moment), node_index(plate, node)
    dofs = plate.dofs.nodal_dofs[3:9, k]  # r_x1, r_x2 of the node

    def tangents(e):
        return np.asarray(e)[dofs].reshape(2, 3).T

    law = tangent_plane_moment(moment, kind, tangents(plate.e0))
    n = plate.n_dofs
    rows, cols = np.repeat(dofs, dofs.size), np.tile(dofs, dofs.size)

    def load(e):
        Q_local, K_local = law(tangents(e))
        Q = np.zeros(n)
        Q[dofs] = Q_local
        return Q, sp.csr_matrix((K_local.ravel(), (rows, cols)), shape=(n, n))
    return load
