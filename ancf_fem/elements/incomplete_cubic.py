"""The incomplete cubic Hermite functions of the unit square and cube (ANCF plate 3443, brick 3843).

Along one local coordinate t in [0, 1] a node at the corner c = 0 or 1 has
the linear function L, the cubic Hermite value function H and slope function
G (:func:`~ancf_fem.elements.hermite_cubic.hermite_cubic`)::

    c = 0:  L = 1 - t,  H = H1 = 1 - 3 t^2 + 2 t^3,  G = H2 = t - 2 t^2 + t^3,
    c = 1:  L = t,      H = H3 = 3 t^2 - 2 t^3,      G = H4 = -t^2 + t^3.

On the unit k-cube (k = 2 or 3, local points xi = (xi_1, ..., xi_k)) the
node at the corner (c_1, ..., c_k) has the value function and the k slope
functions of unit extents::

    s_r   = sum_j H_j prod_{m != j} L_m - (k - 1) prod_m L_m,
    s_x_j = G_j prod_{m != j} L_m,

H_j, G_j, L_m the functions of xi_j, xi_m for the corner's c_j, c_m. At its
own node s_r is 1 and s_x_j has the xi_j-derivative 1; every other value
and first derivative of them at every node is 0. Each term is cubic in one
coordinate and linear in the others: on a face xi_j = c_j a node's
functions reduce to those of the face (k - 1 dimensions), those of the
nodes off the face vanish.

Every term is a product f_1(xi_1) ... f_k(xi_k) of one-dimensional factors,
so its derivatives are products too: d/dxi_j replaces f_j by f_j', and
d2/dxi_i dxi_j replaces f_i, f_j by f_i', f_j' (i != j) or f_j by f_j''
(i = j). :func:`incomplete_cubic` gives values and gradients,
:func:`incomplete_cubic_hessian` adds the Hessians (the thin plate 3433,
whose curvatures need them); both come from the same products.
"""

import numpy as np

from .ancf_element import ElementCornerANCF
from .hermite_cubic import hermite_cubic


def corner_factors(t, corner, second=False):
    """((L, L'), (H, H'), (G, G')) along t of the node at ``corner`` (0 or 1), shaped like ``t``.

    With ``second`` each factor carries its second derivative too: ((L, L',
    L''), (H, H', H''), (G, G', G'')), L'' = 0.
    """
    values, first, seconds = hermite_cubic(t)
    linear = (t, np.ones_like(t)) if corner else (1 - t, -np.ones_like(t))
    factors = (linear, (values[2 * corner], first[2 * corner]),
               (values[2 * corner + 1], first[2 * corner + 1]))
    if not second:
        return factors
    return tuple(f + (s,) for f, s in zip(factors, (np.zeros_like(t), seconds[2 * corner],
                                                     seconds[2 * corner + 1])))


def _product(factors):
    """Value, gradient (k, ...) and, for factors (f, f', f''), Hessian (k, k, ...) of the product
    of k one-dimensional factors (f, f') or (f, f', f'')."""
    def term(*axes):  # the product with factor m differentiated axes.count(m) times
        return np.prod([f[axes.count(m)] for m, f in enumerate(factors)], axis=0)

    k = len(factors)
    value, gradient = term(), np.array([term(j) for j in range(k)])
    if len(factors[0]) == 2:
        return value, gradient
    return value, gradient, np.array([[term(i, j) for j in range(k)] for i in range(k)])


def multilinear(xi, corner):
    """prod_m L_m of the node at ``corner`` of the unit k-cube at ``xi`` (k, ...).

    Returns the value (...) and the derivatives with respect to xi_1..xi_k (k, ...).
    """
    return _product([corner_factors(t, c)[0] for t, c in zip(xi, corner)])


def incomplete_cubic(xi, corner, direction=None):
    """s_r (``direction`` None) or s_x_j (``direction`` j) of the node at ``corner``.

    ``xi`` (k, ...) local points of the unit k-cube, ``corner`` k zeros and
    ones. Returns the value (...) and the derivatives with respect to
    xi_1..xi_k (k, ...), for unit extents (the caller scales a slope function
    by its extent).
    """
    return _incomplete_cubic(xi, corner, direction, False)


def incomplete_cubic_hessian(xi, corner, direction=None):
    """As :func:`incomplete_cubic`, with the second derivatives: (value, gradient, Hessian).

    Returns the value (...), the derivatives d/dxi_j (k, ...) and the second
    derivatives d2/dxi_i dxi_j (k, k, ...), symmetric, for unit extents (the
    caller scales a slope function by its extent).
    """
    return _incomplete_cubic(xi, corner, direction, True)


def _incomplete_cubic(xi, corner, direction, second):
    """(value, gradient) or, with ``second``, (value, gradient, Hessian) of s_r or s_x_j."""
    factors = [corner_factors(t, c, second) for t, c in zip(xi, corner)]
    linear = [f[0] for f in factors]

    def replaced(j, kind):  # the product with factor j of the given kind (1: H, 2: G)
        return _product(linear[:j] + [factors[j][kind]] + linear[j + 1:])

    if direction is not None:
        return replaced(direction, 2)
    parts = tuple((1 - len(corner)) * part for part in _product(linear))
    for j in range(len(corner)):
        parts = tuple(part + term for part, term in zip(parts, replaced(j, 1)))
    return parts


class ElementIncompleteCubic(ElementCornerANCF):
    """Base of the fully parameterized plate 3443 (k = 2) and brick 3843 (k = 3).

    Nodes at the corners of the unit k-cube, each with the nodal vectors
    [r, r_x1, r_x2, r_x3]. Local points X = (xi_1, ..., xi_k, x_{k+1}, ...,
    x_3): the k local coordinates xi_j = x_j / size_j in [0, 1] of the
    parameter element, then the physical coordinates (the plate's
    thickness coordinate x3). Node n's function of vector j (4 n + j) is s_r
    (j = 0), size_j s_x_j (1 <= j <= k), or x_j prod_m L_m (j > k).

    A subclass gives ``refdom`` (k is its ``dim``), ``nodes`` (the corners in
    node order), ``doflocs``, ``n_shape_functions`` = 4 len(nodes),
    ``size_powers`` and ``name`` (for the messages).
    """

    nodal_dofs = 4
    maxdeg = 3
    dofnames = ["u", "u_x1", "u_x2", "u_x3"]
    #: Names of the nodal vectors, in DOF order.
    nodal_vectors = ("r", "r_x1", "r_x2", "r_x3")

    def _node_function(self, corner, kind, X, sizes):
        k = self.dim
        dvalue = np.zeros(X.shape)
        if kind > k:
            linear, dvalue[:k] = multilinear(X[:k], corner)
            dvalue *= X[kind - 1]
            dvalue[kind - 1] = linear
            return X[kind - 1] * linear, dvalue
        value, dvalue[:k] = incomplete_cubic(X[:k], corner, kind - 1 if kind else None)
        scale = sizes[:, kind - 1, None] if kind else 1.0
        return scale * value, scale * dvalue
