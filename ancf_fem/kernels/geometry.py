"""The reference geometry of a continuum element at a point: material gradients from nodal vectors.

An element's reference position is X = sum_i s_i x0_i, so its Jacobian with
respect to the local coordinates is DF = sum_i x0_i (x) ds_i/dxi, and the
material gradients of the functions are g_i = DF^-T ds_i/dxi (in the beam
frame Q, Gram-Schmidt of the columns of DF, for a law that acts in it:
Q^T g_i), with the volume element dx = |det DF| w. The local derivatives are
those of the element of unit extents times prod_k l_k^p_ik, the element's
extents l_k in parameter space (``lengths`` (t, 3)) to the powers of the
function (``powers`` (n, 3): a beam's Hermite slope functions carry its
length, p_i0 = 1; a plate's or brick's gradient functions the extent along
their direction; Lagrange functions none), so one table per rule serves
every element and nothing is stored per point
(:mod:`ancf_fem.kernels.continuum` rebuilds them at each point).
"""

import numpy as np
from numba import njit

from .dense import invert


@njit(cache=True)
def material_gradients(x0, dN, q, scale, local, G, DF, inverse, M, Q):
    """g_i = grad_X s_i (into G (d, n)) at point q of one element; returns |det DF|.

    ``x0`` (n, d) the element's reference nodal vectors times their scales
    (:func:`scaled_reference`), ``dN`` (q, d, n) local derivatives of the
    unit-extent functions, ``scale`` (n,) prod_k l_k^p_ik. With ``local`` the
    gradients are in the frame Q of the reference: Q^T g_i. DF, inverse, M,
    Q (d, d) are scratch space: the point loops neither allocate nor take
    views (each view costs reference counting).
    """
    dim, n = G.shape
    for a in range(dim):
        for b in range(dim):
            total = 0.0
            for i in range(n):
                total += x0[i, a] * dN[q, b, i]
            DF[a, b] = total
    det = invert(DF, inverse)
    # g_i = M ds_i/dxi with M = DF^-T, or Q^T DF^-T
    if local:
        frame(DF, Q)
        for a in range(dim):
            for c in range(dim):
                total = 0.0
                for b in range(dim):
                    total += Q[b, a] * inverse[c, b]
                M[a, c] = total
    else:
        for a in range(dim):
            for c in range(dim):
                M[a, c] = inverse[c, a]
    for i in range(n):
        for a in range(dim):
            total = 0.0
            for c in range(dim):
                total += M[a, c] * dN[q, c, i]
            G[a, i] = total * scale[i]
    return abs(det)


@njit(cache=True)
def frame(DF, Q):
    """Q = [t, n2, n3]: t along DF e_1, n2 the part of DF e_2 normal to t, n3 = t x n2 (3D)."""
    dim = DF.shape[0]
    norm = 0.0
    for a in range(dim):
        norm += DF[a, 0] ** 2
    norm = np.sqrt(norm)
    projection = 0.0
    for a in range(dim):
        Q[a, 0] = DF[a, 0] / norm
        projection += DF[a, 1] * Q[a, 0]
    norm = 0.0
    for a in range(dim):
        Q[a, 1] = DF[a, 1] - projection * Q[a, 0]
        norm += Q[a, 1] ** 2
    norm = np.sqrt(norm)
    for a in range(dim):
        Q[a, 1] /= norm
    if dim == 3:
        Q[0, 2] = Q[1, 0] * Q[2, 1] - Q[2, 0] * Q[1, 1]
        Q[1, 2] = Q[2, 0] * Q[0, 1] - Q[0, 0] * Q[2, 1]
        Q[2, 2] = Q[0, 0] * Q[1, 1] - Q[1, 0] * Q[0, 1]


@njit(cache=True)
def scaled_reference(x0, lengths, powers, t, scale, x0_scaled):
    """scale_i = prod_k l_tk^p_ik of element t and its reference nodal vectors times them,
    x0_scaled (n, d): ``lengths`` (t, 3) the element's extents, ``powers`` (n, 3)."""
    for i in range(scale.shape[0]):
        scale[i] = 1.0
        for k in range(lengths.shape[1]):
            if powers[i, k] != 0:
                scale[i] *= lengths[t, k] ** powers[i, k]
        for a in range(x0_scaled.shape[1]):
            x0_scaled[i, a] = x0[t, i, a] * scale[i]


@njit(cache=True)
def material_gradient_table(dN, W, powers, lengths, x0, local, G, dx):
    """g_i and dx = |det DF| w at every point of every element: G (t, q, d, n), dx (t, q)."""
    scale, dim = np.empty(dN.shape[2]), dN.shape[1]
    x0_scaled = np.empty((dN.shape[2], dim))
    DF, inverse, M, Q = np.empty((dim, dim)), np.empty((dim, dim)), np.empty((dim, dim)), np.empty(
        (dim, dim))
    for t in range(G.shape[0]):
        scaled_reference(x0, lengths, powers, t, scale, x0_scaled)
        for q in range(G.shape[1]):
            dx[t, q] = W[q] * material_gradients(x0_scaled, dN, q, scale, local, G[t, q], DF,
                                                 inverse, M, Q)
