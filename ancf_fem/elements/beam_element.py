"""The global basis shared by the fully parameterized 3D ANCF beam elements."""

import numpy as np
from skfem.element import DiscreteField, Element
from skfem.refdom import RefLine


class ElementBeamANCF(Element):
    """Base of the scalar 3D beam elements in local points (xi, x2, x3).

    A subclass supplies ``shape_function(i, X, lengths)`` -> (value, derivatives
    with respect to (xi, x2, x3)), ``n_shape_functions`` and the scikit-fem DOF
    layout; it is used as ``ElementVector(element, dim=3)`` with a
    :class:`~ancf_fem.mapping.MappingANCF`, which supplies the element lengths
    and the reference geometry X = S e0.
    """

    refdom = RefLine

    def gbasis(self, mapping, X, i, tind=None):
        """Global basis: grad = DF^-T d/d(xi, x2, x3), DF = dX/d(xi, x2, x3)."""
        if not 0 <= i < self.n_shape_functions:
            self._index_error()
        lengths = mapping.element_lengths(tind)
        value, dvalue = self.shape_function(i, X, lengths)
        invDF = mapping.invDF(X, tind)
        return (DiscreteField(value=value,
                              grad=np.einsum('ij...,i...->j...', invDF, dvalue)),)
