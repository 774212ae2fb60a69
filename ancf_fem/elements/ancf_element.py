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
