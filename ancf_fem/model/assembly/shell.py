"""The shell 3423's compiled force, tangent, energy and discrete gradient of its assumed strains.

The definition is the element-level numpy reference of
:mod:`ancf_fem.forms.assumed_strain` (its tables P, A, dx, D, G of the
body's points, built by the body); the compiled kernels of :mod:`ancf_fem.kernels.assumed_strain`
evaluate the same sums element by element, and :meth:`ShellAssembler.reference_forces`
assembles the reference for the tests. Element matrices go into the global
CSR through fixed COO rows and columns (the thin plate's way). Every law is
linear (S = D E), the enhanced strains are condensed element by element,
and the strain is quadratic in the coordinates, so the energy-conserving
scheme's discrete gradient is exact.
"""

import numpy as np
import scipy.sparse as sp

from ...forms import assumed_strain as ans
from ...kernels import assumed_strain as kernels
from ...validation import state_vector


class ShellAssembler:
    """Force, tangent, energy and discrete gradient of a body's quadratic-strain term.

    ``element_dofs`` (n_local, t) the global DOFs of each element (local order
    3 k + a, scikit-fem's Dofs of ``ElementVector(s, 3)``), ``n_dofs`` their
    number, ``x0`` (t, n, 3) the reference nodal vectors, ``term`` the
    :class:`~ancf_fem.forms.assumed_strain.QuadraticStrainTerm` of the body
    (the points of all its laws, :func:`~ancf_fem.forms.assumed_strain.merged`).
    """

    def __init__(self, element_dofs, n_dofs, x0, term):
        self.element_dofs = np.ascontiguousarray(np.asarray(element_dofs).T, dtype=np.int64)
        self.n_dofs = int(n_dofs)
        self.x0 = np.ascontiguousarray(x0, dtype=float)
        self.term = ans.QuadraticStrainTerm(*(np.ascontiguousarray(array, dtype=float)
                                              for array in (term.D, term.P, term.A, term.dx,
                                                            term.G)))
        #: the kernels' tables after e: P, A, dx, x0 (t, 3n), D, G, H^-1
        self.tables = (self.term.P, self.term.A, self.term.dx,
                       np.ascontiguousarray(self.x0.reshape(self.x0.shape[0], -1)),
                       self.term.D, self.term.G,
                       np.ascontiguousarray(ans.condensation_inverse(self.term)))
        n_local = self.element_dofs.shape[1]
        self._rows = np.repeat(self.element_dofs, n_local, axis=1).ravel()
        self._cols = np.tile(self.element_dofs, n_local).ravel()
        self._no_matrices = np.zeros((0, n_local, n_local))

    def _state(self, e, name="e"):
        return state_vector(name, e, self.n_dofs)

    def _forces(self, mode, e, previous=None):
        """(f, K CSR or None) of the kernels' ``mode``."""
        e = self._state(e)
        previous = e if previous is None else self._state(previous, "previous")
        f = np.zeros(self.n_dofs)
        tangent = mode != kernels.FORCE
        local = (np.empty((self.element_dofs.shape[0],) + self._no_matrices.shape[1:]) if tangent
                 else self._no_matrices)
        kernels.quadratic_strain_forces(mode, e, previous, self.element_dofs, *self.tables, f,
                                        local)
        return f, self._csr(local) if tangent else None

    def _csr(self, matrices):
        return sp.csr_matrix((matrices.ravel(), (self._rows, self._cols)),
                             shape=(self.n_dofs, self.n_dofs))

    def internal_force(self, e):
        """Global internal force vector."""
        return self._forces(kernels.FORCE, e)[0]

    def internal_force_and_tangent(self, e):
        """Internal force and the exact, symmetric tangent K = d f / d e (CSR)."""
        return self._forces(kernels.FORCE_AND_TANGENT, e)

    def discrete_gradient_force_and_tangent(self, previous, e):
        """The exact discrete gradient f(e_n, e) (U(e) - U(e_n) = f . (e - e_n)) and d f / d e."""
        return self._forces(kernels.DISCRETE_GRADIENT, e, previous)

    def strain_energy(self, e):
        """Strain energy (condensed over the enhanced strains)."""
        return float(kernels.quadratic_strain_energy(self._state(e), self.element_dofs,
                                                     *self.tables))

    def reference_forces(self, e):
        """(U, f, K CSR) by the numpy definition of :mod:`~ancf_fem.forms.assumed_strain`."""
        e = self._state(e)
        x = e[self.element_dofs].reshape(self.x0.shape)
        f = np.zeros(self.n_dofs)
        np.add.at(f, self.element_dofs.ravel(), ans.element_forces(self.term, x, self.x0).ravel())
        return (ans.strain_energy(self.term, x, self.x0), f,
                self._csr(ans.element_tangents(self.term, x, self.x0)))
