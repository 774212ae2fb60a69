"""Constraints kept with Lagrange multipliers (Shabana (2023), sec. 5.11): C(x, t) = 0.

A constraint acts on a few coordinates x = e[indices] of the whole system and
gives its residuals, Jacobian, the multiplier term of the tangent and the
time derivatives an integrator needs; the :class:`~ancf_fem.model.system.system.System`
maps them to the independent coordinates. Quadratic constraints (rigid-body
orthonormality, squared distances) are written once in
:class:`QuadraticConstraint`, linear ones kept with multipliers in
:class:`LinearRows`; the compiled loop evaluates these two
(:mod:`ancf_fem.kernels.constraints`), and only these.
"""

from abc import ABC, abstractmethod

import numpy as np


class NonlinearConstraint(ABC):
    """C(x, t) = 0 on the coordinates ``x = e[indices]`` (``n_equations`` rows).

    Subclasses implement :meth:`residual`, :meth:`jacobian`, :meth:`hessian`
    and :meth:`gamma`; :meth:`rate` (dC/dt at fixed x) is zero unless the
    constraint depends on time.
    """

    name = "constraint"
    #: what the constraint is, for the System's report ("orthonormality", "distance", ...)
    kind = "user"

    def __init__(self, indices, n_equations, name=None, kind=None):
        self.indices = np.asarray(indices, dtype=np.intp)
        self.n_equations = int(n_equations)
        if name is not None:
            self.name = name
        if kind is not None:
            self.kind = kind

    @abstractmethod
    def residual(self, x, t):
        """C(x, t), shape (n_equations,)."""

    @abstractmethod
    def jacobian(self, x, t):
        """C_x, shape (n_equations, len(x))."""

    @abstractmethod
    def hessian(self, x, multipliers, t):
        """d(C_x^T lambda)/dx, shape (len(x), len(x))."""

    def rate(self, x, t):
        """C_t, the partial time derivative at fixed x."""
        return np.zeros(self.n_equations)

    @abstractmethod
    def gamma(self, x, xdot, t):
        """-(d(C_x xdot)/dx) xdot - 2 C_xt xdot - C_tt: C_x x'' = gamma on the constraint."""


class QuadraticConstraint(NonlinearConstraint):
    """C_k(x) = x^T H_k x / 2 + b_k . x + c_k, constant H_k, b_k, c_k.

    Then C_x = [x^T H_k + b_k], d(C_x^T lambda)/dx = sum_k lambda_k H_k and
    gamma_k = -xdot^T H_k xdot, exactly; the midpoint Jacobian is the exact
    discrete derivative (Gonzalez 1999). ``H`` is (k, n, n), ``b`` (k, n),
    ``c`` (k,).
    """

    def __init__(self, indices, H, b, c, name=None, kind=None):
        H, b, c = (np.asarray(a, dtype=float) for a in (H, b, c))
        super().__init__(indices, len(c), name, kind)
        self.H, self.b, self.c = H, b, c

    def residual(self, x, t):
        return 0.5 * np.einsum('i,kij,j->k', x, self.H, x) + self.b @ x + self.c

    def jacobian(self, x, t):
        return self.H @ x + self.b

    def hessian(self, x, multipliers, t):
        return np.tensordot(multipliers, self.H, axes=1)

    def gamma(self, x, xdot, t):
        return -np.einsum('i,kij,j->k', xdot, self.H, xdot)


class LinearRows(NonlinearConstraint):
    """A linear constraint A e = b(t) kept with multipliers: C = A x - b(t) on the coordinates it
    touches (``linear`` a :class:`~ancf_fem.model.system.linear_constraints.LinearConstraint`)."""

    def __init__(self, linear):
        A = linear.A.tocsr()
        indices = np.unique(A.indices)
        super().__init__(indices, A.shape[0], linear.name, linear.kind)
        self.A, self.rhs = A[:, indices].toarray(), linear.rhs

    def residual(self, x, t):
        return self.A @ x - self.rhs(t)[0]

    def jacobian(self, x, t):
        return self.A

    def hessian(self, x, multipliers, t):
        return np.zeros((x.size, x.size))

    def rate(self, x, t):
        return -self.rhs(t)[1]

    def gamma(self, x, xdot, t):
        return self.rhs(t)[2]
