"""Kirchhoff-Love strain energy, internal force and exact tangent of the gradient-deficient plate.

A thin plate is its mid-surface r(x_1, x_2): only the two tangents r_1 = dr/dx_1 and r_2 = dr/dx_2
are gradients, and the unit normal n = r_1 x r_2 / |r_1 x r_2| of the matrix J_def = [r_1 r_2 n]
is not (Shabana (2023), sec. 6.5, eq. 14). J_def captures only the membrane strains (eps_33 =
eps_13 = eps_23 = 0), so the bending energy needs the curvature of a classical plate theory: this
module is that theory, Kirchhoff-Love with the plane-stress law. The state enters as the assembly
keyword ``position`` (the interpolated field of e) and the reference state as ``reference`` (the
field of e0), as in :mod:`.cable`. On a plate basis ``grad[:, a]`` of such a field is r_a and
``hess[:, a, b]`` is r_ab = d2r/dx_a dx_b, a, b = 1, 2; the parameters x_a need not be arc lengths
nor orthogonal, and dx (the assembly measure) is the parameter area.

Strains, covariant (components on the parameter lines), with R the reference and N its normal::

    eps_ab   = (r_a . r_b - R_a . R_b) / 2,                  membrane,
    kappa_ab = n . r_ab - N . R_ab,                          bending (change of the second
                                                             fundamental form).

Both are referred to a local orthonormal frame of the reference tangent plane, e_1 = R_1 / |R_1|,
e_2 = N x e_1, through Q0 = [e_1 e_2]^T [R_1 R_2] (2 x 2, upper triangular, det Q0 = |R_1 x R_2|)::

    E = Q0^-T eps Q0^-1,      K = Q0^-T kappa Q0^-1,

so that E is the Green-Lagrange strain of the mid-surface and K the curvature change in that frame
(ds^2 - dS^2 = 2 dx^T eps dx = 2 dX^T E dX with dX = Q0 dx the local reference coordinates). The
strain energy per unit reference area, with the Voigt vectors e = (E_11, E_22, 2 E_12) and
k = (K_11, K_22, 2 K_12) and C the plane-stress law
(:func:`~ancf_fem.forms.materials.plane_stress_voigt`), is::

    W = (h / 2) e^T C e + (h^3 / 24) k^T C k,        U = int W |R_1 x R_2| dx,

h the thickness: the membrane energy of the thickness and the bending energy of the moment
integral of x_3 sigma over it (D = E h^3 / (12 (1 - nu^2)) is the plate's bending stiffness; a
flat plate bent to a cylinder of radius rho stores D / (2 rho^2)). C is isotropic, so the choice of
e_1 in the tangent plane does not matter and W is a function of the geometry, not of the
parameterization. Rigid motions leave eps and kappa, hence W, zero; a curved reference is
stress-free. As in every thin-shell theory of this kind the terms of order h |kappa_0| of a curved
reference (the change of the area and of the metric through the thickness) are neglected.

For the derivatives the local Voigt strains are a fixed linear map of the covariant ones:
e = M (eps_11, eps_22, eps_12), k = M (kappa_11, kappa_22, kappa_12), M of the reference only
(:func:`strain_transformation`), so W = (h / 2) eps^T A eps + (h^3 / 24) kappa^T A kappa with
A = M^T C M. The point's "jet" y = (r_1, r_2, r_11, r_12, r_22) (15 numbers, r_21 = r_12 counted
once) carries all the state W depends on; with the first and second derivatives of the strains
with respect to it::

    dW/dy     = h deps^T A eps + (h^3 / 12) dkappa^T A kappa,
    d2W/dy2   = h (deps^T A deps + sum_i (A eps)_i d2eps_i)
                + (h^3 / 12) (dkappa^T A dkappa + sum_i (A kappa)_i d2kappa_i).

Membrane: d eps_ab [u] = (r_a . u_b + r_b . u_a) / 2, d2 eps_ab [u, v] = (u_a . v_b + u_b . v_a) / 2
(u_a, u_ab the jet blocks of u).
Bending, with g = r_1 x r_2, s = |g|, n = g / s, P = I - n n^T (u, v directions of the jet)::

    dg [u]      = u_1 x r_2 + r_1 x u_2 = G u,     G = [-[r_2]x, [r_1]x]  (3 x 6),
    d2g [u, v]  = u_1 x v_2 + v_1 x u_2,
    dn [u]      = P dg[u] / s,
    d2n [u, v]  = P d2g[u, v] / s - ((n . dg[v]) P dg[u] + (n . dg[u]) P dg[v]
                                     + (P dg[u] . P dg[v]) n) / s^2,

(the second line from differentiating dn = (dg - n (n . dg)) / s once more and using dn = P dg / s
again), so that for kappa_ab = n . b - N . R_ab, b = r_ab::

    d kappa_ab [u]     = b . dn[u] + n . u_ab,
    d2 kappa_ab [u, v] = b . d2n[u, v] + dn[u] . v_ab + dn[v] . u_ab,
    b . d2n [u, v]     = c . d2g[u, v] - ((n . dg[v]) (c . dg[u]) + (n . dg[u]) (c . dg[v])
                                          + (n . b) (P dg[u] . P dg[v]) / s) / s,   c = P b / s.

The weighted sum sum_i m_i d2kappa_i is linear in the b_i, so it is formed once with
b = sum_i m_i b_i (:class:`_Kinematics`). The tangent is the exact second derivative of the energy
and symmetric.

The pure numpy point functions (:func:`surface_jet`, :func:`covariant_strains`,
:func:`strain_transformation`, :func:`local_strains`, :func:`energy_density`,
:func:`energy_gradient`, :func:`energy_hessian`, :func:`area_ratio`) take jets of shape (..., 15)
and are what a compiled kernel is tested against; the forms :func:`thin_plate_energy`,
:func:`thin_plate_force` and :func:`thin_plate_tangent` are built on them.
"""

import numbers

import numpy as np
from skfem import BilinearForm, Functional, LinearForm

from .materials import plane_stress_voigt

#: Names of the jet's five 3-vectors, in order: y = (r_1, r_2, r_11, r_12, r_22), shape (..., 15).
JET = ("r_1", "r_2", "r_11", "r_12", "r_22")
#: Jet block (0 to 4) of the r_ab of each covariant curvature (kappa_11, kappa_22, kappa_12).
_CURVATURE_BLOCKS = (2, 4, 3)  # r_11, r_22, r_12


def surface_jet(grad, hess):
    """The jet y = (r_1, r_2, r_11, r_12, r_22), shape (..., 15), of a surface field.

    ``grad`` (3, 2, ...) and ``hess`` (3, 2, 2, ...) are the field's parameter derivatives
    (the layout of a scikit-fem ``DiscreteField``); hess[:, 1, 0] is not read (r_21 = r_12).
    """
    parts = (grad[:, 0], grad[:, 1], hess[:, 0, 0], hess[:, 0, 1], hess[:, 1, 1])
    return np.moveaxis(np.concatenate(parts, axis=0), 0, -1)


def _parts(jet):
    """(r_1, r_2, r_11, r_12, r_22), each (..., 3), of a jet (..., 15)."""
    jet = np.asarray(jet, dtype=float)
    if jet.shape[-1:] != (15,):
        raise ValueError(f"jet: expected an array of shape (..., 15) (r_1, r_2, r_11, r_12, r_22), "
                         f"got shape {jet.shape}")
    return tuple(jet[..., 3 * i:3 * i + 3] for i in range(5))


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _skew(a):
    """[a]x, shape (..., 3, 3): [a]x b = a x b."""
    z = np.zeros_like(a[..., 0])
    return np.stack([np.stack([z, -a[..., 2], a[..., 1]], -1),
                     np.stack([a[..., 2], z, -a[..., 0]], -1),
                     np.stack([-a[..., 1], a[..., 0], z], -1)], -2)


def _normal(r_1, r_2):
    """(n, s): the unit normal n = g / s and s = |g| of g = r_1 x r_2."""
    g = np.cross(r_1, r_2)
    s = np.sqrt(_dot(g, g))
    return g / s[..., None], s


def area_ratio(reference_jet):
    """|R_1 x R_2| (...): the reference area per unit parameter area, dA0 / dx."""
    R_1, R_2 = _parts(reference_jet)[:2]
    return _normal(R_1, R_2)[1]


def covariant_strains(jet, reference_jet):
    """(eps, kappa), each (..., 3) in the order (11, 22, 12): the covariant membrane strains
    eps_ab = (r_a . r_b - R_a . R_b) / 2 and curvature changes kappa_ab = n . r_ab - N . R_ab."""
    def metric_and_curvature(y):
        r_1, r_2, r_11, r_12, r_22 = _parts(y)
        n = _normal(r_1, r_2)[0]
        metric = np.stack([_dot(r_1, r_1), _dot(r_2, r_2), _dot(r_1, r_2)], -1)
        return metric, np.stack([_dot(n, r_11), _dot(n, r_22), _dot(n, r_12)], -1)

    (a, b), (a_0, b_0) = metric_and_curvature(jet), metric_and_curvature(reference_jet)
    return 0.5 * (a - a_0), b - b_0


def _inverse_frame(reference_jet):
    """T = Q0^-1 (..., 2, 2), Q0 = [e_1 e_2]^T [R_1 R_2], e_1 = R_1 / |R_1|, e_2 = N x e_1."""
    R_1, R_2 = _parts(reference_jet)[:2]
    N = _normal(R_1, R_2)[0]
    e_1 = R_1 / np.sqrt(_dot(R_1, R_1))[..., None]
    e_2 = np.cross(N, e_1)
    q11, q12, q21, q22 = _dot(e_1, R_1), _dot(e_1, R_2), _dot(e_2, R_1), _dot(e_2, R_2)
    det = q11 * q22 - q12 * q21
    inverse = np.stack([np.stack([q22, -q12], -1), np.stack([-q21, q11], -1)], -2)
    return inverse / det[..., None, None]


def strain_transformation(reference_jet):
    """M (..., 3, 3): local Voigt strains (E_11, E_22, 2 E_12) = M (eps_11, eps_22, eps_12).

    From E_cd = T_ac T_bd eps_ab with T = Q0^-1 and eps_21 = eps_12::

        M = [[T_11^2,       T_21^2,       2 T_11 T_21],
             [T_12^2,       T_22^2,       2 T_12 T_22],
             [2 T_11 T_12,  2 T_21 T_22,  2 (T_11 T_22 + T_21 T_12)]].

    The same M maps kappa to (K_11, K_22, 2 K_12).
    """
    T = _inverse_frame(reference_jet)
    t11, t12, t21, t22 = T[..., 0, 0], T[..., 0, 1], T[..., 1, 0], T[..., 1, 1]
    rows = ([t11**2, t21**2, 2 * t11 * t21], [t12**2, t22**2, 2 * t12 * t22],
            [2 * t11 * t12, 2 * t21 * t22, 2 * (t11 * t22 + t21 * t12)])
    return np.stack([np.stack(row, -1) for row in rows], -2)


def local_strains(jet, reference_jet):
    """(E, K), each (..., 2, 2): E = Q0^-T eps Q0^-1, K = Q0^-T kappa Q0^-1 in the local
    orthonormal frame (e_1, e_2) of the reference tangent plane."""
    T = _inverse_frame(reference_jet)

    def local(c):
        tensor = np.stack([np.stack([c[..., 0], c[..., 2]], -1),
                           np.stack([c[..., 2], c[..., 1]], -1)], -2)
        return np.swapaxes(T, -1, -2) @ tensor @ T

    eps, kappa = covariant_strains(jet, reference_jet)
    return local(eps), local(kappa)


def _voigt(S):
    return np.stack([S[..., 0, 0], S[..., 1, 1], 2 * S[..., 0, 1]], -1)


def energy_density(jet, reference_jet, h, E, nu):
    """W = (h / 2) e^T C e + (h^3 / 24) k^T C k (...), per unit reference area.

    e, k the Voigt vectors of :func:`local_strains`, C = :func:`plane_stress_voigt` (E, nu),
    h the thickness.
    """
    C = plane_stress_voigt(E, nu)
    e, k = (_voigt(S) for S in local_strains(jet, reference_jet))
    return 0.5 * h * np.einsum('...i,ij,...j->...', e, C, e) + h**3 / 24 * np.einsum(
        '...i,ij,...j->...', k, C, k)


class _Kinematics:
    """The covariant strains of a jet and their first and second derivatives with respect to it."""

    def __init__(self, jet, reference_jet):
        self.r_1, self.r_2, r_11, r_12, r_22 = _parts(jet)
        self.b = (r_11, r_22, r_12)
        self.eps, self.kappa = covariant_strains(jet, reference_jet)
        self.n, self.s = _normal(self.r_1, self.r_2)
        self.P = np.eye(3) - self.n[..., :, None] * self.n[..., None, :]
        # dg/d(r_1, r_2), (..., 3, 6)
        self.G = np.concatenate([-_skew(self.r_2), _skew(self.r_1)], -1)
        self.dn = self.P @ self.G / self.s[..., None, None]  # dn/d(r_1, r_2), (..., 3, 6)

    @property
    def shape(self):
        return self.s.shape

    def first(self):
        """(deps, dkappa), each (..., 3, 15): rows (11, 22, 12), columns the jet."""
        deps = np.zeros(self.shape + (3, 15))
        dkappa = np.zeros(self.shape + (3, 15))
        r_1, r_2 = self.r_1, self.r_2
        deps[..., 0, 0:3] = r_1
        deps[..., 1, 3:6] = r_2
        deps[..., 2, 0:3], deps[..., 2, 3:6] = 0.5 * r_2, 0.5 * r_1
        for i, (b, block) in enumerate(zip(self.b, _CURVATURE_BLOCKS)):
            dkappa[..., i, 0:6] = np.einsum('...k,...kj->...j', b, self.dn)
            dkappa[..., i, 3 * block:3 * block + 3] = self.n
        return deps, dkappa

    def second(self, m_eps, m_kappa):
        """sum_i m_eps_i d2eps_i + sum_i m_kappa_i d2kappa_i (..., 15, 15); m (..., 3), order
        (11, 22, 12)."""
        H = np.zeros(self.shape + (15, 15))
        eye = np.eye(3)
        H[..., 0:3, 0:3] = m_eps[..., 0, None, None] * eye
        H[..., 3:6, 3:6] = m_eps[..., 1, None, None] * eye
        H[..., 0:3, 3:6] = H[..., 3:6, 0:3] = 0.5 * m_eps[..., 2, None, None] * eye
        # b . d2n with b = sum_i m_i b_i (linear in b): the (r_1, r_2) x (r_1, r_2) block
        b = sum(m_kappa[..., i, None] * self.b[i] for i in range(3))
        s = self.s[..., None, None]
        c = np.einsum('...jk,...k->...j', self.P, b) / self.s[..., None]
        p = np.einsum('...kj,...k->...j', self.G, self.n)  # n . dg, (..., 6)
        q = np.einsum('...kj,...k->...j', self.G, c)  # c . dg
        Pdg = self.P @ self.G
        block = -(q[..., :, None] * p[..., None, :] + p[..., :, None] * q[..., None, :]) / s
        block -= _dot(self.n, b)[..., None, None] * (np.swapaxes(Pdg, -1, -2) @ Pdg) / s**2
        C = _skew(c)  # c . (u_1 x v_2) = -u_1 . [c]x v_2, c . (v_1 x u_2) = u_2 . [c]x v_1
        block[..., 0:3, 3:6] -= C
        block[..., 3:6, 0:3] += C
        H[..., 0:6, 0:6] += block
        # dn[u] . v_ab + dn[v] . u_ab: the (r_1, r_2) x r_ab blocks
        for i, j in enumerate(_CURVATURE_BLOCKS):
            cross = m_kappa[..., i, None, None] * self.dn
            H[..., 3 * j:3 * j + 3, 0:6] += cross
            H[..., 0:6, 3 * j:3 * j + 3] += np.swapaxes(cross, -1, -2)
        return H


def _covariant_stiffness(reference_jet, E, nu):
    """A = M^T C M (..., 3, 3): W = (h / 2) eps^T A eps + (h^3 / 24) kappa^T A kappa."""
    M = strain_transformation(reference_jet)
    return np.swapaxes(M, -1, -2) @ plane_stress_voigt(E, nu) @ M


def _resultants(jet, reference_jet, h, E, nu):
    """(kinematics, A, deps, dkappa, h A eps, (h^3 / 12) A kappa) at the points."""
    kin = _Kinematics(jet, reference_jet)
    A = _covariant_stiffness(reference_jet, E, nu)
    deps, dkappa = kin.first()
    return (kin, A, deps, dkappa, h * np.einsum('...ij,...j->...i', A, kin.eps),
            h**3 / 12 * np.einsum('...ij,...j->...i', A, kin.kappa))


def energy_gradient(jet, reference_jet, h, E, nu):
    """dW/dy (..., 15) = h deps^T A eps + (h^3 / 12) dkappa^T A kappa, y the jet."""
    _, _, deps, dkappa, n_eps, n_kappa = _resultants(jet, reference_jet, h, E, nu)
    return (np.einsum('...ij,...i->...j', deps, n_eps)
            + np.einsum('...ij,...i->...j', dkappa, n_kappa))


def energy_hessian(jet, reference_jet, h, E, nu):
    """d2W/dy2 (..., 15, 15), exact (module docstring); symmetric."""
    kin, A, deps, dkappa, n_eps, n_kappa = _resultants(jet, reference_jet, h, E, nu)
    return (h * np.swapaxes(deps, -1, -2) @ A @ deps
            + h**3 / 12 * np.swapaxes(dkappa, -1, -2) @ A @ dkappa + kin.second(n_eps, n_kappa))


# ----------------------------------------------------------------------------- scikit-fem forms

def _positive(name, value):
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
    if not (ok and np.isfinite(value) and value > 0):
        raise ValueError(f"{name}: expected a finite positive number, got {value!r}")
    return float(value)


def _parameters(h, E, nu):
    ok = isinstance(nu, numbers.Real) and not isinstance(nu, bool)
    if not (ok and -1 < nu < 0.5):
        raise ValueError(f"nu: expected a Poisson ratio in (-1, 0.5), got {nu!r}")
    return _positive("h", h), _positive("E", E), float(nu)


def _jet(w, name):
    """The jet (n_elements, n_points, 15) of the assembly keyword ``name``."""
    field = w.get(name)
    if field is None:
        raise ValueError(f"{name}: expected the assembly keyword {name!r} (the interpolated field "
                         "of the coordinates), got None")
    grad, hess = getattr(field, 'grad', None), getattr(field, 'hess', None)
    if grad is None or hess is None or grad.ndim != 4 or grad.shape[:2] != (3, 2):
        shape = None if grad is None else grad.shape
        raise ValueError(f"{name}: expected the interpolated field of a 3D plate (grad of shape "
                         "(3, 2, n_elements, n_points) and hess), got "
                         f"{type(field).__name__} with grad of shape {shape}"
                         + (" and no hess" if grad is not None and hess is None else ""))
    jet = surface_jet(grad, hess)
    s = area_ratio(jet)
    if not np.all(s > 0):
        raise ValueError(f"{name}: the tangents r_1, r_2 are parallel (|r_1 x r_2| = 0) at "
                         f"{np.count_nonzero(~(s > 0))} quadrature points: no normal")
    return jet


def _state(w):
    """(jet of ``position``, jet of ``reference``, |R_1 x R_2|)."""
    reference = _jet(w, 'reference')
    return _jet(w, 'position'), reference, area_ratio(reference)


def _test_jet(v):
    """The jet (n_elements, n_points, 15) of a test or trial function of a plate basis."""
    return surface_jet(v.grad, v.hess)


def thin_plate_energy(h, E, nu):
    """Functional  U = int W |R_1 x R_2| dx, W of :func:`energy_density` (module docstring)."""
    h, E, nu = _parameters(h, E, nu)

    @Functional
    def thin_plate_energy(w):
        jet, reference, weight = _state(w)
        return energy_density(jet, reference, h, E, nu) * weight
    return thin_plate_energy


def thin_plate_force(h, E, nu):
    """LinearForm  Q(v) = int (dW/dy . y[v]) |R_1 x R_2| dx, the derivative of
    :func:`thin_plate_energy`; y[v] = (v_1, v_2, v_11, v_12, v_22) the jet of v."""
    h, E, nu = _parameters(h, E, nu)

    @LinearForm
    def thin_plate_force(v, w):
        jet, reference, weight = _state(w)
        return _dot(energy_gradient(jet, reference, h, E, nu), _test_jet(v)) * weight
    return thin_plate_force


def thin_plate_tangent(h, E, nu):
    """BilinearForm  K(u, v) = int (y[u] . d2W/dy2 y[v]) |R_1 x R_2| dx, the exact and symmetric
    second derivative of :func:`thin_plate_energy`."""
    h, E, nu = _parameters(h, E, nu)

    @BilinearForm
    def thin_plate_tangent(u, v, w):
        jet, reference, weight = _state(w)
        H = energy_hessian(jet, reference, h, E, nu)
        return np.einsum('...i,...ij,...j->...', _test_jet(u), H, _test_jet(v)) * weight
    return thin_plate_tangent
