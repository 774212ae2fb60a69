"""Compiled continuum kernels: internal force, tangent, energy, discrete gradient and damping.

One kernel serves every body whose position field is r = sum_i s_i x_i with
scalar functions s_i and nodal d-vectors x_i (d = 3, or 2 in the plane): the
fully parameterized beams 3243, 3333, 2232 and the Lagrange solids. It
integrates the forms of :mod:`ancf_fem.forms.elasticity` and
:mod:`ancf_fem.forms.damping` element by element, point by point:

    F = sum_i x_i (x) g_i,  E = (F^T F - I)/2 - theta I,  S = law(E),
    f_ia = sum_q dx (F S g_i)_a,
    K_(ia)(jb) = sum_q dx [B_ia . D B_jb + delta_ab g_i . S g_j],

with g_i = grad_X s_i and B[v, (i, a)] = dE_v/dx_ia the strain matrix
(dE = sym(F^T (e_a (x) g_i)), engineering shear). The material gradients
g_i and weights dx are not stored: each point rebuilds them from the
element's reference nodal vectors (:mod:`ancf_fem.kernels.geometry`).

Element vectors and matrices go straight into a global vector and into the
CSR values of a fixed pattern (:class:`~ancf_fem.kernels.pattern.Pattern`):
``f[dofs[t, i]] += f_e[i]`` and each element block into its rows through
``indptr`` and ``offsets``, so several terms (and bodies) add into one
array. A point with det F <= 0 (or NaN), or outside the law's domain, is
skipped and reported in ``info`` = (smallest det F, element, point): the
caller raises.

Cost (benchmarks/bench_assembly.py): 58-68 us per 3243 element for force and
tangent with the default 68 points, 163 us per Hex2 element. perf puts a third
of it in numba's atomic reference counting of arrays (NRT_incref/decref);
inlining the helpers, the NumPy error model, compile-time modes and reading
the gradients from tables instead of rebuilding them did not change the time,
so its source in this kernel is still to be found (the cable kernel lost it
with compile-time sizes, :mod:`ancf_fem.kernels.cable`).
"""

import numpy as np
from numba import njit

from .dense import determinant
from .geometry import material_gradients, scaled_reference
from .laws import LINEAR, energy_density, stress_and_moduli, voigt_pair

#: Modes of :func:`internal_forces`: the force, the force and its tangent, the discrete gradient.
FORCE, FORCE_AND_TANGENT, DISCRETE_GRADIENT = 0, 1, 2


@njit(cache=True)
def _gather(e, dofs, t, x):
    """Nodal vectors x (n, d) of element t: x[i, a] = e[dofs[t, i d + a]]."""
    n, dim = x.shape
    for i in range(n):
        for a in range(dim):
            x[i, a] = e[dofs[t, i * dim + a]]


@njit(cache=True)
def _gradient(x, G, F):
    """F = sum_i x_i (x) g_i (d, d)."""
    n, dim = x.shape
    for a in range(dim):
        for b in range(dim):
            total = 0.0
            for i in range(n):
                total += x[i, a] * G[b, i]
            F[a, b] = total


@njit(cache=True)
def _strain(F, theta, E):
    """E = (F^T F - I)/2 - theta I."""
    dim = F.shape[0]
    for p in range(dim):
        for r in range(dim):
            total = 0.0
            for a in range(dim):
                total += F[a, p] * F[a, r]
            E[p, r] = 0.5 * total - ((0.5 + theta) if p == r else 0.0)


@njit(cache=True)
def _tensor(S_voigt, S):
    """The symmetric tensor S (d, d) of the Voigt vector S_voigt."""
    dim = S.shape[0]
    for v in range(S_voigt.shape[0]):
        p, r = voigt_pair(dim, v)
        S[p, r] = S[r, p] = S_voigt[v]


@njit(cache=True)
def _strain_matrix(G, F, B):
    """B[v, (i, a)] = dE_v/dx_ia = F_ap g_ri + F_ar g_pi (p != r) for the Voigt pair v = (p, r)."""
    dim, n = G.shape
    for v in range(B.shape[0]):
        p, r = voigt_pair(dim, v)
        for i in range(n):
            for a in range(dim):
                value = F[a, p] * G[r, i]
                if p != r:
                    value += F[a, r] * G[p, i]
                B[v, i * dim + a] = value


@njit(cache=True)
def _scaled_product(A, B, weight, C):
    """C = weight A B of small matrices."""
    for a in range(A.shape[0]):
        for b in range(B.shape[1]):
            total = 0.0
            for c in range(A.shape[1]):
                total += A[a, c] * B[c, b]
            C[a, b] = weight * total


@njit(cache=True)
def _add_force(F, S, G, weight, f_e, P):
    """f_e[(i, a)] += weight (F S g_i)_a (P (d, d) scratch)."""
    dim, n = G.shape
    _scaled_product(F, S, weight, P)
    for i in range(n):
        for a in range(dim):
            total = 0.0
            for b in range(dim):
                total += P[a, b] * G[b, i]
            f_e[i * dim + a] += total


@njit(cache=True)
def _add_transpose_times(B_left, DB, rows, K_e):
    """K_e += B_left[rows]^T DB[rows]: the material stiffness B^T D B over the Voigt rows where
    DB is not zero, the geometric G^T S G and the damping's (D B)^T B(dF/dt).

    Outer products of rows of B_left and DB, three rows at a time: the
    innermost loop runs along a row of K_e (it vectorizes), and each pass
    over K_e does three multiply-adds per load and store (measured about
    twice as fast as one row per pass, and faster than exploiting the
    symmetry with rows of varying length).
    """
    n = K_e.shape[0]
    count = rows.shape[0]
    k = 0
    while k + 3 <= count:
        B_0, B_1, B_2 = B_left[rows[k]], B_left[rows[k + 1]], B_left[rows[k + 2]]
        D_0, D_1, D_2 = DB[rows[k]], DB[rows[k + 1]], DB[rows[k + 2]]
        for row in range(n):
            b_0, b_1, b_2 = B_0[row], B_1[row], B_2[row]
            K_row = K_e[row]
            for column in range(n):
                K_row[column] += b_0 * D_0[column] + b_1 * D_1[column] + b_2 * D_2[column]
        k += 3
    for j in range(k, count):
        B_v, DB_v = B_left[rows[j]], DB[rows[j]]
        for row in range(n):
            b = B_v[row]
            K_row = K_e[row]
            for column in range(n):
                K_row[column] += b * DB_v[column]


@njit(cache=True)
def _times_moduli(D, B, rows, weight, DB):
    """DB[v] = weight sum_w D[v, w] B[w] for the Voigt ``rows`` v (the other rows of D are zero)."""
    n_voigt, n_local = B.shape
    for k in range(rows.shape[0]):
        v = rows[k]
        for column in range(n_local):
            DB[v, column] = 0.0
        for w in range(n_voigt):
            d = D[v, w]
            if d != 0.0:
                for column in range(n_local):
                    DB[v, column] += weight * d * B[w, column]


@njit(cache=True)
def _nonzero_rows(D):
    """The rows of D with a nonzero entry (all rows of a law whose moduli change per point)."""
    count = 0
    rows = np.empty(D.shape[0], dtype=np.int64)
    for v in range(D.shape[0]):
        for w in range(D.shape[1]):
            if D[v, w] != 0.0:
                rows[count] = v
                count += 1
                break
    return rows[:count]


@njit(cache=True)
def _add_blocks(H, K_e, dim):
    """K_e[(i, a), (j, a)] += H[i, j]: the geometric stiffness H (x) I_d."""
    n = H.shape[0]
    for i in range(n):
        for j in range(n):
            for a in range(dim):
                K_e[i * dim + a, j * dim + a] += H[i, j]


@njit(cache=True)
def _report(info, det, t, q):
    """Keep the worst inadmissible point in ``info`` (NaN before any negative value)."""
    worse = np.isnan(det) or (not np.isnan(info[0]) and det < info[0])
    if info[1] < 0 or worse:
        info[0], info[1], info[2] = det, t, q


@njit(cache=True)
def _scatter_vector(dofs, t, f_e, f):
    """f[dofs[t, i]] += f_e[i]."""
    for i in range(f_e.shape[0]):
        f[dofs[t, i]] += f_e[i]


@njit(cache=True)
def _scatter_matrix(dofs, indptr, offsets, t, K_e, data):
    """data[indptr[dofs[t, i d + a]] + offsets[t, i, j] + b] += K_e[i d + a, j d + b] (pattern.py)."""
    n = offsets.shape[1]
    dim = K_e.shape[0] // n
    for i in range(n):
        for a in range(dim):
            row = i * dim + a
            start = indptr[dofs[t, row]]
            for j in range(n):
                base = start + offsets[t, i, j]
                for b in range(dim):
                    data[base + b] += K_e[row, j * dim + b]


@njit(cache=True)
def internal_forces(mode, e, e_previous, dofs, indptr, offsets, dN, W, powers, lengths, x0, local,
                    theta, kind, params, f, data, info):
    """Internal force (and tangent) of one elastic term of a body, added into ``f`` and ``data``.

    ``mode``: :data:`FORCE`, :data:`FORCE_AND_TANGENT`, or :data:`DISCRETE_GRADIENT`
    (f(e_n, e) = int (F_m S_a) : grad v with F_m = (F_n + F)/2, S_a = D (E_n + E)/2
    of the linear law and its derivative in e, which carries the factor 1/2: Simo and
    Tarnow 1992; ``e_previous`` = e_n, unused otherwise). ``e`` (n_dofs,), ``dofs``
    (t, n_local), ``indptr`` and ``offsets`` (t, n, n) of the pattern
    (:class:`~ancf_fem.kernels.pattern.Pattern`), ``dN`` (q, d, n) the local
    derivatives of the unit-length functions at the rule's points, ``W`` (q,) its
    weights, ``powers`` (n, 3), ``lengths`` (t, 3), ``x0`` (t, n, d), ``local`` the law
    acts in the beam frame, ``theta`` (t, q) the thermal strain or an empty (0, 0)
    array, the law (``kind``, ``params``) of :mod:`ancf_fem.kernels.laws`. ``info``
    (3,) returns (det F, element, point) of the worst inadmissible point (element -1
    if none).
    """
    n_elements, n_points = dofs.shape[0], W.shape[0]
    dim, n = dN.shape[1], dN.shape[2]
    n_local, n_voigt = n * dim, 3 if dim == 2 else 6
    tangent = mode != FORCE
    factor = 0.5 if mode == DISCRETE_GRADIENT else 1.0
    thermal = theta.shape[0] > 0
    x, x_previous, scale = np.empty((n, dim)), np.empty((n, dim)), np.empty(n)
    x0_scaled, strain = np.empty((n, dim)), np.empty(n_voigt)
    G = np.empty((dim, n))
    F, F_previous, F_left = np.empty((dim, dim)), np.empty((dim, dim)), np.empty((dim, dim))
    E, E_previous, S = np.empty((dim, dim)), np.empty((dim, dim)), np.zeros((dim, dim))
    S_voigt, D = np.empty(n_voigt), np.empty((n_voigt, n_voigt))
    B, B_left, DB = np.empty((n_voigt, n_local)), np.empty((n_voigt, n_local)), np.empty(
        (n_voigt, n_local))
    f_e, K_e = np.empty(n_local), np.empty((n_local, n_local))
    DF, inverse, M, Q = np.empty((dim, dim)), np.empty((dim, dim)), np.empty((dim, dim)), np.empty(
        (dim, dim))
    SG, H, all_rows = np.empty((dim, n)), np.empty((n, n)), np.arange(dim)
    linear = kind == LINEAR
    if linear:  # constant moduli: D once, and only its nonzero rows in the products
        stress_and_moduli(kind, params, np.zeros((dim, dim)), S_voigt, D, True, strain)
        rows = _nonzero_rows(D)
    else:
        rows = np.arange(n_voigt)
    info[0], info[1], info[2] = np.inf, -1.0, -1.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        if mode == DISCRETE_GRADIENT:
            _gather(e_previous, dofs, t, x_previous)
        scaled_reference(x0, lengths, powers, t, scale, x0_scaled)
        f_e[:] = 0.0
        if tangent:
            K_e[:, :] = 0.0
            H[:, :] = 0.0
        for q in range(n_points):
            dx = material_gradients(x0_scaled, dN, q, scale, local, G, DF, inverse, M, Q) * W[q]
            _gradient(x, G, F)
            det = determinant(F)
            if not det > 0:
                _report(info, det, t, q)
                continue
            theta_q = theta[t, q] if thermal else 0.0
            _strain(F, theta_q, E)
            if mode == DISCRETE_GRADIENT:
                _gradient(x_previous, G, F_previous)
                _strain(F_previous, theta_q, E_previous)
                for a in range(dim):
                    for b in range(dim):
                        E[a, b] = 0.5 * (E[a, b] + E_previous[a, b])
                        F_left[a, b] = 0.5 * (F[a, b] + F_previous[a, b])
            else:
                F_left[:, :] = F
            if not stress_and_moduli(kind, params, E, S_voigt, D, tangent and not linear, strain):
                _report(info, det, t, q)
                continue
            _tensor(S_voigt, S)
            _add_force(F_left, S, G, dx, f_e, M)
            if not tangent:
                continue
            _strain_matrix(G, F, B)
            if mode == DISCRETE_GRADIENT:
                _strain_matrix(G, F_left, B_left)
            _times_moduli(D, B, rows, factor * dx, DB)
            _add_transpose_times(B_left if mode == DISCRETE_GRADIENT else B, DB, rows, K_e)
            _scaled_product(S, G, factor * dx, SG)  # the geometric stiffness g_i . S g_j
            _add_transpose_times(G, SG, all_rows, H)
        _scatter_vector(dofs, t, f_e, f)
        if tangent:
            _add_blocks(H, K_e, dim)
            _scatter_matrix(dofs, indptr, offsets, t, K_e, data)


@njit(cache=True)
def strain_energy(e, dofs, dN, W, powers, lengths, x0, local, theta, kind, params, info):
    """sum_q W(E_m) dx of one elastic term (arguments as :func:`internal_forces`)."""
    n_elements, n_points = dofs.shape[0], W.shape[0]
    dim, n = dN.shape[1], dN.shape[2]
    thermal = theta.shape[0] > 0
    x, scale, G = np.empty((n, dim)), np.empty(n), np.empty((dim, n))
    x0_scaled = np.empty((n, dim))
    F, E = np.empty((dim, dim)), np.empty((dim, dim))
    DF, inverse, M, Q = np.empty((dim, dim)), np.empty((dim, dim)), np.empty((dim, dim)), np.empty(
        (dim, dim))
    info[0], info[1], info[2] = np.inf, -1.0, -1.0
    energy = 0.0
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        scaled_reference(x0, lengths, powers, t, scale, x0_scaled)
        for q in range(n_points):
            dx = material_gradients(x0_scaled, dN, q, scale, local, G, DF, inverse, M, Q) * W[q]
            _gradient(x, G, F)
            det = determinant(F)
            if not det > 0:
                _report(info, det, t, q)
                continue
            _strain(F, theta[t, q] if thermal else 0.0, E)
            energy += energy_density(kind, params, E) * dx
    return energy


@njit(cache=True)
def damping_forces(tangent, alpha, e, edot, dofs, indptr, offsets, dN, W, powers, lengths, x0, local,
                   voigt, f, data_K, data_C):
    """Kelvin-Voigt force S_d = alpha D dE/dt of one term and its Jacobians, added in place.

    With dE/dt = B(F) x' (engineering shear) per point:
    f_d = sum dx B^T S_d, C = d f_d/d x' = sum alpha dx B^T D B (symmetric) and
    K_d = d f_d/d x = sum alpha dx (D B)^T B(dF/dt) + (g S_d g^T) (x) I_d, the last two
    from the F inside dE/dt and in F S_d (forms/damping.py). ``voigt`` is the law's
    Voigt matrix D (n_v, n_v); with ``tangent`` False only f is written.
    """
    n_elements, n_points = dofs.shape[0], W.shape[0]
    dim, n = dN.shape[1], dN.shape[2]
    n_local, n_voigt = n * dim, voigt.shape[0]
    x, xdot, scale = np.empty((n, dim)), np.empty((n, dim)), np.empty(n)
    x0_scaled = np.empty((n, dim))
    x_local = np.empty(n_local)
    G, F, F_dot = np.empty((dim, n)), np.empty((dim, dim)), np.empty((dim, dim))
    S, S_d, E_dot = np.zeros((dim, dim)), np.empty(n_voigt), np.empty(n_voigt)
    B, B_dot, DB = (np.empty((n_voigt, n_local)), np.empty((n_voigt, n_local)),
                    np.empty((n_voigt, n_local)))
    f_e, K_e, C_e = np.empty(n_local), np.empty((n_local, n_local)), np.empty((n_local, n_local))
    DF, inverse, M, Q = np.empty((dim, dim)), np.empty((dim, dim)), np.empty((dim, dim)), np.empty(
        (dim, dim))
    SG, H, all_rows = np.empty((dim, n)), np.empty((n, n)), np.arange(dim)
    rows = _nonzero_rows(voigt)
    for t in range(n_elements):
        _gather(e, dofs, t, x)
        _gather(edot, dofs, t, xdot)
        for i in range(n):
            for a in range(dim):
                x_local[i * dim + a] = xdot[i, a]
        scaled_reference(x0, lengths, powers, t, scale, x0_scaled)
        f_e[:] = 0.0
        if tangent:
            K_e[:, :] = 0.0
            C_e[:, :] = 0.0
            H[:, :] = 0.0
        for q in range(n_points):
            weight = alpha * W[q] * material_gradients(x0_scaled, dN, q, scale, local, G, DF,
                                                       inverse, M, Q)
            _gradient(x, G, F)
            _strain_matrix(G, F, B)
            for w in range(n_voigt):  # dE/dt = B x'
                rate = 0.0
                for column in range(n_local):
                    rate += B[w, column] * x_local[column]
                E_dot[w] = rate
            for v in range(n_voigt):  # S_d = alpha dx D dE/dt
                total = 0.0
                for w in range(n_voigt):
                    total += voigt[v, w] * E_dot[w]
                S_d[v] = weight * total
            for column in range(n_local):
                total = 0.0
                for v in range(n_voigt):
                    total += B[v, column] * S_d[v]
                f_e[column] += total
            if not tangent:
                continue
            _times_moduli(voigt, B, rows, weight, DB)
            _add_transpose_times(B, DB, rows, C_e)
            _gradient(xdot, G, F_dot)
            _strain_matrix(G, F_dot, B_dot)
            _add_transpose_times(DB, B_dot, rows, K_e)  # K_d += (D B)^T B(dF/dt)
            _tensor(S_d, S)
            _scaled_product(S, G, 1.0, SG)
            _add_transpose_times(G, SG, all_rows, H)
        _scatter_vector(dofs, t, f_e, f)
        if tangent:
            _add_blocks(H, K_e, dim)
            _scatter_matrix(dofs, indptr, offsets, t, K_e, data_K)
            _scatter_matrix(dofs, indptr, offsets, t, C_e, data_C)
