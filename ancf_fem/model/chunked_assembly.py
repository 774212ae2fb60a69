"""Stock scikit-fem assembly of constant forms on a scalar basis, element chunk by element chunk.

The constant matrices and loads of a body with ``ElementVector(s, d)`` need
only the scalar element s: its shape-function matrix is S = s (x) I_d, so
int rho S^T S = kron(M_s, I_d) for the scalar mass matrix M_s (global vector
DOF d k + a is component a of scalar DOF k), and a constant force density g
has the generalized force M_s (x) I_d applied to the coordinates of the
uniform field g (exact: S of those coordinates is g everywhere). The scalar
basis is built :data:`CHUNK` elements at a time, so the memory of a
1e5-element mesh stays that of one chunk.
"""

import numpy as np
import scipy.sparse as sp
from skfem import asm

#: Elements per chunk of the scalar basis (about 17 MB for a 3243 beam at 16 mass points).
CHUNK = 4096


def assemble_in_chunks(form, basis_of, n_elements):
    """sum over chunks of ``asm(form, basis_of(elements))``; ``basis_of`` builds a basis of ``elements``."""
    total = 0
    for start in range(0, n_elements, CHUNK):
        total = total + asm(form, basis_of(np.arange(start, min(start + CHUNK, n_elements))))
    return total


def vector_matrix(scalar_matrix, dim):
    """kron(M_s, I_dim) as CSR: the matrix of ``ElementVector(s, dim)`` from that of s."""
    return sp.csr_matrix(sp.kron(scalar_matrix, sp.identity(dim)))


def uniform_field(vector, n_points, point_size):
    """Coordinates of the uniform field ``vector`` (d,): it on each point's position, 0 on its gradients.

    The coordinates are ``n_points`` blocks of ``point_size`` values, the
    position first (ANCF nodes and middle nodes; a Lagrange node is its
    position alone).
    """
    vector = np.asarray(vector, dtype=float)
    field = np.zeros((n_points, point_size))
    field[:, :len(vector)] = vector
    return field.ravel()
