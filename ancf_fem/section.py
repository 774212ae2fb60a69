"""Beam cross-sections: geometry and their 2D quadrature rules."""

from dataclasses import dataclass

import numpy as np

from .validation import positive, positive_int


@dataclass(frozen=True)
class RectangularSection:
    """Rectangle of ``height`` along the section axis x2 and ``width`` along x3.

    The section is centred on the beam axis: x2 in [-height/2, height/2],
    x3 in [-width/2, width/2].
    """

    height: float
    width: float

    def __post_init__(self):
        positive("height", self.height)
        positive("width", self.width)

    @property
    def area(self):
        return self.height * self.width

    @property
    def second_moments(self):
        """(I2, I3) = (int x3^2 dA, int x2^2 dA): bending about x2 and about x3."""
        return (self.height * self.width**3 / 12, self.width * self.height**3 / 12)

    def quadrature(self, n):
        """Tensor Gauss rule with ``n`` points per direction: (points (2, n^2), weights)."""
        n = positive_int("n_section", n)
        x, w = np.polynomial.legendre.leggauss(n)
        x2, x3 = np.meshgrid(0.5 * self.height * x, 0.5 * self.width * x,
                             indexing="ij")
        weights = np.outer(0.5 * self.height * w, 0.5 * self.width * w)
        return np.array([x2.ravel(), x3.ravel()]), weights.ravel()

    def centre(self):
        """One point at the section centre carrying the area: (points (2, 1), weights)."""
        return np.zeros((2, 1)), np.array([self.area])


def timoshenko_shear_factor(nu):
    """Shear correction factor 10 (1 + nu) / (12 + 11 nu) of a rectangle (Cowper 1966)."""
    return 10 * (1 + nu) / (12 + 11 * nu)
