"""Kelvin-Voigt damping of the Green-Lagrange strain rate, which spares rigid-body motion.

With the position field r (F = grad r) and the velocity field r' (dF/dt =
grad r'), the strain rate and the damping stress of a linear law S = D E are

    dE/dt = sym(F^T dF/dt),        S_d = alpha D dE/dt,

the viscous part of S = D (E + alpha dE/dt), the Kelvin-Voigt law of the
Project Chrono ANCF elements (its unit-test data ``IntFrcNoDispSmallVel`` and
``Jac*WithDamping``, tests/data/README.md). The damping force is

    f_d(v) = int_V (F S_d) : grad v dV,

and its Jacobians with respect to the velocities (the damping matrix) and
the positions are

    C(du, v) = int_V F (alpha D sym(F^T grad du)) : grad v dV          (symmetric),
    K_d(du, v) = int_V (grad du S_d + F alpha D sym(grad du^T dF/dt)) : grad v dV,

the second term from the F inside dE/dt (not symmetric). A rigid velocity
field r' = W r + c with W skew has dF/dt = W F, so F^T dF/dt = F^T W F is
skew and dE/dt = 0 at every deformed state: rigid-body motion is not damped
(Shabana (2023), sec. 8.9, "one must ensure that the rigid body modes are not damped
out by using proper constitutive models"). The dissipated power is
f_d(r') = int_V dE/dt : alpha D : dE/dt dV >= 0 for a positive semi-definite
D. With the locking-relieved split every (law, basis) term carries its own
alpha D dE/dt on its own rule, as the elastic stress does.

The state enters as the assembly keywords ``position`` and ``velocity``
(the interpolated fields of e and e'), with ``frame`` for local laws, as in
:mod:`.elasticity`. Only laws linear in E (:class:`.LinearElasticLaw`) have
the constant D of this model.
"""

import numpy as np
from skfem import BilinearForm, Functional, LinearForm
from skfem.helpers import ddot, grad, mul

from .materials import LinearElasticLaw
from .strain import linearized_green_lagrange


def damping_coefficient(alpha):
    """``alpha`` as a float if it is a finite number >= 0 (the Kelvin-Voigt time constant in s)."""
    ok = isinstance(alpha, (int, float, np.integer, np.floating)) and not isinstance(alpha, bool)
    if not (ok and np.isfinite(alpha) and alpha >= 0):
        raise ValueError(f"alpha: expected a finite damping coefficient >= 0 (seconds), got "
                         f"{alpha!r}")
    return float(alpha)


def _checked(law, alpha):
    if not isinstance(law, LinearElasticLaw):
        raise ValueError(f"law: Kelvin-Voigt damping alpha D dE/dt needs the constant Voigt matrix "
                         f"D of a LinearElasticLaw, got {type(law).__name__}")
    return law, damping_coefficient(alpha)


def _rate(w):
    """(F, dF/dt, dE/dt = sym(F^T dF/dt)) of the keywords ``position`` and ``velocity``."""
    F, F_dot = grad(w.position), grad(w.velocity)
    return F, F_dot, linearized_green_lagrange(F, F_dot)


def damping_force(law, alpha):
    """LinearForm  f_d(v) = int_V (F alpha D sym(F^T dF/dt)) : grad v dV, the damping residual."""
    law, alpha = _checked(law, alpha)

    @LinearForm
    def damping_force(v, w):
        F, _, E_dot = _rate(w)
        return ddot(mul(F, alpha * law.stress(E_dot, w.get('frame'))), grad(v))
    return damping_force


def damping_matrix(law, alpha):
    """BilinearForm  C(du, v) = int_V F (alpha D sym(F^T grad du)) : grad v dV = d f_d / d e'."""
    law, alpha = _checked(law, alpha)

    @BilinearForm
    def damping_matrix(du, v, w):
        F = grad(w.position)
        dS = alpha * law.stress(linearized_green_lagrange(F, grad(du)), w.get('frame'))
        return ddot(mul(F, dS), grad(v))
    return damping_matrix


def damping_tangent(law, alpha):
    """BilinearForm  K_d(du, v) = int_V (grad du S_d + F alpha D sym(grad du^T dF/dt)) : grad v dV.

    The derivative of :func:`damping_force` with respect to the positions at
    fixed velocities, S_d = alpha D dE/dt; not symmetric.
    """
    law, alpha = _checked(law, alpha)

    @BilinearForm
    def damping_tangent(du, v, w):
        F, F_dot, E_dot = _rate(w)
        frame = w.get('frame')
        dF = grad(du)
        S = alpha * law.stress(E_dot, frame)
        dS = alpha * law.stress(linearized_green_lagrange(dF, F_dot), frame)
        return ddot(mul(dF, S) + mul(F, dS), grad(v))
    return damping_tangent


def dissipation(law, alpha):
    """Functional  P = int_V dE/dt : alpha D : dE/dt dV = f_d(r'), the dissipated power (>= 0)."""
    law, alpha = _checked(law, alpha)

    @Functional
    def dissipation(w):
        _, _, E_dot = _rate(w)
        return alpha * np.einsum('ij...,ij...->...', law.stress(E_dot, w.get('frame')), E_dot)
    return dissipation
