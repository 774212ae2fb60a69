"""Green-Lagrange strain and Voigt notation."""

import numpy as np

# Voigt order (11, 22, 33, 23, 13, 12), engineering shear strains 2 E_ij.
VOIGT_PAIRS = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))


def green_lagrange(F):
    """E = (F^T F - I) / 2 for F of shape (3, 3, ...) (seed sec. 6.4)."""
    C = np.einsum('ki...,kj...->ij...', F, F)
    return 0.5 * (C - np.eye(3).reshape((3, 3) + (1,) * (F.ndim - 2)))


def linearized_green_lagrange(F, dF):
    """dE = sym(F^T dF), the derivative of E in the direction dF."""
    FtdF = np.einsum('ki...,kj...->ij...', F, dF)
    return 0.5 * (FtdF + np.swapaxes(FtdF, 0, 1))


def to_voigt(E):
    """Strain tensor (3, 3, ...) -> Voigt vector (6, ...) with 2 E_ij shear entries."""
    return np.array([E[i, j] * (1 if i == j else 2) for i, j in VOIGT_PAIRS])


def from_voigt(S):
    """Stress Voigt vector (6, ...) -> symmetric tensor (3, 3, ...)."""
    T = np.empty((3, 3) + S.shape[1:])
    for k, (i, j) in enumerate(VOIGT_PAIRS):
        T[i, j] = T[j, i] = S[k]
    return T
