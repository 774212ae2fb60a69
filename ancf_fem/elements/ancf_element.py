"""The global basis of every fully parameterized ANCF element: material gradients through the
reference geometry X = S e0 (:class:`~ancf_fem.mapping.MappingANCF`)."""

import numpy as np
from skfem.element import DiscreteField, Element


class ElementANCF(Element):
    """Base of the scalar ANCF elements whose local derivatives map to material gradients.

    A subclass supplies ``shape_function(i, X, extents)`` -> (value, derivatives
    with respect to its local coordinates), ``n_shape_functions``, ``refdom``
    and the scikit-fem DOF layout; it is used as ``ElementVector(element,
    dim)`` with a :class:`~ancf_fem.mapping.MappingANCF`, which supplies the
    element extents and the reference geometry X = S e0.
    """

    def gbasis(self, mapping, X, i, tind=None):
        """Global basis: grad = DF^-T d/d(local), DF = dX/d(local coordinates)."""
        if not 0 <= i < self.n_shape_functions:
            self._index_error()
        value, dvalue = self.shape_function(i, X, mapping.element_lengths(tind))
        invDF = mapping.invDF(X, tind)
        return (DiscreteField(value=value,
                              grad=np.einsum('ij...,i...->j...', invDF, dvalue)),)


class ElementCornerANCF(ElementANCF):
    """Base of the ANCF elements with nodes at the corners of the unit k-cube (plates, brick).

    Local points X = (xi_1, ..., xi_k, x_{k+1}, ..., x_3): the k local
    coordinates xi_j = x_j / size_j in [0, 1] of the parameter element, then
    the physical coordinates (a plate's thickness coordinate x3). Node n's
    function of nodal vector j is number ``len(nodal_vectors) n + j``.

    A subclass gives ``refdom`` (k is its ``dim``), ``nodes`` (the corners in
    node order), ``nodal_vectors``, ``doflocs``, ``n_shape_functions``,
    ``size_powers``, ``name`` (for the messages) and
    ``_node_function(corner, kind, X, sizes)``: the value (t, q) and the
    local derivatives (3, t, q) of vector ``kind``'s function of the node at
    ``corner``, at the checked points X (3, t, q).
    """

    def shape_function(self, i, X, sizes):
        """Value of s_{i+1} and its derivatives with respect to the three local coordinates.

        ``X`` local points (3, n_points) or (3, n_elements, n_points); points
        of k rows (scikit-fem's reference points) have zero physical
        coordinates. ``sizes`` (n_elements, k) the element extents in
        parameter space, or (n_elements, 3) of which the first k are read
        (the kernels' padded extents). Returns the value (n_elements,
        n_points) and the derivatives (3, n_elements, n_points).
        """
        if not 0 <= i < self.n_shape_functions:
            raise IndexError(f"i: expected a shape function index in [0, "
                             f"{self.n_shape_functions}) of the {self.name}, got {i}")
        k = self.dim
        X = np.asarray(X, dtype=float)
        if X.shape[0] == k < 3:
            X = np.concatenate([X, np.zeros((3 - k,) + X.shape[1:])])
        sizes = np.asarray(sizes, dtype=float)
        if sizes.ndim != 2 or sizes.shape[1] not in (k, 3):
            raise ValueError(f"sizes: expected the element extents of shape (n_elements, "
                             f"{k}{'' if k == 3 else ' or 3'}) of the {self.name}, got shape "
                             f"{sizes.shape}")
        if X.shape[0] != 3 or X.ndim not in (2, 3):
            raise ValueError(f"X: expected local points of shape (3, n_points) or (3, "
                             f"n_elements, n_points) of the {self.name}, got shape {X.shape}")
        X = np.broadcast_to(X if X.ndim == 3 else X[:, None], (3, len(sizes), X.shape[-1]))
        node, kind = divmod(i, len(self.nodal_vectors))
        return self._node_function(self.nodes[node], kind, X, sizes)
