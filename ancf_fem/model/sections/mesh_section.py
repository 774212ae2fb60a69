"""A beam cross-section covered by straight-sided triangles (a ``skfem.MeshTri``): any shape, holes included.

The section's geometry comes from the triangles exactly (the conical
product rule of :mod:`~ancf_fem.model.sections.triangles` integrates the
moments up to degree 3 without error), its torsion constant, shear centre
and shear factors from the Saint-Venant problems of
:mod:`~ancf_fem.model.sections.warping`, solved with P2 triangles on the
mesh refined ``refinements`` times.
"""

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from skfem import MeshTri1, MeshTri2

from ...validation import positive_int, real, vector
from .rules import SectionRules
from .triangles import barycentric, signed_areas, triangle_rule
from .warping import solve_saint_venant

#: Triangles of area below this fraction of the largest one count as degenerate.
DEGENERATE_AREA = 1e-12
#: Relative spread of the second moments below which every axis is principal (angle 0).
ISOTROPY_TOLERANCE = 1e-12
#: Barycentric coordinate down to which a point still counts as inside a triangle (its edges included).
INSIDE_TOLERANCE = 1e-12


def principal_angle(I2, I3, I23):
    """Angle from the input axis X to the principal axis x2, in (-pi/4, pi/4].

    (I2, I3, I23) = (int Y^2 dA, int X^2 dA, int X Y dA) about the centroid.
    With x2 = X cos(theta) + Y sin(theta), x3 = -X sin(theta) + Y cos(theta),

        int x2 x3 dA = (I2 - I3) sin(2 theta) / 2 + I23 cos(2 theta) = 0

    at tan(2 theta) = 2 I23 / (I3 - I2) (Pilkey, Analysis and Design of
    Elastic Beams, 2002). Of the two principal axes x2 is the one
    nearer to X; a section with I2 = I3 and I23 = 0 (to round-off) has every
    axis principal and keeps x2 = X.
    """
    if np.hypot(I3 - I2, 2 * I23) <= ISOTROPY_TOLERANCE * (I2 + I3):
        return 0.0
    theta = 0.5 * np.arctan2(2 * I23, I3 - I2)
    if theta > np.pi / 4:
        theta -= np.pi / 2
    elif theta <= -np.pi / 4:
        theta += np.pi / 2
    return float(theta)


class MeshSection(SectionRules):
    """A cross-section covered by the triangles of a ``skfem.MeshTri``, in the user's coordinates (X, Y).

    Parameters
    ----------
    mesh
        ``skfem.MeshTri`` (straight-sided triangles, any orientation), one
        connected piece, holes allowed. Its coordinates are the user's: the
        section moves its centroid to the origin and turns its principal
        axes onto (x2, x3) (:attr:`centroid`, :attr:`principal_angle`,
        :meth:`to_section`).
    refinements
        Uniform refinements of ``mesh`` for the Saint-Venant problems
        (default 0: the mesh as given). The geometry, the quadrature and the
        drawing use the triangles of ``mesh`` itself, so a coarse mesh that
        describes the shape exactly and a few refinements give cheap rules
        and an accurate J.

    Section properties (:mod:`~ancf_fem.model.sections.warping`): the
    torsion constant from the warping function (P2, error O(h^4) on smooth
    sections, J_h >= J), the shear centre by Trefftz's definition and the
    shear factors by Cowper's (1966), each from the refined mesh. Its
    :meth:`quadrature` is the conical product rule on the triangles of
    ``mesh`` (n^2 points per triangle, exact to total degree 2 n - 1).

    The beam represents the section field as linear in (x2, x3): no warping,
    and the shear resultant acts at the centroid. For a section whose
    :attr:`shear_centre` x_s is off the centroid x_c (a channel, an angle, a
    semicircle) a transverse force F through the centroid twists the real
    beam by the torque (x_c - x_s) x F about the axis, while the model does
    not twist at all; to follow the real beam, add that torque to the load
    (see :class:`~ancf_fem.model.bodies.beam.Beam`).
    """

    def __init__(self, mesh, refinements=0):
        points, triangles = _checked_triangles(mesh)
        refinements = positive_int("refinements", refinements, minimum=0)
        x, w = triangle_rule(points, triangles, 2)  # exact to degree 3
        area = float(w.sum())
        centroid = x @ w / area
        d = x - centroid[:, None]
        #: (int Y^2, int X^2, int X Y) dA about the centroid, in the input axes (X, Y).
        self.centroidal_moments = tuple(float(w @ f) for f in (d[1]**2, d[0]**2, d[0] * d[1]))
        #: Centroid (X, Y) in the input coordinates.
        self.centroid = centroid
        #: Angle from the input X axis to the principal axis x2 (radians, counter-clockwise).
        self.principal_angle = principal_angle(*self.centroidal_moments)
        self.area = area
        self._points = self.to_section(points)
        self._triangles = triangles
        x, w = triangle_rule(self._points, triangles, 2)
        self.second_moments = (float(w @ x[1]**2), float(w @ x[0]**2))
        self._saint_venant = solve_saint_venant(
            MeshTri1(self._points, triangles).refined(refinements), area, self.second_moments)

    @property
    def torsion_constant(self):
        """Saint-Venant J of the warping function on the refined mesh (see :mod:`~ancf_fem.model.sections.warping`)."""
        return self._saint_venant.torsion_constant

    @property
    def shear_centre(self):
        """Trefftz's shear centre (x2, x3) in section coordinates (the centroid is the origin)."""
        return self._saint_venant.shear_centre

    def shear_factors(self, nu):
        """Cowper's Timoshenko factors (k2, k3) of the shear strains 2 E13 and 2 E12 (flexure problem)."""
        return self._saint_venant.shear_factors(real("nu", nu))

    def to_section(self, points):
        """Section coordinates (x2, x3) of input ``points`` (X, Y), shape (2,) or (2, n)."""
        X = np.asarray(points, dtype=float)
        if X.ndim not in (1, 2) or X.shape[0] != 2:
            raise ValueError(f"points: expected shape (2,) or (2, n), got shape {X.shape}")
        c, s = np.cos(self.principal_angle), np.sin(self.principal_angle)
        d = X - (self.centroid if X.ndim == 1 else self.centroid[:, None])
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def section_point(self, point):
        """Return ``point`` (x2, x3) as floats if it lies in one of the triangles, else raise ValueError."""
        x = vector("section_point", point, 2)
        if not np.any(barycentric(self._points, self._triangles, x).min(axis=0) >= -INSIDE_TOLERANCE):
            raise ValueError(f"section_point: expected (x2, x3) in the section (the union of "
                             f"its triangles), got ({x[0]:g}, {x[1]:g})")
        return x

    def quadrature(self, n):
        """Conical product rule on every triangle: (points (2, m n^2), weights), exact to degree 2 n - 1."""
        return triangle_rule(self._points, self._triangles, n)

    def drawing(self):
        """The mesh's triangles for the VTU writer, counter-clockwise in (x2, x3).

        Returns (points (2, n), [("triangle", connectivity (m, 3))]).
        """
        return self._points.copy(), [("triangle", self._triangles.T.copy())]


def _checked_triangles(mesh):
    """Vertices (2, n) and counter-clockwise triangles (3, m) of ``mesh`` (unused vertices dropped)."""
    if not isinstance(mesh, MeshTri1) or isinstance(mesh, MeshTri2):
        raise TypeError(f"mesh: expected a skfem.MeshTri (straight-sided triangles), got "
                        f"{type(mesh).__name__}")
    used, triangles = np.unique(mesh.t, return_inverse=True)
    points, triangles = mesh.p[:, used].astype(float), triangles.reshape(mesh.t.shape)
    areas = signed_areas(points, triangles)
    degenerate = np.flatnonzero(np.abs(areas) <= DEGENERATE_AREA * np.abs(areas).max())
    if degenerate.size:
        raise ValueError(f"mesh: expected triangles of positive area, got {degenerate.size} "
                         f"degenerate one(s) (triangle {degenerate[0]}, area "
                         f"{areas[degenerate[0]]:.3g})")
    triangles = np.where(areas > 0, triangles, triangles[[0, 2, 1]])
    edges = np.hstack([triangles[[0, 1]], triangles[[1, 2]]])
    graph = coo_matrix((np.ones(edges.shape[1]), edges), shape=(points.shape[1],) * 2)
    pieces = connected_components(graph, directed=False)[0]
    if pieces > 1:
        raise ValueError(f"mesh: expected one connected section, got {pieces} separate pieces")
    return points, triangles
