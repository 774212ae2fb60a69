"""Internal force, consistent tangent and strain energy of hyperelastic solids.

With the position field r, F = grad r (material gradient), the
Green-Lagrange strain E = (F^T F - I)/2 and S = law(E_m) (Shabana (2023), sec. 6.4),
E_m = E - theta I the mechanical strain. The optional assembly keyword
``thermal_strain`` is the field theta = alpha_T dT of a temperature change
dT (a Green-Lagrange eigenstrain: a free body heated by dT stretches by
sqrt(1 + 2 alpha_T dT), see :func:`mechanical_strain`); without it E_m = E.
"""

import numpy as np
from skfem import BilinearForm, Functional, LinearForm
from skfem.helpers import ddot, grad, mul

from .strain import green_lagrange, linearized_green_lagrange


def mechanical_strain(F, thermal_strain=None):
    """E_m = E(F) - theta I with theta = alpha_T dT (or E(F) if ``thermal_strain`` is None).

    The thermal part is an isotropic Green-Lagrange strain: the stress-free
    state of a free body heated by dT has C = (1 + 2 theta) I, a stretch of
    sqrt(1 + 2 alpha_T dT) (= 1 + alpha_T dT to first order), not
    1 + alpha_T dT.
    """
    E = green_lagrange(F)
    if thermal_strain is None:
        return E
    d = F.shape[0]
    return E - np.asarray(thermal_strain) * np.eye(d).reshape((d, d) + (1,) * (F.ndim - 2))


def _stress(law, w):
    F = grad(w.position)
    E = mechanical_strain(F, w.get('thermal_strain'))
    return F, E, law.stress(E, w.get('frame'))


def internal_force(law):
    """LinearForm  Q_int(v) = int_V (F S) : grad v dV, the residual of the elastic forces."""
    @LinearForm
    def internal_force(v, w):
        F, _, S = _stress(law, w)
        return ddot(mul(F, S), grad(v))
    return internal_force


def tangent(law):
    """BilinearForm  K(du, v) = int_V (grad du S + F dS) : grad v dV.

    dS = law.linearized_stress(E, dE) with dE = sym(F^T grad du): the
    derivative of :func:`internal_force` (dS = D dE for a linear law).
    """
    @BilinearForm
    def tangent(du, v, w):
        F, E, S = _stress(law, w)
        dF = grad(du)
        dS = law.linearized_stress(E, linearized_green_lagrange(F, dF), w.get('frame'))
        return ddot(mul(dF, S) + mul(F, dS), grad(v))
    return tangent


def strain_energy(law):
    """Functional  U = int_V W(E_m) dV (E_m : D : E_m / 2 for a linear law)."""
    @Functional
    def strain_energy(w):
        E = mechanical_strain(grad(w.position), w.get('thermal_strain'))
        return law.energy_density(E, w.get('frame'))
    return strain_energy


def _averaged_stress(law, w):
    """F_m = (F_n + F)/2 and S_a = D (E_n + E)/2 of the states ``previous`` (e_n) and ``position``."""
    F, F_previous = grad(w.position), grad(w.previous)
    theta = w.get('thermal_strain')
    E_average = 0.5 * (mechanical_strain(F, theta) + mechanical_strain(F_previous, theta))
    return F, 0.5 * (F + F_previous), law.stress(E_average, w.get('frame'))


def _require_linear(law):
    if not law.linear:
        raise ValueError(f"law: the discrete gradient S_a = D (E_n + E)/2 is exact only for a law "
                         f"linear in E, got {type(law).__name__}")


def discrete_gradient_force(law):
    """LinearForm  f(e_n, e)(v) = int_V (F_m S_a) : grad v dV, the energy-conserving force.

    F_m = (F_n + F)/2 and S_a = D (E_n + E)/2 with the keywords ``previous``
    (the field of e_n) and ``position`` (of e). For a law linear in E,
    E - E_n = sym(F_m^T (F - F_n)) exactly, so U(e) - U(e_n) = f . (e - e_n)
    (Simo and Tarnow 1992): a discrete gradient of the strain energy (also
    with a fixed thermal strain, which shifts E_n and E alike). Other laws
    are refused.
    """
    _require_linear(law)

    @LinearForm
    def discrete_gradient_force(v, w):
        _, F_mid, S = _averaged_stress(law, w)
        return ddot(mul(F_mid, S), grad(v))
    return discrete_gradient_force


def discrete_gradient_tangent(law):
    """BilinearForm  K(du, v) = int_V (grad du S_a + F_m dS) : grad v dV / 2, dS = law(sym(F^T grad du)).

    The derivative of :func:`discrete_gradient_force` with respect to the new
    state ``position``; it is not symmetric (F_m on the left, F on the right).
    """
    _require_linear(law)

    @BilinearForm
    def discrete_gradient_tangent(du, v, w):
        F, F_mid, S = _averaged_stress(law, w)
        dF = grad(du)
        dS = law.stress(linearized_green_lagrange(F, dF), w.get('frame'))
        return 0.5 * ddot(mul(dF, S) + mul(F_mid, dS), grad(v))
    return discrete_gradient_tangent
