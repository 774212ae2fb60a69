"""Beam cross-sections: geometry and their 2D quadrature rules."""

from dataclasses import dataclass

import numpy as np

from ..validation import positive, positive_int, vector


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
        smallest = min(self.area, *self.second_moments)
        largest = max(self.area, *self.second_moments)
        if not (smallest > 0 and np.isfinite(largest)):
            raise ValueError(
                "height, width: expected a section whose area and second moments are "
                f"positive finite floats, got height={self.height!r}, width={self.width!r} "
                f"(area {self.area:g}, second moments {self.second_moments[0]:g}, "
                f"{self.second_moments[1]:g})")

    @property
    def area(self):
        with np.errstate(over="ignore", under="ignore"):
            return float(np.float64(self.height) * self.width)

    @property
    def second_moments(self):
        """(I2, I3) = (int x3^2 dA, int x2^2 dA): bending about x2 and about x3."""
        h, w = np.float64(self.height), np.float64(self.width)
        with np.errstate(over="ignore", under="ignore"):
            return (float(h * w**3 / 12), float(w * h**3 / 12))

    def shear_factors(self, nu):
        """Timoshenko factors (k2, k3) of the shear strains 2 E13 and 2 E12 (Cowper 1966)."""
        k = timoshenko_shear_factor(nu)
        return (k, k)

    def section_point(self, point):
        """Return ``point`` (x2, x3) as floats if it lies in the section, else raise ValueError."""
        x = vector("section_point", point, 2)
        half = np.array([self.height, self.width]) / 2
        if np.any(np.abs(x) > half * (1 + 1e-12)):
            raise ValueError(f"section_point: expected (x2, x3) with |x2| <= {half[0]:g} and "
                             f"|x3| <= {half[1]:g}, got ({x[0]:g}, {x[1]:g})")
        return x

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
