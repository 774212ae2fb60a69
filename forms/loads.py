"""External load forms."""

import numpy as np
from skfem import LinearForm
from skfem.helpers import dot


def _field(vector):
    """A constant vector (2 or 3 components) as a field over (elements, points)."""
    return np.asarray(vector, dtype=float).reshape(-1, 1, 1)


def distributed_force(f):
    """LinearForm  Q(v) = int f . v dx for the constant force density ``f`` (per unit of dx)."""
    @LinearForm
    def distributed_force(v, w):
        return dot(_field(f), v)
    return distributed_force


def traction(t):
    """LinearForm  Q_t(v) = int_Gamma t . v dA for the constant traction ``t`` (force per unit area).

    The integrand is that of :func:`distributed_force`; only the measure
    differs: assemble it on a scikit-fem ``FacetBasis`` of the loaded
    facets, whose dx is the area element dA of the surface Gamma.
    """
    return distributed_force(t)


def gravity(rho, g):
    """LinearForm  Q_g(v) = int rho g . v dV for the acceleration vector g."""
    return distributed_force(rho * np.asarray(g, dtype=float))


def point_force(force):
    """LinearForm  Q_P(v) = F . v(x_P), i.e. S(x_P)^T F (Shabana (2023), sec. 4.1).

    Assemble it on a basis with the single quadrature point x_P and dx = 1
    (see :meth:`ancf_fem.Beam.point_basis`).
    """
    @LinearForm
    def point_force(v, w):
        return dot(_field(force), v)
    return point_force
