"""Small dense linear algebra for the pointwise kernels: 2 x 2 and 3 x 3 inverses and determinants."""

from numba import njit


@njit(cache=True)
def determinant(A):
    """det A of a 2 x 2 or 3 x 3 matrix."""
    if A.shape[0] == 2:
        return A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    return (A[0, 0] * (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1])
            + A[0, 1] * (A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2])
            + A[0, 2] * (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]))


@njit(cache=True)
def invert(A, A_inv):
    """A^-1 of a 2 x 2 or 3 x 3 matrix into ``A_inv`` (the adjugate over det A); returns det A."""
    det = determinant(A)
    if A.shape[0] == 2:
        A_inv[0, 0], A_inv[1, 1] = A[1, 1] / det, A[0, 0] / det
        A_inv[0, 1], A_inv[1, 0] = -A[0, 1] / det, -A[1, 0] / det
        return det
    A_inv[0, 0] = (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]) / det
    A_inv[1, 0] = (A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]) / det
    A_inv[2, 0] = (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]) / det
    A_inv[0, 1] = (A[0, 2] * A[2, 1] - A[0, 1] * A[2, 2]) / det
    A_inv[1, 1] = (A[0, 0] * A[2, 2] - A[0, 2] * A[2, 0]) / det
    A_inv[2, 1] = (A[0, 1] * A[2, 0] - A[0, 0] * A[2, 1]) / det
    A_inv[0, 2] = (A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]) / det
    A_inv[1, 2] = (A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]) / det
    A_inv[2, 2] = (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) / det
    return det
