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
measures with their gradients and Hessians in z are those of
:mod:`ancf_fem.kernels.cable_measures`; this module holds the element loops.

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

import numpy as np
from numba import literally, njit

from .cable_measures import (axial_density, axial_strain, bending_density, curvature,
                             curvature_components, curvature_hessian, kelvin_voigt,
                             squared_norm)

#: The status term of an admissible state.
ADMISSIBLE = -1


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
    (:class:`~ancf_fem.model.loads.damping.KelvinVoigt`).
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
