"""Faces of a solid selected by coordinates: the facets and nodes that supports, joints and loads act on."""

from dataclasses import dataclass

import numpy as np

from ...validation import real

#: Distance from a coordinate plane, relative to the mesh's extent, within which a vertex lies on it.
PLANE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Face:
    """Boundary facets of a :class:`~ancf_fem.model.bodies.solid.SolidBody` and their Lagrange nodes.

    ``facets``: indices of the mesh's boundary facets; ``dofs``: every DOF on
    them (vertex, edge and facet DOFs of the element), sorted; ``nodes``: the
    Lagrange nodes of those DOFs (DOF d is component d % 3 of node d // 3),
    whose reference positions are ``positions`` (3, n).
    """

    facets: np.ndarray
    dofs: np.ndarray
    nodes: np.ndarray
    positions: np.ndarray


def select_facets(mesh, x=None, y=None, z=None, where=None, names=("x", "y", "z")):
    """Indices of the boundary facets whose every vertex meets the criteria.

    ``x``, ``y``, ``z``: the vertex lies on that coordinate plane (within
    :data:`PLANE_TOLERANCE` times the mesh's extent); ``where``: a function
    of the vertices' coordinates X (d, n) returning n booleans. Every
    criterion given must hold; at least one must be given. ValueError if no
    facet is selected, with the mesh's bounds. ``names`` are the
    coordinates' names in the messages (an ANCF body's parameters: x1, x2, x3).
    """
    planes = {axis: real(name, value) for axis, (name, value) in enumerate(
        zip(names, (x, y, z))) if value is not None}
    if not planes and where is None:
        raise TypeError(f"face: expected at least one of {', '.join(names[:mesh.p.shape[0]])} "
                        "(a coordinate plane) or where (a function of the coordinates X "
                        f"({mesh.p.shape[0]}, n)), got none")
    p = mesh.p
    extent = float(np.max(p.max(axis=1) - p.min(axis=1)))
    on = np.ones(p.shape[1], dtype=bool)
    for axis, value in planes.items():
        on &= np.abs(p[axis] - value) <= PLANE_TOLERANCE * extent
    if where is not None:
        if not callable(where):
            raise TypeError(f"where: expected a function of the reference positions X (3, n), "
                            f"got {type(where).__name__}")
        chosen = np.asarray(where(p.copy()))
        if chosen.shape != (p.shape[1],) or chosen.dtype != bool:
            raise ValueError(f"where: expected a function returning {p.shape[1]} booleans (one "
                             f"per vertex), got an array of shape {chosen.shape} and dtype "
                             f"{chosen.dtype}")
        on &= chosen
    boundary = mesh.boundary_facets()
    facets = boundary[np.all(on[mesh.facets[:, boundary]], axis=0)]
    if facets.size == 0:
        bounds = ", ".join(f"{name} in [{low:g}, {high:g}]" for name, low, high in
                           zip(names, p.min(axis=1), p.max(axis=1)))
        given = ", ".join([f"{names[axis]}={value:g}" for axis, value in planes.items()]
                          + (["where"] if where is not None else []))
        raise ValueError(f"face: expected criteria ({given}) that select boundary facets, got "
                         f"none selected on a mesh with {bounds}")
    return facets


def face_of(solid, facets):
    """The :class:`Face` of ``facets`` of ``solid``."""
    dofs = np.unique(solid.dofs.get_facet_dofs(facets).flatten())
    nodes = np.unique(dofs // 3)
    return Face(facets, dofs, nodes, solid.e0.reshape(-1, 3)[nodes].T.copy())
