"""Integration over straight-sided triangles: the conical product Gauss rule, mapped onto a triangulation.

A triangle with corners P0, P1, P2 is the image of the unit square (u, v)
under P = P0 + u (P1 - P0) + u v (P2 - P1), whose Jacobian is 2 |T| u.
Stroud's conical product rule (A. H. Stroud, Approximate Calculation of
Multiple Integrals, 1971) takes n Gauss-Jacobi points in u for the
weight u (the roots of P_n^(0, 1)) and n Gauss-Legendre points in v: a
monomial of total degree d in P is a polynomial of degree d in u and in v,
so the n x n points, all of positive weight, integrate every polynomial of
total degree 2 n - 1 exactly, like n Gauss points per direction on a
rectangle.
"""

import numpy as np
from scipy.special import roots_jacobi

from ...validation import positive_int


def signed_areas(points, triangles):
    """Signed areas (m,) of ``triangles`` (3, m) of ``points`` (2, n): positive if counter-clockwise."""
    a, b, c = (points[:, k] for k in triangles)
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def barycentric(points, triangles, x):
    """Barycentric coordinates (3, m) of the point ``x`` (2,) in each of the ``triangles`` (3, m)."""
    a, b, c = (points[:, k] for k in triangles)
    edges = np.stack([b - a, c - a], axis=-1).transpose(1, 0, 2)  # (m, 2, 2): columns b - a, c - a
    l1, l2 = np.linalg.solve(edges, (x[:, None] - a).T[..., None])[..., 0].T
    return np.array([1 - l1 - l2, l1, l2])


def triangle_rule(points, triangles, n):
    """The conical product rule with n x n points on every triangle: (points (2, m n^2), weights).

    Exact for polynomials of total degree 2 n - 1 in (x2, x3) on the union
    of the ``triangles`` (3, m) of ``points`` (2, n); ``n`` is the user's
    ``n_section``.
    """
    n = positive_int("n_section", n)
    x, wu = roots_jacobi(n, 0.0, 1.0)  # weight (1 + x) on [-1, 1]
    y, wv = np.polynomial.legendre.leggauss(n)
    u, v = np.meshgrid((1 + x) / 2, (1 + y) / 2, indexing="ij")
    reference = np.outer(wu / 4, wv / 2).ravel()  # sums to 1/2, the reference area
    u, v = u.ravel(), v.ravel()
    a, b, c = (points[:, k] for k in triangles)  # (2, m) each
    mapped = (a[:, :, None] + u * (b - a)[:, :, None] + (u * v) * (c - b)[:, :, None])
    weights = 2 * np.abs(signed_areas(points, triangles))[:, None] * reference
    return mapped.reshape(2, -1), weights.ravel()
