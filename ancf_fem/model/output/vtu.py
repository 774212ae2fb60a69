"""Export of deformed bodies for visualization: VTU volume meshes through meshio.

Every body with a volume is drawn as cells whose points are material points
of the body at the state e, with the point data ``displacement`` = x(e) -
x(e0), the motion of the same material points from the reference state:

- the line bodies, :class:`~ancf_fem.model.bodies.beam.Beam` (3243, 3333),
  :class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` (2232) and
  :class:`~ancf_fem.model.bodies.cable.Cable` (2222, 3223), as hexahedra swept over
  their rectangular section along the deformed body
  (:func:`beam_volume_mesh`);
- a :class:`~ancf_fem.model.bodies.solid.SolidBody` as its own mesh at the deformed
  nodal positions: VTK's 8-node ``hexahedron`` for ``ElementHex1``, the
  20-node ``hexahedron20`` for the serendipity ``ElementHexS2`` and the
  27-node ``hexahedron27`` for ``ElementHex2`` (meshio writes both
  higher-order types to VTU, and ParaView draws their curved faces, so no
  nodal position is dropped).

Rigid bodies have no drawing. :class:`~ancf_fem.model.output.series.SeriesWriter`
writes time series of whole systems with :func:`deformed_mesh`.
"""

import meshio
import numpy as np
from skfem import CellBasis, ElementHex1, ElementHex2, ElementHexS2
from skfem.io.meshio import HEX_MAPPING

from ...validation import positive_int, vector
from ..bodies.beam import Beam
from ..bodies.cable import Cable
from ..bodies.planar_beam import PlanarBeam
from ..bodies.solid import SolidBody

#: The bodies that :func:`write_vtu` draws (the others, e.g. rigid bodies, have no volume mesh).
DRAWABLE = (Beam, PlanarBeam, Cable, SolidBody)
_DRAWABLE_NAMES = "a Beam, PlanarBeam, Cable or SolidBody"
#: Corners of the section in (x2, x3), counter-clockwise, in units of the half height and
#: half width: with a right-handed frame [t, n2, n3] each hexahedron has positive volume.
_CORNERS = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float).T
#: meshio cell type and nodes per cell of the Lagrange hexahedra of a SolidBody.
_SOLID_CELLS = {ElementHex1: ("hexahedron", 8), ElementHexS2: ("hexahedron20", 20),
                ElementHex2: ("hexahedron27", 27)}


def beam_volume_mesh(body, e, n_subdivisions=4):
    """Hexahedra swept over the rectangular section along a deformed line body.

    ``body`` is a :class:`~ancf_fem.model.bodies.beam.Beam`,
    :class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` or
    :class:`~ancf_fem.model.bodies.cable.Cable` with a section of ``height`` h
    (along x2) and ``width`` b (along x3). Each element is cut into
    ``n_subdivisions`` slices at xi_j = j / n_subdivisions; the vertices of
    slice j are the images x(xi_j, x2, x3) of the section corners
    (x2, x3) = (+-h/2, +-b/2) (:func:`_placement` gives x for each body), and
    the hexahedron between slices j and j + 1 joins their corners. Returns
    ``(points (n, 3), hexahedra (m, 8))`` in VTK order.
    """
    n_subdivisions = positive_int("n_subdivisions", n_subdivisions)
    place, section = _placement(body, e)
    xi = np.linspace(0.0, 1.0, n_subdivisions + 1)
    corners = _CORNERS * np.array([[section.height / 2], [section.width / 2]])
    points = place(xi, corners)  # (3, n_elements, n_subdivisions + 1, 4)
    n_elements, per_element = points.shape[1], 4 * xi.size
    slices = 4 * np.arange(n_subdivisions)[:, None]
    local = np.hstack([slices + np.arange(4), slices + 4 + np.arange(4)])
    cells = (per_element * np.arange(n_elements)[:, None, None] + local).reshape(-1, 8)
    return points.reshape(3, -1).T, cells


def volume_mesh(body, e, n_subdivisions=4):
    """``(points (n, 3), [(meshio cell type, connectivity)])`` of ``body`` at the state ``e``.

    Line bodies are swept (:func:`beam_volume_mesh`, ``n_subdivisions``
    slices per element), solids are their own mesh (module docstring).
    """
    if isinstance(body, SolidBody):
        return _solid_mesh(body, e)
    if isinstance(body, DRAWABLE):
        points, cells = beam_volume_mesh(body, e, n_subdivisions)
        return points, [("hexahedron", cells)]
    raise TypeError(f"body: expected {_DRAWABLE_NAMES}, got {type(body).__name__}")


def deformed_mesh(body, e, n_subdivisions=4):
    """The meshio Mesh of ``body`` at ``e`` with the point data ``displacement`` x(e) - x(e0)."""
    points, cells = volume_mesh(body, e, n_subdivisions)
    reference = volume_mesh(body, body.e0, n_subdivisions)[0]
    return meshio.Mesh(points, cells, point_data={"displacement": points - reference})


def write_vtu(body, e, path, n_subdivisions=4):
    """Write ``body`` at the state ``e`` to ``path`` as a VTU volume mesh (meshio).

    ``body`` is any body of :data:`DRAWABLE` (module docstring); the point
    data ``displacement`` is the motion from the reference state. Non-finite
    or misshapen coordinates are refused (``e``) before the file is opened.
    """
    meshio.write(path, deformed_mesh(body, e, n_subdivisions))


def _placement(body, e):
    """``(place, section)``: the map (xi (k,), section points (2, c)) -> x (3, n_elements, k, c).

    A fully parameterized beam carries its section field: x = S(xi, x2, x3) e
    in 3D; the planar beam gives (x, y) = S(xi, x2) e in the x-y plane and its
    thickness coordinate x3 is z. A cable has no section vectors: x = r(xi)
    + x2 n(xi) + x3 m(xi) with the frame of :func:`_cable_frame`.
    """
    if not isinstance(body, (Beam, PlanarBeam, Cable)):
        raise TypeError(f"body: expected a line body (a Beam, PlanarBeam or Cable) to sweep, got "
                        f"{type(body).__name__}")
    e = body._coordinates(e)
    n_elements = body.mesh.t.shape[1]
    if isinstance(body, Cable):
        section = body.section

        def place(xi, local):
            r, n, m = _cable_frame(body, e, xi)
            return r[..., None] + n[..., None] * local[0] + m[..., None] * local[1]
    else:
        section = body.section.section if isinstance(body, PlanarBeam) else body.section

        def place(xi, local):
            k, c = xi.size, local.shape[1]
            X = np.vstack([np.repeat(xi, c), np.tile(local, k)])
            x = body.positions(e, X[:body.dim]).reshape(body.dim, n_elements, k, c)
            out_of_plane = np.broadcast_to(X[body.dim:].reshape(-1, 1, k, c),
                                           (3 - body.dim, n_elements, k, c))
            return np.concatenate([x, out_of_plane])
    if not all(hasattr(section, name) for name in ("height", "width")):
        raise TypeError(f"body: expected a rectangular section (height and width) to sweep, got "
                        f"a {type(section).__name__}")
    return place, section


def _centreline(cable, e, xi):
    """Positions r and unit tangents t = r_x / |r_x| at ``xi``: (dim, n_elements, k) each."""
    basis = CellBasis(cable.mesh, cable.element, mapping=cable.mapping, dofs=cable.dofs,
                      quadrature=(xi[None], np.ones(xi.size)))
    field = basis.interpolate(e)
    r, r_x = np.asarray(field), field.grad[:, 0]
    return r, r_x / np.linalg.norm(r_x, axis=0)


def _cable_frame(cable, e, xi):
    """Centreline r and section axes (n, m) of a cable's drawing at ``xi``: (3, n_elements, k) each.

    The section's orientation about the tangent is a visualization choice,
    not part of the model: a cable has no section vectors and no torsion.
    A planar cable (x-y plane) draws its height along n = t turned by +90
    degrees, n = (-t_y, t_x, 0), and its width along m = z. A 3D cable uses
    a rotation-minimizing frame (no twist about the tangent), transported by
    the double reflection method of Wang, Juettler, Zheng and Liu (ACM TOG
    27, 2008; :func:`_double_reflection`) along the samples of the
    centreline, element after element in the order of the mesh coordinate.
    It starts from the reference normal n0 at the first sample (the unit part
    normal to the reference tangent t0 of the global axis least aligned with
    t0: y for a cable along x), carried to the deformed tangent by the
    smallest rotation taking t0 to t (the reflections with v1 = t0); m = t x n.
    On a straight reference the frame is constant, on a plane curve with n0 in
    its plane it stays there (n = t turned in the plane).
    """
    r, t = _centreline(cable, e, xi)
    if cable.dim == 2:
        zero, one = np.zeros_like(t[0]), np.ones_like(t[0])
        return (np.concatenate([r, zero[None]]), np.stack([-t[1], t[0], zero]),
                np.stack([zero, zero, one]))
    order = np.argsort(cable.mesh.p[0, cable.mesh.t[0]])
    t0 = _centreline(cable, cable.e0, xi[:1])[1][:, order[0], 0]
    axis = np.eye(3)[np.argmin(np.abs(t0))]
    n0 = axis - (axis @ t0) * t0
    n0 /= np.linalg.norm(n0)
    # The samples in order along the cable, each element boundary once: (1 + n_elements (k - 1), 3).
    points = np.vstack([r[:, order[0], 0], r[:, order, 1:].reshape(3, -1).T])
    tangents = np.vstack([t[:, order[0], 0], t[:, order, 1:].reshape(3, -1).T])
    normals = np.empty_like(points)
    normals[0] = _double_reflection(t0, n0, t0, tangents[0])
    for i in range(len(points) - 1):
        normals[i + 1] = _double_reflection(points[i + 1] - points[i], normals[i], tangents[i],
                                            tangents[i + 1])
    k = xi.size
    samples = (k - 1) * np.arange(order.size)[:, None] + np.arange(k)  # (n_elements, k) in order
    n = np.empty_like(t)
    n[:, order] = np.moveaxis(normals[samples], -1, 0)
    return r, n, np.cross(t, n, axis=0)


def _double_reflection(v1, normal, tangent, next_tangent):
    """The normal carried from ``tangent`` to ``next_tangent`` by two reflections (Wang et al.).

    With H_v x = x - 2 (v . x) / (v . v) v, the reflection in the plane
    normal to v: reflect by v1 (the chord to the next point), which gives
    t_L = H_v1 t, then by v2 = t_next - t_L, which maps t_L to t_next (both
    unit); r_next = H_v2 H_v1 r. The product of two reflections is a rotation,
    so the frame stays right-handed and orthonormal. A reflection with v = 0
    is skipped (coincident points; t_L already equal to t_next).
    """
    normal, tangent = _reflect(v1, normal, tangent)
    return _reflect(next_tangent - tangent, normal)[0]


def _reflect(v, *vectors):
    """H_v x for each of ``vectors``; unchanged for v = 0."""
    length = v @ v
    if length == 0:
        return vectors
    return tuple(x - (2 / length) * (v @ x) * v for x in vectors)


def _solid_mesh(solid, e):
    """Points (the nodal positions) and the Lagrange hexahedra of a SolidBody, in VTK order.

    The vector Lagrange DOFs come in (x, y, z) triples per node, vertices
    first, then edges, facets and interiors (scikit-fem's numbering), so the
    nodal positions are e reshaped to (n_nodes, 3) and a cell's nodes are its
    x-DOFs / 3, reordered to VTK's node order by scikit-fem's ``HEX_MAPPING``
    (VTK's 27-node hexahedron starts with the 20 nodes of its 20-node one).
    """
    e = vector("e", e, solid.n_dofs)
    scalar = solid.element.elem
    if type(scalar) not in _SOLID_CELLS:
        element = f"{type(solid.element).__name__}({type(scalar).__name__}())"
        raise TypeError(f"body: expected a SolidBody of ElementVector(ElementHex1()), "
                        f"ElementVector(ElementHexS2()) or ElementVector(ElementHex2()), got a "
                        f"SolidBody of {element}")
    cell_type, n_nodes = _SOLID_CELLS[type(scalar)]
    cells = solid.dofs.element_dofs[0::3][HEX_MAPPING[:n_nodes]] // 3
    return e.reshape(-1, 3), [(cell_type, cells.T)]
