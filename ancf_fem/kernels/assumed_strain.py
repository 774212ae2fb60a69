"""Compiled force, tangent, energy and discrete gradient of a strain quadratic in the nodal vectors,
with enhanced assumed strains condensed per element.

The definition is :mod:`ancf_fem.forms.assumed_strain` (the assumed natural
strains of the shell 3423; tests/test_kernels_assumed_strain.py compares the
two). Per element t (n scalar functions, nodal vectors x_k in R^3, local DOF
3 k + a), per quadrature point q, per Voigt component v in (11, 22, 33, 23,
13, 12):

    eps_v = 1/2 sum_kl P[q, v, k, l] (x_k . x_l - x0_k . x0_l)
          = 1/2 (x - x0) . P (x + x0)                 (P symmetric in k, l; x0 the reference)
    E_w = sum_v A[t, q, w, v] eps_v        (the strain in the local frame, engineering shears)
    y[v, 3 k + a] = sum_l P[q, v, k, l] x_l[a]        (d eps_v / d x_ka)
    B[w, 3 k + a] = sum_v A[t, q, w, v] y[v, 3 k + a]  (d E_w / d x_ka)

and m enhanced strain parameters alpha (m,) per element (enhanced assumed
strains, Simo and Rifai 1990; Bischoff and Ramm 1997 for the thickness
strain of shells) add G[t, q] alpha (6,) to E at each point, with the law
D[q] (6, 6) of the point. The energy sum_q dx E~.D E~ / 2, E~ = E + G alpha,
is minimised over alpha element by element (static condensation): with
H = sum_q dx G^T D G (m, m) symmetric positive definite and its inverse
H_inv given,

    r = sum_q dx G^T D E,    alpha = -H_inv r,
    S = D (E + G alpha),    sigma_v = sum_w S_w A[t, q, w, v]     (the covariant stress)
    C = sum_q dx G^T D B  (m, 3n)

    U   = sum_q dx E.D E / 2 + r.alpha / 2      (= min over alpha)
    f_e = sum_q dx sum_v sigma_v y[v]
    K_e = sum_q dx (B^T D B + (sum_v sigma_v P[q, v]) (x) I_3) - C^T H_inv C

(the condensed tangent: d alpha / dx = -H_inv C; symmetric, its upper
triangle is summed and mirrored). With m = 0 this is the plain quadratic
strain. The discrete gradient of Simo and Tarnow (1992) stays exact: the
condensed energy is a quadratic form of the stacked strains E_q, which are
quadratic in x. With the previous state x_n and x_m = (x + x_n) / 2,

    E_a = (E(x) + E(x_n)) / 2,  r_a = sum_q dx G^T D E_a,  alpha = -H_inv r_a,
    S = D (E_a + G alpha),  sigma = A^T S,
    f_e = sum_q dx sum_v sigma_v y_v(x_m),
    K_e = (1/2) [sum_q dx B(x_m)^T D B(x) - C(x_m)^T H_inv C(x)]
          + (1/2) sum_q dx (sum_v sigma_v P[q, v]) (x) I_3       (not symmetric),

so that U(x) - U(x_n) = f(x_n, x) . (x - x_n) up to round-off (the energy
returned is U(x), with alpha(x) = -H_inv r(x)).

Inputs (float64, C-contiguous): ``e`` (N,) the global coordinates, ``dofs``
(t, 3 n) int64 the global DOF of each local DOF 3 k + a, ``P`` (q, 6, n, n)
shared by all elements, ``A`` (t, q, 6, 6), ``dx`` (t, q), ``x0`` (t, 3 n)
the reference nodal vectors of each element (local order 3 k + a), ``D`` (q, 6, 6) symmetric per point
(a body merges the laws of several rules into one term), ``G`` (t, q, 6, m),
``H_inv`` (t, m, m) (m may be 0: G (t, q, 6, 0), H_inv (t, 0, 0)). Scratch is
allocated once per call; the helpers index full arrays (no views in the
loops) and skip the zero entries of A and D in the strain matrix products.

Without enhanced strains (m = 0) :func:`quadratic_strain_forces` runs
:func:`_plain_elements`, one pass finishing each point (the kernel as it was
before the condensation). With m > 0 it runs :func:`_condensed_elements`: a
first pass keeps y (and y(x_m)) and E (E_a) of every point in per-call
scratch (q, 6, 3n) and (q, 6) and sums r; a second pass forms the stresses,
the force, the tangent and C; then K_e -= C^T H_inv C. Two functions rather
than branches in one loop: the m > 0 code inside the m = 0 loop, even
behind a branch, made the force 25 % slower, and helpers wrapping a point's
whole work (many array arguments) 70 %.

Cost (n = 8, q = 16, 1024 elements, isotropic D at every point, medians of 11
warm calls interleaved with the previous kernel's on a shared 2-core machine,
its quiet runs), with the strain then taken as y.x / 2 - eps0: m = 0: the force 6.2 us
per element, force and tangent 23.5 us (1.5 us per point), the discrete
gradient 24.4 us; m = 4 (dense random G): 7.1, 29.2 and 34 us. The strain from
the displacement (P x0 formed with P x) doubles the first loop: on the 32 x 32
Scordelis-Lo roof (m = 4, the split law, 16 points) the force takes 13.3 us per
element and force and tangent 44.6 us (medians of 9 warm calls, a quiet machine). The condensation's extra work per element is q 6 m (6 + 3n) for
C (q 6 m (6 + 3n) twice in the discrete gradient), m (3n)^2 / 2 + m^2 3n for
C^T H_inv C and q 6 m for r, against q 6 (3n)^2 / 2 for the material part.
Two rewrites with contiguous innermost loops (y accumulated over l, K_e
updated per w) were 20-40 % slower.
"""

import numpy as np
from numba import njit

#: Modes of :func:`quadratic_strain_forces`: the force, the force and its tangent, the discrete
#: gradient.
FORCE, FORCE_AND_TANGENT, DISCRETE_GRADIENT = 0, 1, 2


@njit(cache=True, error_model="numpy", inline="always")
def _gather(e, dofs, t, x):
    """x[3 k + a] = e[dofs[t, 3 k + a]]: the nodal vectors of element t."""
    for j in range(x.shape[0]):
        x[j] = e[dofs[t, j]]


@njit(cache=True, error_model="numpy", inline="always")
def _covariant_strains(P, q, x0, t, x, s, y, eps):
    """y[s, v, 3 k + a] = sum_l P[q, v, k, l] x_la and eps_v = (x - x0) . (y_v + P x0) / 2.

    The strain from the displacement u = x - x0 (P symmetric: x.P x - x0.P x0 = u.P (x + x0)):
    differencing x.P x and x0.P x0, sums of terms of the size of the squared positions, would
    lose (|x| / element size)^2 of the digits of a small strain."""
    n = P.shape[2]
    for v in range(6):
        value = 0.0
        for k in range(n):
            y0, y1, y2 = 0.0, 0.0, 0.0
            z0, z1, z2 = 0.0, 0.0, 0.0
            for l in range(n):
                p = P[q, v, k, l]
                y0 += p * x[3 * l]
                y1 += p * x[3 * l + 1]
                y2 += p * x[3 * l + 2]
                z0 += p * x0[t, 3 * l]
                z1 += p * x0[t, 3 * l + 1]
                z2 += p * x0[t, 3 * l + 2]
            y[s, v, 3 * k], y[s, v, 3 * k + 1], y[s, v, 3 * k + 2] = y0, y1, y2
            value += ((x[3 * k] - x0[t, 3 * k]) * (y0 + z0)
                      + (x[3 * k + 1] - x0[t, 3 * k + 1]) * (y1 + z1)
                      + (x[3 * k + 2] - x0[t, 3 * k + 2]) * (y2 + z2))
        eps[v] = 0.5 * value


@njit(cache=True, error_model="numpy", inline="always")
def _local_strain(A, t, q, eps, s, E):
    """E[s, w] = sum_v A[t, q, w, v] eps_v."""
    for w in range(6):
        value = 0.0
        for v in range(6):
            value += A[t, q, w, v] * eps[v]
        E[s, w] = value


@njit(cache=True, error_model="numpy", inline="always")
def _mean_strains(E, E_previous, y, y_mid, s):
    """E[s] <- (E[s] + E_previous[0]) / 2 and y_mid[s] <- (y[s] + y_mid[s]) / 2: with E, y of x
    and E_previous, y_mid of x_n, the mean strain E_a and y(x_m) (y is linear in x)."""
    for w in range(6):
        E[s, w] = 0.5 * (E[s, w] + E_previous[0, w])
    for v in range(6):
        for j in range(y.shape[2]):
            y_mid[s, v, j] = 0.5 * (y[s, v, j] + y_mid[s, v, j])


@njit(cache=True, error_model="numpy", inline="always")
def _energy_density(D, q, E, s):
    """E[s].D[q] E[s] / 2."""
    value = 0.0
    for w in range(6):
        for u in range(6):
            value += E[s, w] * D[q, w, u] * E[s, u]
    return 0.5 * value


@njit(cache=True, error_model="numpy", inline="always")
def _moduli_times(D, q, E, s, DE):
    """DE = D[q] E[s]; returns E[s].D[q] E[s] / 2."""
    energy = 0.0
    for w in range(6):
        value = 0.0
        for u in range(6):
            value += D[q, w, u] * E[s, u]
        DE[w] = value
        energy += E[s, w] * value
    return 0.5 * energy


@njit(cache=True, error_model="numpy", inline="always")
def _add_enhanced_residual(G, t, q, DE, weight, r):
    """r[a] += weight sum_w G[t, q, w, a] DE_w."""
    for a in range(r.shape[0]):
        value = 0.0
        for w in range(6):
            value += G[t, q, w, a] * DE[w]
        r[a] += weight * value


@njit(cache=True, error_model="numpy", inline="always")
def _enhanced_parameters(H_inv, t, r, alpha):
    """alpha = -H_inv[t] r; returns r.alpha / 2 (the condensation's energy, <= 0)."""
    m = r.shape[0]
    energy = 0.0
    for a in range(m):
        value = 0.0
        for b in range(m):
            value += H_inv[t, a, b] * r[b]
        alpha[a] = -value
        energy -= r[a] * value
    return 0.5 * energy


@njit(cache=True, error_model="numpy", inline="always")
def _enhanced_strain(G, t, q, E, s, alpha, E_enhanced):
    """E_enhanced[0] = E[s] + G[t, q] alpha."""
    for u in range(6):
        value = E[s, u]
        for a in range(alpha.shape[0]):
            value += G[t, q, u, a] * alpha[a]
        E_enhanced[0, u] = value


@njit(cache=True, error_model="numpy", inline="always")
def _covariant_stress(D, A, t, q, E, s, S, sigma):
    """S = D[q] E[s] and sigma_v = sum_w S_w A[t, q, w, v]."""
    for w in range(6):
        value = 0.0
        for u in range(6):
            value += D[q, w, u] * E[s, u]
        S[w] = value
    for v in range(6):
        value = 0.0
        for w in range(6):
            value += S[w] * A[t, q, w, v]
        sigma[v] = value


@njit(cache=True, error_model="numpy", inline="always")
def _add_force(sigma, y, s, weight, f_e):
    """f_e[j] += weight sum_v sigma_v y[s, v, j]."""
    for j in range(f_e.shape[0]):
        value = 0.0
        for v in range(6):
            value += sigma[v] * y[s, v, j]
        f_e[j] += weight * value


@njit(cache=True, error_model="numpy", inline="always")
def _strain_matrix(A, t, q, y, s, B):
    """B[w, j] = sum_v A[t, q, w, v] y[s, v, j] (the zero entries of A skipped)."""
    n_local = B.shape[1]
    for w in range(6):
        for j in range(n_local):
            B[w, j] = 0.0
        for v in range(6):
            a = A[t, q, w, v]
            if a != 0.0:
                for j in range(n_local):
                    B[w, j] += a * y[s, v, j]


@njit(cache=True, error_model="numpy", inline="always")
def _times_moduli(D, q, B, weight, DB):
    """DB = weight D[q] B (the zero entries of D skipped)."""
    n_local = B.shape[1]
    for w in range(6):
        for j in range(n_local):
            DB[w, j] = 0.0
        for u in range(6):
            d = weight * D[q, w, u]
            if d != 0.0:
                for j in range(n_local):
                    DB[w, j] += d * B[u, j]


@njit(cache=True, error_model="numpy", inline="always")
def _add_material(B_left, DB, symmetric, K_e):
    """K_e[i, j] += sum_w B_left[w, i] DB[w, j]; only j >= i if ``symmetric``."""
    n_local = K_e.shape[0]
    for i in range(n_local):
        for j in range(i if symmetric else 0, n_local):
            value = 0.0
            for w in range(6):
                value += B_left[w, i] * DB[w, j]
            K_e[i, j] += value


@njit(cache=True, error_model="numpy", inline="always")
def _add_geometric(P, q, sigma, weight, symmetric, K_e):
    """K_e[3 k + a, 3 l + a] += weight sum_v sigma_v P[q, v, k, l]; only l >= k if ``symmetric``."""
    n = P.shape[2]
    for k in range(n):
        for l in range(k if symmetric else 0, n):
            value = 0.0
            for v in range(6):
                value += sigma[v] * P[q, v, k, l]
            value *= weight
            for a in range(3):
                K_e[3 * k + a, 3 * l + a] += value


@njit(cache=True, error_model="numpy", inline="always")
def _add_coupling(D, G, t, q, B, weight, C):
    """C[a, j] += weight sum_wu G[t, q, w, a] D[q, w, u] B[u, j] (weight D G formed first)."""
    n_local = B.shape[1]
    for a in range(C.shape[0]):
        for u in range(6):
            value = 0.0
            for w in range(6):
                value += G[t, q, w, a] * D[q, w, u]
            value *= weight
            if value != 0.0:
                for j in range(n_local):
                    C[a, j] += value * B[u, j]


@njit(cache=True, error_model="numpy", inline="always")
def _subtract_condensed(H_inv, t, C_left, C, HC, factor, symmetric, K_e):
    """K_e[i, j] -= factor sum_ab C_left[a, i] H_inv[t, a, b] C[b, j] (only j >= i if
    ``symmetric``); C_left and C cleared (the same array if ``symmetric``)."""
    m, n_local = C.shape
    for a in range(m):
        for j in range(n_local):
            value = 0.0
            for b in range(m):
                value += H_inv[t, a, b] * C[b, j]
            HC[a, j] = factor * value
    for i in range(n_local):
        for j in range(i if symmetric else 0, n_local):
            value = 0.0
            for a in range(m):
                value += C_left[a, i] * HC[a, j]
            K_e[i, j] -= value
    for a in range(m):
        for j in range(n_local):
            C[a, j] = 0.0
            C_left[a, j] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _scatter_force(dofs, t, f_e, f):
    """f[dofs[t, j]] += f_e[j], and f_e cleared."""
    for j in range(f_e.shape[0]):
        f[dofs[t, j]] += f_e[j]
        f_e[j] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _write_matrix(K_e, symmetric, t, K_local):
    """K_local[t] = K_e (mirrored from its upper triangle if ``symmetric``), and K_e cleared."""
    n_local = K_e.shape[0]
    for i in range(n_local):
        for j in range(i if symmetric else 0, n_local):
            value = K_e[i, j]
            K_local[t, i, j] = value
            if symmetric:
                K_local[t, j, i] = value
            K_e[i, j] = 0.0


@njit(cache=True, error_model="numpy")
def _plain_elements(mode, e, e_previous, dofs, P, A, dx, x0, D, f, K_local):
    """:func:`quadratic_strain_forces` without enhanced strains: each point finished in one pass."""
    n_elements, n_local = dofs.shape
    n_points = P.shape[0]
    tangent = mode != FORCE
    gradient = mode == DISCRETE_GRADIENT
    symmetric = not gradient
    factor = 0.5 if gradient else 1.0  # the discrete gradient's tangent: d E_a / dx = B / 2
    x, x_n = np.empty(n_local), np.empty(n_local)
    y, y_mid = np.empty((1, 6, n_local)), np.empty((1, 6, n_local))
    E, E_previous = np.empty((1, 6)), np.empty((1, 6))
    eps, S, sigma = np.empty(6), np.empty(6), np.empty(6)
    B, B_left, DB = np.empty((6, n_local)), np.empty((6, n_local)), np.empty((6, n_local))
    f_e, K_e = np.zeros(n_local), np.zeros((n_local, n_local))
    energy = 0.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        if gradient:
            _gather(e_previous, dofs, t, x_n)
        for q in range(n_points):
            weight = dx[t, q]
            _covariant_strains(P, q, x0, t, x, 0, y, eps)
            _local_strain(A, t, q, eps, 0, E)
            energy += weight * _energy_density(D, q, E, 0)
            if gradient:  # E <- E_a = (E(x) + E(x_n)) / 2; y_mid <- y(x_n), then y(x_m)
                _covariant_strains(P, q, x0, t, x_n, 0, y_mid, eps)
                _local_strain(A, t, q, eps, 0, E_previous)
                _mean_strains(E, E_previous, y, y_mid, 0)
            _covariant_stress(D, A, t, q, E, 0, S, sigma)
            if gradient:
                _add_force(sigma, y_mid, 0, weight, f_e)
            else:
                _add_force(sigma, y, 0, weight, f_e)
            if not tangent:
                continue
            _strain_matrix(A, t, q, y, 0, B)
            _times_moduli(D, q, B, factor * weight, DB)
            if gradient:
                _strain_matrix(A, t, q, y_mid, 0, B_left)
                _add_material(B_left, DB, False, K_e)
            else:
                _add_material(B, DB, True, K_e)
            _add_geometric(P, q, sigma, factor * weight, symmetric, K_e)
        _scatter_force(dofs, t, f_e, f)
        if tangent:
            _write_matrix(K_e, symmetric, t, K_local)
    return energy


@njit(cache=True, error_model="numpy")
def _condensed_elements(mode, e, e_previous, dofs, P, A, dx, x0, D, G, H_inv, f, K_local):
    """:func:`quadratic_strain_forces` with m > 0 enhanced strains: two passes per element, y
    (y(x_m)) and E (E_a) of every point kept in slot q between them."""
    n_elements, n_local = dofs.shape
    n_points = P.shape[0]
    m = G.shape[3]
    tangent = mode != FORCE
    gradient = mode == DISCRETE_GRADIENT
    symmetric = not gradient
    factor = 0.5 if gradient else 1.0
    x, x_n = np.empty(n_local), np.empty(n_local)
    y = np.empty((n_points, 6, n_local))
    y_mid = np.empty((n_points if gradient else 0, 6, n_local))
    E, E_previous, E_enhanced = np.empty((n_points, 6)), np.empty((1, 6)), np.empty((1, 6))
    eps, DE, S, sigma = np.empty(6), np.empty(6), np.empty(6), np.empty(6)
    B, B_left, DB = np.empty((6, n_local)), np.empty((6, n_local)), np.empty((6, n_local))
    f_e, K_e = np.zeros(n_local), np.zeros((n_local, n_local))
    r, r_mid, alpha = np.zeros(m), np.zeros(m), np.empty(m)
    C, C_left, HC = np.zeros((m, n_local)), np.zeros((m, n_local)), np.empty((m, n_local))
    energy = 0.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        if gradient:
            _gather(e_previous, dofs, t, x_n)
        for q in range(n_points):  # pass 1: y, E (E_a, y(x_m)) in slot q; r (r of E_a)
            weight = dx[t, q]
            _covariant_strains(P, q, x0, t, x, q, y, eps)
            _local_strain(A, t, q, eps, q, E)
            energy += weight * _moduli_times(D, q, E, q, DE)
            _add_enhanced_residual(G, t, q, DE, weight, r)
            if gradient:
                _covariant_strains(P, q, x0, t, x_n, q, y_mid, eps)
                _local_strain(A, t, q, eps, 0, E_previous)
                _mean_strains(E, E_previous, y, y_mid, q)
                _moduli_times(D, q, E, q, DE)
                _add_enhanced_residual(G, t, q, DE, weight, r_mid)
        energy += _enhanced_parameters(H_inv, t, r, alpha)  # the condensed U(x)
        if gradient:
            _enhanced_parameters(H_inv, t, r_mid, alpha)  # alpha of E_a
        for a in range(m):
            r[a], r_mid[a] = 0.0, 0.0
        for q in range(n_points):  # pass 2: S = D (E + G alpha), force, tangent, C (C_left)
            weight = dx[t, q]
            _enhanced_strain(G, t, q, E, q, alpha, E_enhanced)
            _covariant_stress(D, A, t, q, E_enhanced, 0, S, sigma)
            if gradient:
                _add_force(sigma, y_mid, q, weight, f_e)
            else:
                _add_force(sigma, y, q, weight, f_e)
            if not tangent:
                continue
            _strain_matrix(A, t, q, y, q, B)
            _times_moduli(D, q, B, factor * weight, DB)
            _add_coupling(D, G, t, q, B, weight, C)
            if gradient:
                _strain_matrix(A, t, q, y_mid, q, B_left)
                _add_material(B_left, DB, False, K_e)
                _add_coupling(D, G, t, q, B_left, weight, C_left)
            else:
                _add_material(B, DB, True, K_e)
            _add_geometric(P, q, sigma, factor * weight, symmetric, K_e)
        if tangent:  # K_e -= factor C_left^T H_inv C (C_left = C if symmetric)
            _subtract_condensed(H_inv, t, C_left if gradient else C, C, HC, factor, symmetric,
                                K_e)
        _scatter_force(dofs, t, f_e, f)
        if tangent:
            _write_matrix(K_e, symmetric, t, K_local)
    return energy


@njit(cache=True, error_model="numpy")
def quadratic_strain_forces(mode, e, e_previous, dofs, P, A, dx, x0, D, G, H_inv, f, K_local):
    """The element forces added into ``f`` (N,) and the element matrices written into ``K_local``.

    ``mode``: :data:`FORCE` (``K_local`` untouched, pass a (0, 3 n, 3 n) array),
    :data:`FORCE_AND_TANGENT` (``K_local`` (t, 3 n, 3 n) the symmetric condensed element
    tangents, overwritten) or :data:`DISCRETE_GRADIENT` (the discrete gradient f(x_n, x) and its
    derivative in x, not symmetric; ``e_previous`` (N,) the previous state x_n, unused
    otherwise). Other arguments as in the module docstring. Returns the condensed strain energy
    U(x) of ``e`` (in every mode).
    """
    if G.shape[3] == 0:
        return _plain_elements(mode, e, e_previous, dofs, P, A, dx, x0, D, f, K_local)
    return _condensed_elements(mode, e, e_previous, dofs, P, A, dx, x0, D, G, H_inv, f,
                               K_local)


@njit(cache=True, error_model="numpy")
def quadratic_strain_energy(e, dofs, P, A, dx, x0, D, G, H_inv):
    """U = sum_t (sum_q dx[t, q] E.D E / 2 + r.alpha / 2), the condensed energy of the
    coordinates ``e`` (arguments as :func:`quadratic_strain_forces`)."""
    n_elements, n_local = dofs.shape
    m = G.shape[3]
    x, y = np.empty(n_local), np.empty((1, 6, n_local))
    eps, E, DE = np.empty(6), np.empty((1, 6)), np.empty(6)
    r, alpha = np.zeros(m), np.empty(m)
    energy = 0.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        for q in range(P.shape[0]):
            _covariant_strains(P, q, x0, t, x, 0, y, eps)
            _local_strain(A, t, q, eps, 0, E)
            weight = dx[t, q]
            if m > 0:
                energy += weight * _moduli_times(D, q, E, 0, DE)
                _add_enhanced_residual(G, t, q, DE, weight, r)
            else:
                energy += weight * _energy_density(D, q, E, 0)
        if m > 0:
            energy += _enhanced_parameters(H_inv, t, r, alpha)
            for a in range(m):
                r[a] = 0.0
    return energy
