"""Export of deformed bodies for visualization: VTU volume meshes through meshio.

Every body with a volume is drawn as cells whose points are material points
of the body at the state e:

- the line bodies, :class:`~ancf_fem.model.bodies.beam.Beam` (3243, 3333),
  :class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` (2232) and
  :class:`~ancf_fem.model.bodies.cable.Cable` (2222, 3223), as the cells of their
  section's ``drawing()`` swept along the deformed body (:class:`LineDrawing`):
  a quadrilateral of the section sweeps into a VTK ``hexahedron``, a triangle
  into a ``wedge``;
- a :class:`~ancf_fem.model.bodies.solid.SolidBody` as its own mesh at the deformed
  nodal positions (:class:`SolidDrawing`): VTK's 8-node ``hexahedron`` for
  ``ElementHex1``, the 20-node ``hexahedron20`` for the serendipity
  ``ElementHexS2`` and the 27-node ``hexahedron27`` for ``ElementHex2``
  (meshio writes both higher-order types to VTU, and ParaView draws their
  curved faces, so no nodal position is dropped).

The point data are chosen by name (``fields``, default ``("displacement",)``):

- ``displacement``: x(e) - x(e0), the motion of the drawn points from the
  reference state;
- ``velocity``: the velocity of the material point that a drawn point shows,
  from the velocities e' (``edot``): S(X) e' for beams and solids (their
  drawings are linear in e), the centreline velocity r'(xi) = S(xi) e' for a
  cable (the model has no motion of its section);
- the fields of :func:`~ancf_fem.model.output.results.material_point` at the
  drawn points, evaluated by the same law (vectorized): ``strain`` (E),
  ``stress`` (S), ``cauchy`` (sigma) and ``von_mises`` for beams and solids;
  ``axial_strain``, ``stress`` and ``von_mises`` (= |stress|) of the fibre
  through the drawn point for a cable (its uniaxial state, no tensors).

Tensors are written as VTK 3 x 3 tensors (9 components, row-major), which
ParaView reads as tensors; the 2 x 2 tensors of a planar beam fill the
upper left block, the third row and column are zero (plane stress:
sigma_33 = 0; the thickness strain is not part of the planar model). A
solid node is shared by its elements, in which F jumps: each field is
evaluated at the node in every element that holds it and averaged over
them (each field on its own: von Mises is the mean of the elements' von
Mises, not that of the mean Cauchy stress). A state with det F <= 0 at a
drawn point is refused as ``material_point`` refuses it.

Rigid bodies have no drawing. :class:`~ancf_fem.model.output.series.SeriesWriter`
writes time series of whole systems with :func:`body_drawing`; a drawing is
checked when it is built (the section's drawing, the fields), so a writer
refuses at creation what it could not write.
"""

import functools
from pathlib import Path

import meshio
import numpy as np
import scipy.sparse as sp
from skfem import ElementHex1, ElementHex2, ElementHexS2
from skfem.io.meshio import HEX_MAPPING

from ...validation import float_array, positive_int, vector
from ..bodies.beam import Beam
from ..bodies.cable import Cable
from ..bodies.planar_beam import PlanarBeam
from ..bodies.plate_brick import IncompleteCubicBody, Plate
from ..bodies.solid import SolidBody
from .cable_frame import cable_frame, centreline_field
from .results import BeamPoints, CablePoints, SolidPoints, field_names

#: The bodies that :func:`write_vtu` draws (the others, e.g. rigid bodies, have no volume mesh).
DRAWABLE = (Beam, PlanarBeam, Cable, SolidBody, IncompleteCubicBody)
_DRAWABLE_NAMES = "a Beam, PlanarBeam, Cable, SolidBody, Plate or Brick"
#: The point data of the motion, which every drawing can carry.
MOTION_FIELDS = ("displacement", "velocity")
DEFAULT_FIELDS = ("displacement",)
#: The cell swept from a section cell, by the section cell's type: (meshio type, corners of
#: the section cell, the order in which meshio takes the swept cell's VTK nodes). meshio 5.3
#: writes its "wedge" to VTU with the nodes 1, 2 and 4, 5 swapped (``meshio_to_vtk_order``,
#: after the vtkWedge documentation: the base normal points away from the top face), while
#: VTK itself (9.7: the wedge's parametric points, its faces (0, 2, 1) and (3, 4, 5),
#: vtkCellSizeFilter) takes the wedge as the hexahedron: a positive volume when the base is
#: counter-clockwise seen from the top. The order given here undoes meshio's swap.
_SWEPT = {"quad": ("hexahedron", 4, np.arange(8)), "triangle": ("wedge", 3, [0, 2, 1, 3, 5, 4])}
#: meshio cell type and nodes per cell of the Lagrange hexahedra of a SolidBody.
_SOLID_CELLS = {ElementHex1: ("hexahedron", 8), ElementHexS2: ("hexahedron20", 20),
                ElementHex2: ("hexahedron27", 27)}


def drawn_fields(body):
    """The point data a drawing of ``body`` can carry: MOTION_FIELDS and its material fields."""
    return MOTION_FIELDS + field_names(body)


def body_drawing(body, n_subdivisions=4, fields=DEFAULT_FIELDS, name="body"):
    """The checked drawing of ``body``: a :class:`LineDrawing` or a :class:`SolidDrawing`.

    ``n_subdivisions`` slices per element of a line body; ``fields`` the
    point data (module docstring); ``name`` is how errors call the body.
    """
    if isinstance(body, SolidBody):
        return SolidDrawing(body, fields, name)
    if isinstance(body, IncompleteCubicBody):
        return ParameterDrawing(body, n_subdivisions, fields, name)
    if isinstance(body, DRAWABLE):
        return LineDrawing(body, n_subdivisions, fields, name)
    raise TypeError(f"{name}: expected {_DRAWABLE_NAMES}, got {type(body).__name__}")


def beam_volume_mesh(body, e, n_subdivisions=4):
    """``(points (n, 3), [(meshio cell type, connectivity)])`` of a line body swept at ``e``."""
    drawing = LineDrawing(body, n_subdivisions)
    return drawing.points(e), drawing.cells


def volume_mesh(body, e, n_subdivisions=4):
    """``(points (n, 3), [(meshio cell type, connectivity)])`` of ``body`` at the state ``e``.

    Line bodies are swept (``n_subdivisions`` slices per element), solids
    are their own mesh (module docstring).
    """
    drawing = body_drawing(body, n_subdivisions)
    return drawing.points(e), drawing.cells


def deformed_mesh(body, e, n_subdivisions=4, fields=DEFAULT_FIELDS, edot=None):
    """The meshio Mesh of ``body`` at ``e`` with the point data ``fields`` (module docstring)."""
    return body_drawing(body, n_subdivisions, fields).mesh(e, edot)


def write_vtu(body, e, path, n_subdivisions=4, fields=DEFAULT_FIELDS, edot=None):
    """Write ``body`` at the state ``e`` to ``path`` (``.vtu``) as a VTU volume mesh (meshio).

    ``body`` is any body of :data:`DRAWABLE`; ``fields`` names the point
    data (module docstring), ``edot`` gives the velocities de/dt for
    ``"velocity"`` (and only then). Every argument is checked, and the
    drawing computed, before the file is opened: a refused call leaves no file.
    """
    drawing = body_drawing(body, n_subdivisions, fields)
    path = _vtu_path(path)
    meshio.write(path, drawing.mesh(e, edot))


def _vtu_path(path):
    """``path`` as a Path ending in ``.vtu`` (meshio picks the format by the suffix)."""
    if not isinstance(path, (str, Path)):
        raise TypeError(f"path: expected a file path (str or pathlib.Path), got "
                        f"{type(path).__name__}")
    path = Path(path)
    if path.suffix != ".vtu":
        raise ValueError(f"path: expected a file name ending in .vtu, got {str(path)!r}")
    return path


def field_tuple(fields):
    """``fields`` as a tuple of distinct field names (str)."""
    if isinstance(fields, str) or not isinstance(fields, (tuple, list)) \
            or not all(isinstance(field, str) for field in fields):
        raise TypeError(f"fields: expected a tuple of field names (str), got "
                        f"{type(fields).__name__} {fields!r}")
    if len(set(fields)) != len(fields):
        raise ValueError(f"fields: expected distinct names, got {tuple(fields)!r}")
    return tuple(fields)


def _checked_fields(body, fields, name):
    """``fields`` if the drawing of ``body`` carries each, else ValueError naming the body."""
    fields, has = field_tuple(fields), drawn_fields(body)
    missing = [field for field in fields if field not in has]
    if missing:
        raise ValueError(f"fields: expected names of the fields that {name} (a "
                         f"{type(body).__name__}) has ({', '.join(has)}), got "
                         f"{', '.join(map(repr, missing))}")
    return fields


def _point_data(values, n_points):
    """A field at the drawn points as point data: a scalar (n,), a tensor (d, d, ...) as (n, 9).

    The trailing axes of ``values`` run over the points in the drawing's
    order; a 2 x 2 tensor fills the upper left block of the 3 x 3 one.
    """
    flat = np.asarray(values).reshape(-1, n_points)
    if flat.shape[0] == 1:
        return flat[0]
    d = int(np.sqrt(flat.shape[0]))
    tensors = np.zeros((n_points, 3, 3))
    tensors[:, :d, :d] = flat.T.reshape(n_points, d, d)
    return tensors.reshape(n_points, 9)


class _Drawing:
    """What every drawing does: the point data of a state; not used on its own.

    A subclass sets ``cells`` ([(meshio cell type, connectivity)]) and
    implements ``_coordinates(value, name)`` (the body's check of a
    coordinate vector), ``_evaluate(e, names)`` (the points (n, 3) and the
    material fields ``names`` at them, as point data) and
    ``_velocities(edot)`` (n, 3).
    """

    def __init__(self, body, fields, name):
        self.body = body
        self.fields = _checked_fields(body, fields, name)
        #: the material fields among :attr:`fields`
        self.material = [field for field in self.fields if field not in MOTION_FIELDS]

    @functools.cached_property
    def reference(self):
        """The drawn points at the reference state e0 (n, 3)."""
        return self.points(self.body.e0)

    def points(self, e):
        """The drawn points (n, 3) at the state ``e``."""
        return self._evaluate(self._coordinates(e, "e"), ())[0]

    def mesh(self, e, edot=None):
        """The meshio Mesh at ``e`` with the point data :attr:`fields` (``edot``: velocity)."""
        e = self._coordinates(e, "e")
        edot = self._checked_velocities(edot)
        points, data = self._evaluate(e, self.material)
        if "displacement" in self.fields:
            data["displacement"] = points - self.reference
        if edot is not None:
            data["velocity"] = self._velocities(edot)
        return meshio.Mesh(points, self.cells, point_data={field: data[field]
                                                           for field in self.fields})

    def _checked_velocities(self, edot):
        """``edot`` checked: required with the field ``velocity``, refused without it."""
        wanted = "velocity" in self.fields
        if wanted and edot is None:
            raise ValueError("edot: expected the velocities de/dt of the body for the field "
                             "'velocity', got None")
        if not wanted and edot is not None:
            raise ValueError(f"edot: expected None, as fields {self.fields!r} holds no "
                             f"'velocity', got {type(edot).__name__}")
        return None if edot is None else self._coordinates(edot, "edot")


class LineDrawing(_Drawing):
    """A line body drawn as the cells of its section swept along it.

    ``body`` is a :class:`~ancf_fem.model.bodies.beam.Beam`,
    :class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` (its
    :class:`~ancf_fem.model.sections.rectangle.RectangularSection`) or
    :class:`~ancf_fem.model.bodies.cable.Cable` whose section has
    ``drawing()`` (:func:`section_drawing`). Each element is cut into
    ``n_subdivisions`` slices at xi_j = j / n_subdivisions; the points of
    slice j are the images x(xi_j, x2, x3) of the section's drawn points
    (x2, x3), the drawn point i of slice j of element t is point
    (t (n_subdivisions + 1) + j) c + i (c section points), and a section
    cell joins its corners in slices j and j + 1 (:func:`_swept_cells`).

    A fully parameterized beam carries its section field: x = S(xi, x2, x3) e
    in 3D; the planar beam gives (x, y) = S(xi, x2) e in the x-y plane and
    its thickness coordinate x3 is z. A cable has no section vectors:
    x = r(xi) + x2 n(xi) + x3 m(xi) with the frame of :func:`~ancf_fem.model.output.cable_frame.cable_frame`,
    and its drawn point is on the fibre at the offset x2 (plane) or
    x2 n + x3 m (3D) of :class:`~ancf_fem.model.output.results.CablePoints`.
    """

    def __init__(self, body, n_subdivisions=4, fields=DEFAULT_FIELDS, name="body"):
        if not isinstance(body, (Beam, PlanarBeam, Cable)):
            raise TypeError(f"{name}: expected a line body (a Beam, PlanarBeam or Cable) to "
                            f"sweep, got {type(body).__name__}")
        super().__init__(body, fields, name)
        self.xi = np.linspace(0.0, 1.0, positive_int("n_subdivisions", n_subdivisions) + 1)
        section = body.section.section if isinstance(body, PlanarBeam) else body.section
        self.section_points, section_cells = section_drawing(section, name)
        k, c = self.xi.size, self.section_points.shape[1]
        self.cells = _swept_cells(section_cells, c, k, body.mesh.t.shape[1])
        #: the local points (xi, section coordinates) of one element's drawn points, (dim, k c)
        self.local = np.vstack([np.repeat(self.xi, c),
                                np.tile(self.section_points[:body.dim - 1], k)])
        #: where the material fields are evaluated (None without material fields)
        self.sampler = None if not self.material else (
            CablePoints(body, self.xi) if isinstance(body, Cable) else BeamPoints(body, self.local))

    def _coordinates(self, value, name):
        return self.body._coordinates(value, name)

    def _evaluate(self, e, names):
        if isinstance(self.body, Cable):
            points, values = self._cable(e, names)
        else:
            points, values = self._beam(e, names)
        points = points.reshape(3, -1).T
        return points, {name: _point_data(values[name], len(points)) for name in names}

    def _beam(self, e, names):
        """Points (3, n_elements, k c) of a beam and its material fields ``names`` at them."""
        x = self.body.positions(e, self.local)
        if self.body.dim == 2:  # the thickness coordinate x3 is z
            thickness = np.tile(self.section_points[1], self.xi.size)
            x = np.concatenate([x, np.broadcast_to(thickness, (1,) + x.shape[1:])])
        return x, self.sampler.fields(e) if names else {}

    def _cable(self, e, names):
        """Points (3, n_elements, k, c) of a cable and the fibre fields ``names`` at them."""
        r, n, m = cable_frame(self.body, e, self.xi)
        offsets = n[..., None] * self.section_points[0] + m[..., None] * self.section_points[1]
        points = r[..., None] + offsets
        if not names:
            return points, {}
        fibres = offsets if self.body.dim == 3 else np.broadcast_to(
            self.section_points[0], (1,) + offsets.shape[1:])
        return points, self.sampler.fields(e, fibres)

    def _velocities(self, edot):
        """S(X) e' at the drawn points of a beam, the centreline's S(xi) e' for a cable (n, 3)."""
        c = self.section_points.shape[1]
        if isinstance(self.body, Cable):
            v = np.repeat(np.asarray(centreline_field(self.body, edot, self.xi)), c, axis=-1)
        else:
            v = self.body.positions(edot, self.local)
        return np.concatenate([v, np.zeros((3 - self.body.dim,) + v.shape[1:])]).reshape(3, -1).T


class ParameterDrawing(_Drawing):
    """A plate or brick drawn as hexahedra of its elements cut ``n_subdivisions`` times per
    parameter direction (a plate between its faces x3 = -h/2 and h/2).

    The drawn points of an element are the images x = S(X) e of a tensor grid
    of local points X (:attr:`local`), element after element; a hexahedron
    joins the grid's neighbours in VTK order, positive in volume for a
    right-handed reference (r_x3 on the side of r_x1 x r_x2). The material
    fields are those of :class:`~ancf_fem.model.output.results.BeamPoints`
    at the drawn points.
    """

    def __init__(self, body, n_subdivisions=4, fields=DEFAULT_FIELDS, name="body"):
        super().__init__(body, fields, name)
        grid = np.linspace(0.0, 1.0, positive_int("n_subdivisions", n_subdivisions) + 1)
        third = (np.array([-0.5, 0.5]) * body.thickness if isinstance(body, Plate) else grid)
        axes = (grid, grid, third)
        #: the local points of one element's drawn points, (3, n_grid)
        self.local = np.array([x.ravel() for x in np.meshgrid(*axes, indexing="ij")])
        index = np.arange(self.local.shape[1]).reshape([len(a) for a in axes])
        low, high = slice(None, -1), slice(1, None)
        corners = [index[i, j, k] for k in (low, high)
                   for i, j in ((low, low), (high, low), (high, high), (low, high))]
        local_cells = np.stack([c.ravel() for c in corners], axis=1)
        n_elements = body.mesh.t.shape[1]
        self.cells = [("hexahedron", (local_cells[None] + self.local.shape[1] * np.arange(
            n_elements)[:, None, None]).reshape(-1, 8))]
        self.sampler = BeamPoints(body, self.local) if self.material else None

    def _coordinates(self, value, name):
        return self.body._coordinates(value, name)

    def _evaluate(self, e, names):
        points = self.body.positions(e, self.local).reshape(3, -1).T
        values = self.sampler.fields(e) if names else {}
        return points, {name: _point_data(values[name], len(points)) for name in names}

    def _velocities(self, edot):
        """S(X) e' at the drawn points (n, 3)."""
        return self.body.positions(edot, self.local).reshape(3, -1).T


def section_drawing(section, name="body"):
    """The checked drawing of a section: (points (2, c), [(cell type, connectivity (m, v))]).

    ``section.drawing()`` returns the points (x2, x3) and cells that cover
    the section: ``"quad"`` (m, 4) or ``"triangle"`` (m, 3), each
    counter-clockwise in (x2, x3), i.e. of positive signed area
    A = 1/2 sum_i (x2_i x3_{i+1} - x2_{i+1} x3_i), so that a cell swept
    along a right-handed frame [t, n2, n3] has positive volume. ``name`` is
    how errors call the body of the section.
    """
    if not callable(getattr(section, "drawing", None)):
        raise TypeError(f"{name}: expected a section with drawing() (points (2, n) and 'quad' "
                        f"or 'triangle' cells in (x2, x3)) to sweep, got a "
                        f"{type(section).__name__} without drawing()")
    drawn = section.drawing()
    if not isinstance(drawn, tuple) or len(drawn) != 2:
        raise ValueError(f"{name}: expected section.drawing() to return (points, cells), got "
                         f"{type(drawn).__name__}")
    points = float_array(f"{name}: section.drawing() points", drawn[0])
    if points.ndim != 2 or points.shape[0] != 2 or not np.all(np.isfinite(points)):
        raise ValueError(f"{name}: expected section.drawing() points of shape (2, n), finite, "
                         f"got shape {points.shape}")
    return points, [_section_cells(points, block, name) for block in drawn[1]]


def _section_cells(points, block, name):
    """One (cell type, connectivity) block of a section drawing, checked (see section_drawing)."""
    cell_type, connectivity = block
    if cell_type not in _SWEPT:
        raise ValueError(f"{name}: expected section.drawing() cells of type 'quad' or "
                         f"'triangle', got {cell_type!r}")
    connectivity = np.asarray(connectivity)
    corners = _SWEPT[cell_type][1]
    if connectivity.ndim != 2 or connectivity.shape[1] != corners \
            or not np.issubdtype(connectivity.dtype, np.integer) \
            or connectivity.size == 0 or connectivity.min() < 0 \
            or connectivity.max() >= points.shape[1]:
        raise ValueError(f"{name}: expected section.drawing() {cell_type!r} cells as integer "
                         f"indices (m, {corners}) of its {points.shape[1]} points, got "
                         f"{connectivity.dtype} of shape {connectivity.shape}")
    x2, x3 = points[:, connectivity]
    areas = 0.5 * np.sum(x2 * np.roll(x3, -1, axis=1) - np.roll(x2, -1, axis=1) * x3, axis=1)
    if not np.all(areas > 0):
        bad = int(np.argmin(areas))
        raise ValueError(f"{name}: expected section.drawing() cells counter-clockwise in "
                         f"(x2, x3) (positive area), got {cell_type!r} cell {bad} with signed "
                         f"area {areas[bad]:.3g}")
    return cell_type, connectivity.astype(int)


def _swept_cells(section_cells, c, k, n_elements):
    """The cells that join each section cell between consecutive slices, for meshio.

    With c section points and k slices per element, a section cell with
    corners a in slice j sweeps into the VTK cell [a + s, a + s + c],
    s = (t k + j) c the first point of slice j of element t: VTK's
    hexahedron and wedge both list the bottom face, then the top face in the
    same order, and have positive volume when the bottom is counter-clockwise
    seen from the top (VTK 9.7 measures +1/2 for the unit wedge in this
    order); meshio takes the wedge's nodes in its own order (:data:`_SWEPT`).
    Returns [(meshio cell type, connectivity)].
    """
    starts = c * (k * np.arange(n_elements)[:, None] + np.arange(k - 1)).reshape(-1, 1, 1)
    swept = []
    for cell_type, connectivity in section_cells:
        meshio_type, _, order = _SWEPT[cell_type]
        corners = np.hstack([connectivity, connectivity + c])[:, order]
        swept.append((meshio_type, (starts + corners).reshape(-1, corners.shape[1])))
    return swept


class SolidDrawing(_Drawing):
    """A SolidBody drawn as its own mesh: the nodal positions and its Lagrange hexahedra.

    The vector Lagrange DOFs come in (x, y, z) triples per node, vertices
    first, then edges, facets and interiors (scikit-fem's numbering), so the
    nodal positions are e reshaped to (n_nodes, 3) and a cell's nodes are its
    x-DOFs / 3, reordered to VTK's node order by scikit-fem's ``HEX_MAPPING``
    (VTK's 27-node hexahedron starts with the 20 nodes of its 20-node one).
    The material fields are evaluated at the scalar element's nodes
    (``doflocs``) in every element and averaged over the elements of each
    node (:attr:`average`).
    """

    def __init__(self, body, fields=DEFAULT_FIELDS, name="body"):
        scalar = body.element.elem
        if type(scalar) not in _SOLID_CELLS:
            element = f"{type(body.element).__name__}({type(scalar).__name__}())"
            raise TypeError(f"{name}: expected a SolidBody of ElementVector(ElementHex1()), "
                            f"ElementVector(ElementHexS2()) or ElementVector(ElementHex2()), got "
                            f"a SolidBody of {element}")
        super().__init__(body, fields, name)
        cell_type, n_nodes = _SOLID_CELLS[type(scalar)]
        nodes = body.dofs.element_dofs[0::3] // 3  # (nodes per element, n_elements)
        self.cells = [(cell_type, nodes[HEX_MAPPING[:n_nodes]].T)]
        #: where the material fields are evaluated: the element's nodes (None without them)
        self.sampler = SolidPoints(body, scalar.doflocs.T) if self.material else None
        index = nodes.T.ravel()  # the node of each (element, local node), element-major
        count = np.bincount(index)
        #: the mean over the elements at each node, (n_nodes, n_elements x nodes per element)
        self.average = sp.csr_matrix((1.0 / count[index], (index, np.arange(index.size))),
                                     shape=(count.size, index.size))

    def _coordinates(self, value, name):
        return vector(name, value, self.body.n_dofs)

    def _evaluate(self, e, names):
        points = e.reshape(-1, 3)
        values = self.sampler.fields(e) if names else {}
        return points, {name: _point_data(self._nodal(values[name]), len(points))
                        for name in names}

    def _nodal(self, values):
        """The node means of a field (..., n_elements, nodes per element): (..., n_nodes)."""
        flat = values.reshape(-1, self.average.shape[1])
        return (self.average @ flat.T).T.reshape(values.shape[:-2] + (-1,))

    def _velocities(self, edot):
        return edot.reshape(-1, 3)
