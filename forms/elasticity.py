"""Internal force, consistent tangent and strain energy of hyperelastic solids.

With the position field r, F = grad r (material gradient), the
Green-Lagrange strain E = (F^T F - I)/2 and S = law(E) (seed sec. 6.4).
"""

from skfem import BilinearForm, Functional, LinearForm
from skfem.helpers import ddot, grad, mul

from .strain import green_lagrange, linearized_green_lagrange


def _stress(law, w):
    F = grad(w.position)
    return F, law.stress(green_lagrange(F), w.get('frame'))


def internal_force(law):
    """LinearForm  Q_int(v) = int_V (F S) : grad v dV, the residual of the elastic forces."""
    @LinearForm
    def internal_force(v, w):
        F, S = _stress(law, w)
        return ddot(mul(F, S), grad(v))
    return internal_force


def tangent(law):
    """BilinearForm  K(du, v) = int_V (grad du S + F dS) : grad v dV.

    dS = law(dE) with dE = sym(F^T grad du): the derivative of
    :func:`internal_force` for a law that is linear in E.
    """
    @BilinearForm
    def tangent(du, v, w):
        F, S = _stress(law, w)
        dF = grad(du)
        dS = law.stress(linearized_green_lagrange(F, dF), w.get('frame'))
        return ddot(mul(dF, S) + mul(F, dS), grad(v))
    return tangent


def strain_energy(law):
    """Functional  U = int_V E : D : E / 2 dV."""
    @Functional
    def strain_energy(w):
        F = grad(w.position)
        return law.energy_density(green_lagrange(F), w.get('frame'))
    return strain_energy
