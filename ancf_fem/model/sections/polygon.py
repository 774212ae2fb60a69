"""A beam cross-section given by a simple polygon: its checks, its triangulation, the section.

The polygon (counter-clockwise vertices, no self-intersection) is
triangulated by ear clipping (each step clips the ear of largest smallest
angle) followed by Lawson's edge flips, which make it the constrained
Delaunay triangulation of the vertices: among the triangulations of the
polygon on those vertices the one that maximizes the smallest angle (L. P.
Chew, Constrained Delaunay triangulations, Algorithmica 4, 1989). Those few
triangles carry the geometry and the quadrature exactly; the Saint-Venant
problems are solved on their uniform refinement.
"""

import numpy as np
from skfem import MeshTri1

from ...validation import float_array
from .mesh_section import MeshSection

#: Orientation tests count a value below this fraction of the squared polygon size as zero.
COLLINEAR_TOLERANCE = 1e-12


class PolygonSection(MeshSection):
    """A cross-section bounded by a simple polygon, in the user's coordinates (X, Y).

    Parameters
    ----------
    vertices
        (n, 2) corners (X, Y), counter-clockwise, n >= 3, without repeating
        the first at the end; no edge may cross or touch another (holes: use
        :class:`~ancf_fem.model.sections.mesh_section.MeshSection` with a
        mesh that has them). Vertices on a straight run are dropped.
    refinements
        Uniform refinements of the polygon's triangulation for the
        Saint-Venant problems (default 4: 4^4 = 256 triangles for each
        triangle of the n - 2).

    Everything else is that of :class:`~ancf_fem.model.sections.mesh_section.MeshSection`:
    centroidal principal coordinates, the warping J (P2, O(h^4), slower next
    to re-entrant corners), Trefftz's shear centre, Cowper's shear factors,
    the conical product rule on the n - 2 triangles (exact to total degree
    2 n_section - 1). Its paragraph on the shear centre holds here: the
    beam's shear resultant acts at the centroid.
    """

    def __init__(self, vertices, refinements=4):
        self.vertices = checked_polygon(vertices)
        self.vertices.flags.writeable = False
        corners = _without_straight_runs(self.vertices)
        super().__init__(MeshTri1(corners.T, triangulate(corners)), refinements)


def checked_polygon(vertices):
    """``vertices`` as an (n, 2) float array if they bound a simple counter-clockwise polygon, else raise."""
    v = float_array("vertices", vertices)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise ValueError(f"vertices: expected an (n, 2) array of corners (X, Y) with n >= 3, got "
                         f"shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("vertices: expected finite coordinates, got non-finite ones")
    n = len(v)
    edges = np.roll(v, -1, axis=0) - v
    zero = COLLINEAR_TOLERANCE * np.ptp(v, axis=0).max()**2
    short = np.flatnonzero(np.einsum("ij,ij->i", edges, edges) <= zero)
    if short.size:
        k = short[0]
        raise ValueError(f"vertices: expected distinct consecutive corners (do not repeat the first "
                         f"at the end), got corner {(k + 1) % n} equal to corner {k}, "
                         f"{v[k].tolist()}")
    for i in range(n):
        j = (i + 1) % n
        if abs(_cross(edges[i], edges[j])) <= zero and edges[i] @ edges[j] < 0:
            raise ValueError(f"vertices: expected a simple polygon, got edges {i} and {j} that "
                             f"fold back onto each other at corner {j}, {v[j].tolist()}")
        for k in range(i + 2, n - (i == 0)):
            if _segments_meet(v[i], v[j], v[k], v[(k + 1) % n], zero):
                raise ValueError(f"vertices: expected a simple polygon, got edges {i} "
                                 f"({v[i].tolist()} to {v[j].tolist()}) and {k} "
                                 f"({v[k].tolist()} to {v[(k + 1) % n].tolist()}) that meet")
    signed_area = 0.5 * np.sum(_cross(v, np.roll(v, -1, axis=0)))
    if signed_area <= 0:
        raise ValueError(f"vertices: expected counter-clockwise corners (positive signed area), "
                         f"got a clockwise polygon (signed area {signed_area:.6g}); reverse them")
    return v


def triangulate(vertices):
    """Triangles (3, n - 2) of the simple counter-clockwise polygon ``vertices`` (n, 2).

    No corner may lie on a straight run (:func:`_without_straight_runs`).

    Ear clipping, the ear of largest smallest angle first, then Lawson's
    flips of every interior edge whose opposite corner lies inside the
    other triangle's circumcircle, until none is left: the constrained
    Delaunay triangulation.
    """
    size = np.ptp(vertices, axis=0).max()
    zero = COLLINEAR_TOLERANCE * size**2
    remaining, triangles = list(range(len(vertices))), []
    while len(remaining) > 3:
        ears = [(_smallest_angle(vertices[list(t)]), k) for k, t in enumerate(_corners(remaining))
                if _is_ear(vertices, remaining, t, zero)]
        k = max(ears)[1]
        triangles.append(_corners(remaining)[k])
        del remaining[k]
    triangles.append(tuple(remaining))
    return _delaunay_flips(vertices, triangles, zero * size**2)


def _corners(remaining):
    """The corner triples (previous, vertex, next) of the polygon ``remaining``."""
    n = len(remaining)
    return [(remaining[k - 1], remaining[k], remaining[(k + 1) % n]) for k in range(n)]


def _is_ear(vertices, remaining, triangle, zero):
    """Whether the convex corner ``triangle`` holds no other corner of the polygon (its edges included)."""
    a, b, c = vertices[list(triangle)]
    if _cross(b - a, c - b) <= zero:
        return False
    others = vertices[[k for k in remaining if k not in triangle]]
    inside = ((_cross(b - a, others - a) >= -zero) & (_cross(c - b, others - b) >= -zero)
              & (_cross(a - c, others - c) >= -zero))
    return not np.any(inside)


def _delaunay_flips(vertices, triangles, zero):
    """Flip interior edges that fail the circumcircle test until none does: (3, m) counter-clockwise.

    ``zero``: in-circle determinants (size^4) up to which four corners count as on one circle.
    """
    triangles = [list(t) for t in triangles]
    flipped = True
    while flipped:
        flipped = False
        owner = {}
        for index, t in enumerate(triangles):
            for k in range(3):
                owner[(t[k], t[(k + 1) % 3])] = (index, t[(k + 2) % 3])
        for (a, b), (first, c) in owner.items():
            second, d = owner.get((b, a), (None, None))
            if second is not None and _in_circle(vertices[[a, b, c]], vertices[d], zero):
                triangles[first], triangles[second] = [a, d, c], [d, b, c]
                flipped = True
                break
    return np.array(triangles).T


def _in_circle(triangle, point, zero):
    """Whether ``point`` lies strictly inside the circumcircle of the counter-clockwise ``triangle``."""
    d = triangle - point
    return np.linalg.det(np.column_stack([d, np.einsum("ij,ij->i", d, d)])) > zero


def _smallest_angle(triangle):
    a, b, c = triangle
    angles = []
    for p, q, r in ((a, b, c), (b, c, a), (c, a, b)):
        u, w = q - p, r - p
        angles.append(np.arctan2(abs(_cross(u, w)), u @ w))
    return min(angles)


def _without_straight_runs(vertices):
    """The corners of ``vertices`` where the boundary turns (a corner on a straight edge is dropped)."""
    zero = COLLINEAR_TOLERANCE * np.ptp(vertices, axis=0).max()**2
    before = vertices - np.roll(vertices, 1, axis=0)
    after = np.roll(vertices, -1, axis=0) - vertices
    return vertices[np.abs(_cross(before, after)) > zero]


def _segments_meet(p, q, r, s, zero):
    """Whether the closed segments pq and rs have a point in common."""
    o = [_cross(q - p, r - p), _cross(q - p, s - p), _cross(s - r, p - r), _cross(s - r, q - r)]
    side = [0 if abs(x) <= zero else np.sign(x) for x in o]
    if not any(side):  # collinear: do their extents overlap?
        axis = np.argmax(np.abs(q - p))
        return max(min(p[axis], q[axis]), min(r[axis], s[axis])) <= min(
            max(p[axis], q[axis]), max(r[axis], s[axis]))
    return side[0] * side[1] <= 0 and side[2] * side[3] <= 0


def _cross(u, w):
    return u[..., 0] * w[..., 1] - u[..., 1] * w[..., 0]
