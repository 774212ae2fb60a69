"""An energy-conserving implicit step without numerical damping (discrete gradient, midpoint type).

For M q'' + R(q, t) + C_q^T lambda = 0, C(q, t) = 0 the step from (q_n, v_n)
to (q, v) over h solves

    q - q_n = h (v_n + v) / 2
    M (v - v_n) / h + R_d(q_n, q) + C_q(q_m)^T lambda = 0,    C(q, t) = 0

with q_m = (q_n + q)/2 and the problem's ``discrete_gradient_forces`` R_d:
for St. Venant-Kirchhoff type laws (S = D E, a quadratic strain energy U)
the internal force int (F_m S_a) : grad v with F_m = F(q_m) and
S_a = D (E_n + E)/2 gives U(q) - U(q_n) = f . (q - q_n) exactly (Simo and
Tarnow 1992), and constant loads (gravity) do their exact work. The kinetic
energy changes by (v + v_n)/2 . M (v - v_n) = (q - q_n) . M (v - v_n)/h, so
the total energy changes by (q - q_n) . r - lambda . (C(q) - C(q_n)) with
the residual r of the equations (exact for quadratic constraints, for which
C(q) - C(q_n) = C_q(q_m) (q - q_n): orthonormality of rigid bodies, squared
distances, and linear ones; Gonzalez 1999): the energy is conserved to the
Newton tolerance, whatever h. The constraints hold at every step and their
forces do no work. The free rigid body also keeps its angular momentum,
because its constraints are invariant under rotations.

Physical damping (a problem whose ``discrete_gradient_forces`` include a
damping force, such as the Kelvin-Voigt components of a
:class:`~ancf_fem.model.system.system.System`) enters at the midpoint, f_d(q_m, v_m)
with the mean velocity v_m = (v_n + v)/2 = (q - q_n)/h: the energy then
decreases in each step by exactly the damping work h v_m . f_d(q_m, v_m)
(>= 0 for Kelvin-Voigt damping), again up to the Newton tolerance, and by
nothing else.

The scheme is second order and does not damp numerically: high frequencies that the step
does not resolve keep their energy (and alias), unlike generalized-alpha with
rho_inf < 1. Multipliers and the accelerations (v - v_n)/h belong to the
middle of the step, t_n + h/2 (they are stored with t_{n+1}).

Laws that are not quadratic in E (a Neo-Hookean law): the averaged stress
(S(E_n) + S(E))/2 is then not a discrete gradient, and the energy error is
O(h^2) like that of any second-order scheme; exact conservation needs
Gonzalez's correction of S_a by the energy difference along E - E_n. Every
law of :mod:`ancf_fem.forms` is linear (S = D E), so the identity holds for
every body of the library.

References
----------
J. C. Simo, N. Tarnow, The discrete energy-momentum method. Conserving
algorithms for nonlinear elastodynamics, ZAMP 43 (1992) 757-792.
O. Gonzalez, Mechanical systems subject to holonomic constraints:
differential-algebraic formulations and conservative integration, Physica D
132 (1999) 165-174.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .step import Calls, State, abs_product, norm

__all__ = ["EnergyConserving", "EnergyConservingStep"]


@dataclass(frozen=True)
class EnergyConserving:
    """The energy-conserving scheme (module docstring); it has no parameters.

    Pass ``scheme=EnergyConserving()`` to :func:`~ancf_fem.solvers.implicit.integrate`;
    the problem must provide ``discrete_gradient_forces(q_n, q, t_n, t) -> (R, K)``.
    """

    name = "energy-conserving"
    requires = ("discrete_gradient_forces",)


class EnergyConservingStep:
    """The equations of one energy-conserving step from ``s`` to ``t = s.t + h``.

    Unknowns q and the scaled multipliers h^2/2 lambda: the dynamic rows times
    h^2/2 give the matrix [[M + h^2/2 (K_d + H(q_m)/2), C_q(q_m)^T], [C_q(q), 0]]
    (not symmetric). The predictor is q_p = q_n + h v_n + h^2 a_n / 2 with the
    last step's acceleration, lambda = lambda_n.
    """

    def __init__(self, scheme: EnergyConserving, calls: Calls, M, s: State, h: float, t: float):
        self.calls, self.M, self.s = calls, M, s
        self.h, self.t, self.t_mid = h, t, s.t + h / 2
        self.scale = h * h / 2
        self.lam_p = s.lam
        # q, v = 2 (q - q_n)/h - v_n and (v - v_n)/h at the predictor, and their rates d/dq
        self.start = (s.q + h * s.v + self.scale * s.qdd, s.v + h * s.qdd, s.qdd)
        self.rates = (1.0, 2 / h, 1 / self.scale)

    def evaluate(self, X, lam, tangent):
        s, calls = self.s, self.calls
        q, _, acceleration = X
        R, self.K = calls.discrete_gradient_forces(s.q, q, s.t, self.t)  # always with K
        C, self.C_q = calls.constraints(q, self.t)
        r = self.M @ acceleration + R
        self.C_mid = self.C_q
        if calls.m:
            _, self.C_mid = calls.constraints(0.5 * (s.q + q), self.t_mid)
            r = r + self.C_mid.T @ lam
        return r, C

    def floor(self, X, lam):
        magnitude = abs_product(self.K, X[0]) + abs_product(self.M, X[2])
        if self.calls.m:
            magnitude = magnitude + abs_product(self.C_mid.T, lam)
        return np.finfo(float).eps * norm(magnitude)

    def matrix(self, X, lam, saddle):
        terms = [(1.0, self.M), (self.scale, self.K)]
        if self.calls.m:  # d(C_q(q_m)^T lambda)/dq = H(q_m, lambda) / 2
            terms.append((self.scale / 2,
                          self.calls.hessian(0.5 * (self.s.q + X[0]), lam, self.t_mid)))
        return saddle(terms, self.C_q, self.C_mid)

    def state(self, X, lam):
        q, v, acceleration = X
        return State(self.t, q, v, acceleration, acceleration, lam)

