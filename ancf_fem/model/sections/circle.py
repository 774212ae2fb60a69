"""Elliptic cross-sections in closed form: the solid circle, the tube (hollow circle), the ellipse.

Each is the image of an annulus m <= r <= 1 under (x2, x3) = (a r cos t,
b r sin t): semi-axis a along x2, b along x3, m the ratio of the hole (0 for
solid sections). Their axes are principal and their centroid, shear centre
and centre of twist are the origin (two symmetry axes).

Properties (the torsion constants from Timoshenko and Goodier, Theory of
Elasticity, 3rd ed. 1970, on the elliptic bar and the hollow shaft):

    A = pi a b (1 - m^2),
    (I2, I3) = (int x3^2 dA, int x2^2 dA) = pi a b (1 - m^4) (b^2, a^2) / 4,
    J = pi a^3 b^3 (1 - m^4) / (a^2 + b^2)

(a hollow section bounded by two similar ellipses keeps the stress function
of the solid one; a = b gives the polar moment pi (r_o^4 - r_i^4) / 2, the
tube does not warp). Shear factors: Cowper (1966), see
:func:`tube_shear_factor` and :func:`ellipse_shear_factor`.
"""

from dataclasses import dataclass

import numpy as np

from ...validation import positive, positive_int, vector
from .rules import SectionRules

#: Sides of the polygons that draw a section for the VTU writer (chord error 1 - cos(pi/32) = 0.5 %).
DRAWING_SEGMENTS = 32


def tube_shear_factor(nu, m):
    """Cowper's (1966) shear factor of a tube of radius ratio m = r_i / r_o (m = 0: the solid circle).

        k = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2),

    6 (1 + nu) / (7 + 6 nu) for the solid circle, 2 (1 + nu) / (4 + 3 nu) for
    a thin tube (m -> 1).
    """
    s = (1 + m**2)**2
    return 6 * (1 + nu) * s / ((7 + 6 * nu) * s + (20 + 12 * nu) * m**2)


def ellipse_shear_factor(nu, m):
    """Cowper's (1966) shear factor of a solid ellipse, the shear force along m times the other semi-axis.

        k = 12 (1 + nu) m^2 (3 m^2 + 1) / ((40 + 37 nu) m^4 + (16 + 10 nu) m^2 + nu),

    m = (semi-axis along the force) / (semi-axis across it); m = 1 gives
    the circle's 6 (1 + nu) / (7 + 6 nu). Checked against the flexure
    problem of :mod:`~ancf_fem.model.sections.warping` on an ellipse of
    m = 2 and 1/2 at nu = 0, 0.3, 0.5 (tests/test_sections.py).
    """
    return 12 * (1 + nu) * m**2 * (3 * m**2 + 1) / ((40 + 37 * nu) * m**4
                                                   + (16 + 10 * nu) * m**2 + nu)


class _EllipticAnnulus(SectionRules):
    """What the three sections share, from the semi-axes and hole ratio (a, b, m) of their ``_shape()``.

    Section coordinates are centroidal principal; ``shear_centre`` is the
    origin.
    """

    shear_centre = (0.0, 0.0)

    @property
    def area(self):
        a, b, m = self._shape()
        return float(np.pi * a * b * (1 - m**2))

    @property
    def second_moments(self):
        """(I2, I3) = (int x3^2 dA, int x2^2 dA) = pi a b (1 - m^4) (b^2, a^2) / 4."""
        a, b, m = self._shape()
        scale = np.pi * a * b * (1 - m**4) / 4
        return (float(scale * b**2), float(scale * a**2))

    @property
    def torsion_constant(self):
        """Saint-Venant J = pi a^3 b^3 (1 - m^4) / (a^2 + b^2) (Timoshenko and Goodier)."""
        a, b, m = self._shape()
        return float(np.pi * a**3 * b**3 * (1 - m**4) / (a**2 + b**2))

    def section_point(self, point):
        """Return ``point`` (x2, x3) as floats if it lies in the section, else raise ValueError."""
        x = vector("section_point", point, 2)
        a, b, m = self._shape()
        r2 = (x[0] / a)**2 + (x[1] / b)**2
        if not m**2 * (1 - 1e-12) <= r2 <= 1 + 1e-12:
            raise ValueError(f"section_point: expected (x2, x3) with {m**2:g} <= (x2 / {a:g})^2 + "
                             f"(x3 / {b:g})^2 <= 1, got ({x[0]:g}, {x[1]:g})")
        return x

    def quadrature(self, n):
        """Polar product rule: (points (2, 2 n ceil(n / 2)), weights), exact to total degree 2 n - 1.

        With s = r^2 the area element is a b ds dt / 2 and a monomial of
        total degree d is s^(d/2) times a trigonometric polynomial of degree
        d in t. ceil(n / 2) Gauss-Legendre points in s on [m^2, 1] integrate
        the even d <= 2 n - 2 exactly (degree d / 2 <= n - 1 in s), and the
        2 n equally spaced angles t_j = pi j / n integrate every
        trigonometric polynomial of degree <= 2 n - 1, so the odd d vanish
        exactly whatever the radial rule: every polynomial of total degree
        2 n - 1 in (x2, x3) is integrated exactly (n = 3, the default: 12
        points, degree 5, where the continuum beam's energy density is of
        degree 4; the mass needs degree 2, n = 2: 4 points). Positive weights.
        """
        n = positive_int("n_section", n)
        a, b, m = self._shape()
        x, w = np.polynomial.legendre.leggauss((n + 1) // 2)
        s = (1 + m**2) / 2 + (1 - m**2) / 2 * x
        t = np.pi * np.arange(2 * n) / n
        r, angle = np.meshgrid(np.sqrt(s), t, indexing="ij")
        points = np.array([a * (r * np.cos(angle)).ravel(), b * (r * np.sin(angle)).ravel()])
        weights = np.outer((1 - m**2) / 2 * w, np.full(2 * n, np.pi / n)) * a * b / 2
        return points, weights.ravel()

    def drawing(self):
        """Cells covering the section for the VTU writer, counter-clockwise in (x2, x3).

        A solid section is a fan of :data:`DRAWING_SEGMENTS` triangles about
        the centre, a hollow one a ring of as many quads between the two
        boundaries: (points (2, n), [(cell type, connectivity)]).
        """
        a, b, m = self._shape()
        k = np.arange(DRAWING_SEGMENTS)
        t = 2 * np.pi * k / DRAWING_SEGMENTS
        ring = np.array([a * np.cos(t), b * np.sin(t)])
        following = (k + 1) % DRAWING_SEGMENTS
        if m == 0:
            points = np.hstack([np.zeros((2, 1)), ring])
            return points, [("triangle", np.column_stack([np.zeros_like(k), k + 1, following + 1]))]
        points = np.hstack([m * ring, ring])
        n = DRAWING_SEGMENTS
        return points, [("quad", np.column_stack([k, k + n, following + n, following]))]


@dataclass(frozen=True)
class CircularSection(_EllipticAnnulus):
    """Solid circle of ``radius`` r centred on the beam axis.

    A = pi r^2, I2 = I3 = pi r^4 / 4, J = pi r^4 / 2 (no warping), Cowper's
    shear factor 6 (1 + nu) / (7 + 6 nu) in both directions; see
    :mod:`~ancf_fem.model.sections.circle` for the rules.
    """

    radius: float

    def __post_init__(self):
        positive("radius", self.radius)

    def _shape(self):
        return float(self.radius), float(self.radius), 0.0

    def shear_factors(self, nu):
        """Timoshenko factors (k2, k3) of the shear strains 2 E13 and 2 E12: 6 (1 + nu) / (7 + 6 nu)."""
        k = tube_shear_factor(nu, 0.0)
        return (k, k)


@dataclass(frozen=True)
class HollowCircularSection(_EllipticAnnulus):
    """Tube of ``outer_radius`` r_o and ``inner_radius`` r_i < r_o, centred on the beam axis.

    A = pi (r_o^2 - r_i^2), I2 = I3 = pi (r_o^4 - r_i^4) / 4,
    J = pi (r_o^4 - r_i^4) / 2, Cowper's shear factor of
    :func:`tube_shear_factor` with m = r_i / r_o. The centre and the slope
    rule's points may lie in the hole (the rules integrate polynomials).
    """

    outer_radius: float
    inner_radius: float

    def __post_init__(self):
        outer = positive("outer_radius", self.outer_radius)
        inner = positive("inner_radius", self.inner_radius)
        if not inner < outer:
            raise ValueError(f"inner_radius: expected a number below outer_radius = {outer:g}, "
                             f"got {self.inner_radius!r}")

    def _shape(self):
        outer = float(self.outer_radius)
        return outer, outer, float(self.inner_radius) / outer

    def shear_factors(self, nu):
        """Timoshenko factors (k2, k3) of the shear strains 2 E13 and 2 E12 (:func:`tube_shear_factor`)."""
        k = tube_shear_factor(nu, self._shape()[2])
        return (k, k)


@dataclass(frozen=True)
class EllipticalSection(_EllipticAnnulus):
    """Solid ellipse with ``semi_axis_2`` a along x2 and ``semi_axis_3`` b along x3.

    A = pi a b, (I2, I3) = pi a b (b^2, a^2) / 4, J = pi a^3 b^3 / (a^2 + b^2),
    Cowper's shear factors of :func:`ellipse_shear_factor`.
    """

    semi_axis_2: float
    semi_axis_3: float

    def __post_init__(self):
        positive("semi_axis_2", self.semi_axis_2)
        positive("semi_axis_3", self.semi_axis_3)

    def _shape(self):
        return float(self.semi_axis_2), float(self.semi_axis_3), 0.0

    def shear_factors(self, nu):
        """Timoshenko factors (k2, k3): k2 for the shear force along x3 (2 E13), k3 along x2 (2 E12)."""
        a, b, _ = self._shape()
        return (ellipse_shear_factor(nu, b / a), ellipse_shear_factor(nu, a / b))
