"""Stock scikit-fem assembly of constant forms on a scalar basis, element chunk by element chunk.

The constant matrices and loads of a body with ``ElementVector(s, d)`` need
only the scalar element s: its shape-function matrix is S = s (x) I_d, so
int rho S^T S = kron(M_s, I_d) for the scalar mass matrix M_s (global vector
DOF d k + a is component a of scalar DOF k), and a constant force density g
has the generalized force int rho S^T g = (M_s c) (x) g with the scalar
coordinates c of the constant field 1 (sum_k c_k s_k = 1: exact with the
mass rule, without the vector mass matrix). The scalar basis is built
:data:`CHUNK` elements at a time, so the memory of a 1e5-element mesh stays
that of one chunk.
"""

import numpy as np
import scipy.sparse as sp
from skfem import asm

#: Elements per chunk of the scalar basis (about 17 MB for a 3243 beam at 16 mass points; each
#: basis also evaluates the whole mesh once in scikit-fem, so fewer, larger chunks are faster).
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


def unit_field(n_points, point_size):
    """Scalar coordinates c of the constant field 1: 1 on each point's value, 0 on its gradients.

    The scalar coordinates are ``n_points`` blocks of ``point_size`` values,
    the value first (ANCF nodes and middle nodes: position and gradient
    functions; a Lagrange node is its value alone).
    """
    field = np.zeros((n_points, point_size))
    field[:, 0] = 1.0
    return field.ravel()


def uniform_load(scalar_matrix, unit, vector):
    """Generalized force (M_s c) (x) v of the constant density ``vector`` v: int w S^T v."""
    return np.outer(scalar_matrix @ unit, np.asarray(vector, dtype=float)).ravel()
