"""Reference geometry of ANCF elements as a scikit-fem mapping, X = S(x) e0 (3D or planar)."""

from collections import OrderedDict

import numpy as np
from skfem import MeshLine1
from skfem.mapping import Mapping

from .local_points import local_points


def nodal_vectors(e, element_dofs, n_shape_functions):
    """Element-wise nodal vectors of a global coordinate vector.

    Returns an array (n_elements, n_shape_functions, d): entry [t, i] is the
    d-vector multiplying the scalar shape function s_i in element t, with
    d = len(element_dofs) / n_shape_functions (3, or 2 for a planar element).
    """
    local = np.asarray(e)[element_dofs]  # (d n_shape_functions, n_elements)
    return local.T.reshape(-1, n_shape_functions, len(element_dofs) // n_shape_functions)


def check_line_mesh(mesh):
    """The element lengths of a MeshLine1 in arc length; ValueError for an element of zero,
    negative or non-finite length and for elements that overlap (every body on a line mesh:
    beams and cables)."""
    if not isinstance(mesh, MeshLine1) or mesh.p.shape[0] != 1:
        raise TypeError(f"mesh: expected a skfem.MeshLine1 with one coordinate (the arc length), "
                        f"got {type(mesh).__name__}" + (f" with {mesh.p.shape[0]} coordinates"
                                                       if isinstance(mesh, MeshLine1) else ""))
    lengths = mesh.p[0, mesh.t[1]] - mesh.p[0, mesh.t[0]]
    if not np.all(lengths > 0):  # NaN-safe
        bad = int(np.flatnonzero(~(lengths > 0))[0])
        raise ValueError("mesh: every element must have a positive length "
                         f"in parameter space, element {bad} has length "
                         f"{float(lengths[bad])}")
    start = mesh.p[0, mesh.t[0]]
    order = np.argsort(start)
    overlap = np.flatnonzero(start[order[1:]] < start[order[:-1]] + lengths[order[:-1]]
                             - 1e-12 * lengths[order[:-1]])
    if overlap.size:
        a, b = order[overlap[0]], order[overlap[0] + 1]
        raise ValueError(
            f"mesh: elements {a} and {b} overlap in parameter space: "
            f"[{start[a]:g}, {start[a] + lengths[a]:g}] and "
            f"[{start[b]:g}, {start[b] + lengths[b]:g}]; each arc length "
            "coordinate x1 must belong to one element")
    return lengths


def _box_corners(mesh):
    """(corners (k, n_vertices, n_elements) in {0, 1}, sizes (n_elements, k)) of a mesh's elements
    in their bounding boxes; ValueError unless every vertex is a corner of its box."""
    P = mesh.p[:, mesh.t]  # (k, n_vertices, n_elements)
    low, sizes = P.min(axis=1), np.ptp(P, axis=1)
    if not np.all(sizes > 0):  # NaN-safe
        bad = int(np.flatnonzero(~np.all(sizes > 0, axis=0))[0])
        raise ValueError(f"mesh: expected elements of positive extent along every parameter "
                         f"axis, element {bad} has extents {sizes[:, bad].tolist()}")
    corners = (P - low[:, None]) / sizes[:, None]
    rounded = np.round(corners)
    if np.abs(corners - rounded).max() > 1e-9 or np.any(np.prod(
            np.ptp(rounded, axis=1), axis=0) == 0):
        bad = int(np.argmax(np.abs(corners - rounded).max(axis=(0, 1))))
        raise ValueError(f"mesh: expected axis-aligned rectangular elements in parameter space "
                         f"(the plate and brick scale their gradient functions by the element's "
                         f"extents along x1, x2, x3), element {bad} has the vertices "
                         f"{mesh.p[:, mesh.t[:, bad]].T.tolist()}")
    return rounded.astype(int), sizes.T


def ordered_mesh(mesh, element):
    """``mesh`` with each element's vertices in ``element.nodes`` order (the corners of its box).

    The incomplete cubic elements (:mod:`ancf_fem.elements.incomplete_cubic`)
    number their nodes by the corners of the unit square or cube, from the
    corner of smallest coordinates; scikit-fem's ``init_tensor`` meshes list
    them in another order, so the columns of ``t`` are permuted here (the
    vertices and their coordinates are unchanged). ValueError for an element
    that is not an axis-aligned box.
    """
    corners, _ = _box_corners(mesh)
    code = np.tensordot(2 ** np.arange(corners.shape[0]), corners, axes=1)  # (n_vertices, t)
    wanted = np.array([sum(c << k for k, c in enumerate(node)) for node in element.nodes])
    order = np.argsort(code, axis=0)[np.argsort(np.argsort(wanted))]
    return type(mesh)(mesh.p, np.take_along_axis(mesh.t, order, axis=0))


def parameter_extents(mesh):
    """Element extents in parameter space: the lengths (t,) of a MeshLine1 (:func:`check_line_mesh`)
    or the sides (t, k) of the axis-aligned elements of a MeshQuad or MeshHex."""
    if isinstance(mesh, MeshLine1):
        return check_line_mesh(mesh)
    return _box_corners(mesh)[1]


def _nbytes(arrays):
    return sum(a.nbytes for a in arrays)


class MappingANCF(Mapping):
    """The mapping X(xi, x2, x3) = S(xi, x2, x3) e0 of the reference geometry.

    ``mesh`` is a scikit-fem MeshLine1 in parameter space (its coordinate is
    the axial coordinate x1); ``element`` the scalar ANCF element (for
    example :class:`~ancf_fem.elements.ElementBeamANCF3243`); ``e0`` the
    reference nodal coordinates on ``dofs``, the Dofs of
    ``ElementVector(element, dim=3)`` that the basis shares. DF is the
    derivative with respect to the local coordinates (xi, x2, x3), so that
    DF = J0 diag(l, 1, 1) with J0 = dX/dx the reference position-gradient
    matrix (Shabana (2023), eq. 8), and basis gradients are material gradients d/dX:
    grad of the position field is F = J J0^-1.

    A planar element (:class:`~ancf_fem.elements.ElementBeamANCF2232`,
    ``ElementVector(element, dim=2)``) works the same way in two dimensions:
    the dimension :attr:`dim` is that of the nodal vectors of e0 on ``dofs``
    (``len(element_dofs) / n_shape_functions``), local points are (xi, x2),
    DF = J0 diag(l, 1) is 2 x 2.

    DF, invDF and detDF are cached for the :data:`CACHE_SIZE` most recently
    used point sets, so that sampling many points (positions in a time loop)
    does not grow memory; a basis keeps its own arrays once built, so an
    evicted entry only costs a recomputation. The cache also holds at most
    :data:`CACHE_BYTES`: a larger point set is not cached at all (the checks
    at construction evaluate all elements once: on 1e5 3243 elements the
    nodal check alone held 275 MB), and older entries are evicted to make room
    for a new one (a chunk of the mass matrix's scalar basis asks for its own
    arrays several times, then never again). A reference geometry whose
    Jacobian is singular or inverted at a requested point raises ValueError.
    """

    CACHE_SIZE = 16
    CACHE_BYTES = 32 * 2**20

    def __init__(self, mesh, element, e0, dofs):
        self.mesh = mesh
        self.element = element
        self.lengths = parameter_extents(mesh)
        e0 = np.asarray(e0, dtype=float)
        if e0.shape != (dofs.N,):
            raise ValueError(f"e0: expected a vector of shape ({dofs.N},), "
                             f"got shape {e0.shape}")
        if not np.all(np.isfinite(e0)):
            raise ValueError("e0: all reference coordinates must be finite")
        self.nodal = nodal_vectors(e0, dofs.element_dofs,
                                   element.n_shape_functions)
        #: Dimension of the reference geometry (3, or 2 for a planar element).
        self.dim = self.nodal.shape[-1]
        self._cache = OrderedDict()

    def element_lengths(self, tind=None):
        """Element extents in parameter space (lengths (t,), or sides (t, k)), optionally for ``tind``."""
        return self.lengths if tind is None else self.lengths[tind]

    def _select(self, tind):
        return self.nodal if tind is None else self.nodal[tind]

    def evaluate(self, nodal, X, tind=None):
        """Position sum_i s_i(X) nodal_i and its derivative w.r.t. (xi, x2, x3) (planar: (xi, x2)).

        ``nodal`` (n_elements, n_shape_functions, d) as returned by
        :func:`nodal_vectors`. Returns arrays (d, n_elements, n_points) and
        (d, d, n_elements, n_points).
        """
        lengths = self.element_lengths(tind)
        position = 0.0
        derivative = 0.0
        for i in range(self.element.n_shape_functions):
            value, dvalue = self.element.shape_function(i, X, lengths)
            vector = nodal[:, i, :].T[:, :, None]  # (d, n_elements, 1)
            position = position + vector * value
            derivative = derivative + vector[:, None] * dvalue[None]
        return position, derivative

    def F(self, X, tind=None):
        return self.evaluate(self._select(tind), self._local(X), tind)[0]

    def _local(self, X):
        """Local points of the element: the reference dimension's rows padded (:func:`local_points`)."""
        return local_points(X, self.dim, self.mesh.dim())

    def _jacobian(self, X, tind):
        X = self._local(X)
        key = (X.shape, X.tobytes(),
               None if tind is None else np.asarray(tind).tobytes())
        if key in self._cache:
            self._cache.move_to_end(key)
        else:
            DF = self.evaluate(self._select(tind), X, tind)[1]
            DFt = np.moveaxis(DF, (0, 1), (-2, -1))
            det = np.linalg.det(DFt)
            scale = np.prod(np.linalg.norm(DFt, axis=-2), axis=-1)
            if not np.all(det > 1e-12 * scale):
                t, q = np.unravel_index(np.argmin(det / scale), det.shape)
                element = t if tind is None else int(np.ravel(tind)[t])  # the mesh's number
                coordinates = ", ".join(f"x{k + 1}" for k in range(self.dim))
                gradients = ", ".join(f"r_x{k + 1}" for k in range(self.dim))
                raise ValueError(
                    f"e0: the reference Jacobian dX/d({coordinates}) is singular or "
                    f"inverted (det = {det[t, q]:.3e}) in element {element} at "
                    f"local point {q}; "
                    f"the gradient vectors {gradients} must be "
                    "independent and right-handed")
            invDF = np.moveaxis(np.linalg.inv(DFt), (-2, -1), (0, 1))
            entry = (DF, invDF, det)
            if _nbytes(entry) > self.CACHE_BYTES:
                return entry
            self._cache[key] = entry
            while (len(self._cache) > self.CACHE_SIZE
                   or sum(map(_nbytes, self._cache.values())) > self.CACHE_BYTES):
                self._cache.popitem(last=False)
        return self._cache[key]

    def centreline_lengths(self, n_points=8):
        """Arc length of the reference centreline X(xi, 0, 0) in each element (Gauss rule)."""
        x, w = np.polynomial.legendre.leggauss(n_points)
        X = np.vstack([0.5 * (x + 1), np.zeros((self.dim - 1, n_points))])
        tangent = self.evaluate(self.nodal, X)[1][:, 0]  # dX/dxi, (d, n_elements, n_points)
        return np.linalg.norm(tangent, axis=0) @ (0.5 * w)

    def DF(self, X, tind=None):
        return self._jacobian(X, tind)[0]

    def invDF(self, X, tind=None):
        return self._jacobian(X, tind)[1]

    def detDF(self, X, tind=None):
        return self._jacobian(X, tind)[2]

    def frame(self, X, tind=None):
        """Orthonormal beam frame Q = [t, n2, n3] (3, 3, n_elements, n_points), planar [t, n2].

        Gram-Schmidt of the reference gradients: t along r_x1, n2 the part of
        r_x2 normal to t, n3 = t x n2 (3D only). Strain and stress in this
        frame are Q^T E Q; for a straight beam Q = J0. In the plane Q is
        (2, 2, n_elements, n_points), and n2 is t turned by +90 degrees
        (det DF > 0).
        """
        DF = self.DF(X, tind)
        t = DF[:, 0] / np.linalg.norm(DF[:, 0], axis=0)
        n2 = DF[:, 1] - np.sum(DF[:, 1] * t, axis=0) * t
        n2 = n2 / np.linalg.norm(n2, axis=0)
        columns = [t, n2] if self.dim == 2 else [t, n2, np.cross(t, n2, axis=0)]
        return np.stack(columns, axis=1)
