"""Inertia forms."""

from skfem import BilinearForm
from skfem.helpers import dot


def mass(rho):
    """BilinearForm  M(u, v) = int_V rho u . v dV (rho S^T S for ANCF, Shabana (2023), sec. 5.6).

    Works on scalar and vector bases; for a vector basis of the form
    ElementVector(e), M equals kron(M_scalar, I3).
    """
    @BilinearForm
    def mass(u, v, w):
        return rho * dot(u, v) if u.ndim > 2 else rho * u * v
    return mass
