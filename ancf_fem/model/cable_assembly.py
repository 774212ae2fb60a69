"""Structured fast path for the ANCF cables: internal force, tangent and strain energy.

The strain energy of a cable (:mod:`ancf_fem.forms.cable`) depends at each
quadrature point only on z = (r', r'') (the axial term on r' alone), and z
is linear in the element's nodal vectors x_i (i = 1..4, dim components
each): r' = sum_i s_i' x_i, r'' = sum_i s_i'' x_i with the scalar Hermite
functions s_i, i.e. z = B x with B = N (x) I_dim, N the scalar derivatives.
So with W(z) the energy per unit reference length,

    U = sum_q W dx,    f = sum_q B^T dW/dz dx,    K = sum_q B^T d2W/dz2 B dx,

and all an energy term needs is W(z) with its gradient and Hessian in z, at
all points of all elements at once. The measures below are those of the
forms (same formulas, same straight-reference tolerance in 3D), written as
gradients and Hessians instead of directional derivatives, and dimension
independent: a x b = eps : a b with the Levi-Civita symbol, which in 2D is
the single matrix [[0, 1], [-1, 0]] (the scalar a_1 b_2 - a_2 b_1).

Layout: in the pointwise functions, as in the forms, the components come
first and the points last, (..., n_elements, n_points), so that every numpy
operation runs over all points at once; the sums over an element's functions
and points are batched matrix products over the elements (:class:`_Term`).
Measured on 128 3D elements: the curvature with its Hessian costs 3 times
more with points-first arrays (trailing 3-vectors), and numpy's einsum is
up to 10 times slower than matmul for the element sums.

The tangent is the exact Hessian (symmetric to round-off); the CSR pattern
holds every (i, j) pair of every element, whatever the values, so it does
not change between calls. The fast path reproduces the stock assembly of
the forms (:class:`~ancf_fem.model.assembly.FormAssembler`) to round-off
(tests/test_cable_fast_assembly.py); benchmarks/bench_cable_assembly.py
times both.
"""

import numpy as np

from ..errors import InadmissibleStateError
from ..forms.cable import CURVATURES, STRAIGHT_TOLERANCE
from .assembly import ElementScatter, refuse_discrete_gradient


def _dot(a, b):
    """a . b over the first axis."""
    return np.einsum('c...,c...->...', a, b)


def _outer(a, b):
    """a b^T over the first axes: (m, n, ...)."""
    return a[:, None] * b[None]


_EYE = {dim: np.eye(dim)[:, :, None, None] for dim in (2, 3)}


def _eye(dim):
    """I_dim, broadcast over (n_elements, n_points)."""
    return _EYE[dim]


def levi_civita(dim):
    """The symbol eps (m, dim, dim) of (a x b)_k = eps_kcd a_c b_d: m = 1 in 2D, 3 in 3D."""
    if dim == 2:
        return np.array([[[0.0, 1.0], [-1.0, 0.0]]])
    eps = np.zeros((3, 3, 3))
    for k, c, d in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        eps[k, c, d], eps[k, d, c] = 1.0, -1.0
    return eps


def engineering_strain(a, second=True):
    """eps = |a| - 1 of the tangent a = r', its gradient t = a / |a| and Hessian (I - t t^T) / |a|.

    ``a`` (dim, ...); returns eps (...), d eps/da (dim, ...) and d2 eps/da2
    (dim, dim, ...) or None.
    """
    norm = np.sqrt(_dot(a, a))
    t = a / norm
    return norm - 1, t, (_eye(a.shape[0]) - _outer(t, t)) / norm if second else None


def green_strain(a, second=True):
    """eps = (|a|^2 - 1) / 2 of the tangent a = r', its gradient a and Hessian I (as above)."""
    norm = np.sqrt(_dot(a, a))  # |a|^2 as the forms compute it, to reproduce them to the last bit
    dim = a.shape[0]
    return (0.5 * (norm**2 - 1), a,
            np.broadcast_to(_eye(dim), (dim,) + a.shape) if second else None)


#: The axial strain of each name in :data:`ancf_fem.forms.cable.AXIAL_STRAINS`.
AXIAL_STRAIN = {"engineering": engineering_strain, "green": green_strain}


class Curvature:
    """kappa = (a x b) g, g = |a|^-p, of a = r', b = r'' with its derivatives in z = (a, b).

    p = 2 is the "elastica", p = 3 the "geometric" curvature
    (:data:`ancf_fem.forms.cable.CURVATURES`). With c = a x b, dc/da = eps b,
    dc/db = eps a, dg/da = -p g a~ and a~ = a / |a|^2, the Jacobian is

        J_a = d kappa/da = g dc/da - p kappa (x) a~,      J_b = d kappa/db = g dc/db,

    and the Hessian of s . kappa for a fixed s (what the tangent needs),
    with v = J^T s, k = s . kappa and E(s) the matrix s_k eps_kcd
    (s . (u x w) = u^T E w), follows by differentiating J_a and J_b once
    more and putting g dc/da back in terms of J_a:

        d2/da2 = -p (a~ (x) v_a + v_a (x) a~) + p (2 - p) k a~ (x) a~ - p k / |a|^2 I,
        d2/da db = g E(s) - p a~ (x) v_b,      d2/db2 = 0.

    ``a``, ``b`` have shape (dim, ...); the attributes ``value`` (m, ...)
    and ``jacobian`` (m, 2 dim, ...) have m = 1 in 2D and 3 in 3D.
    """

    def __init__(self, a, b, power):
        dim = a.shape[0]
        self.p, self.eps = power, levi_civita(dim)
        shape = (-1, dim) + a.shape[1:]
        # dc/da = eps b and dc/db = -eps a (eps_kcd = -eps_kdc) as matrix products
        dc_da = (self.eps.reshape(-1, dim) @ b.reshape(dim, -1)).reshape(shape)
        dc_db = (-self.eps.reshape(-1, dim) @ a.reshape(dim, -1)).reshape(shape)
        c = (dc_db * b).sum(axis=1)
        self.aa = _dot(a, a)
        self.g = self.aa ** (-power / 2)
        self.a_aa = a / self.aa
        self.value = c * self.g
        self.jacobian = np.concatenate([self.g * dc_da - power * _outer(self.value, self.a_aa),
                                        self.g * dc_db], axis=1)

    def hessian(self, s, v):
        """d2 (s . kappa)/dz2 (2 dim, 2 dim, ...) for the fixed s (m, ...) and v = J^T s."""
        dim, p, a_aa = self.a_aa.shape[0], self.p, self.a_aa
        k = _dot(s, self.value)
        v_a, v_b = v[:dim], v[dim:]
        hessian = np.zeros((2 * dim, 2 * dim) + self.aa.shape)
        product = _outer(a_aa, v_a)
        hessian[:dim, :dim] = (-p * (product + product.swapaxes(0, 1))
                               - (p * k / self.aa) * _eye(dim))
        if p != 2:  # the a~ (x) a~ term vanishes for the elastica
            hessian[:dim, :dim] += p * (2 - p) * k * _outer(a_aa, a_aa)
        hessian[:dim, dim:] = (self.g * np.einsum('k...,kcd->cd...', s, self.eps)
                               - p * _outer(a_aa, v_b))
        hessian[dim:, :dim] = np.swapaxes(hessian[:dim, dim:], 0, 1)
        return hessian


def bending_moment(kappa, size_0):
    """The moment per EI, s = dW/dkappa / EI, and C = d2W/dkappa2 / EI (as in the forms).

    2D (m = 1): ``size_0`` is the signed kappa_0, s = kappa - kappa_0 and
    C = 1. 3D: ``size_0`` = |kappa_0| (0 for a straight reference),
    n = kappa / |kappa| and rho = |kappa_0| / |kappa| (both 0 at kappa = 0),
    s = kappa - |kappa_0| n and C = (1 - rho) I + rho n n^T, so that
    W / EI = |s|^2 / 2 = (|kappa| - |kappa_0|)^2 / 2.
    """
    if kappa.shape[0] == 1:
        return kappa - size_0, np.ones((1,) + kappa.shape)
    size = np.sqrt(_dot(kappa, kappa))
    positive = size > 0
    n = np.divide(kappa, size, out=np.zeros_like(kappa), where=positive)
    rho = np.divide(size_0, size, out=np.zeros_like(size), where=positive)
    return kappa - size_0 * n, (1 - rho) * _eye(3) + rho * _outer(n, n)


class _Term:
    """One energy term on its own basis: its scalar derivatives N, weights dx and W(z).

    ``orders`` = 1 (z = r') or 2 (z = (r', r'')). N (orders, 4, t, q) is
    taken from the vector basis (its function dim i is s_i e_1), so it holds
    the numbers the forms see. The sums over the element's functions and
    points are batched matrix products over the elements:

        z_kc = sum_i N_ki x_ic,    f_ic = sum_qk dx N_ki dW/dz_kc,
        K_icjd = sum_qkl dx N_ki N_lj d2W/dz_kc dz_ld.

    Subclasses give ``density(z, tangent)``: W (t, q), dW/dz (n_z, t, q) and
    d2W/dz2 (n_z, n_z, t, q) or None, n_z = orders dim.
    """

    def __init__(self, basis, orders):
        self.dim, self.orders = basis.Nbfun // 4, orders
        scalar = [basis.basis[self.dim * i][0] for i in range(4)]
        N = np.array([[s.grad[0, 0] for s in scalar], [s.hess[0, 0, 0] for s in scalar]][:orders])
        self.dx = basis.dx
        t, q = self.dx.shape
        N_dx = N * self.dx
        self._rates = np.ascontiguousarray(N.transpose(2, 0, 3, 1).reshape(t, orders * q, 4))
        self._force = np.ascontiguousarray(N_dx.transpose(2, 1, 0, 3).reshape(t, 4, orders * q))
        self._tangent = np.einsum('kitq,ljtq->tijqkl', N_dx, N).reshape(t, 16, -1)

    def rates(self, x):
        """z (orders dim, t, q) of the nodal vectors x (t, 4, dim): r' = sum_i s_i' x_i, ..."""
        z = (self._rates @ x).reshape(x.shape[0], self.orders, -1, self.dim)  # (t, k, q, c)
        return z.transpose(1, 3, 0, 2).reshape((-1,) + self.dx.shape)

    def _check(self, aa):
        """Refuse r' = 0 (or non-finite): the strain measures divide by |r'|."""
        if not np.all(aa > 0):
            t, q = np.unravel_index(np.argmin(np.where(np.isnan(aa), -np.inf, aa)), aa.shape)
            raise InadmissibleStateError(
                f"e: not an admissible state: |r'|^2 = {aa[t, q]:.3g} in element {t} at "
                f"quadrature point {q} (the cable is collapsed to a point there)")

    def _element_force(self, gradient):
        """f_ic = sum_qk dx N_ki g_kc of a z-space vector g (orders dim, t, q): (t, 4, dim)."""
        (t, q), k, c = self.dx.shape, self.orders, self.dim
        return self._force @ gradient.reshape(k, c, t, q).transpose(2, 0, 3, 1).reshape(t, k * q, c)

    def _element_matrix(self, hessian):
        """K_icjd = sum_qkl dx N_ki N_lj H_kc,ld of a z-space matrix H (n_z, n_z, t, q): (t, 4, 4, dim, dim)."""
        (t, q), k, c = self.dx.shape, self.orders, self.dim
        # H as (t, q, k, l, c, d): K_(ij)(cd) = sum_(qkl) P_(ij)(qkl) H_(qkl)(cd)
        hessian = hessian.reshape(k, c, k, c, t, q).transpose(4, 5, 0, 2, 1, 3)
        return (self._tangent @ hessian.reshape(t, q * k * k, c * c)).reshape(t, 4, 4, c, c)

    def assemble(self, x, tangent):
        """(U, element forces (t, 4, dim), element tangents (t, 4, 4, dim, dim) or None)."""
        z = self.rates(x)
        self._check(_dot(z[:self.dim], z[:self.dim]))
        W, gradient, hessian = self.density(z, tangent)
        energy, f = np.sum(W * self.dx), self._element_force(gradient)
        return energy, f, self._element_matrix(hessian) if tangent else None

    def assemble_damping(self, x, xdot, alpha, tangent):
        """Kelvin-Voigt force of the rate of this term's measure m (eps or kappa) and its Jacobians.

        With m' = J z' (J = dm/dz, z' = B x') the damping force is
        f_d = sum_q dx B^T alpha k J^T m' (k = EA or EI), the velocity
        Jacobian C = alpha k B^T J^T J B and the position Jacobian
        K_d = alpha k B^T (d2 (m' . m)/dz2 + J^T (H z')) B with H the Hessian of
        m (m' fixed in the first term). Returns (f (t, 4, dim), K_d, C (t, 4, 4,
        dim, dim) or None).
        """
        z, zdot = self.rates(x), self.rates(xdot)
        self._check(_dot(z[:self.dim], z[:self.dim]))
        J, weighted_hessian = self.measure_derivatives(z)
        rate = np.einsum('mz...,z...->m...', J, zdot)
        stiffness = alpha * self.stiffness
        f = self._element_force(stiffness * np.einsum('mz...,m...->z...', J, rate))
        if not tangent:
            return f, None, None
        C = stiffness * np.einsum('my...,mz...->yz...', J, J)
        K = stiffness * (weighted_hessian(rate) + np.einsum(
            'my...,mz...->yz...', J, np.einsum('mzw...,w...->mz...', weighted_hessian(None), zdot)))
        return f, self._element_matrix(K), self._element_matrix(C)


class _AxialTerm(_Term):
    """W = EA eps^2 / 2 with eps = eps(r') - eps(r0') - theta from the reference state (theta thermal)."""

    def __init__(self, basis, x0, EA, measure):
        super().__init__(basis, orders=1)
        self.EA, self.strain = EA, AXIAL_STRAIN[measure]
        self.eps_0 = self.strain(self.rates(x0), second=False)[0]
        #: theta = alpha_T dT at the points (t, q): eps_m = eps - eps_0 - theta
        self.thermal = 0.0

    @property
    def stiffness(self):
        return self.EA

    def measure_derivatives(self, z):
        """(J = d eps/dz (1, n_z, ...), H(s): s d2 eps/dz2 (n_z, n_z, ...), or (1, n_z, n_z, ...) for s None)."""
        _, d, dd = self.strain(z)
        return d[None], lambda s: dd[None] if s is None else s[0] * dd

    def density(self, z, tangent):
        """W, dW/dz = EA eps d eps, d2W/dz2 = EA (d eps (x) d eps + eps d2 eps)."""
        eps, d, dd = self.strain(z, second=tangent)
        eps = eps - self.eps_0 - self.thermal
        W, gradient = 0.5 * self.EA * eps**2, self.EA * eps * d
        return W, gradient, self.EA * (_outer(d, d) + eps * dd) if tangent else None


class _BendingTerm(_Term):
    """W = EI |s|^2 / 2 with s the moment per EI (:func:`bending_moment`) of kappa from kappa_0."""

    def __init__(self, basis, x0, EI, measure):
        super().__init__(basis, orders=2)
        self.EI, self.power = EI, CURVATURES[measure]
        kappa_0 = self._curvature(self.rates(x0)).value
        if self.dim == 2:
            self.size_0 = kappa_0
        else:
            size_0 = np.sqrt(_dot(kappa_0, kappa_0))
            h = np.abs(basis.mapping.detDF(basis.X))  # the element length: the forms' w.h
            self.size_0 = np.where(size_0 * h <= STRAIGHT_TOLERANCE, 0.0, size_0)

    def _curvature(self, z):
        return Curvature(z[:self.dim], z[self.dim:], self.power)

    @property
    def stiffness(self):
        return self.EI

    def measure_derivatives(self, z):
        """(J = d kappa/dz (m, n_z, ...), H(s): d2 (s . kappa)/dz2, or d2 kappa/dz2 (m, n_z, n_z, ...)).

        Planar cables only (m = 1): the rate of a 3D curvature vector is not
        invariant under rigid rotations of a curved cable (:class:`~ancf_fem.model.damping.KelvinVoigt`).
        """
        kappa = self._curvature(z)
        ones = np.ones_like(kappa.value)
        unit = kappa.hessian(ones, kappa.jacobian[0])[None]

        def hessian(s):
            return unit if s is None else kappa.hessian(s, (kappa.jacobian * s[:, None]).sum(axis=0))
        return kappa.jacobian, hessian

    def density(self, z, tangent):
        """W, dW/dz = EI J^T s, d2W/dz2 = EI (J^T C J + d2 (s . kappa)), J = d kappa/dz."""
        kappa = self._curvature(z)
        s, C = bending_moment(kappa.value, self.size_0)
        J = kappa.jacobian
        v = (J * s[:, None]).sum(axis=0)
        W, gradient = 0.5 * self.EI * _dot(s, s), self.EI * v
        if not tangent:
            return W, gradient, None
        if self.dim == 2:  # C = 1
            JCJ = _outer(J[0], J[0])
        else:
            JCJ = np.einsum('ky...,kz...->yz...', J, np.einsum('kl...,lz...->kz...', C, J))
        return W, gradient, self.EI * (JCJ + kappa.hessian(s, v))


class CableAssembler:
    """Fast internal force, tangent and strain energy of a cable (:mod:`ancf_fem.forms.cable`).

    Parameters
    ----------
    e0
        Reference coordinates.
    axial_basis, bending_basis
        The cable's bases (``ElementVector`` of the Hermite element on one
        Dofs) with the axial and the bending rule of
        :func:`~ancf_fem.elements.cable_quadrature`.
    EA, EI
        Axial and bending stiffness.
    axial, curvature
        Measure names, as for the forms.
    no_discrete_gradient
        Why the cable has no discrete gradient, for the error of
        :meth:`discrete_gradient_force_and_tangent` (as for
        :class:`~ancf_fem.model.assembly.FormAssembler`).

    Same interface as :class:`~ancf_fem.model.assembly.FormAssembler`; the
    tangent is CSR with a fixed pattern. A state with r' = 0 at a point
    raises :class:`~ancf_fem.errors.InadmissibleStateError` (the forms give
    NaN there).
    """

    def __init__(self, e0, axial_basis, bending_basis, EA, EI, axial, curvature,
                 no_discrete_gradient):
        self.no_discrete_gradient = no_discrete_gradient
        self.n_dofs = axial_basis.N
        self.element_dofs = axial_basis.element_dofs  # (4 dim, t), shared by both bases
        x0 = self._nodal(e0)
        self.terms = [_AxialTerm(axial_basis, x0, EA, axial),
                      _BendingTerm(bending_basis, x0, EI, curvature)]
        self.scatter = ElementScatter(self.element_dofs, self.n_dofs)

    def _nodal(self, e):
        """Nodal vectors (t, 4, dim) of every element (the local order is dim i + c)."""
        local = np.asarray(e, dtype=float)[self.element_dofs]
        return local.T.reshape(local.shape[1], 4, -1)

    def element_arrays(self, e, tangent=True):
        """(U, element forces (t, n), element tangents (t, n, n) or None) of the coordinates e."""
        x = self._nodal(e)
        (U_a, f_a, K_a), (U_b, f_b, K_b) = (term.assemble(x, tangent) for term in self.terms)
        t, n = x.shape[0], self.element_dofs.shape[0]
        f = (f_a + f_b).reshape(t, n)
        if not tangent:
            return U_a + U_b, f, None
        return U_a + U_b, f, (K_a + K_b).transpose(0, 1, 3, 2, 4).reshape(t, n, n)  # (t, i c, j d)

    def damping_element_arrays(self, e, edot, alpha, tangent=True):
        """Kelvin-Voigt (f_d (t, n), K_d, C (t, n, n) or None) of the rates of eps and kappa.

        See :meth:`_Term.assemble_damping`; a planar cable's eps and kappa do
        not change under rigid motions, so neither do they damp them. The force
        reproduces :func:`ancf_fem.forms.axial_damping_force` and
        :func:`ancf_fem.forms.bending_damping_force` on the two rules.
        """
        x, xdot = self._nodal(e), self._nodal(edot)
        parts = [term.assemble_damping(x, xdot, alpha, tangent) for term in self.terms]
        t, n = x.shape[0], self.element_dofs.shape[0]
        f = sum(part[0] for part in parts).reshape(t, n)
        if not tangent:
            return f, None, None
        K, C = (sum(part[k] for part in parts).transpose(0, 1, 3, 2, 4).reshape(t, n, n)
                for k in (1, 2))
        return f, K, C

    def internal_force(self, e):
        """Global internal force vector."""
        return self.scatter.vector(self.element_arrays(e, tangent=False)[1])

    def internal_force_and_tangent(self, e):
        """Internal force and tangent K = d f / d e (CSR, fixed pattern)."""
        _, f, K = self.element_arrays(e)
        return self.scatter.vector(f), self.scatter.matrix(K)

    def strain_energy(self, e):
        """Strain energy of the axial and bending terms."""
        return float(self.element_arrays(e, tangent=False)[0])

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Refused: the cable's energy is not quadratic in e (ValueError with the reason)."""
        refuse_discrete_gradient(self.no_discrete_gradient)
