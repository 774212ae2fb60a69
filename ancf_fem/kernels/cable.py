"""Compiled force, tangent, strain energy and Kelvin-Voigt damping of the ANCF cables.

The physics is that of :mod:`ancf_fem.forms.cable` (the definition these
kernels are tested against). At a quadrature point a cable's energy density
depends only on z = (a, b) = (r', r'') (the axial term on a alone), which is
linear in the element's nodal vectors x_i (i = 0..3, dim components each):

    a_c = sum_i N_0i x_(i c),    b_c = sum_i N_1i x_(i c),

with N the first and second derivatives of the four scalar Hermite functions
at the point (the tables ``rates`` (n_elements, n_points, orders, 4)) and the
local DOF of x_(i c) at i dim + c. With W(z) the energy per unit reference
length and dx the point's weight,

    U = sum W dx,    f_(i c) = sum dx N_ki dW/dz_(k c),
    K_(i c)(j d) = sum dx N_ki N_lj d2W/dz_(k c) dz_(l d),

z-space vectors and matrices stored flat (index k dim + c). The pointwise
functions give the measures with their gradients and Hessians in z. Cross
products use the Levi-Civita form (a x b)_k = eps_kcd a_c b_d, which in 2D
is the single component k = 0 with eps_0cd = [[0, 1], [-1, 0]] (the scalar
a_1 b_2 - a_2 b_1), so the same functions serve planar cables (m = 1
curvature component) and 3D cables (m = 3).

The entry points (:data:`FORCES` of a planar and of a 3D cable,
:func:`planar_cable_damping`) loop over the elements, and in each over the
points of the axial and then of the bending rule, and ADD into the caller's
arrays: the force into ``f`` (n_dofs,) at ``dofs`` (n_elements, 4 dim), the
matrices into CSR values ``data`` (nnz,) through ``indptr`` and ``offsets``
(:class:`ancf_fem.kernels.pattern.Pattern`), so that several bodies can
share one global array. They stop at the first point with |r'|^2 <= 0 or NaN
(the measures divide by |r'|) and report it in a status (term, element,
point, |r'|^2): term 0 the axial and 1 the bending rule, -1
(:data:`ADMISSIBLE`) for an admissible state; the arrays are then partly
written.

Speed (measured on a planar cable of 16 elements, force and tangent): the
atomic reference counting of arrays first took 36 % of the time, in
NRT_incref/decref. numba's pass that removes it fails on views, on
exception paths and on array-taking calls inside a branch on a runtime
value, so here: NumPy's error model everywhere (a division by zero gives
inf or NaN instead of raising: 4 ns per engineering strain against 40 ns);
the array-taking pointwise functions inlined (numba IR) and called
unconditionally, the choices inside them (Green or engineering strain, 2D or
3D moment) as scalar selects; no slices or row views in the loops (arrays
and indices instead). The tangent flag and the dimension are compile-time
constants of the bodies (:func:`cable_terms`, :func:`damping_terms`, through
``literally``): with constant sizes the small loops unroll (23 -> 12 us).
Cold compilation: about 9 s for the forces of each dimension and 19 s for
the damping (numba's inlining and LLVM), cached afterwards.
"""

from math import sqrt

import numpy as np
from numba import literally, njit

#: The status term of an admissible state.
ADMISSIBLE = -1


@njit(cache=True, error_model="numpy")
def levi_civita(k, c, d, dim):
    """eps_kcd of (a x b)_k = eps_kcd a_c b_d: d - c in 2D (k = 0), (k - c)(c - d)(d - k) / 2 in 3D."""
    if dim == 2:
        return float(d - c)
    return 0.5 * (k - c) * (c - d) * (d - k)


@njit(cache=True, error_model="numpy")
def curvature_components(dim):
    """m: 1 (the signed curvature) in 2D, 3 (the curvature vector) in 3D."""
    return 1 if dim == 2 else 3


@njit(cache=True, error_model="numpy", inline="always")
def squared_norm(a):
    """a . a."""
    value = 0.0
    for c in range(a.shape[0]):
        value += a[c] * a[c]
    return value


@njit(cache=True, error_model="numpy", inline="always")
def gather(e, dofs, t, x):
    """The coordinates x_l = e[dofs[t, l]] of element t."""
    for local in range(x.shape[0]):
        x[local] = e[dofs[t, local]]


@njit(cache=True, error_model="numpy", inline="always")
def centreline_rates(rates, t, q, x, a, b):
    """a = r' and, on a rule with second derivatives, b = r'' at point q of element t: sum_i N_ki x_i."""
    dim = a.shape[0]
    for k in range(rates.shape[2]):
        for c in range(dim):
            value = 0.0
            for i in range(4):
                value += rates[t, q, k, i] * x[i * dim + c]
            if k == 0:
                a[c] = value
            else:
                b[c] = value


@njit(cache=True, error_model="numpy")
def engineering_strain(norm):
    """eps = |a| - 1 of the tangent a = r' and (alpha, beta) of its derivatives (:func:`axial_strain`).

    d eps/da = a / |a| and d2 eps/da2 = (I - a a^T / |a|^2) / |a|: alpha = 1 / |a|, beta = 1 / |a|^3.
    """
    inverse = 1.0 / norm
    return norm - 1.0, inverse, inverse * inverse * inverse


@njit(cache=True, error_model="numpy")
def green_strain(norm):
    """eps = (|a|^2 - 1) / 2 of the tangent a = r' and (alpha, beta) = (1, 0): d eps/da = a, d2 eps/da2 = I."""
    return 0.5 * (norm * norm - 1.0), 1.0, 0.0  # |a|^2 as the square of |a|, as the forms compute it


@njit(cache=True, error_model="numpy", inline="always")
def axial_strain(a, green, gradient, hessian):
    """The Green (``green``) or engineering strain eps of a = r'.

    Writes d eps/da = alpha a (dim,) and d2 eps/da2 = alpha I - beta a a^T (dim, dim).
    """
    dim = a.shape[0]
    norm = sqrt(squared_norm(a))
    eps, alpha, beta = green_strain(norm) if green else engineering_strain(norm)
    for c in range(dim):
        gradient[c] = alpha * a[c]
        for d in range(dim):
            hessian[c, d] = (alpha if c == d else 0.0) - beta * a[c] * a[d]
    return eps


@njit(cache=True, error_model="numpy")
def curvature_factor(aa, power):
    """g = |a|^-p of |a|^2: 1 / |a|^2 (p = 2) and 1 / (|a|^2 |a|) (p = 3) without pow (10 ns a call)."""
    if power == 2.0:
        return 1.0 / aa
    if power == 3.0:
        return 1.0 / (aa * sqrt(aa))
    return aa ** (-0.5 * power)


@njit(cache=True, error_model="numpy", inline="always")
def curvature(a, b, aa, power, kappa, jacobian):
    """kappa = (a x b) g, g = |a|^-p, of a = r', b = r''; writes kappa (m,) and J = d kappa/dz (m, 2 dim).

    p = 2 is the "elastica", p = 3 the "geometric" curvature; ``aa`` =
    |a|^2 > 0. With c = a x b, dc_k/da_c = eps_kcd b_d, dc_k/db_c =
    eps_kdc a_d, dg/da = -p g a~ and a~ = a / |a|^2:

        J_a = g dc/da - p kappa (x) a~,    J_b = g dc/db.

    Returns g.
    """
    dim = a.shape[0]
    g, inverse = curvature_factor(aa, power), 1.0 / aa
    for k in range(kappa.shape[0]):
        cross = 0.0
        for c in range(dim):
            for d in range(dim):
                cross += levi_civita(k, c, d, dim) * a[c] * b[d]
        kappa[k] = cross * g
        for c in range(dim):
            dc_da, dc_db = 0.0, 0.0
            for d in range(dim):
                dc_da += levi_civita(k, c, d, dim) * b[d]
                dc_db += levi_civita(k, d, c, dim) * a[d]
            jacobian[k, c] = g * dc_da - power * kappa[k] * (a[c] * inverse)
            jacobian[k, dim + c] = g * dc_db
    return g


@njit(cache=True, error_model="numpy", inline="always")
def curvature_hessian(a, aa, g, power, kappa, s, v, j, tangent, hessian):
    """d2 (s . kappa)/dz2 (2 dim, 2 dim) for a fixed s (m,) with v = J^T s, k = s . kappa.

    Differentiating J once more and writing g dc/da back in terms of J_a
    (E(s)_cd = s_k eps_kcd, so that s . (u x w) = u^T E(s) w):

        d2/da2  = -p (a~ (x) v_a + v_a (x) a~) + p (2 - p) k a~ (x) a~ - p k / |a|^2 I,
        d2/da db = g E(s) - p a~ (x) v_b,      d2/db2 = 0.

    ``v`` is row ``j`` of a 2D array (2 dim columns). Only if ``tangent``.
    """
    dim = a.shape[0]
    inverse = 1.0 / aa
    k = 0.0
    for l in range(s.shape[0]):
        k += s[l] * kappa[l]
    if tangent:
        for c in range(dim):
            for d in range(dim):
                a_c, a_d = a[c] * inverse, a[d] * inverse
                block = (-power * (a_c * v[j, d] + v[j, c] * a_d)
                         + power * (2.0 - power) * k * a_c * a_d)
                if c == d:
                    block -= power * k * inverse
                hessian[c, d] = block
                moment = 0.0
                for l in range(s.shape[0]):
                    moment += s[l] * levi_civita(l, c, d, dim)
                mixed = g * moment - power * a_c * v[j, dim + d]
                hessian[c, dim + d] = mixed
                hessian[dim + d, c] = mixed
                hessian[dim + c, dim + d] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def bending_moment(kappa, kappa0, s, C):
    """The moment per EI, s = dW/dkappa / EI, and C = d2W/dkappa2 / EI, written into s (m,), C (m, m).

    2D (m = 1): ``kappa0`` is the signed kappa_0, s = kappa - kappa_0 and
    C = 1. 3D: ``kappa0`` = |kappa_0| (0 for a straight reference),
    n = kappa / |kappa| and rho = |kappa_0| / |kappa| (both 0 at kappa = 0),
    s = kappa - |kappa_0| n and C = (1 - rho) I + rho n n^T, so that
    W / EI = |s|^2 / 2 = (|kappa| - |kappa_0|)^2 / 2.
    """
    m = kappa.shape[0]
    planar = m == 1
    size = sqrt(squared_norm(kappa))
    scale = 1.0 / size if size > 0.0 else 0.0
    rho = 0.0 if planar else kappa0 * scale
    for j in range(m):
        n_j = 1.0 if planar else kappa[j] * scale  # 2D: s = kappa - kappa_0 1, C = 1
        s[j] = kappa[j] - kappa0 * n_j
        for l in range(m):
            n_l = 1.0 if planar else kappa[l] * scale
            C[j, l] = ((1.0 - rho) if j == l else 0.0) + rho * n_j * n_l


@njit(cache=True, error_model="numpy", inline="always")
def axial_density(a, eps0, theta, green, tangent, d_eps, dd_eps, gradient, hessian):
    """W / EA = eps_m^2 / 2 of eps_m = eps(a) - eps0 - theta; writes its gradient and Hessian in a.

    d(W / EA)/da = eps_m d eps and d2(W / EA)/da2 = d eps (x) d eps + eps_m d2 eps
    (the latter only if ``tangent``).
    """
    dim = a.shape[0]
    eps = axial_strain(a, green, d_eps, dd_eps) - eps0 - theta
    for c in range(dim):
        gradient[c] = eps * d_eps[c]
        if tangent:
            for d in range(dim):
                hessian[c, d] = d_eps[c] * d_eps[d] + eps * dd_eps[c, d]
    return 0.5 * eps * eps


@njit(cache=True, error_model="numpy", inline="always")
def bending_density(a, b, aa, kappa0, power, tangent, kappa, J, s, C, v, gradient, hessian):
    """W / EI = |s|^2 / 2 of the moment s per EI (:func:`bending_moment`); its gradient and Hessian in z.

    d(W / EI)/dz = J^T s and d2(W / EI)/dz2 = J^T C J + d2 (s . kappa)/dz2
    (the latter only if ``tangent``), J = d kappa/dz, aa = |a|^2 > 0. ``v``
    (1, 2 dim) is scratch for J^T s.
    """
    n_z, m = 2 * a.shape[0], kappa.shape[0]
    g = curvature(a, b, aa, power, kappa, J)
    bending_moment(kappa, kappa0, s, C)
    for y in range(n_z):
        value = 0.0
        for j in range(m):
            value += J[j, y] * s[j]
        v[0, y] = value
        gradient[y] = value
    curvature_hessian(a, aa, g, power, kappa, s, v, 0, tangent, hessian)
    if tangent:
        for y in range(n_z):
            for w in range(n_z):
                value = 0.0
                for j in range(m):
                    for l in range(m):
                        value += J[j, y] * C[j, l] * J[l, w]
                hessian[y, w] += value
    return 0.5 * squared_norm(s)


@njit(cache=True, error_model="numpy", inline="always")
def add_element_force(rates, t, q, weight, gradient, f_e):
    """f_(i c) += weight sum_k N_ki g_(k c) of a z-space vector g at point q of element t."""
    dim = f_e.shape[0] // 4
    for i in range(4):
        for k in range(rates.shape[2]):
            w = weight * rates[t, q, k, i]
            for c in range(dim):
                f_e[i * dim + c] += w * gradient[k * dim + c]


@njit(cache=True, error_model="numpy", inline="always")
def add_element_matrix(rates, t, q, weight, H, symmetric, tangent, T, K_e):
    """K_(i c)(j d) += weight sum_kl N_ki N_lj H_(k c)(l d) of a z-space matrix H at point q of element t.

    In two products, T_(k c)(j d) = sum_l H_(k c)(l d) N_lj (scratch T
    (orders dim, 4 dim)) and K_(i c)(j d) += weight sum_k N_ki T_(k c)(j d).
    A ``symmetric`` H gives a symmetric K: only its upper triangle (column >=
    row) is added (:func:`scatter_matrix`). Only if ``tangent``.
    """
    orders, n_local = rates.shape[2], K_e.shape[0]
    dim = n_local // 4
    if tangent:
        for y in range(orders * dim):
            for j in range(4):
                for d in range(dim):
                    value = 0.0
                    for l in range(orders):
                        value += H[y, l * dim + d] * rates[t, q, l, j]
                    T[y, j * dim + d] = value
        for i in range(4):
            for c in range(dim):
                row = i * dim + c
                for column in range(row if symmetric else 0, n_local):
                    value = 0.0
                    for k in range(orders):
                        value += rates[t, q, k, i] * T[k * dim + c, column]
                    K_e[row, column] += weight * value


@njit(cache=True, error_model="numpy", inline="always")
def scatter_vector(f_e, dofs, t, f):
    """f[dofs[t, l]] += f_e[l] of element t; zeroes f_e."""
    for local in range(f_e.shape[0]):
        f[dofs[t, local]] += f_e[local]
        f_e[local] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def scatter_matrix(K_e, dofs, indptr, offsets, t, symmetric, tangent, data):
    """data[indptr[dofs[t, i d + a]] + offsets[t, i, j] + b] += K_e[i d + a, j d + b] (pattern.py).

    Of element t; zeroes K_e. Of a ``symmetric`` K_e only the upper triangle
    is read. Only if ``tangent``.
    """
    n_local = K_e.shape[0]
    dim = n_local // 4
    if tangent:
        for row in range(n_local):
            start = indptr[dofs[t, row]]
            for j in range(4):
                base = start + offsets[t, row // dim, j]
                for b in range(dim):
                    column = j * dim + b
                    if symmetric and column < row:
                        data[base + b] += K_e[column, row]
                    else:
                        data[base + b] += K_e[row, column]
        for row in range(n_local):
            for column in range(n_local):
                K_e[row, column] = 0.0


@njit(cache=True, error_model="numpy")
def cable_terms(tangent, dim, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta, EA,
                green, bending_rates, bending_dx, kappa0, EI, power, f, data):
    """Internal force (into ``f``) and, if ``tangent``, tangent (into ``data``) of the coordinates e.

    The axial term W = EA eps_m^2 / 2 on its rule (``axial_rates`` (t, q, 1,
    4), ``axial_dx``, the reference strain ``eps0`` and the thermal strain
    ``theta`` (t, q)) and the bending term W = EI |s|^2 / 2 on its rule
    (``bending_rates`` (t, q, 2, 4), ``bending_dx``, ``kappa0`` (t, q):
    signed in 2D, |kappa_0| in 3D); ``green`` selects the axial strain,
    ``power`` the curvature. ``tangent`` and ``dim`` (2 or 3) are
    compile-time constants of the entry points. Returns (U, term, element,
    point, |r'|^2).
    """
    literally(tangent)
    literally(dim)
    n_elements, n_local = dofs.shape[0], 4 * dim
    m = curvature_components(dim)
    x, a, b = np.empty(n_local), np.empty(dim), np.empty(dim)
    gradient, H = np.empty(2 * dim), np.empty((2 * dim, 2 * dim))
    d_eps, dd_eps = np.empty(dim), np.empty((dim, dim))
    kappa, J, s, C = np.empty(m), np.empty((m, 2 * dim)), np.empty(m), np.empty((m, m))
    v, T = np.empty((1, 2 * dim)), np.empty((2 * dim, n_local))
    f_e, K_e = np.zeros(n_local), np.zeros((n_local, n_local))
    energy = 0.0
    for t in range(n_elements):
        gather(e, dofs, t, x)
        for q in range(axial_rates.shape[1]):
            centreline_rates(axial_rates, t, q, x, a, b)
            aa = squared_norm(a)
            if not aa > 0.0:
                return energy, 0, t, q, aa
            weight = EA * axial_dx[t, q]
            energy += weight * axial_density(a, eps0[t, q], theta[t, q], green, tangent, d_eps,
                                             dd_eps, gradient, H)
            add_element_force(axial_rates, t, q, weight, gradient, f_e)
            add_element_matrix(axial_rates, t, q, weight, H, True, tangent, T, K_e)
        for q in range(bending_rates.shape[1]):
            centreline_rates(bending_rates, t, q, x, a, b)
            aa = squared_norm(a)
            if not aa > 0.0:
                return energy, 1, t, q, aa
            weight = EI * bending_dx[t, q]
            energy += weight * bending_density(a, b, aa, kappa0[t, q], power, tangent, kappa, J, s,
                                               C, v, gradient, H)
            add_element_force(bending_rates, t, q, weight, gradient, f_e)
            add_element_matrix(bending_rates, t, q, weight, H, True, tangent, T, K_e)
        scatter_vector(f_e, dofs, t, f)
        scatter_matrix(K_e, dofs, indptr, offsets, t, True, tangent, data)
    return energy, ADMISSIBLE, -1, -1, 0.0


@njit(cache=True, error_model="numpy")
def planar_cable_forces(tangent, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta, EA,
                        green, bending_rates, bending_dx, kappa0, EI, power, f, data):
    """:func:`cable_terms` of a planar cable: the force and, if ``tangent``, the tangent."""
    if tangent:
        return cable_terms(True, 2, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta,
                           EA, green, bending_rates, bending_dx, kappa0, EI, power, f, data)
    return cable_terms(False, 2, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta, EA,
                       green, bending_rates, bending_dx, kappa0, EI, power, f, data)


@njit(cache=True, error_model="numpy")
def spatial_cable_forces(tangent, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta,
                         EA, green, bending_rates, bending_dx, kappa0, EI, power, f, data):
    """:func:`cable_terms` of a 3D cable: the force and, if ``tangent``, the tangent."""
    if tangent:
        return cable_terms(True, 3, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta,
                           EA, green, bending_rates, bending_dx, kappa0, EI, power, f, data)
    return cable_terms(False, 3, e, dofs, indptr, offsets, axial_rates, axial_dx, eps0, theta, EA,
                       green, bending_rates, bending_dx, kappa0, EI, power, f, data)


@njit(cache=True, error_model="numpy", inline="always")
def kelvin_voigt(J, j, H, adot, bdot, coefficient, tangent, gradient, K, C):
    """Adds the Kelvin-Voigt terms of one scalar measure m (eps or a curvature component).

    With J = dm/dz (row ``j`` of ``J``), H = d2m/dz2 (n_z = dim for eps, 2 dim
    for kappa), z' = (a', b') and the rate m' = J . z', the damping force is
    c m' J (c = alpha EA or alpha EI), so with g = H z'

        gradient += c m' J,    K += c (m' H + J (x) g),    C += c J (x) J,

    the z-space force and its position and velocity Jacobians (these only if ``tangent``).
    """
    dim, n_z = adot.shape[0], H.shape[0]
    rate = 0.0
    for y in range(n_z):
        rate += J[j, y] * (adot[y] if y < dim else bdot[y - dim])
    for w in range(n_z):
        gradient[w] += coefficient * rate * J[j, w]
        if tangent:
            Hz = 0.0
            for u in range(n_z):
                Hz += H[w, u] * (adot[u] if u < dim else bdot[u - dim])
            for y in range(n_z):
                K[y, w] += coefficient * (rate * H[y, w] + J[j, y] * Hz)
                C[y, w] += coefficient * J[j, y] * J[j, w]


@njit(cache=True, error_model="numpy", inline="always")
def add_damping_arrays(rates, t, q, weight, tangent, gradient, K, C, T, f_e, K_e, C_e):
    """The z-space damping force and Jacobians of a point into the element arrays; zeroes them."""
    add_element_force(rates, t, q, weight, gradient, f_e)
    add_element_matrix(rates, t, q, weight, K, False, tangent, T, K_e)
    add_element_matrix(rates, t, q, weight, C, True, tangent, T, C_e)
    for y in range(gradient.shape[0]):
        gradient[y] = 0.0
        for w in range(gradient.shape[0]):
            K[y, w] = 0.0
            C[y, w] = 0.0


@njit(cache=True, error_model="numpy")
def damping_terms(tangent, dim, e, edot, dofs, indptr, offsets, axial_rates, axial_dx, EA, green,
                  bending_rates, bending_dx, EI, power, alpha, f, data_K, data_C):
    """Kelvin-Voigt force of the rates of eps and kappa (into ``f``), K_d (``data_K``) and C (``data_C``).

    f_d = alpha (EA eps' d eps + EI J^T kappa') on the two rules (tables as
    in :func:`cable_terms`), each measure through :func:`kelvin_voigt`: eps
    with d eps and d2 eps, each curvature component kappa_j with its row of
    J and d2 kappa_j/dz2 = :func:`curvature_hessian` at s = e_j. K_d =
    d f_d/de and C = d f_d/de' only if ``tangent``; ``tangent`` and ``dim``
    as for :func:`cable_terms`. Returns (term, element, point, |r'|^2).
    """
    literally(tangent)
    literally(dim)
    n_elements, n_local = dofs.shape[0], 4 * dim
    m = curvature_components(dim)
    x, xdot = np.empty(n_local), np.empty(n_local)
    a, b, adot, bdot = np.empty(dim), np.empty(dim), np.empty(dim), np.empty(dim)
    dd_eps, unit = np.empty((dim, dim)), np.empty(m)
    kappa, J, H = np.empty(m), np.empty((m, 2 * dim)), np.empty((2 * dim, 2 * dim))
    gradient, K, C = np.zeros(2 * dim), np.zeros((2 * dim, 2 * dim)), np.zeros((2 * dim, 2 * dim))
    d_eps, T, f_e = np.empty(dim), np.empty((2 * dim, n_local)), np.zeros(n_local)
    K_e, C_e = np.zeros((n_local, n_local)), np.zeros((n_local, n_local))
    for t in range(n_elements):
        gather(e, dofs, t, x)
        gather(edot, dofs, t, xdot)
        for q in range(axial_rates.shape[1]):
            centreline_rates(axial_rates, t, q, x, a, b)
            centreline_rates(axial_rates, t, q, xdot, adot, bdot)
            aa = squared_norm(a)
            if not aa > 0.0:
                return 0, t, q, aa
            axial_strain(a, green, d_eps, dd_eps)
            for c in range(dim):
                J[0, c] = d_eps[c]
            kelvin_voigt(J, 0, dd_eps, adot, bdot, alpha * EA, tangent, gradient, K, C)
            add_damping_arrays(axial_rates, t, q, axial_dx[t, q], tangent, gradient, K, C, T, f_e,
                               K_e, C_e)
        for q in range(bending_rates.shape[1]):
            centreline_rates(bending_rates, t, q, x, a, b)
            centreline_rates(bending_rates, t, q, xdot, adot, bdot)
            aa = squared_norm(a)
            if not aa > 0.0:
                return 1, t, q, aa
            g = curvature(a, b, aa, power, kappa, J)
            for j in range(m):
                for l in range(m):
                    unit[l] = 1.0 if l == j else 0.0
                curvature_hessian(a, aa, g, power, kappa, unit, J, j, tangent, H)
                kelvin_voigt(J, j, H, adot, bdot, alpha * EI, tangent, gradient, K, C)
            add_damping_arrays(bending_rates, t, q, bending_dx[t, q], tangent, gradient, K, C, T,
                               f_e, K_e, C_e)
        scatter_vector(f_e, dofs, t, f)
        scatter_matrix(K_e, dofs, indptr, offsets, t, False, tangent, data_K)
        scatter_matrix(C_e, dofs, indptr, offsets, t, True, tangent, data_C)
    return ADMISSIBLE, -1, -1, 0.0


@njit(cache=True, error_model="numpy")
def planar_cable_damping(tangent, e, edot, dofs, indptr, offsets, axial_rates, axial_dx, EA, green,
                         bending_rates, bending_dx, EI, power, alpha, f, data_K, data_C):
    """:func:`damping_terms` of a planar cable: the force and, if ``tangent``, K_d and C.

    Planar only: a 3D curved cable's curvature vector turns with a rigid
    rotation, so its rate would damp rigid motion
    (:class:`~ancf_fem.model.damping.KelvinVoigt`).
    """
    if tangent:
        return damping_terms(True, 2, e, edot, dofs, indptr, offsets, axial_rates, axial_dx, EA,
                             green, bending_rates, bending_dx, EI, power, alpha, f, data_K, data_C)
    return damping_terms(False, 2, e, edot, dofs, indptr, offsets, axial_rates, axial_dx, EA, green,
                         bending_rates, bending_dx, EI, power, alpha, f, data_K, data_C)


#: The forces of a planar (2) and of a 3D (3) cable.
FORCES = {2: planar_cable_forces, 3: spatial_cable_forces}


@njit(cache=True, error_model="numpy")
def reference_measures(e0, dofs, axial_rates, green, bending_rates, power, eps0, kappa0):
    """The measures of the reference state: eps (t, q_a) and kappa (t, q_b, m), written in place.

    Returns (term, element, point, |r'|^2) as :func:`cable_terms`.
    """
    n_elements, n_local = dofs.shape
    dim = n_local // 4
    m = curvature_components(dim)
    x, a, b, kappa = np.empty(n_local), np.empty(dim), np.empty(dim), np.empty(m)
    d_eps, dd_eps, J = np.empty(dim), np.empty((dim, dim)), np.empty((m, 2 * dim))
    for t in range(n_elements):
        gather(e0, dofs, t, x)
        for q in range(axial_rates.shape[1]):
            centreline_rates(axial_rates, t, q, x, a, b)
            aa = squared_norm(a)
            if not aa > 0.0:
                return 0, t, q, aa
            eps0[t, q] = axial_strain(a, green, d_eps, dd_eps)
        for q in range(bending_rates.shape[1]):
            centreline_rates(bending_rates, t, q, x, a, b)
            aa = squared_norm(a)
            if not aa > 0.0:
                return 1, t, q, aa
            curvature(a, b, aa, power, kappa, J)
            for k in range(m):
                kappa0[t, q, k] = kappa[k]
    return ADMISSIBLE, -1, -1, 0.0
