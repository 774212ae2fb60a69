"""The reference domain shared by the fully parameterized ANCF beam elements."""

from skfem.refdom import RefLine

from .ancf_element import ElementANCF


class ElementBeamANCF(ElementANCF):
    """Base of the scalar beam elements in local points (xi, x2, x3) (planar: (xi, x2)).

    A subclass supplies ``shape_function(i, X, lengths)`` -> (value, derivatives
    with respect to (xi, x2, x3)), ``n_shape_functions`` and the scikit-fem DOF
    layout (:class:`~ancf_fem.elements.ancf_element.ElementANCF`); the
    mapping's element extents are the element lengths.
    """

    refdom = RefLine
