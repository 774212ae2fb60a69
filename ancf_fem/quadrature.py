"""Tensor-product rules for beams: axial Gauss points x a cross-section rule.

Points have three rows (xi, x2, x3) with xi in [0, 1]; the axial weights sum
to 1, the section weights to the section area, so with the mapping's
detDF = l det(J0) the weights integrate over the element volume. With a
:class:`~ancf_fem.model.sections.rectangle.PlanarSection` (one row x2 across the height,
weights summing to the area b h) the same functions give the rules (xi, x2)
of a planar beam, whose degree counts are those below without x3.
"""

import numpy as np

from .validation import positive_int

# Degree counts for the 3243 beam on a straight reference (J0 constant):
# s_i is cubic in xi and linear in (x2, x3). The mass integrand s_i s_j has
# degree 6 in xi and 2 in each of x2, x3: 4 x 2 x 2 Gauss points are exact.
# The St. Venant-Kirchhoff force and tangent have degree 8 in xi and 4 in
# (x2, x3): 5 x 3 x 3 points are exact. The 3333 (quadratic in xi, F quadratic
# like the 3243's) has mass degree 4 and the same elastic degrees.
MASS_POINTS = (4, 2)
ELASTIC_POINTS = (5, 3)


def axial_gauss(n_axial):
    """Gauss-Legendre rule on [0, 1] with ``n_axial`` points."""
    n_axial = positive_int("n_axial", n_axial)
    x, w = np.polynomial.legendre.leggauss(n_axial)
    return 0.5 * (x + 1), 0.5 * w


def tensor_rule(axial, section):
    """Tensor product of an axial rule (points, weights) and a section rule."""
    xi, wa = axial
    ys, ws = section
    X = np.vstack([np.repeat(xi, len(ws)), np.tile(ys, len(xi))])
    return X, np.outer(wa, ws).ravel()


def beam_quadrature(section, n_axial=ELASTIC_POINTS[0], n_section=ELASTIC_POINTS[1]):
    """Axial Gauss x section Gauss rule (defaults exact for the 3243 elastic forms)."""
    return tensor_rule(axial_gauss(n_axial), section.quadrature(n_section))


def centreline_quadrature(section, n_axial=ELASTIC_POINTS[0]):
    """Axial Gauss points on the centreline, each weighted with the section area."""
    return tensor_rule(axial_gauss(n_axial), section.centre())


def nodal_quadrature(section, nodal_rule, n_section=ELASTIC_POINTS[1]):
    """An axial rule at the element's nodes x section Gauss rule.

    ``nodal_rule`` (points, weights) in xi, e.g. the 3243's two-point
    Lobatto rule at xi = 0, 1 (exact for integrands linear in xi) or the
    3333's three-point rule at its three nodes: it samples quantities where
    the element's interpolation of the section gradients is exact.
    """
    return tensor_rule(nodal_rule, section.quadrature(n_section))


def mass_quadrature(section):
    """Rule that integrates the 3243 and 3333 mass matrices exactly on a straight reference."""
    return beam_quadrature(section, *MASS_POINTS)
