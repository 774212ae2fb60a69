"""Compiled force, tangent and strain energy of the Kirchhoff-Love thin plate 3433.

The physics is that of :mod:`ancf_fem.forms.thin_plate` (the definition these
kernels are tested against). At a quadrature point the energy density W
depends only on the surface jet y = (r_1, r_2, r_11, r_12, r_22) (15 numbers),
which is linear in the element's nodal vectors x_k (k = 0..11, 3 components
each, local DOF 3 k + c):

    y_(3 m + c) = sum_k N_mk x_(k c),

N (5, 12) the parameter derivatives (d_1, d_2, d_11, d_12, d_22) of the 12
scalar functions at the point (the table ``rates`` (n_elements, n_points, 5,
12)): the jet of the vector function 3 k + c is N_(., k) in component c, so
the jets B (15, 36) of the forms' assembler are N (x) I_3 and are never
formed. With w = |R_1 x R_2| dx the point's reference area,

    U = sum w W,    f_(k c) = sum w N_mk dW/dy_(3 m + c),
    K_(k c)(l d) = sum w N_mk N_nl d2W/dy_(3 m + c) dy_(3 n + d).

Per point, with the covariant strains eps = (a - a_0) / 2 (a = (r_1.r_1,
r_2.r_2, r_1.r_2)) and kappa = (n.r_11, n.r_22, n.r_12) - b_0 and the
covariant stiffness A = M^T C M of the point (M the forms'
``strain_transformation``, C the plane-stress law), which depend on the
reference only and are tabulated by the caller (``reference`` (t, q, 6) =
(a_0, b_0) from :func:`reference_measures`, ``stiffness`` (t, q, 3, 3)):

    W = (h / 2) eps.A eps + (h^3 / 24) kappa.A kappa,
    dW/dy = deps^T n_eps + dkappa^T n_kappa,   n_eps = h A eps, n_kappa = (h^3 / 12) A kappa,
    d2W/dy2 = h deps^T A deps + (h^3 / 12) dkappa^T A dkappa
              + sum_i n_eps_i d2eps_i + sum_i n_kappa_i d2kappa_i,

the first and second variations of the strains (and of the unit normal n =
g / |g|, g = r_1 x r_2) exactly those of ``forms.thin_plate._Kinematics``
(its docstring has the derivation). The element tangent is built from the
upper triangle of the point Hessians and written out mirrored: exactly
symmetric.

The entry points (:func:`thin_plate_forces`, :func:`jet_derivatives`,
:func:`reference_measures`) stop at the first point with |r_1 x r_2| <= 0
or NaN (no normal; the forms give NaN there) and return it as (element,
point, |r_1 x r_2|), element -1 (:data:`ADMISSIBLE`) for an admissible
state; the outputs are then partly written. As in :mod:`.cable`: NumPy's
error model, the pointwise helpers inlined, the tangent flag a compile-time
constant (``literally``), no array views in the loops.
"""

import numpy as np
from numba import literally, njit

#: The element of an admissible state in the status of the kernels.
ADMISSIBLE = -1
#: Jet offsets of r_11, r_22, r_12: the r_ab of each covariant curvature (kappa_11, kappa_22,
#: kappa_12), as ``forms.thin_plate._CURVATURE_BLOCKS`` (2, 4, 3) times 3.
CURVATURE_OFFSETS = (6, 12, 9)


@njit(cache=True, error_model="numpy", inline="always")
def gather(e, dofs, t, x):
    """The coordinates x_l = e[dofs[t, l]] of element t."""
    for local in range(x.shape[0]):
        x[local] = e[dofs[t, local]]


@njit(cache=True, error_model="numpy", inline="always")
def element_jet(rates, t, q, x, y):
    """y_(3 m + c) = sum_k N_mk x_(3 k + c): the surface jet at point q of element t."""
    for m in range(5):
        for c in range(3):
            value = 0.0
            for k in range(rates.shape[3]):
                value += rates[t, q, m, k] * x[3 * k + c]
            y[3 * m + c] = value


@njit(cache=True, error_model="numpy", inline="always")
def unit_normal(y, n):
    """n = g / s of g = r_1 x r_2 into ``n``; returns s = |g| (not > 0: no normal)."""
    g0 = y[1] * y[5] - y[2] * y[4]
    g1 = y[2] * y[3] - y[0] * y[5]
    g2 = y[0] * y[4] - y[1] * y[3]
    s = np.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
    n[0], n[1], n[2] = g0 / s, g1 / s, g2 / s
    return s


@njit(cache=True, error_model="numpy", inline="always")
def surface_measures(y, n, measures, t, q):
    """measures[t, q] = (r_1.r_1, r_2.r_2, r_1.r_2, n.r_11, n.r_22, n.r_12); returns |r_1 x r_2|."""
    s = unit_normal(y, n)
    a11, a22, a12 = 0.0, 0.0, 0.0
    for c in range(3):
        a11 += y[c] * y[c]
        a22 += y[3 + c] * y[3 + c]
        a12 += y[c] * y[3 + c]
    measures[t, q, 0], measures[t, q, 1], measures[t, q, 2] = a11, a22, a12
    for i in range(3):
        offset = CURVATURE_OFFSETS[i]
        measures[t, q, 3 + i] = n[0] * y[offset] + n[1] * y[offset + 1] + n[2] * y[offset + 2]
    return s


@njit(cache=True, error_model="numpy", inline="always")
def plate_density(y, reference, stiffness, t, q, h, tangent, n, current, G, dn, deps, dkappa,
                  strains, forces, work, small, gradient, H):
    """W of the jet ``y`` (15) at point q of element t; dW/dy into ``gradient`` (15) and, if
    ``tangent``, d2W/dy2 into ``H`` (15, 15).

    ``reference`` (t, q, 6) the reference's (a_0, b_0) (:func:`reference_measures`),
    ``stiffness`` (t, q, 3, 3) A = M^T C M, ``h`` the thickness. Scratch: n (3), current
    (1, 1, 6), G, dn (3, 6), deps, dkappa (3, 15), strains, forces (6), work (6, 15), small
    (4, 6). Returns (W, s), s = |r_1 x r_2| (if not s > 0 the outputs are meaningless).
    """
    s = surface_measures(y, n, current, 0, 0)
    # covariant strains (eps_11, eps_22, eps_12, kappa_11, kappa_22, kappa_12) and their
    # conjugates n_eps = h A eps, n_kappa = (h^3 / 12) A kappa
    for i in range(3):
        strains[i] = 0.5 * (current[0, 0, i] - reference[t, q, i])
        strains[3 + i] = current[0, 0, 3 + i] - reference[t, q, 3 + i]
    bending = h * h * h / 12.0
    energy = 0.0
    for i in range(3):
        membrane, moment = 0.0, 0.0
        for j in range(3):
            membrane += stiffness[t, q, i, j] * strains[j]
            moment += stiffness[t, q, i, j] * strains[3 + j]
        forces[i], forces[3 + i] = h * membrane, bending * moment
        energy += 0.5 * (strains[i] * forces[i] + strains[3 + i] * forces[3 + i])
    # G = dg/d(r_1, r_2) = [-[r_2]x, [r_1]x] (3, 6), [a]x b = a x b; dn = P G / s, P = I - n n^T
    for half in range(2):
        sign = -1.0 if half == 0 else 1.0
        base = 3 - 3 * half  # -[r_2]x in the columns of r_1, [r_1]x in those of r_2
        col = 3 * half
        G[0, col], G[0, col + 1], G[0, col + 2] = 0.0, -sign * y[base + 2], sign * y[base + 1]
        G[1, col], G[1, col + 1], G[1, col + 2] = sign * y[base + 2], 0.0, -sign * y[base]
        G[2, col], G[2, col + 1], G[2, col + 2] = -sign * y[base + 1], sign * y[base], 0.0
    for j in range(6):
        ng = n[0] * G[0, j] + n[1] * G[1, j] + n[2] * G[2, j]
        for a in range(3):
            dn[a, j] = (G[a, j] - n[a] * ng) / s
    # first variations, rows (11, 22, 12): d eps_ab = (r_a . u_b + r_b . u_a) / 2,
    # d kappa_ab = b . dn + n . u_ab
    for i in range(3):
        for j in range(15):
            deps[i, j] = 0.0
            dkappa[i, j] = 0.0
    for c in range(3):
        deps[0, c] = y[c]
        deps[1, 3 + c] = y[3 + c]
        deps[2, c] = 0.5 * y[3 + c]
        deps[2, 3 + c] = 0.5 * y[c]
    for i in range(3):
        offset = CURVATURE_OFFSETS[i]
        for j in range(6):
            dkappa[i, j] = (y[offset] * dn[0, j] + y[offset + 1] * dn[1, j]
                            + y[offset + 2] * dn[2, j])
        for c in range(3):
            dkappa[i, offset + c] = n[c]
    for j in range(15):
        value = 0.0
        for i in range(3):
            value += deps[i, j] * forces[i] + dkappa[i, j] * forces[3 + i]
        gradient[j] = value
    if tangent:
        # h deps^T A deps + (h^3 / 12) dkappa^T A dkappa, upper triangle
        for i in range(3):
            for k in range(15):
                membrane, curving = 0.0, 0.0
                for j in range(3):
                    membrane += stiffness[t, q, i, j] * deps[j, k]
                    curving += stiffness[t, q, i, j] * dkappa[j, k]
                work[i, k] = h * membrane
                work[3 + i, k] = bending * curving
        for j in range(15):
            for k in range(j, 15):
                value = 0.0
                for i in range(3):
                    value += deps[i, j] * work[i, k] + dkappa[i, j] * work[3 + i, k]
                H[j, k] = value
        # sum_i n_eps_i d2eps_i: d2 eps_ab [u, v] = (u_a . v_b + u_b . v_a) / 2
        for c in range(3):
            H[c, c] += forces[0]
            H[3 + c, 3 + c] += forces[1]
            H[c, 3 + c] += 0.5 * forces[2]
        # sum_i n_kappa_i d2kappa_i, linear in the b_i: with b = sum_i n_kappa_i b_i,
        # c = P b / s, p = G^T n, q = G^T c (small rows 0 to 3)
        nb = 0.0
        for c in range(3):
            value = 0.0
            for i in range(3):
                value += forces[3 + i] * y[CURVATURE_OFFSETS[i] + c]
            small[0, c] = value
            nb += n[c] * value
        for c in range(3):
            small[1, c] = (small[0, c] - n[c] * nb) / s
        for j in range(6):
            pj, qj = 0.0, 0.0
            for a in range(3):
                pj += G[a, j] * n[a]
                qj += G[a, j] * small[1, a]
            small[2, j], small[3, j] = pj, qj
        # b . d2n on (r_1, r_2): -(q p^T + p q^T) / s - (n . b) dn^T dn + the [c]x blocks
        for j in range(6):
            for k in range(j, 6):
                value = 0.0
                for a in range(3):
                    value += dn[a, j] * dn[a, k]
                H[j, k] += (-(small[3, j] * small[2, k] + small[2, j] * small[3, k]) / s
                            - nb * value)
        c0, c1, c2 = small[1, 0], small[1, 1], small[1, 2]
        # block[0:3, 3:6] -= [c]x
        H[0, 4] += c2
        H[0, 5] -= c1
        H[1, 3] -= c2
        H[1, 5] += c0
        H[2, 3] += c1
        H[2, 4] -= c0
        # dn[u] . v_ab + dn[v] . u_ab: the (r_1, r_2) x r_ab blocks (upper: rows 0:6)
        for i in range(3):
            offset = CURVATURE_OFFSETS[i]
            m = forces[3 + i]
            for a in range(3):
                for j in range(6):
                    H[j, offset + a] += m * dn[a, j]
        for j in range(15):
            for k in range(j):
                H[j, k] = H[k, j]
    return energy, s


@njit(cache=True, error_model="numpy", inline="always")
def add_element_force(rates, t, q, weight, gradient, f_e):
    """f_(3 k + c) += weight sum_m N_mk g_(3 m + c) at point q of element t."""
    for k in range(rates.shape[3]):
        for m in range(5):
            w = weight * rates[t, q, m, k]
            for c in range(3):
                f_e[3 * k + c] += w * gradient[3 * m + c]


@njit(cache=True, error_model="numpy", inline="always")
def add_element_matrix(rates, t, q, weight, H, T, K_e):
    """K_(3 k + c)(col) += weight sum_mn N_mk H_(3 m + c)(3 n + d) N_nl, col = 3 l + d >= row.

    In two products through the scratch T (15, 36): T = H (N (x) I_3), then the upper triangle
    of weight (N (x) I_3)^T T.
    """
    n_scalar = rates.shape[3]
    for row in range(15):
        for l in range(n_scalar):
            for d in range(3):
                value = 0.0
                for m in range(5):
                    value += H[row, 3 * m + d] * rates[t, q, m, l]
                T[row, 3 * l + d] = value
    for k in range(n_scalar):
        for c in range(3):
            row = 3 * k + c
            for column in range(row, 3 * n_scalar):
                value = 0.0
                for m in range(5):
                    value += rates[t, q, m, k] * T[3 * m + c, column]
                K_e[row, column] += weight * value


@njit(cache=True, error_model="numpy")
def plate_terms(tangent, e, dofs, rates, weights, reference, stiffness, h, f, local):
    """Energy, force (added into ``f``) and, if ``tangent``, element tangents (into ``local``).

    ``e`` (n_dofs,), ``dofs`` (n_elements, 36) the global DOF of each local DOF 3 k + c,
    ``rates`` (n_elements, n_points, 5, 12) the scalar functions' jets N, ``weights``
    (n_elements, n_points) w = |R_1 x R_2| dx, ``reference`` (n_elements, n_points, 6) and
    ``stiffness`` (n_elements, n_points, 3, 3) as for :func:`plate_density`, ``h`` the
    thickness, ``local`` (n_elements, 36, 36) written (not added; symmetric). ``tangent`` is a
    compile-time constant of :func:`thin_plate_forces`. Returns (U, element, point, s): element
    :data:`ADMISSIBLE` or the first point with |r_1 x r_2| = s not > 0.
    """
    literally(tangent)
    n_elements, n_local = dofs.shape
    x, y, n, current = np.empty(n_local), np.empty(15), np.empty(3), np.empty((1, 1, 6))
    G, dn, deps, dkappa = np.empty((3, 6)), np.empty((3, 6)), np.empty((3, 15)), np.empty((3, 15))
    strains, forces, work, small = np.empty(6), np.empty(6), np.empty((6, 15)), np.empty((4, 6))
    gradient, H, T = np.empty(15), np.empty((15, 15)), np.empty((15, n_local))
    f_e, K_e = np.zeros(n_local), np.zeros((n_local, n_local))
    energy = 0.0
    for t in range(n_elements):
        gather(e, dofs, t, x)
        for q in range(rates.shape[1]):
            element_jet(rates, t, q, x, y)
            W, s = plate_density(y, reference, stiffness, t, q, h, tangent, n, current, G, dn,
                                 deps, dkappa, strains, forces, work, small, gradient, H)
            if not s > 0.0:
                return energy, t, q, s
            weight = weights[t, q]
            energy += weight * W
            add_element_force(rates, t, q, weight, gradient, f_e)
            if tangent:
                add_element_matrix(rates, t, q, weight, H, T, K_e)
        for l in range(n_local):
            f[dofs[t, l]] += f_e[l]
            f_e[l] = 0.0
        if tangent:
            for row in range(n_local):
                for column in range(row, n_local):
                    value = K_e[row, column]
                    local[t, row, column] = value
                    local[t, column, row] = value
                    K_e[row, column] = 0.0
    return energy, ADMISSIBLE, -1, 0.0


@njit(cache=True, error_model="numpy")
def thin_plate_forces(tangent, e, dofs, rates, weights, reference, stiffness, h, f, local):
    """:func:`plate_terms`: the energy, the force and, if ``tangent``, the element tangents."""
    if tangent:
        return plate_terms(True, e, dofs, rates, weights, reference, stiffness, h, f, local)
    return plate_terms(False, e, dofs, rates, weights, reference, stiffness, h, f, local)


@njit(cache=True, error_model="numpy")
def jet_derivatives(jets, reference, stiffness, h, W, gradient, hessian):
    """W (t, q), dW/dy (t, q, 15) and d2W/dy2 (t, q, 15, 15) of the jets (t, q, 15), written.

    The point function of :func:`plate_terms` on given jets (``reference``, ``stiffness`` as
    there): what the tests compare with the forms' point functions. Returns (element, point,
    s) as :func:`plate_terms`.
    """
    y, n, current = np.empty(15), np.empty(3), np.empty((1, 1, 6))
    G, dn, deps, dkappa = np.empty((3, 6)), np.empty((3, 6)), np.empty((3, 15)), np.empty((3, 15))
    strains, forces, work, small = np.empty(6), np.empty(6), np.empty((6, 15)), np.empty((4, 6))
    g, H = np.empty(15), np.empty((15, 15))
    for t in range(jets.shape[0]):
        for q in range(jets.shape[1]):
            for j in range(15):
                y[j] = jets[t, q, j]
            energy, s = plate_density(y, reference, stiffness, t, q, h, True, n, current, G, dn,
                                      deps, dkappa, strains, forces, work, small, g, H)
            if not s > 0.0:
                return t, q, s
            W[t, q] = energy
            for j in range(15):
                gradient[t, q, j] = g[j]
                for k in range(15):
                    hessian[t, q, j, k] = H[j, k]
    return ADMISSIBLE, -1, 0.0


@njit(cache=True, error_model="numpy")
def reference_measures(jets, measures):
    """measures[t, q] = (a_0, b_0) = (R_1.R_1, R_2.R_2, R_1.R_2, N.R_11, N.R_22, N.R_12) of the
    reference jets (t, q, 15), written. Returns (element, point, s) as :func:`plate_terms`."""
    y, n = np.empty(15), np.empty(3)
    for t in range(jets.shape[0]):
        for q in range(jets.shape[1]):
            for j in range(15):
                y[j] = jets[t, q, j]
            s = surface_measures(y, n, measures, t, q)
            if not s > 0.0:
                return t, q, s
    return ADMISSIBLE, -1, 0.0
