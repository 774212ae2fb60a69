"""The thin plate's force, tangent and energy, assembled through the surface jet at once.

The forms of :mod:`ancf_fem.forms.thin_plate` are the definition; scikit-fem's
stock assembly of the bilinear form evaluates the 15 x 15 Hessian of the
energy density once per pair of basis functions (1296 times per element).
Here each local function's jet y_i = (s_1, s_2, s_11, s_12, s_22) (15, one
row per component) is tabulated once, B (t, q, 15, n_local), and with the
point functions of the forms

    f_e = sum_q w_q B^T dW/dy,    K_e = sum_q w_q B^T (d2W/dy2) B,

w_q = |R_1 x R_2| dx the reference area of the point. The tests compare it
with the stock assembly of the forms on random states.
"""

import numpy as np
import scipy.sparse as sp

from ...forms import thin_plate as plate_forms
from .reference import refuse_discrete_gradient


class ThinPlateAssembler:
    """Internal force, tangent and strain energy of a thin plate on ``basis`` (module docstring).

    ``basis`` the plate's vector CellBasis (its quadrature is the elastic
    rule), ``e0`` the reference coordinates, ``h, E, nu`` the thickness and
    the plane-stress law's constants, ``no_discrete_gradient`` why the
    energy-conserving scheme is refused.
    """

    def __init__(self, basis, e0, h, E, nu, no_discrete_gradient):
        self.h, self.E, self.nu = h, E, nu
        self.no_discrete_gradient = no_discrete_gradient
        self.dofs = basis.element_dofs  # (n_local, t)
        self.n_dofs = basis.N
        # B[t, q, :, i]: the jet of local function i
        self.B = np.stack([plate_forms.surface_jet(phi[0].grad, phi[0].hess)
                           for phi in basis.basis], axis=-1)
        self.reference = np.einsum("tqji,it->tqj", self.B, e0[self.dofs])
        self.weights = plate_forms.area_ratio(self.reference) * basis.dx
        n_local = self.dofs.shape[0]
        self._rows = np.repeat(self.dofs.T, n_local, axis=1).ravel()
        self._cols = np.tile(self.dofs.T, n_local).ravel()

    def _jet(self, e):
        return np.einsum("tqji,it->tqj", self.B, np.asarray(e)[self.dofs])

    def _force(self, gradient):
        local = np.einsum("tqji,tqj,tq->ti", self.B, gradient, self.weights)
        f = np.zeros(self.n_dofs)
        np.add.at(f, self.dofs.T, local)
        return f

    def internal_force(self, e):
        return self._force(plate_forms.energy_gradient(self._jet(e), self.reference, self.h,
                                                       self.E, self.nu))

    def internal_force_and_tangent(self, e):
        jet = self._jet(e)
        gradient = plate_forms.energy_gradient(jet, self.reference, self.h, self.E, self.nu)
        hessian = plate_forms.energy_hessian(jet, self.reference, self.h, self.E, self.nu)
        local = np.einsum("tqji,tqjk,tqkl,tq->til", self.B, hessian, self.B, self.weights,
                          optimize=True)
        K = sp.csr_matrix((local.ravel(), (self._rows, self._cols)),
                          shape=(self.n_dofs, self.n_dofs))
        return self._force(gradient), K

    def strain_energy(self, e):
        return float(np.sum(plate_forms.energy_density(self._jet(e), self.reference, self.h,
                                                       self.E, self.nu) * self.weights))

    def discrete_gradient_force_and_tangent(self, previous, e):
        refuse_discrete_gradient(self.no_discrete_gradient)
