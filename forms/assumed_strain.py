"""Assumed natural strains of the ANCF shell 3423: the element-level definition of the remedy.

The shell's position field r = sum_k s_k x_k (:class:`~ancf_fem.elements.ElementShellANCF3423`,
local coordinates X = (xi1, xi2, x3)) has the covariant Green-Lagrange strains

    eps_ij = (g_i . g_j - G_i . G_j) / 2,    g_i = dr/dX_i,  G_i = dR/dX_i,

the strain of F = J DF^-1 seen through the reference Jacobian DF = [G_1,
G_2, G_3] (E = DF^-T eps DF^-1). Bilinear in the plane, its transverse shear
strains and its thickness strain lock: a pure bending of the element gives
eps_13, eps_23 that vary along the element (transverse shear locking), and
between nodal directors at an angle the bilinear director is shorter than
they are (curvature-thickness locking). Their assumed natural strains take
them from sampling points where they are free of these errors, at the
point's own thickness coordinate x3:

    eps_13(xi1, xi2) = (1 - xi2) eps_13(1/2, 0) + xi2 eps_13(1/2, 1),
    eps_23(xi1, xi2) = (1 - xi1) eps_23(0, 1/2) + xi1 eps_23(1, 1/2),
    eps_33(xi1, xi2) = sum_k L_k(xi1, xi2) eps_33(corner k),

the edge midpoints of Dvorkin and Bathe, Eng. Comput. 1 (1984) 77-88 (the
MITC4 shell), and the corners of Betsch and Stein, Commun. Numer. Methods
Eng. 11 (1995) 899-909 (Bischoff and Ramm, Int. J. Numer. Methods Eng. 40
(1997) 4427-4449); eps_11, eps_22, eps_12 stay those of the point. The
remedy is not pointwise: the strain at a point depends on the field at
other points of its element, so it is defined here element by element
(scikit-fem's forms see one point at a time), and the compiled kernel
:mod:`ancf_fem.kernels.assumed_strain` is tested against this module.

Every assumed component is a linear combination sum_s T[q, v, s] eps_v(s) of
covariant strains at sampling points s, so the assumed strain is quadratic
in the nodal vectors, with tables of the rule alone,

    eps_v(q) = 1/2 sum_kl P[q, v, k, l] (x_k . x_l - x0_k . x0_l),
    P[q, v] = sum_s T[q, v, s] (dN_i(s) (x) dN_j(s) + dN_j(s) (x) dN_i(s)) / 2,

v = (i, j) in the Voigt order 11, 22, 33, 23, 13, 12 and dN_i(s) (n,) the
local derivatives of the n functions at s. The strain in the orthonormal
frame Q of the reference (:func:`~ancf_fem.kernels.geometry.frame`, 3 the
normal of the element) is E = M^T eps M, M = DF^-1 Q, in Voigt form E = A
eps with engineering shears (:func:`strain_transformation`). With :func:`pointwise_tying`
(every component at its own point) it is the plain continuum strain of
:mod:`ancf_fem.forms.elasticity` (tested).

A bilinear element also locks in in-plane bending (its in-plane shear
strain cannot vanish when its edges bend). Enhanced assumed strains relieve
it: E + G alpha, with the four membrane modes of :func:`membrane_enhancement`
and parameters alpha of the element that make the energy stationary,

    U(x) = min over alpha of sum_q dx_q (E_q + G_q alpha).D_q (E_q + G_q alpha) / 2,
    alpha = -H^-1 sum_q dx_q G_q^T D_q E_q,   H = sum_q dx_q G_q^T D_q G_q,

linear laws D_q (Voigt) at the points and dx_q their reference volumes.
With D and G independent of the state, alpha is linear in the strains, so U
is a quadratic form of the strains of the element's points (condensed once,
not iterated), the force is sum_q dx B^T D (E + G alpha) and the tangent
gets -C^T H^-1 C, C = sum_q dx G^T D B. Without enhancement (m = 0) U is
sum_q dx E.D E / 2. In both cases U is a quadratic form of strains that are
quadratic in the coordinates, so the discrete gradient of Simo and Tarnow,
Z. angew. Math. Phys. 43 (1992) 757-792, is exact (:func:`discrete_gradient`).
"""

from dataclasses import dataclass

import numpy as np

#: Covariant index pairs (i, j) of the Voigt components 11, 22, 33, 23, 13, 12.
VOIGT = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))
#: The corners (xi1, xi2) of the element in node order A, B, C, D.
CORNERS = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))


def _points(X):
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[0] != 3:
        raise ValueError(f"X: expected local points (xi1, xi2, x3) of shape (3, q), got shape "
                         f"{X.shape}")
    return X


def pointwise_tying(X):
    """(points X, T (q, 6, q)): every component at its own point (the plain continuum strain)."""
    X = _points(X)
    q = X.shape[1]
    T = np.zeros((q, 6, q))
    T[np.arange(q), :, np.arange(q)] = 1.0
    return X, T


def shell_tying(X):
    """(points (3, s), T (q, 6, s)): the assumed natural strains of the shell 3423 at the points X.

    ``X`` (3, q) the rule's local points (xi1, xi2, x3). The sampling points
    are the rule's points (eps_11, eps_22, eps_12), and at each distinct x3
    of the rule the four edge midpoints (eps_13 from (1/2, 0), (1/2, 1),
    eps_23 from (0, 1/2), (1, 1/2)) and the four corners (eps_33): module
    docstring.
    """
    X = _points(X)
    q = X.shape[1]
    levels = np.unique(X[2])
    edges = ((0.5, 0.0), (0.5, 1.0), (0.0, 0.5), (1.0, 0.5))
    extra = [(xi1, xi2, z) for z in levels for xi1, xi2 in edges + CORNERS]
    points = np.hstack([X, np.array(extra).T])
    index = {point: q + s for s, point in enumerate(extra)}
    T = np.zeros((q, 6, points.shape[1]))
    for p, (xi1, xi2, z) in enumerate(X.T):
        for v in (0, 1, 5):  # 11, 22, 12 at the point
            T[p, v, p] = 1.0
        T[p, 4, index[0.5, 0.0, z]], T[p, 4, index[0.5, 1.0, z]] = 1.0 - xi2, xi2
        T[p, 3, index[0.0, 0.5, z]], T[p, 3, index[1.0, 0.5, z]] = 1.0 - xi1, xi1
        for (c1, c2) in CORNERS:  # the bilinear function of the corner
            weight = (xi1 if c1 else 1.0 - xi1) * (xi2 if c2 else 1.0 - xi2)
            T[p, 2, index[c1, c2, z]] = weight
    return points, T


def covariant_tables(element, points, T):
    """P (q, 6, n, n) of the assumed strain sum_s T[q, v, s] eps_v(s) (module docstring).

    ``element`` a scalar element whose functions carry no extent
    (``size_powers`` zero: the tables serve every element), ``points`` (3,
    s) the sampling points, ``T`` (q, 6, s).
    """
    if np.any(np.asarray(element.size_powers)):
        raise ValueError(f"element: expected functions without extents (the tables are shared "
                         f"by all elements), the {element.name} scales some by its sizes")
    n = element.n_shape_functions
    unit = np.ones((1, element.dim))
    dN = np.stack([element.shape_function(k, points, unit)[1][:, 0] for k in range(n)],
                  axis=-1)  # (3, s, n)
    P = np.zeros(T.shape[:2] + (n, n))
    for v, (i, j) in enumerate(VOIGT):
        outer = np.einsum("sk,sl->skl", dN[i], dN[j])
        P[:, v] = np.einsum("qs,skl->qkl", T[:, v], 0.5 * (outer + np.swapaxes(outer, 1, 2)))
    return P


def strain_transformation(M):
    """A (..., 6, 6) with E = A eps: E_ab = sum_ij M_ia M_jb eps_ij in Voigt form (engineering shears).

    ``M`` (..., 3, 3) = DF^-1 Q maps covariant strains to the frame Q.
    """
    M = np.asarray(M, dtype=float)
    A = np.empty(M.shape[:-2] + (6, 6))
    for w, (a, b) in enumerate(VOIGT):
        for v, (i, j) in enumerate(VOIGT):
            value = M[..., i, a] * M[..., j, b]
            if i != j:  # eps_ij and eps_ji
                value = value + M[..., j, a] * M[..., i, b]
            A[..., w, v] = value if a == b else 2.0 * value
    return A


@dataclass
class QuadraticStrainTerm:
    """Linear laws on the points of a strain quadratic in the nodal vectors (module docstring).

    ``D`` (q, 6, 6) the law at each point (Voigt, engineering shears: the
    points of several rules, each with its law, make one term), ``P`` (q, 6,
    n, n) the covariant tables (:func:`covariant_tables`), ``A`` (t, q, 6, 6)
    the transformations to the elements' frames (:func:`strain_transformation`),
    ``dx`` (t, q) the reference volumes of the points, ``G`` (t, q, 6, m) the
    enhanced strains of m parameters per element (:func:`membrane_enhancement`;
    m = 0: none), condensed element by element (:func:`condensation_inverse`).
    """

    D: np.ndarray
    P: np.ndarray
    A: np.ndarray
    dx: np.ndarray
    G: np.ndarray


def merged(terms):
    """One :class:`QuadraticStrainTerm` of the points of ``terms`` (same elements and functions).

    Each term's enhanced strains on its own points, padded with zero
    parameters to the largest m; the condensation then acts on the points
    of all terms together (the element's energy is one).
    """
    m = max(term.G.shape[-1] for term in terms)
    G = [np.concatenate([term.G, np.zeros(term.G.shape[:3] + (m - term.G.shape[-1],))], -1)
         for term in terms]
    return QuadraticStrainTerm(np.concatenate([term.D for term in terms]),
                               np.concatenate([term.P for term in terms]),
                               np.concatenate([term.A for term in terms], axis=1),
                               np.concatenate([term.dx for term in terms], axis=1),
                               np.concatenate(G, axis=1))


def membrane_enhancement(X, DF, DF_centre, Q_centre):
    """G (t, q, 6, 4): the four enhanced membrane strains at the points X (3, q) of each element.

    The enhanced covariant strains in the centred coordinates s = 2 xi1 - 1,
    r = 2 xi2 - 1 are eps_11 = s alpha_1, eps_22 = r alpha_2, 2 eps_12 = s
    alpha_3 + r alpha_4 (the incompatible in-plane modes of Wilson, Taylor et
    al. as enhanced strains: Simo and Rifai, Int. J. Numer. Methods Eng. 29
    (1990) 1595-1638; Andelfinger and Ramm, Int. J. Numer. Methods Eng. 36
    (1993) 1311-1337), mapped to the element's frame with the centre's
    transformation and scaled by det DF_centre / det DF, so that their
    integral over the element vanishes (the patch test: a constant strain
    state has alpha = 0). ``DF`` (t, q, 3, 3) at the points, ``DF_centre``,
    ``Q_centre`` (t, 3, 3) at the element's centre (xi = 1/2, x3 = 0).
    """
    X = _points(X)
    s, r = 2.0 * X[0] - 1.0, 2.0 * X[1] - 1.0
    modes = np.zeros((X.shape[1], 6, 4))  # covariant Voigt (11, 22, 33, 23, 13, 12), tensor shear
    modes[:, 0, 0], modes[:, 1, 1] = s, r
    modes[:, 5, 2], modes[:, 5, 3] = 0.5 * s, 0.5 * r
    A_centre = strain_transformation(np.linalg.solve(DF_centre, Q_centre))  # (t, 6, 6)
    ratio = np.linalg.det(DF_centre)[:, None] / np.linalg.det(DF)  # (t, q)
    return np.einsum("tq,twv,qvm->tqwm", ratio, A_centre, modes)


def condensation_inverse(term):
    """H^-1 (t, m, m), H = sum_q dx G^T D G: the enhanced strains' stiffness per element."""
    H = np.einsum("tq,tqvm,qvw,tqwk->tmk", term.dx, term.G, term.D, term.G)
    return np.linalg.inv(H) if H.shape[-1] else H


def _strain(term, x, x0):
    """(E (t, q, 6), B (t, q, 6, n, 3) = dE/dx) at the nodal vectors x (t, n, 3).

    The covariant strain from the displacement: x.P x - x0.P x0 = (x - x0).P (x + x0) (P
    symmetric), whose round-off is relative to the strain; the difference of the two metrics,
    sums of terms of the size of the squared positions, would leave an error of eps (|x| /
    element size)^2 of the metric (measured: internal forces of 5 % of the roof's load at the
    reference state on 64 x 64 shells)."""
    y = np.einsum("qvkl,tla->tqvka", term.P, x)  # d eps_v / d x_ka
    eps = 0.5 * np.einsum("tka,qvkl,tla->tqv", x - x0, term.P, x + x0)
    return (np.einsum("tqwv,tqv->tqw", term.A, eps),
            np.einsum("tqwv,tqvka->tqwka", term.A, y))


def strain(term, x, x0):
    """E (t, q, 6): the compatible strain in the elements' frames at the nodal vectors x (t, n, 3)."""
    return _strain(term, x, x0)[0]


def _stress(term, E):
    """(S (t, q, 6), r (t, m), alpha (t, m)): S = D (E + G alpha) at the condensed alpha =
    -H^-1 r, r = sum_q dx G^T D E."""
    DE = np.einsum("qvw,tqw->tqv", term.D, E)
    r = np.einsum("tq,tqvm,tqv->tm", term.dx, term.G, DE)
    alpha = -np.einsum("tmk,tk->tm", condensation_inverse(term), r)
    S = DE + np.einsum("qvw,tqwm,tm->tqv", term.D, term.G, alpha)
    return S, r, alpha


def strain_energy(term, x, x0):
    """The condensed energy: sum_t min over alpha of sum_q dx (E + G alpha).D (E + G alpha) / 2,
    = sum dx E.D E / 2 + r.alpha / 2 at alpha = -H^-1 r."""
    E = strain(term, x, x0)
    _, r, alpha = _stress(term, E)
    return float(0.5 * np.einsum("tq,tqv,qvw,tqw->", term.dx, E, term.D, E)
                 + 0.5 * np.sum(r * alpha))


def element_forces(term, x, x0):
    """f (t, n, 3): the gradient of :func:`strain_energy` with respect to each element's x."""
    E, B = _strain(term, x, x0)
    return np.einsum("tq,tqv,tqvka->tka", term.dx, _stress(term, E)[0], B)


def _geometric(term, S, dx):
    """(sum_q dx sum_v sigma_v P[q, v]) (x) I_3 (t, 3n, 3n), sigma = A^T S the covariant stress."""
    sigma = np.einsum("tqw,tqwv->tqv", S, term.A)
    H = np.einsum("tq,tqv,qvkl->tkl", dx, sigma, term.P)
    return np.einsum("tkl,ab->tkalb", H, np.eye(3)).reshape(H.shape[0], 3 * H.shape[1], -1)


def _material(term, B_left, B_right):
    """sum_q dx B_l^T D B_r - C_l^T H^-1 C_r (t, 3n, 3n), C = sum_q dx G^T D B (the condensation)."""
    t, q = term.dx.shape
    B_left, B_right = B_left.reshape(t, q, 6, -1), B_right.reshape(t, q, 6, -1)
    plain = np.einsum("tq,tqvi,qvw,tqwj->tij", term.dx, B_left, term.D, B_right)
    C_left, C_right = (np.einsum("tq,tqvm,qvw,tqwj->tmj", term.dx, term.G, term.D, B)
                       for B in (B_left, B_right))
    return plain - np.einsum("tmi,tmk,tkj->tij", C_left, condensation_inverse(term), C_right)


def element_tangents(term, x, x0):
    """K (t, 3n, 3n), local order 3 k + a: the Hessian of :func:`strain_energy` per element."""
    E, B = _strain(term, x, x0)
    return _material(term, B, B) + _geometric(term, _stress(term, E)[0], term.dx)


def discrete_gradient(term, x_previous, x, x0):
    """(f (t, n, 3), K = df/dx (t, 3n, 3n)): the discrete gradient of the condensed energy.

    f = sum_q dx B(x_m)^T S_a, x_m = (x_n + x) / 2, S_a the condensed stress
    of the mean strain (E(x_n) + E(x)) / 2; the condensed energy is a
    quadratic form of the strains of the element's points, which are
    quadratic in x, so E(x) - E(x_n) = B(x_m) (x - x_n) makes U(x) - U(x_n) =
    f . (x - x_n) exact. K is not symmetric.
    """
    E, B = _strain(term, x, x0)
    _, B_mid = _strain(term, 0.5 * (x_previous + x), x0)
    S = _stress(term, 0.5 * (strain(term, x_previous, x0) + E))[0]
    f = np.einsum("tq,tqv,tqvka->tka", term.dx, S, B_mid)
    return f, 0.5 * _material(term, B_mid, B) + _geometric(term, S, 0.5 * term.dx)


def quadratic_strain_term(D, element, rule, DF, Q, tying=shell_tying):
    """The :class:`QuadraticStrainTerm` of the law ``D`` (6, 6) on ``rule`` (X (3, q), W (q,)).

    ``element`` the scalar element, ``DF`` (t, q, 3, 3) the reference
    Jacobians dX_a/dX_i at the rule's points, ``Q`` (t, q, 3, 3) the frames
    in which the law acts (columns), ``tying`` the assumed strain
    (:func:`shell_tying`, or :func:`pointwise_tying` for the plain strain);
    no enhanced strains.
    """
    X, W = rule
    DF, Q = np.asarray(DF, dtype=float), np.asarray(Q, dtype=float)
    P = covariant_tables(element, *tying(X))
    A = strain_transformation(np.linalg.solve(DF, Q))
    return QuadraticStrainTerm(np.broadcast_to(np.asarray(D, dtype=float), (P.shape[0], 6, 6)),
                               P, A, np.abs(np.linalg.det(DF)) * np.asarray(W, dtype=float),
                               np.zeros(A.shape[:3] + (0,)))
