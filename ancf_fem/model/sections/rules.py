"""The section rules every cross-section shares: the centre rule and the slope rule of the torsion correction.

Both depend only on the area A and the second moments (I2, I3) =
(int x3^2 dA, int x2^2 dA) of a section in centroidal principal
coordinates: every 3D section class inherits them from :class:`SectionRules`
and provides ``area`` and ``second_moments``.
"""

import numpy as np


class SectionRules:
    """The centre and slope rules of a section from its ``area`` and ``second_moments``."""

    def centre(self):
        """One point at the centroid carrying the area: (points (2, 1), weights (1,)).

        The ECM centre term of :func:`ancf_fem.forms.enhanced_continuum` samples
        the section there; the centroid is the origin of the section coordinates.
        """
        return np.zeros((2, 1)), np.array([float(self.area)])

    def slope_rule(self, axis):
        """The rule of :func:`slope_rule` for this section."""
        return slope_rule(self.area, self.second_moments, axis)


def slope_rule(area, second_moments, axis):
    """Rule that integrates the squared slope of a linear field along x2 (``axis=2``) or x3 (``3``).

    Returns (points (2, 3), weights (3,)): the centroid with weight -A and
    the two points at plus and minus the radius of gyration
    rho = sqrt(I / A) on the axis with A / 2 each, I = int x_axis^2 dA
    (I3 for x2, I2 for x3; a rectangle's rho = side / sqrt(12)). The weights sum to zero and A rho^2 = I, so for
    f = f0 + f2 x2 + f3 x3

        sum_k w_k f(x_k)^2 = -A f0^2 + (A / 2) ((f0 + rho f_a)^2 + (f0 - rho f_a)^2)
                           = A rho^2 f_a^2 = I f_a^2:

    the rule sees neither the mean f0 nor the slope along the other axis.
    It integrates polynomial fields, so its points need not lie in the
    section (in a thin tube rho < inner radius: they lie in the hole).
    :func:`ancf_fem.forms.materials.torsion_correction` integrates its terms
    with it.
    """
    if axis not in (2, 3):
        raise ValueError(f"axis: expected 2 (x2) or 3 (x3), got {axis!r}")
    I2, I3 = second_moments
    inertia = I3 if axis == 2 else I2
    points = np.zeros((2, 3))
    points[axis - 2, 1:] = np.array([1.0, -1.0]) * np.sqrt(inertia / area)
    return points, np.array([-1.0, 0.5, 0.5]) * area
