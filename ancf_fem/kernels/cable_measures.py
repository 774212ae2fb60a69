"""Pointwise measures of the ANCF cables with their derivatives in z = (r', r''): compiled.

The axial strain (engineering |a| - 1 or Green (|a|^2 - 1)/2 of a = r'), the
curvature kappa = (a x b) |a|^-p of b = r'' (p = 2 the elastica, p = 3 the
geometric curvature), the bending moment per EI measured from the
reference curvature, the two energy densities with their gradients and
Hessians in z, and the Kelvin-Voigt terms of their rates: the physics of
:mod:`ancf_fem.forms.cable` at one quadrature point, for the element loops of
:mod:`ancf_fem.kernels.cable`. Cross products use the Levi-Civita form
(a x b)_k = eps_kcd a_c b_d, which in 2D is the single component k = 0, so
the same functions serve planar cables (m = 1 curvature component) and 3D
cables (m = 3). Every function is inlined into its caller (numba IR) and
uses NumPy's error model (see the speed notes of :mod:`ancf_fem.kernels.cable`).
"""

from math import sqrt

from numba import njit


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
