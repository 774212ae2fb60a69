"""Builders of the reference nodal coordinates e0 (seed sec. 5.9, eq. 8).

e0 holds 12 numbers per mesh node, [r, r_x1, r_x2, r_x3], node after node:
the DOF order of ``ElementVector(ElementBeamANCF3243(), dim=3)``. The mesh
coordinate is the arc length x1 of the reference centreline; r_x1 is the unit
tangent and (r_x2, r_x3) the unit section axes, so J0 is a rotation at the
nodes.
"""

import numpy as np
from skfem import MeshLine1

from ..validation import positive, positive_int, vector3


def _unit(name, vectors):
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    if not np.all(norms > 0):
        raise ValueError(f"{name}: vectors must be non-zero")
    return vectors / norms


def _nodal_array(name, value, n_nodes):
    array = np.asarray(value, dtype=float)
    if array.shape == (3,):
        array = np.tile(array, (n_nodes, 1))
    if array.shape != (n_nodes, 3) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected 3 finite numbers or an array of "
                         f"shape ({n_nodes}, 3), got shape {np.shape(value)}")
    return array


def curved_beam(mesh, points, tangents, section_axis):
    """e0 of a beam through ``points`` with ``tangents`` at the mesh nodes.

    ``points`` and ``tangents`` are (n_nodes, 3); tangents are normalized
    (the mesh coordinate is taken as arc length). ``section_axis`` (3,) or
    (n_nodes, 3) orients the cross-section: r_x2 is its part normal to the
    tangent, r_x3 = r_x1 x r_x2.
    """
    n = mesh.p.shape[1]
    points = _nodal_array("points", points, n)
    tangent = _unit("tangents", _nodal_array("tangents", tangents, n))
    axis = _nodal_array("section_axis", section_axis, n)
    normal = axis - np.sum(axis * tangent, axis=1, keepdims=True) * tangent
    if not np.all(np.linalg.norm(normal, axis=1) > 1e-12 * np.linalg.norm(axis, axis=1)):
        raise ValueError("section_axis: must not be parallel to the tangent")
    normal = _unit("section_axis", normal)
    return np.hstack([points, tangent, normal, np.cross(tangent, normal)]).ravel()


def straight_beam(mesh, origin=(0.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0),
                  section_axis=(0.0, 1.0, 0.0)):
    """e0 of a straight beam from ``origin`` along ``direction``.

    Node k sits at origin + x1_k d with x1_k its mesh coordinate and d the
    unit ``direction``; ``section_axis`` orients r_x2 as in :func:`curved_beam`.
    """
    origin = vector3("origin", origin)
    d = _unit("direction", vector3("direction", direction))
    x1 = mesh.p[0]
    return curved_beam(mesh, origin + x1[:, None] * d, d, vector3("section_axis", section_axis))


def circular_arc(radius, angle, n_elements):
    """Mesh and e0 of a circular arc in the x-y plane.

    Starts at the origin heading along +x and bends towards +y about the
    centre (0, radius, 0); r_x2 points to the centre, r_x3 = +z. Returns
    ``(mesh, e0)`` with the mesh coordinate the arc length in [0, radius angle].
    """
    radius = positive("radius", radius)
    angle = positive("angle", angle)
    n_elements = positive_int("n_elements", n_elements)
    mesh = MeshLine1.init_tensor(np.linspace(0.0, radius * angle, n_elements + 1))
    phi = mesh.p[0] / radius
    zero = np.zeros_like(phi)
    points = np.column_stack([radius * np.sin(phi), radius * (1 - np.cos(phi)), zero])
    tangents = np.column_stack([np.cos(phi), np.sin(phi), zero])
    inward = np.column_stack([-np.sin(phi), np.cos(phi), zero])
    return mesh, curved_beam(mesh, points, tangents, inward)
