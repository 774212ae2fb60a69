"""Green-Lagrange strain and Voigt notation, in 3D and in the plane.

The dimension d (2 or 3) is read from the leading axes of the argument:
F and E are (d, d, ...), Voigt vectors (3, ...) in the plane and (6, ...)
in 3D.
"""

import numpy as np

# Voigt order (11, 22, 33, 23, 13, 12), engineering shear strains 2 E_ij.
VOIGT_PAIRS = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))
# Planar Voigt order (11, 22, 12), engineering shear strain 2 E_12.
VOIGT_PAIRS_2D = ((0, 0), (1, 1), (0, 1))


def voigt_pairs(dim):
    """The Voigt index pairs (i, j) in ``dim`` dimensions: :data:`VOIGT_PAIRS_2D` or :data:`VOIGT_PAIRS`."""
    if dim not in (2, 3):
        raise ValueError(f"dim: expected 2 or 3 (a planar or a 3D tensor), got {dim!r}")
    return VOIGT_PAIRS_2D if dim == 2 else VOIGT_PAIRS


def green_lagrange(F):
    """E = (F^T F - I) / 2 for F of shape (d, d, ...), d = 2 or 3 (Shabana (2023), sec. 6.4)."""
    C = np.einsum('ki...,kj...->ij...', F, F)
    d = F.shape[0]
    return 0.5 * (C - np.eye(d).reshape((d, d) + (1,) * (F.ndim - 2)))


def linearized_green_lagrange(F, dF):
    """dE = sym(F^T dF), the derivative of E in the direction dF."""
    FtdF = np.einsum('ki...,kj...->ij...', F, dF)
    return 0.5 * (FtdF + np.swapaxes(FtdF, 0, 1))


def to_voigt(E):
    """Strain tensor (d, d, ...) -> Voigt vector (3 or 6, ...) with 2 E_ij shear entries."""
    return np.array([E[i, j] * (1 if i == j else 2) for i, j in voigt_pairs(E.shape[0])])


def from_voigt(S):
    """Stress Voigt vector (3 or 6, ...) -> symmetric tensor (2, 2, ...) or (3, 3, ...)."""
    sizes = {3: 2, 6: 3}
    if S.shape[0] not in sizes:
        raise ValueError(f"S: expected a Voigt vector of 3 (planar) or 6 (3D) rows, got shape "
                         f"{S.shape}")
    d = sizes[S.shape[0]]
    T = np.empty((d, d) + S.shape[1:])
    for k, (i, j) in enumerate(voigt_pairs(d)):
        T[i, j] = T[j, i] = S[k]
    return T
