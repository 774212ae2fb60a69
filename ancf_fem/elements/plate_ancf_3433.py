"""The gradient-deficient four-node 3D ANCF thin plate element (digit code 3433)."""

import numpy as np
from skfem.element import DiscreteField, Element
from skfem.refdom import RefQuad

from .incomplete_cubic import incomplete_cubic_hessian

#: Largest |off-diagonal| and largest change of a diagonal entry of dx/dxi over an element's
#: vertices accepted, relative to its largest extent: the element must be an axis-aligned rectangle.
RECTANGLE_TOLERANCE = 1e-12


class ElementPlateANCF3433(Element):
    """Gradient-deficient 3D ANCF thin plate, digit code 3433: 4 nodes, 3 vectors, 3 components.

    36 coordinates e = [e^A, e^B, e^C, e^D], e^k = [r^k, r_x1^k, r_x2^k]
    (Shabana (2023), sec. 6.5: the displacement field r = r(x1, x2) of the
    mid-surface only; no r_x3), the Adini-Dufva-Shabana thin plate (Dufva
    and Shabana, Proc. IMechE K 219 (2005) 345-355), on a parameter element
    of sizes a x b along x1, x2::

        x2
        |  D (0, 1) o-----------o C (1, 1)
        |           |           |
        |           |           | b
        |  A (0, 0) o-----------o B (1, 0)
        +----------------- a ------------> x1

    The node order A, B, C, D is ``RefQuad``'s (that of the 3443): every
    element of the ``MeshQuad`` in parameter space must list its vertices
    counter-clockwise from its corner of smallest (x1, x2);
    ``MeshQuad.init_tensor`` lists them clockwise (A, D, C, B), so reorder
    its columns with :func:`ancf_fem.mapping.ordered_mesh`.

    The 12 scalar shape functions are the 3443's mid-surface functions (the
    12-term incomplete cubic of the Adini-Clough (1961) plate,
    :mod:`~ancf_fem.elements.incomplete_cubic`) without its r_x3 function.
    With xi1 = (x1 - x1^A) / a, xi2 = (x2 - x2^A) / b in [0, 1] and the
    one-dimensional L, H, G of a node's corner along each xi, the functions
    s_{3k+1}..s_{3k+3} of node k are::

        s_r  = H(xi1) L(xi2) + L(xi1) H(xi2) - L(xi1) L(xi2),
        s_x1 = a G(xi1) L(xi2),   s_x2 = b L(xi1) G(xi2);

    at node A: s1 = (1 - xi1)(1 - xi2)(1 + xi1 + xi2 - 2 xi1^2 - 2 xi2^2),
    s2 = a xi1 (1 - xi1)^2 (1 - xi2), s3 = b xi2 (1 - xi2)^2 (1 - xi1); the
    other nodes' by the reflections xi -> 1 - xi. r = S e with S = [s1 I,
    ..., s12 I]; at node k, r = r^k, dr/dx1 = r_x1^k, dr/dx2 = r_x2^k. The
    functions span the 12 monomials xi1^p xi2^q, p, q <= 3, min(p, q) <= 1
    (all of degree <= 3 and xi1^3 xi2, xi1 xi2^3): every cubic surface r(x1,
    x2) is reproduced exactly, with its first and second derivatives.

    Conformity: on an edge, say xi2 = 0, the functions of the off-edge nodes
    vanish and those of the edge nodes are the edge's cubic Hermite functions
    (s_r = H(xi1), s_x1 = a G(xi1), s_x2 = 0), so the position and its
    gradient along the edge are continuous across an edge shared by two
    elements. The slope across the edge is not: r_x2 on xi2 = 0 depends on
    the off-edge nodes (through (r^A - r^D) / b and the like) and jumps
    between neighbours except at the nodes, where it is the nodal r_x2 (the
    Adini non-conformity; the measured jump is in
    ``tests/test_element_3433.py``). The twist r_x1x2 is not a nodal vector:
    it is interpolated from the nodal r, r_x1, r_x2.

    Gradient deficiency (Shabana (2023), eq. 14): only r_x1 and r_x2 are
    position gradients. J_def = [r_x1, r_x2, n], n = r_x1 x r_x2 / |r_x1 x
    r_x2|, has the unit normal as its third column, not a derivative with
    respect to a coordinate x3: it is not the J of a fully parameterized
    element and gives the membrane strains only (eps_33 = eps_13 = eps_23 =
    0). The forms use plate theory: the membrane strains of r_x1, r_x2 and
    the curvatures r_xixj . n of the second derivatives, never a continuum
    law of a square J.

    :meth:`gbasis` returns, for scikit-fem's own mapping of a ``MeshQuad`` in
    parameter space (its default isoparametric one; not
    :class:`~ancf_fem.mapping.MappingANCF`), the value, ``grad`` = ds/dx (2,
    n_elements, n_points) and ``hess`` = d2s/dx dx (2, 2, n_elements,
    n_points) with respect to the parameters x1, x2. The sizes a, b are read
    from the mapping's DF = dx/dxi = diag(a, b). Use it as
    ``ElementVector(ElementPlateANCF3433(), dim=3)`` (DOF order per node
    e^k, xyz inside each vector): an interpolated position field has ``grad``
    [r_x1, r_x2] (3, 2, ...) and ``hess`` r_xixj (3, 2, 2, ...).
    """

    name = "plate 3433"
    nodal_dofs = 3
    maxdeg = 3
    dofnames = ["u", "u_x1", "u_x2"]
    #: Names of the nodal vectors, in DOF order.
    nodal_vectors = ("r", "r_x1", "r_x2")
    refdom = RefQuad
    #: Corners (xi1, xi2) of the nodes A, B, C, D.
    nodes = ((0, 0), (1, 0), (1, 1), (0, 1))
    doflocs = np.repeat(np.array(nodes, dtype=float), 3, axis=0)
    n_shape_functions = 12

    def parameter_basis(self, i, X, sizes):
        """s_{i+1}, its derivatives d/dx_j (2, ...) and d2/dx_i dx_j (2, 2, ...) in parameter space.

        ``X`` local points (xi1, xi2) of shape (2, n_points) or (2,
        n_elements, n_points); ``sizes`` (n_elements, 2) the extents a, b.
        Returns arrays of shapes (n_elements, n_points), (2, n_elements,
        n_points) and (2, 2, n_elements, n_points): d/dx_j = d/dxi_j / size_j.
        """
        if not 0 <= i < self.n_shape_functions:
            raise IndexError(f"i: expected a shape function index in [0, "
                             f"{self.n_shape_functions}) of the {self.name}, got {i}")
        X, sizes = np.asarray(X, dtype=float), np.asarray(sizes, dtype=float)
        if sizes.ndim != 2 or sizes.shape[1] != 2:
            raise ValueError(f"sizes: expected the element extents of shape (n_elements, 2) of "
                             f"the {self.name}, got shape {sizes.shape}")
        if X.shape[0] != 2 or X.ndim not in (2, 3):
            raise ValueError(f"X: expected local points of shape (2, n_points) or (2, "
                             f"n_elements, n_points) of the {self.name}, got shape {X.shape}")
        X = np.broadcast_to(X if X.ndim == 3 else X[:, None], (2, len(sizes), X.shape[-1]))
        node, kind = divmod(i, 3)
        value, gradient, hessian = incomplete_cubic_hessian(X, self.nodes[node],
                                                            kind - 1 if kind else None)
        scale = sizes[:, kind - 1, None] if kind else 1.0
        inverse = 1.0 / sizes.T[:, :, None]  # (2, n_elements, 1)
        # 1 / (size_i size_j) first: the Hessian stays exactly symmetric
        return (scale * value, scale * inverse * gradient,
                (inverse[:, None] * inverse[None]) * (scale * hessian))

    def element_sizes(self, mapping, tind=None):
        """Extents (n_elements, 2) of the elements ``tind`` (all for None) from the mapping's DF.

        DF = dx/dxi is read at the four vertices, which determine the
        bilinear map: it must be diag(a, b) with a, b > 0 at each, to
        :data:`RECTANGLE_TOLERANCE` relative to max(a, b); otherwise the
        element is not an axis-aligned rectangle with its vertices in the node
        order A, B, C, D, and a ValueError names it.
        """
        corners = np.array(self.nodes, dtype=float).T
        DF = mapping.DF(corners, tind)  # (2, 2, n_elements, 4)
        if DF.shape[:2] != (2, 2):
            raise ValueError(f"mapping: expected dx/dxi of shape (2, 2, ...) from a MeshQuad in "
                             f"parameter space (two coordinate rows) for the {self.name}, got "
                             f"shape {DF.shape[:2]}")
        sizes = np.stack([DF[0, 0, :, 0], DF[1, 1, :, 0]], axis=1)
        scale = np.abs(DF).max(axis=(0, 1, 3))
        deviation = np.maximum.reduce([np.abs(DF[0, 1]).max(axis=-1),
                                       np.abs(DF[1, 0]).max(axis=-1),
                                       np.ptp(DF[0, 0], axis=-1), np.ptp(DF[1, 1], axis=-1)])
        good = (sizes > 0).all(axis=1) & (deviation <= RECTANGLE_TOLERANCE * scale)  # NaN-safe
        if not good.all():
            bad = int(np.flatnonzero(~good)[0])
            element = bad if tind is None else int(np.asarray(tind).ravel()[bad])
            vertices = mapping.F(corners, tind)[:, bad].T  # (4, 2)
            raise ValueError(
                f"mesh: element {element} is not an axis-aligned rectangle with its vertices in "
                f"the order A (0, 0), B (1, 0), C (1, 1), D (0, 1) of RefQuad, as the "
                f"{self.name} requires (dx/dxi = diag(a, b), a, b > 0): its vertices are "
                f"{vertices.tolist()} and dx/dxi at A is {DF[:, :, bad, 0].tolist()}; reorder "
                f"a MeshQuad.init_tensor mesh with ancf_fem.mapping.ordered_mesh")
        return sizes

    def gbasis(self, mapping, X, i, tind=None):
        """Shape function s_{i+1} with its first and second derivatives in x1, x2.

        Points of more than two rows (scikit-fem's ``probes`` build them with
        ``ElementVector.dim`` = 3 rows) are read as (xi1, xi2) from their first
        two: the thin plate has no thickness coordinate.
        """
        if not 0 <= i < self.n_shape_functions:
            self._index_error()
        X = np.asarray(X)[:2]
        value, gradient, hessian = self.parameter_basis(i, X, self.element_sizes(mapping, tind))
        return (DiscreteField(value=value, grad=gradient, hess=hessian),)
