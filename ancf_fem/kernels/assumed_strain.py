"""Compiled force, tangent, energy and discrete gradient of a strain quadratic in the nodal vectors.

The definition is :mod:`ancf_fem.forms.assumed_strain` (the assumed natural
strains of the shell 3423; tests/test_kernels_assumed_strain.py compares the
two). Per element t (n scalar functions, nodal vectors x_k in R^3, local DOF
3 k + a), per quadrature point q, per Voigt component v in (11, 22, 33, 23,
13, 12):

    eps_v = 1/2 sum_kl P[q, v, k, l] x_k . x_l - eps0[t, q, v]      (P symmetric in k, l)
    E_w = sum_v A[t, q, w, v] eps_v        (the strain in the local frame, engineering shears)
    S = D E,    sigma_v = sum_w S_w A[t, q, w, v]     (the covariant stress)
    y[v, 3 k + a] = sum_l P[q, v, k, l] x_l[a]        (d eps_v / d x_ka)
    B[w, 3 k + a] = sum_v A[t, q, w, v] y[v, 3 k + a]  (d E_w / d x_ka)

    U   += dx[t, q] E.D E / 2
    f_e += dx[t, q] sum_v sigma_v y[v]
    K_e += dx[t, q] (B^T D B + (sum_v sigma_v P[q, v]) (x) I_3)

(the tangent symmetric: its upper triangle is summed and mirrored). The
discrete gradient of Simo and Tarnow (1992), exact here because E is
quadratic in x: with the previous state x_n and x_m = (x + x_n) / 2,

    E_a = (E(x) + E(x_n)) / 2,  S = D E_a,  sigma = A^T S,
    f_e = dx sum_v sigma_v y_v(x_m),
    K_e = dx (B(x_m)^T D B(x) / 2 + (1/2) (sum_v sigma_v P[q, v]) (x) I_3)   (not symmetric),

so that U(x) - U(x_n) = f(x_n, x) . (x - x_n) up to round-off.

Inputs (float64, C-contiguous): ``e`` (N,) the global coordinates, ``dofs``
(t, 3 n) int64 the global DOF of each local DOF 3 k + a, ``P`` (q, 6, n, n)
shared by all elements, ``A`` (t, q, 6, 6), ``dx`` (t, q), ``eps0`` (t, q, 6)
(the reference's 1/2 sum P x0_k . x0_l), ``D`` (6, 6) symmetric. Scratch is
allocated once per call; the helpers index full arrays (no views in the
loops) and skip the zero entries of A and D in the strain matrix products.

Cost (n = 8, q = 16, 1024 elements, isotropic D, median of 5 warm calls on a shared
2-core machine): 23-34 us per element for force and tangent (1.5-2.1 us per point), about
the same for the discrete gradient, 6-8 us for the force alone. Two rewrites with contiguous
innermost loops (y accumulated over l, K_e updated per w) were 20-40 % slower.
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
def _covariant_strains(P, q, eps0, t, x, y, eps):
    """y[v, 3 k + a] = sum_l P[q, v, k, l] x_la and eps_v = y_v . x / 2 - eps0[t, q, v]."""
    n = P.shape[2]
    for v in range(6):
        value = 0.0
        for k in range(n):
            y0, y1, y2 = 0.0, 0.0, 0.0
            for l in range(n):
                p = P[q, v, k, l]
                y0 += p * x[3 * l]
                y1 += p * x[3 * l + 1]
                y2 += p * x[3 * l + 2]
            y[v, 3 * k], y[v, 3 * k + 1], y[v, 3 * k + 2] = y0, y1, y2
            value += y0 * x[3 * k] + y1 * x[3 * k + 1] + y2 * x[3 * k + 2]
        eps[v] = 0.5 * value - eps0[t, q, v]


@njit(cache=True, error_model="numpy", inline="always")
def _local_strain(A, t, q, eps, E):
    """E_w = sum_v A[t, q, w, v] eps_v."""
    for w in range(6):
        value = 0.0
        for v in range(6):
            value += A[t, q, w, v] * eps[v]
        E[w] = value


@njit(cache=True, error_model="numpy", inline="always")
def _energy_density(D, E):
    """E.D E / 2."""
    value = 0.0
    for w in range(6):
        for u in range(6):
            value += E[w] * D[w, u] * E[u]
    return 0.5 * value


@njit(cache=True, error_model="numpy", inline="always")
def _covariant_stress(D, A, t, q, E, S, sigma):
    """S = D E and sigma_v = sum_w S_w A[t, q, w, v]."""
    for w in range(6):
        value = 0.0
        for u in range(6):
            value += D[w, u] * E[u]
        S[w] = value
    for v in range(6):
        value = 0.0
        for w in range(6):
            value += S[w] * A[t, q, w, v]
        sigma[v] = value


@njit(cache=True, error_model="numpy", inline="always")
def _add_force(sigma, y, weight, f_e):
    """f_e[j] += weight sum_v sigma_v y[v, j]."""
    for j in range(f_e.shape[0]):
        value = 0.0
        for v in range(6):
            value += sigma[v] * y[v, j]
        f_e[j] += weight * value


@njit(cache=True, error_model="numpy", inline="always")
def _strain_matrix(A, t, q, y, B):
    """B[w, j] = sum_v A[t, q, w, v] y[v, j] (the zero entries of A skipped)."""
    n_local = B.shape[1]
    for w in range(6):
        for j in range(n_local):
            B[w, j] = 0.0
        for v in range(6):
            a = A[t, q, w, v]
            if a != 0.0:
                for j in range(n_local):
                    B[w, j] += a * y[v, j]


@njit(cache=True, error_model="numpy", inline="always")
def _times_moduli(D, B, weight, DB):
    """DB = weight D B (the zero entries of D skipped)."""
    n_local = B.shape[1]
    for w in range(6):
        for j in range(n_local):
            DB[w, j] = 0.0
        for u in range(6):
            d = weight * D[w, u]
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
def quadratic_strain_forces(mode, e, e_previous, dofs, P, A, dx, eps0, D, f, K_local):
    """The element forces added into ``f`` (N,) and the element matrices written into ``K_local``.

    ``mode``: :data:`FORCE` (``K_local`` untouched, pass a (0, 3 n, 3 n) array),
    :data:`FORCE_AND_TANGENT` (``K_local`` (t, 3 n, 3 n) the symmetric element tangents,
    overwritten) or :data:`DISCRETE_GRADIENT` (the discrete gradient f(x_n, x) and its
    derivative in x, not symmetric; ``e_previous`` (N,) the previous state x_n, unused
    otherwise). Other arguments as in the module docstring. Returns the strain energy U(x) of
    ``e`` (in every mode).
    """
    n_elements, n_local = dofs.shape
    n_points = P.shape[0]
    tangent = mode != FORCE
    gradient = mode == DISCRETE_GRADIENT
    symmetric = not gradient
    factor = 0.5 if gradient else 1.0  # the discrete gradient's tangent: d E_a / dx = B / 2
    x, x_n = np.empty(n_local), np.empty(n_local)
    y, y_mid = np.empty((6, n_local)), np.empty((6, n_local))
    eps, eps_previous = np.empty(6), np.empty(6)
    E, E_previous, S, sigma = np.empty(6), np.empty(6), np.empty(6), np.empty(6)
    B, B_left, DB = np.empty((6, n_local)), np.empty((6, n_local)), np.empty((6, n_local))
    f_e, K_e = np.zeros(n_local), np.zeros((n_local, n_local))
    energy = 0.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        if gradient:
            _gather(e_previous, dofs, t, x_n)
        for q in range(n_points):
            weight = dx[t, q]
            _covariant_strains(P, q, eps0, t, x, y, eps)
            _local_strain(A, t, q, eps, E)
            energy += weight * _energy_density(D, E)
            if gradient:  # E <- E_a = (E(x) + E(x_n)) / 2; y_mid <- y(x_n), then y(x_m)
                _covariant_strains(P, q, eps0, t, x_n, y_mid, eps_previous)
                _local_strain(A, t, q, eps_previous, E_previous)
                for w in range(6):
                    E[w] = 0.5 * (E[w] + E_previous[w])
                for v in range(6):
                    for j in range(n_local):
                        y_mid[v, j] = 0.5 * (y[v, j] + y_mid[v, j])
            _covariant_stress(D, A, t, q, E, S, sigma)
            if gradient:
                _add_force(sigma, y_mid, weight, f_e)
            else:
                _add_force(sigma, y, weight, f_e)
            if not tangent:
                continue
            _strain_matrix(A, t, q, y, B)
            _times_moduli(D, B, factor * weight, DB)
            if gradient:
                _strain_matrix(A, t, q, y_mid, B_left)
                _add_material(B_left, DB, False, K_e)
            else:
                _add_material(B, DB, True, K_e)
            _add_geometric(P, q, sigma, factor * weight, symmetric, K_e)
        _scatter_force(dofs, t, f_e, f)
        if tangent:
            _write_matrix(K_e, symmetric, t, K_local)
    return energy


@njit(cache=True, error_model="numpy")
def quadratic_strain_energy(e, dofs, P, A, dx, eps0, D):
    """U = sum_t sum_q dx[t, q] E.D E / 2 of the coordinates ``e`` (arguments as
    :func:`quadratic_strain_forces`)."""
    n_elements, n_local = dofs.shape
    x, y = np.empty(n_local), np.empty((6, n_local))
    eps, E = np.empty(6), np.empty(6)
    energy = 0.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        for q in range(P.shape[0]):
            _covariant_strains(P, q, eps0, t, x, y, eps)
            _local_strain(A, t, q, eps, E)
            energy += dx[t, q] * _energy_density(D, E)
    return energy
