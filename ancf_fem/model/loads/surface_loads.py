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
``state_load`` with its (non-symmetric) tangent as the pressure.
"""

import numpy as np
import scipy.sparse as sp

from ...validation import positive_int, real, vector3
from ..bodies.plate_brick import Plate, gauss_rule, product_rule
from ..bodies.thin_plate import ThinPlate
from .moments import gradient_moment, moment_kind

#: Gauss points per direction of the mid-surface rules (module docstring).
SURFACE_POINTS = 5


def _plate(plate, director=False):
    """``plate`` if it is a Plate or, unless ``director`` (a load that needs r_x3), a ThinPlate."""
    kinds = (Plate,) if director else (Plate, ThinPlate)
    if not isinstance(plate, kinds):
        names = " or ".join(kind.__name__ for kind in kinds)
        raise TypeError(f"plate: expected a {names}, got {type(plate).__name__}"
                        + (" (this load acts on r_x3, which a thin plate has not)"
                           if isinstance(plate, ThinPlate) else ""))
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

    The edge is x1 = ``x1`` or x2 = ``x2`` (one of them) of the parameter
    mesh, as for :func:`edge_load`. At a point of the mid-surface on it the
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
    state_load=[(plate, load)])``.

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
    plate, m, kind = _plate(plate, director=True), vector3("m", m), moment_kind(kind)
    _, dN, ds, dofs = _edge(plate, x1, x2, n_points)
    n, size, n_elements = plate.n_dofs, dofs.shape[0], dofs.shape[1]
    rows, cols = np.repeat(dofs.T, size, axis=1).ravel(), np.tile(dofs.T, size).ravel()

    def gradients(e):  # J (t, q, 3, 3) at the edge points: J[..., i, c] = (r_xc)_i
        return np.einsum("tni,tcnq->tqic", np.asarray(e)[dofs].T.reshape(n_elements, -1, 3), dN)

    law = gradient_moment(m, kind, gradients(plate.e0))

    def load(e):
        Q_columns, jacobian = law(gradients(e))  # (t, q, 9), (t, q, 9, 9): (column, component)
        Q_columns = Q_columns.reshape(n_elements, -1, 3, 3)
        local = np.einsum("tcnq,tqci,tq->tni", dN, Q_columns, ds).reshape(n_elements, -1)
        Q = np.zeros(n)
        np.add.at(Q, dofs.T, local)
        # optimize: pairwise contractions (BLAS), 13 times faster than the one loop over all
        K = np.einsum("tcnq,tqcidj,tdkq,tq->tnikj", dN,
                      jacobian.reshape(n_elements, -1, 3, 3, 3, 3), dN, ds, optimize=True)
        return Q, sp.csr_matrix((K.reshape(n_elements, size, size).ravel(), (rows, cols)),
                                shape=(n, n))
    return load
