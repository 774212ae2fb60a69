"""The thin plate's compiled force, tangent and energy, assembled through the surface jet.

The forms of :mod:`ancf_fem.forms.thin_plate` are the definition; scikit-fem's
stock assembly of the bilinear form evaluates the 15 x 15 Hessian of the
energy density once per pair of basis functions (1296 times per element).
Here the kernels of :mod:`ancf_fem.kernels.thin_plate` evaluate it once per
point from the jets N (5, 12) of the 12 scalar functions (the jet of the
vector function 3 k + c is N_(., k) in component c):

    f_e = sum_q w_q B^T dW/dy,    K_e = sum_q w_q B^T (d2W/dy2) B,    B = N (x) I_3,

w_q = |R_1 x R_2| dx the reference area of the point. Everything that
depends on the reference only is tabulated here once: the weights, the
reference metric and curvature (a_0, b_0) and the covariant stiffness
A = M^T C M (M the forms' :func:`~ancf_fem.forms.thin_plate.strain_transformation`,
C the plane-stress law). The tangent is CSR from the element matrices through
fixed COO rows and columns. tests/test_kernels_thin_plate.py compares the
kernels with the stock assembly of the forms and with their point functions.
"""

import numpy as np
import scipy.sparse as sp

from ...errors import InadmissibleStateError
from ...forms import thin_plate as plate_forms
from ...forms.materials import plane_stress_voigt
from ...kernels import thin_plate as kernels
from ...validation import state_vector
from .reference import refuse_discrete_gradient


def scalar_jets(basis):
    """N (n_elements, n_points, 5, 12): the jets (d_1, d_2, d_11, d_12, d_22) of the scalar
    functions, read from component 0 of the vector functions 3 k of ``basis``."""
    dim = 3
    scalar = [basis.basis[dim * k][0] for k in range(basis.Nbfun // dim)]
    jets = np.stack([plate_forms.surface_jet(phi.grad, phi.hess)[..., ::dim] for phi in scalar],
                    axis=-1)
    return np.ascontiguousarray(jets, dtype=float)


def covariant_stiffness(reference_jet, E, nu):
    """A = M^T C M (..., 3, 3): W = (h / 2) eps.A eps + (h^3 / 24) kappa.A kappa (covariant)."""
    M = plate_forms.strain_transformation(reference_jet)
    return np.ascontiguousarray(np.swapaxes(M, -1, -2) @ plane_stress_voigt(E, nu) @ M)


def inadmissible(name, element, point, s):
    """The error of a state with |r_1 x r_2| = ``s`` not > 0 at a quadrature point."""
    return InadmissibleStateError(
        f"{name}: not an admissible state: |r_x1 x r_x2| = {s:.3g} in element {element} at "
        f"quadrature point {point} (the mid-surface has no normal there)")


class ThinPlateAssembler:
    """Compiled internal force, tangent and strain energy of a thin plate (module docstring).

    ``basis`` the plate's vector CellBasis (its quadrature is the elastic
    rule), ``e0`` the reference coordinates, ``h, E, nu`` the thickness and
    the plane-stress law's constants, ``no_discrete_gradient`` why the
    energy-conserving scheme is refused. A state with r_x1 x r_x2 = 0 (or
    NaN) at a point raises :class:`~ancf_fem.errors.InadmissibleStateError`
    (the forms give NaN there).
    """

    def __init__(self, basis, e0, h, E, nu, no_discrete_gradient):
        self.h, self.E, self.nu = float(h), float(E), float(nu)
        self.no_discrete_gradient = no_discrete_gradient
        self.dofs = basis.element_dofs  # (n_local, t)
        self.n_dofs = basis.N
        n_local, n_elements = self.dofs.shape
        self.element_dofs = np.ascontiguousarray(self.dofs.T, dtype=np.int64)
        #: N[t, q, m, k]: jet component m of scalar function k
        self.rates = scalar_jets(basis)
        x0 = np.asarray(e0, dtype=float)[self.dofs].T.reshape(n_elements, -1, 3)
        #: the reference jets (t, q, 15)
        self.reference = np.einsum("tqmk,tkc->tqmc", self.rates, x0).reshape(
            self.rates.shape[:2] + (15,))
        self.weights = np.ascontiguousarray(plate_forms.area_ratio(self.reference) * basis.dx)
        self.stiffness = covariant_stiffness(self.reference, E, nu)
        self.reference_measures = np.empty(self.rates.shape[:2] + (6,))
        element, point, s = kernels.reference_measures(self.reference, self.reference_measures)
        if element != kernels.ADMISSIBLE:
            raise inadmissible("e0", element, point, s)
        self._no_matrices = np.zeros((0, n_local, n_local))
        self._rows = np.repeat(self.dofs.T, n_local, axis=1).ravel()
        self._cols = np.tile(self.dofs.T, n_local).ravel()

    def _state(self, e):
        return state_vector("e", e, self.n_dofs)

    def element_terms(self, e, tangent):
        """(U, f, element tangents (t, 36, 36) or None) of the coordinates e, by the kernel."""
        f = np.zeros(self.n_dofs)
        local = (np.empty((self.element_dofs.shape[0],) + self._no_matrices.shape[1:]) if tangent
                 else self._no_matrices)
        energy, element, point, s = kernels.thin_plate_forces(
            tangent, self._state(e), self.element_dofs, self.rates, self.weights,
            self.reference_measures, self.stiffness, self.h, f, local)
        if element != kernels.ADMISSIBLE:
            raise inadmissible("e", element, point, s)
        return energy, f, local if tangent else None

    def internal_force(self, e):
        """Global internal force vector."""
        return self.element_terms(e, False)[1]

    def internal_force_and_tangent(self, e):
        """Internal force and the exact, symmetric tangent K = d f / d e (CSR)."""
        _, f, local = self.element_terms(e, True)
        K = sp.csr_matrix((local.ravel(), (self._rows, self._cols)),
                          shape=(self.n_dofs, self.n_dofs))
        return f, K

    def strain_energy(self, e):
        """Membrane and bending strain energy."""
        return float(self.element_terms(e, False)[0])

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Refused: the plate's energy has no discrete gradient (ValueError with the reason)."""
        refuse_discrete_gradient(self.no_discrete_gradient)
