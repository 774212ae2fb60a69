"""The cables' compiled assembly: internal force, tangent, strain energy and Kelvin-Voigt damping.

:class:`CableAssembler` builds the tables of the kernels of
:mod:`ancf_fem.kernels.cable` once from the cable's two scikit-fem bases (the
axial and the bending rule) and calls them: per point the scalar
derivatives N (orders, 4) of the four Hermite functions (taken from the
vector basis, whose function dim i is s_i e_1, so they are the numbers the
forms see), the weights dx, the reference strain eps_0 and curvature kappa_0
(signed in 2D, |kappa_0| in 3D, 0 where the reference is straight to
round-off as in the forms) and the thermal strain. The tangent and the
damping Jacobians are CSR with the fixed pattern of the elements
(:class:`~ancf_fem.kernels.pattern.Pattern`), which holds every (i, j) pair
of every element whatever its value.

The kernels reproduce the stock assembly of the forms
(:class:`~ancf_fem.model.assembly.reference.FormAssembler`, ``Cable.form_assembler``)
to round-off (tests/test_kernels_cable.py); benchmarks/bench_cable_assembly.py
times both.
"""

import numpy as np

from ...errors import InadmissibleStateError
from ...forms.cable import CURVATURES, STRAIGHT_TOLERANCE
from ...kernels import cable as kernels
from ...kernels.pattern import Pattern
from ...validation import state_vector
from .reference import refuse_discrete_gradient

#: Whether each axial measure of :data:`ancf_fem.forms.cable.AXIAL_STRAINS` is the Green strain
#: (the ``green`` flag of the kernels; the other is the engineering strain).
GREEN = {"engineering": False, "green": True}


def hermite_rates(basis, orders):
    """N (n_elements, n_points, orders, 4): s_i' (and s_i'') of the 4 Hermite functions at the points."""
    dim = basis.Nbfun // 4
    scalar = [basis.basis[dim * i][0] for i in range(4)]
    derivatives = [[s.grad[0, 0] for s in scalar], [s.hess[0, 0, 0] for s in scalar]][:orders]
    return np.ascontiguousarray(np.array(derivatives).transpose(2, 3, 0, 1))


def _table(values):
    """A C-contiguous float copy (the kernels are compiled for C-contiguous arrays)."""
    return np.ascontiguousarray(values, dtype=float).copy()


def inadmissible(name, element, point, aa):
    """The error of a state with |r'|^2 = ``aa`` <= 0 (or NaN) at a quadrature point."""
    return InadmissibleStateError(
        f"{name}: not an admissible state: |r'|^2 = {aa:.3g} in element {element} at quadrature "
        f"point {point} (the cable is collapsed to a point there)")


class CableAssembler:
    """Compiled internal force, tangent, strain energy and damping of a cable (:mod:`ancf_fem.forms.cable`).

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
        :class:`~ancf_fem.model.assembly.reference.FormAssembler`).

    Same interface as :class:`~ancf_fem.model.assembly.reference.FormAssembler`; the
    tangent is CSR with the fixed :attr:`pattern`. A state with r' = 0 (or
    NaN) at a point raises :class:`~ancf_fem.errors.InadmissibleStateError`
    (the forms give NaN there).
    """

    def __init__(self, e0, axial_basis, bending_basis, EA, EI, axial, curvature,
                 no_discrete_gradient):
        self.no_discrete_gradient = no_discrete_gradient
        self.n_dofs = axial_basis.N
        self.element_dofs = axial_basis.element_dofs  # (4 dim, t), shared by both bases
        self.dim = self.element_dofs.shape[0] // 4
        self.pattern = Pattern(self.element_dofs, self.n_dofs, self.dim)
        self._forces = kernels.FORCES[self.dim]
        self._empty = np.zeros(0)
        self.EA, self.EI = float(EA), float(EI)
        self.green, self.power = GREEN[axial], float(CURVATURES[curvature])
        self.axial_rates, self.axial_dx = hermite_rates(axial_basis, 1), _table(axial_basis.dx)
        self.bending_rates = hermite_rates(bending_basis, 2)
        self.bending_dx = _table(bending_basis.dx)
        h = np.abs(bending_basis.mapping.detDF(bending_basis.X))  # the element length: the forms' w.h
        self.reference_strain, self.reference_curvature = self._reference(
            np.ascontiguousarray(e0, dtype=float), h)
        #: theta = alpha_T dT at the axial points (t, q): eps_m = eps - eps_0 - theta
        self.thermal_strain = np.zeros_like(self.axial_dx)

    def _reference(self, e0, h):
        """(eps_0 (t, q_a), kappa_0 (t, q_b)): kappa_0 signed in 2D, |kappa_0| in 3D.

        In 3D |kappa_0| is 0 where |kappa_0| h <= STRAIGHT_TOLERANCE (round-off of a straight
        reference), as in the forms.
        """
        eps0 = np.zeros_like(self.axial_dx)
        m = 1 if self.dim == 2 else 3
        kappa0 = np.zeros(self.bending_dx.shape + (m,))
        term, element, point, aa = kernels.reference_measures(
            e0, self.pattern.dofs, self.axial_rates, self.green, self.bending_rates, self.power,
            eps0, kappa0)
        if term != kernels.ADMISSIBLE:
            raise inadmissible("e0", element, point, aa)
        if self.dim == 2:
            return eps0, _table(kappa0[..., 0])
        size = np.sqrt(np.sum(kappa0 * kappa0, axis=-1))
        return eps0, _table(np.where(size * h <= STRAIGHT_TOLERANCE, 0.0, size))

    def _state(self, e, name="e"):
        """``e`` as a contiguous float vector of the body's size."""
        return state_vector(name, e, self.n_dofs)

    def force_arguments(self, e, f, data):
        """The arguments of ``kernels.FORCES[dim]`` after its tangent flag, adding into ``f``, ``data``.

        ``e`` a contiguous float vector (n_dofs,), ``f`` (n_dofs,) and ``data``
        (nnz,) of the :attr:`pattern` (empty for the force alone).
        """
        pattern = self.pattern
        return (e, pattern.dofs, pattern.indptr, pattern.offsets, self.axial_rates, self.axial_dx,
                self.reference_strain, self.thermal_strain, self.EA, self.green,
                self.bending_rates, self.bending_dx, self.reference_curvature, self.EI, self.power,
                f, data)

    def _evaluate(self, e, tangent):
        """(U, f, CSR values of the tangent or None) of the coordinates e."""
        f = np.zeros(self.n_dofs)
        data = self.pattern.zeros() if tangent else self._empty
        energy, term, element, point, aa = self._forces(
            tangent, *self.force_arguments(self._state(e), f, data))
        if term != kernels.ADMISSIBLE:
            raise inadmissible("e", element, point, aa)
        return energy, f, data if tangent else None

    def internal_force(self, e):
        """Global internal force vector."""
        return self._evaluate(e, False)[1]

    def internal_force_and_tangent(self, e):
        """Internal force and tangent K = d f / d e (CSR, fixed pattern)."""
        _, f, data = self._evaluate(e, True)
        return f, self.pattern.csr(data)

    def strain_energy(self, e):
        """Strain energy of the axial and bending terms."""
        return float(self._evaluate(e, False)[0])

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Refused: the cable's energy is not quadratic in e (ValueError with the reason)."""
        refuse_discrete_gradient(self.no_discrete_gradient)

    def set_thermal_strain(self, theta):
        """The thermal strain theta = alpha_T dT of the axial term (eps_m = eps - eps_0 - theta).

        ``theta``: a number or an array (n_elements, n_points) at the points of
        the axial rule; the assembler keeps a copy.
        """
        theta = np.asarray(theta, dtype=float)
        shape = self.axial_dx.shape
        if theta.shape not in ((), shape):
            raise ValueError(f"theta: expected a number or an array of shape {shape} (elements, "
                             f"axial points), got shape {theta.shape}")
        if not np.all(np.isfinite(theta)):
            raise ValueError("theta: expected finite thermal strains, got non-finite values")
        self.thermal_strain = _table(np.broadcast_to(theta, shape))

    def _damping(self, e, edot, alpha, tangent):
        """(f_d, CSR values of K_d and C or None) of the Kelvin-Voigt damping of a planar cable."""
        if self.dim != 2:
            raise ValueError("damping: Kelvin-Voigt damping of a 3D cable is not defined (the rate "
                             "of a curved cable's curvature vector does not vanish under rigid "
                             "rotations); planar cables only")
        f = np.zeros(self.n_dofs)
        data_K, data_C = ((self.pattern.zeros(), self.pattern.zeros()) if tangent
                          else (self._empty, self._empty))
        pattern = self.pattern
        term, element, point, aa = kernels.planar_cable_damping(
            tangent, self._state(e), self._state(edot, "edot"), pattern.dofs, pattern.indptr,
            pattern.offsets, self.axial_rates, self.axial_dx, self.EA, self.green,
            self.bending_rates, self.bending_dx, self.EI, self.power, float(alpha), f, data_K,
            data_C)
        if term != kernels.ADMISSIBLE:
            raise inadmissible("e", element, point, aa)
        return f, data_K, data_C

    def damping_force(self, e, edot, alpha):
        """Kelvin-Voigt force f_d = alpha B^T (EA eps' d eps + EI J^T kappa') of the rates of eps and kappa.

        The viscous part of EA (eps_m + alpha eps_m') and EI (kappa - kappa_0 +
        alpha kappa'); it reproduces :func:`ancf_fem.forms.axial_damping_force`
        and :func:`ancf_fem.forms.bending_damping_force` on the two rules. A
        planar cable's eps and kappa do not change under rigid motions, so
        neither do they damp them; a 3D cable is refused (ValueError: its
        curvature vector turns with them, as for
        :class:`~ancf_fem.model.loads.damping.KelvinVoigt`).
        """
        return self._damping(e, edot, alpha, False)[0]

    def damping_forces(self, e, edot, alpha):
        """(f_d, K_d = d f_d / d e, C = d f_d / d e'), CSR with the pattern of the tangent."""
        f, data_K, data_C = self._damping(e, edot, alpha, True)
        return f, self.pattern.csr(data_K), self.pattern.csr(data_C)
