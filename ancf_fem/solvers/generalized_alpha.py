"""The generalized-alpha step for constrained mechanical systems (index 3).

The system is seen only through a :class:`~ancf_fem.solvers.problem.DynamicProblem`:

    M q'' + R(q, v, t) + C_q^T lambda = 0,        C(q, t) = 0,

M constant. The scheme of Arnold and Bruls (2007) carries algorithmic
accelerations a besides the physical ones q'':

    (1 - a_m) a_{n+1} + a_m a_n = (1 - a_f) q''_{n+1} + a_f q''_n
    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}

and the equations of motion and the position constraints hold at t_{n+1}.
Newton's method on (q_{n+1}, lambda_{n+1}) has the iteration matrix
[[M b' + D g' + K + H, C_q^T], [C_q, 0]] with b' = (1 - a_m) / (beta h^2 (1 - a_f)),
g' = gamma / (beta h) and H = d(C_q^T lambda)/dq; its condition number grows
like h^-4. Following Bottasso, Bauchau and Cardona (2007) the dynamic rows are
multiplied by beta h^2 and the unknowns are the scaled multipliers beta h^2 lambda,
which gives the matrix of :func:`iteration_matrix`, bounded as h -> 0.

References
----------
M. Arnold, O. Bruls, Convergence of the generalized-alpha scheme for
constrained mechanical systems, Multibody Syst. Dyn. 18 (2007) 185-202.
C. L. Bottasso, O. A. Bauchau, A. Cardona, Time-step-size-independent
conditioning and sensitivity to perturbations in the numerical solution of
index three differential algebraic equations, SIAM J. Sci. Comput. 29 (2007) 397-414.
J. Chung, G. M. Hulbert, A time integration algorithm for structural dynamics
with improved numerical dissipation: the generalized-alpha method, J. Appl.
Mech. 60 (1993) 371-375.
"""

from __future__ import annotations

from dataclasses import astuple

import numpy as np

from .scheme import Scheme, iteration_matrix
from .step import Calls, State, abs_product, norm

__all__ = ["GeneralizedAlphaStep"]


class GeneralizedAlphaStep:
    """The equations of one generalized-alpha step from ``s`` to ``t = s.t + h`` (module docstring).

    The predictor is q''_{n+1} = q''_n, lambda_{n+1} = lambda_n; v, a and q''
    are linear in q through the Newmark relations.
    """

    def __init__(self, scheme: Scheme, calls: Calls, M, s: State, h: float, t: float):
        am, af, beta, gamma = astuple(scheme)
        self.scheme, self.calls, self.M = scheme, calls, M
        self.h, self.t, self.lam_p = h, t, s.lam
        self.scale = beta * h * h
        a = (s.qdd - am * s.a) / (1 - am)
        q = s.q + h * s.v + h * h * ((0.5 - beta) * s.a + beta * a)
        v = s.v + h * ((1 - gamma) * s.a + gamma * a)
        #: (q, v, a, q'') and their rates d/dq: 1, g', 1/(beta h^2), b'
        self.start = (q, v, a, s.qdd)
        self.rates = (1.0, gamma / (beta * h), 1 / self.scale, (1 - am) / (self.scale * (1 - af)))

    def evaluate(self, X, lam, tangent):
        q, v, _, qdd = X
        if tangent or not self.calls.has_residual:
            R, self.K, self.D = self.calls.forces(q, v, self.t)
        else:  # the tangents follow in _tangents if the floor or a matrix needs them
            R, self.K, self.D = self.calls.residual(q, v, self.t), None, None
        C, self.C_q = self.calls.constraints(q, self.t)
        r = self.M @ qdd + R
        return (r + self.C_q.T @ lam if self.calls.m else r), C

    def _tangents(self, X):
        """K and D at the last evaluated iterate X (evaluated there if evaluate left them)."""
        if self.K is None:
            _, self.K, self.D = self.calls.forces(X[0], X[1], self.t)
        return self.K, self.D

    def floor(self, X, lam):
        """eps max(|K||q| + |M||q''| + |C_q^T||lambda|) with the last tangent K evaluated.

        That is K at X where this iterate evaluated it, else at an earlier
        iterate (of the kept factorization, with modified Newton): the floor
        is a magnitude, which a few iterations do not change, and taking it
        from an earlier K spares the tangent evaluations modified Newton
        exists to save. Only before any tangent of the run (a restart on a
        checkpoint's factorization) are the tangents evaluated at X.
        """
        q, qdd = X[0], X[3]
        K = self.K if self.K is not None else self.calls.last_tangent
        if K is None:
            K = self._tangents(X)[0]
        magnitude = abs_product(K, q) + abs_product(self.M, qdd)
        if self.calls.m:
            magnitude = magnitude + abs_product(self.C_q.T, lam)
        return np.finfo(float).eps * norm(magnitude)

    def matrix(self, X, lam, saddle):
        K, D = self._tangents(X)
        H = self.calls.hessian(X[0], lam, self.t) if self.calls.m else None
        return iteration_matrix(self.scheme, self.h, self.M, K, D, self.C_q, H, saddle)

    def state(self, X, lam):
        return State(self.t, *X, lam)
