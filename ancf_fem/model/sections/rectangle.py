"""Beam cross-sections: geometry and their quadrature rules; planar views for planar beams."""

from dataclasses import dataclass

import numpy as np
from scipy.special import zeta

from ...validation import positive, positive_int, real, vector
from .rules import SectionRules

#: Odd n of the Saint-Venant series kept by :attr:`RectangularSection.torsion_constant`:
#: the first omitted term, 2 exp(-13 pi) / 13^5 ~ 1e-23, is below round-off for every a >= b.
_TORSION_SERIES = np.arange(1, 13, 2)


@dataclass(frozen=True)
class RectangularSection(SectionRules):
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

    @property
    def torsion_constant(self):
        """Saint-Venant torsion constant J: the torque G J phi' of a uniform twist rate phi'.

        With a >= b the longer and the shorter side (Timoshenko and Goodier,
        Theory of Elasticity, 3rd ed. 1970, sec. 109),

            J = (a b^3 / 3) (1 - (192 / pi^5) (b / a) sum_{n odd} tanh(n pi a / (2 b)) / n^5).

        The sum is evaluated as lambda(5) - sum_{n odd} (1 - tanh(n pi a / (2 b))) / n^5
        with lambda(5) = (31/32) zeta(5), the sum of 1 / n^5 over odd n, and
        1 - tanh(x) = 2 / (exp(2 x) + 1): the remaining terms fall like
        exp(-n pi a / b), so n <= 11 reaches round-off for every a >= b. A
        square of side 2 a' gives J = 2.2492 a'^4 = 0.14058 (2 a')^4, a 4:1
        rectangle 0.28081 a b^3, a thin strip tends to a b^3 / 3. J < I2 + I3,
        the polar moment (the section warps).
        """
        a, b = np.float64(max(self.height, self.width)), np.float64(min(self.height, self.width))
        n = _TORSION_SERIES
        with np.errstate(over="ignore", under="ignore"):
            tail = np.sum(2 / (np.exp(n * np.pi * (a / b)) + 1) / n**5.0)
            series = 31 / 32 * zeta(5) - tail
            return float(a * b**3 / 3 * (1 - 192 / np.pi**5 * (b / a) * series))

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

    def drawing(self):
        """Cells that cover the section for the VTU writer: (points (2, 4), [("quad", (1, 4))]).

        The corners counter-clockwise in (x2, x3), so that a cell swept along
        a right-handed frame [t, n2, n3] has positive volume.
        """
        half = np.array([[self.height / 2], [self.width / 2]])
        corners = np.array([[-1.0, 1.0, 1.0, -1.0], [-1.0, -1.0, 1.0, 1.0]]) * half
        return corners, [("quad", np.array([[0, 1, 2, 3]]))]


def timoshenko_shear_factor(nu):
    """Shear correction factor 10 (1 + nu) / (12 + 11 nu) of a rectangle (Cowper 1966)."""
    return 10 * (1 + nu) / (12 + 11 * nu)


@dataclass(frozen=True)
class PlanarSection:
    """A :class:`RectangularSection` seen from the plane of a planar beam (plane stress).

    The section's ``height`` h lies in the plane along x2 in [-h/2, h/2], its
    ``width`` b is the thickness out of the plane. The rules have one row
    (x2) and weights that sum to the area b h, so that with the planar
    mapping's detDF = l det(J0) the weights integrate over the volume, as the
    (x2, x3) rules of the 3D beams do; the rule functions of
    :mod:`ancf_fem.quadrature` take this section unchanged.
    """

    section: RectangularSection

    def __post_init__(self):
        if not isinstance(self.section, RectangularSection):
            raise TypeError("section: expected a RectangularSection (height in the plane, width "
                            f"the thickness), got {type(self.section).__name__}")

    @property
    def area(self):
        return self.section.area

    @property
    def second_moment(self):
        """I = b h^3 / 12: bending in the plane (I3 of the section)."""
        return self.section.second_moments[1]

    def shear_factor(self, nu):
        """Timoshenko factor of the in-plane shear strain 2 E12 (k3 of the section)."""
        return self.section.shear_factors(nu)[1]

    def section_point(self, x2):
        """Return ``x2`` as a float if it lies in the height, else raise ValueError."""
        x2 = real("section_point", x2)
        half = self.section.height / 2
        if abs(x2) > half * (1 + 1e-12):
            raise ValueError(f"section_point: expected x2 with |x2| <= {half:g}, got {x2:g}")
        return x2

    def quadrature(self, n):
        """Gauss rule with ``n`` points across the height: (points (1, n), weights b h w / 2)."""
        n = positive_int("n_section", n)
        x, w = np.polynomial.legendre.leggauss(n)
        h, b = self.section.height, self.section.width
        return 0.5 * h * x[None], 0.5 * h * w * b

    def centre(self):
        """One point at the section centre carrying the area: (points (1, 1), weights)."""
        return np.zeros((1, 1)), np.array([self.area])
