"""Builders of the reference nodal coordinates e0 of the beams (Shabana (2023), sec. 5.9, Shabana (2023), eq. 8).

e0 holds the element's nodal vectors at each of its points, point after
point, in the DOF order of ``ElementVector(element, dim=3)``: 12 numbers
[r, r_x1, r_x2, r_x3] per mesh node for the 3243 (the default element), 9
numbers [r, r_x2, r_x3] per mesh node and then per element middle node for
the 3333 (:func:`beam_points`). The mesh coordinate is the arc length x1 of
the reference centreline; r_x1 is the unit tangent and (r_x2, r_x3) the unit
section axes, so J0 is a rotation at the points. The planar beam (2232) has
its own builders at the end (:func:`curved_planar_beam`,
:func:`straight_planar_beam`): 6 numbers [r, r_x1, r_x2] per node in the
x-y plane.
"""

import numpy as np
from skfem import MeshLine1

from ..elements import ElementBeamANCF3243
from ..mapping import check_line_mesh
from ..validation import positive, positive_int, vector, vector3

#: The reference vector of each nodal vector name: the point, the tangent, the two section axes.
_FRAME_COLUMN = {"r": 0, "r_x1": 1, "r_x2": 2, "r_x3": 3}


def beam_points(mesh, element=None):
    """Arc length coordinates x1 of the element's points, in DOF order (n_points,).

    The mesh nodes first, then, for an element with interior DOFs (the
    3333's middle node), each element's interior points at its ``doflocs``.
    ``element`` is the scalar beam element, default the 3243.
    """
    element = element or ElementBeamANCF3243()
    check_line_mesh(mesh)
    x1 = mesh.p[0]
    if not element.interior_dofs:
        return x1
    per_vector = len(element.nodal_vectors)
    xi = element.doflocs[-element.interior_dofs::per_vector, 0]
    start, end = x1[mesh.t[0]], x1[mesh.t[1]]
    return np.concatenate([x1, (start[:, None] + xi * (end - start)[:, None]).ravel()])


def _unit(name, vectors):
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    if not np.all(norms > 0):
        raise ValueError(f"{name}: vectors must be non-zero")
    return vectors / norms


def _nodal_array(name, value, n_nodes, dim=3):
    array = np.asarray(value, dtype=float)
    if array.shape == (dim,):
        array = np.tile(array, (n_nodes, 1))
    if array.shape != (n_nodes, dim) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected {dim} finite numbers or an array of "
                         f"shape ({n_nodes}, {dim}), got shape {np.shape(value)}")
    return array


def curved_beam(mesh, points, tangents, section_axis, element=None):
    """e0 of a beam through ``points`` with ``tangents`` at the element's points.

    ``points`` and ``tangents`` are (n_points, 3) at the points of
    :func:`beam_points` (the mesh nodes for the 3243, the nodes and then the
    middle nodes for the 3333); tangents are normalized (the mesh coordinate
    is taken as arc length). ``section_axis`` (3,) or (n_points, 3) orients
    the cross-section: r_x2 is its part normal to the tangent,
    r_x3 = r_x1 x r_x2. ``element``: the scalar beam element (default the
    3243), whose ``nodal_vectors`` say which of these vectors e0 holds.
    """
    element = element or ElementBeamANCF3243()
    n = beam_points(mesh, element).size
    points = _nodal_array("points", points, n)
    tangent = _unit("tangents", _nodal_array("tangents", tangents, n))
    axis = _nodal_array("section_axis", section_axis, n)
    normal = axis - np.sum(axis * tangent, axis=1, keepdims=True) * tangent
    if not np.all(np.linalg.norm(normal, axis=1) > 1e-12 * np.linalg.norm(axis, axis=1)):
        raise ValueError("section_axis: must not be parallel to the tangent")
    normal = _unit("section_axis", normal)
    frame = (points, tangent, normal, np.cross(tangent, normal))
    return np.hstack([frame[_FRAME_COLUMN[name]] for name in element.nodal_vectors]).ravel()


def straight_beam(mesh, origin=(0.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0),
                  section_axis=(0.0, 1.0, 0.0), element=None):
    """e0 of a straight beam from ``origin`` along ``direction``.

    The point at the arc length x1 sits at origin + x1 d with d the unit
    ``direction``; ``section_axis`` orients r_x2 and ``element`` (default
    the 3243) chooses the nodal vectors as in :func:`curved_beam`.
    """
    origin = vector3("origin", origin)
    d = _unit("direction", vector3("direction", direction))
    x1 = beam_points(mesh, element)
    return curved_beam(mesh, origin + x1[:, None] * d, d, vector3("section_axis", section_axis),
                       element)


def circular_arc(radius, angle, n_elements, element=None):
    """Mesh and e0 of a circular arc in the x-y plane.

    Starts at the origin heading along +x and bends towards +y about the
    centre (0, radius, 0); r_x2 points to the centre, r_x3 = +z. Returns
    ``(mesh, e0)`` with the mesh coordinate the arc length in [0, radius angle];
    ``element`` (default the 3243) as in :func:`curved_beam`.
    """
    radius = positive("radius", radius)
    angle = positive("angle", angle)
    n_elements = positive_int("n_elements", n_elements)
    mesh = MeshLine1.init_tensor(np.linspace(0.0, radius * angle, n_elements + 1))
    phi = beam_points(mesh, element) / radius
    zero = np.zeros_like(phi)
    points = np.column_stack([radius * np.sin(phi), radius * (1 - np.cos(phi)), zero])
    tangents = np.column_stack([np.cos(phi), np.sin(phi), zero])
    inward = np.column_stack([-np.sin(phi), np.cos(phi), zero])
    return mesh, curved_beam(mesh, points, tangents, inward, element)


def curved_planar_beam(mesh, points, tangents):
    """e0 of a planar beam (:class:`~ancf_fem.elements.ElementBeamANCF2232`) in the x-y plane.

    ``points`` and ``tangents`` are (n_nodes, 2) at the mesh nodes; tangents
    are normalized (the mesh coordinate is taken as arc length). Per node e0
    holds [r, r_x1, r_x2] (6 numbers): r_x1 the unit tangent t and r_x2 = n
    the unit normal, t turned by +90 degrees, so J0 = [t, n] is a rotation.
    """
    n = mesh.p.shape[1]
    points = _nodal_array("points", points, n, 2)
    tangent = _unit("tangents", _nodal_array("tangents", tangents, n, 2))
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    return np.hstack([points, tangent, normal]).ravel()


def straight_planar_beam(mesh, origin=(0.0, 0.0), direction=(1.0, 0.0)):
    """e0 of a straight planar beam from ``origin`` along ``direction`` (2 components each).

    Node k sits at origin + x1_k d with x1_k its mesh coordinate and d the
    unit ``direction``; r_x2 is d turned by +90 degrees (:func:`curved_planar_beam`).
    """
    origin = vector("origin", origin, 2)
    d = _unit("direction", vector("direction", direction, 2))
    return curved_planar_beam(mesh, origin + mesh.p[0][:, None] * d, d)


def nodal_coordinates(mesh, positions, gradients):
    """e0 of a plate (``MeshQuad``) or brick (``MeshHex``) from its nodal vectors (Shabana (2023), sec. 5.9).

    ``positions(x)`` (3, n) and ``gradients(x)`` (3, 3, n) (column j the
    gradient r_xj) at the mesh vertices x (k, n) in parameter space: 12
    numbers [r, r_x1, r_x2, r_x3] per vertex, in the DOF order of
    ``ElementVector(element, dim=3)``. A flat plate and a curved shell differ
    only in these vectors.
    """
    x = mesh.p
    n = x.shape[1]
    r = _nodal_array("positions(x)", np.asarray(positions(x.copy()), dtype=float).T, n)
    J = np.asarray(gradients(x.copy()), dtype=float)
    if J.shape != (3, 3, n) or not np.all(np.isfinite(J)):
        raise ValueError(f"gradients: expected finite gradients of shape (3, 3, {n}), got shape "
                         f"{J.shape}")
    return np.concatenate([r[:, None, :], J.transpose(2, 1, 0)], axis=1).ravel()


def flat_coordinates(mesh):
    """e0 of the identity parameterization: a flat plate r = (x1, x2, 0) in the x-y plane, or a
    brick r = (x1, x2, x3), with the gradients [r_x1, r_x2, r_x3] = I at every vertex."""
    k = mesh.p.shape[0]
    return nodal_coordinates(mesh, lambda x: np.vstack([x, np.zeros((3 - k, x.shape[1]))]),
                             lambda x: np.repeat(np.eye(3)[:, :, None], x.shape[1], axis=2))
