"""The fully parameterized plate 3443 and brick 3843 as bodies: the continuum strain on the generic kernel.

Both carry the position and the three gradients at each node
(:mod:`ancf_fem.elements.incomplete_cubic`), so their strain is the
Green-Lagrange strain of F = J J0^-1 (Shabana (2023), sec. 6.4) as for the
fully parameterized beams, and the same compiled continuum kernels evaluate
it from the scalar element alone (the element extents a, b (and c) scale
the gradient functions: ``size_powers``). The mesh lives in parameter space
(a :class:`skfem.MeshQuad` of the plate's (x1, x2), a :class:`skfem.MeshHex`
of the brick's (x1, x2, x3)) with axis-aligned elements, whose vertices are
put in the element's corner order (:func:`~ancf_fem.mapping.ordered_mesh`);
the geometry is that of e0 alone (Shabana (2023), sec. 5.9): a flat plate
and a curved shell differ only in their nodal vectors.

The brick's law is plain St. Venant-Kirchhoff on a tensor Gauss rule; the
plate's is by default the locking-relieved split of
:func:`~ancf_fem.forms.plate_enhanced_continuum` (``elasticity="ecm"``),
plain St. Venant-Kirchhoff with ``"svk"``. The defaults integrate the
elastic forms of an undistorted element exactly (degree 12 in each
in-plane coordinate, 7 points; the plate's thickness, degree 4, 3 points),
the rule of the Chrono unit-test matrices that the tests match; the mass
rule is exact on undistorted (affine) references (degree 6 per direction,
4 points; the plate's thickness, degree 2, 2 points), and converges on
curved ones, whose det J0 is of higher degree. Loads on the mid-surface
and edges are in :mod:`ancf_fem.model.loads.surface_loads`.

The reference geometry is checked when a body is built
(:meth:`IncompleteCubicBody._check_reference_geometry`): J0 regular and
right-handed wherever the body evaluates it, the nodal gradients the
derivatives with respect to the mesh's parameters along every element edge
(the parameters need not be arc lengths: a stretch alpha_l of Shabana
(2023), eq. 8, is allowed), and for a plate r_x3 the unit normal at the
nodes. The builders of curved plates are in :mod:`ancf_fem.model.surfaces`.
"""

import numpy as np
from skfem import ElementVector, MeshHex, MeshQuad

from ... import forms
from ...elements import ElementBrickANCF3843, ElementPlateANCF3443
from ...mapping import MappingANCF, ordered_mesh
from ...validation import instance, positive, positive_int, vector
from ..assembly.continuum import ContinuumAssembler
from ..material import Material
from .continuum_beam import GRADIENT_TOLERANCE
from .fully_parameterized import FullyParameterizedBody
from .solid_selection import Face, select_facets

#: Gauss points of the arc length of an element edge (as the beams' centreline lengths).
EDGE_POINTS = 8
#: Points x elements of one evaluation of J0 in the construction check: the mapping's peak is
#: about 330 bytes each (DF, its inverse and the temporaries, measured), some 43 MB.
CHECK_BATCH = 2**17


def gauss_rule(n, low=0.0, high=1.0):
    """Gauss-Legendre points (n,) and weights (n,) on [low, high]."""
    x, w = np.polynomial.legendre.leggauss(positive_int("n", n))
    return 0.5 * (high - low) * x + 0.5 * (high + low), 0.5 * (high - low) * w


def product_rule(*rules):
    """Tensor product of one-dimensional rules (points (n_k,), weights (n_k,)): (points (k, N), weights (N,))."""
    points = np.meshgrid(*[x for x, _ in rules], indexing="ij")
    weights = np.prod(np.meshgrid(*[w for _, w in rules], indexing="ij"), axis=0)
    return np.array([x.ravel() for x in points]), weights.ravel()


class IncompleteCubicBody(FullyParameterizedBody):
    """Base of :class:`Plate` and :class:`Brick` (module docstring); not used on its own.

    A subclass gives ``element_class``, ``mesh_class``,
    :meth:`_rule` (the tensor Gauss rule of n points per parameter
    direction, and of ``n_thickness`` through a plate) and
    :meth:`_local_point`.
    """

    element_class = None
    mesh_class = None
    nodal_vectors = ("r", "r_x1", "r_x2", "r_x3")
    #: Gauss points per direction of the mass rule (exact: degree 6 per direction) and through
    #: a plate's thickness (degree 2).
    MASS_POINTS = (4, 2)

    def _build(self, mesh, e0, material, n_points, n_thickness, geometry_tolerance):
        instance("mesh", mesh, self.mesh_class, f"a skfem.{self.mesh_class.__name__} in "
                 "parameter space")
        instance("material", material, Material, "an ancf_fem.Material")
        element = self.element_class()
        self._setup(ordered_mesh(mesh, element), e0, ElementVector(element, dim=3), element,
                    material)
        self.mapping = MappingANCF(self.mesh, element, self._e0, self.dofs)
        #: (law, quadrature (X, W)) of each elastic term
        self.rules = self._elastic_terms(positive_int("n_points", n_points),
                                         positive_int("n_thickness", n_thickness))
        self._check_reference_geometry(positive("geometry_tolerance", geometry_tolerance))
        self.temperature_change = 0.0
        self.assembler = self._assembler()

    def _assembler(self):
        """The compiled continuum kernels of :attr:`rules`."""
        return ContinuumAssembler(
            self.dofs.element_dofs, self.dofs.N, self.mapping.nodal, self.mapping.lengths,
            [(law, rule, self.scalar_element) for law, rule in self.rules])

    def _elastic_terms(self, n_points, n_thickness):
        """[(plain St. Venant-Kirchhoff, the full rule)]."""
        return [(forms.st_venant_kirchhoff(self.material.E, self.material.nu),
                 self._rule(n_points, n_thickness))]

    def _check_reference_geometry(self, tolerance):
        """e0 against the mesh: the edges' arc lengths (:meth:`_check_edges`), J0 (:meth:`_check_jacobian`)."""
        self._check_edges(tolerance)
        self._check_jacobian()

    def _check_edges(self, tolerance):
        """Refuse nodal gradients that are not derivatives with respect to the mesh's parameters.

        The analogue of the beams' check (the centreline arc length of an
        element against its mesh length), for parameters that need not be arc
        lengths: along each element edge in the direction x_j, of parameter
        length a_j, the arc length L of the interpolated edge (Gauss,
        :data:`EDGE_POINTS` points) must equal a_j (|r_xj^1| + |r_xj^2|) / 2,
        the trapezoidal rule of the speed |dr/dx_j| from its two nodes, to
        the relative ``tolerance``. For parameters proportional to arc length
        along each edge (the speed constant along it: a plane or a cylinder
        in arc lengths, a sphere in latitude and longitude, any of them in
        angles) the trapezoid is the edge's exact length and the mismatch is
        the interpolation error of L alone, as for a beam (a quarter circle on
        one element: 7.7e-3); a speed that varies along an edge adds the
        trapezoid's error, O(a_j^2) relative. Gradients given for other
        parameters (unit tangents for an angle, or another mesh) miss it by
        their ratio.
        """
        mapping, corners = self.mapping, np.array(self.scalar_element.nodes)
        k = corners.shape[1]
        code = corners @ 2 ** np.arange(k)  # node number by its corner
        edges = [(j, start, int(np.flatnonzero(code == code[start] + 2**j)[0]))
                 for j in range(k) for start in np.flatnonzero(corners[:, j] == 0)]
        along, w = gauss_rule(EDGE_POINTS)
        X = np.zeros((3, len(edges), EDGE_POINTS))
        for n, (j, start, _) in enumerate(edges):
            X[:k, n] = corners[start][:, None]
            X[j, n] = along
        DF = mapping.evaluate(mapping.nodal, X.reshape(3, -1))[1]
        DF = DF.reshape(3, 3, -1, len(edges), EDGE_POINTS)
        direction = [j for j, _, _ in edges]
        # |dX/dxi_j| = a_j |dr/dx_j| along each edge: (edge, element, point)
        speed = np.linalg.norm(DF[:, direction, :, range(len(edges))], axis=1)
        length = (speed @ w).T  # (element, edge)
        ends = np.stack([np.linalg.norm(mapping.nodal[:, [4 * a + 1 + j, 4 * b + 1 + j]],
                                        axis=-1) for j, a, b in edges], axis=1)  # (el., edge, 2)
        trapezoid = mapping.lengths[:, direction] * ends.mean(axis=2)
        mismatch = np.abs(length - trapezoid) / trapezoid
        if not np.all(mismatch <= tolerance):  # NaN-safe
            e, n = np.unravel_index(np.argmax(mismatch), mismatch.shape)  # the largest, or a NaN
            j, a, b = edges[n]
            raise ValueError(
                f"e0: the edge of element {e} from node {self.mesh.t[a, e]} to node "
                f"{self.mesh.t[b, e]} along x{j + 1} is {length[e, n]:.6g} long, but its "
                f"parameter length {mapping.lengths[e, j]:.6g} times the mean length of "
                f"r_x{j + 1} at its nodes ({ends[e, n, 0]:.6g}, {ends[e, n, 1]:.6g}) gives "
                f"{trapezoid[e, n]:.6g} (relative mismatch {mismatch[e, n]:.3g} > "
                f"geometry_tolerance {tolerance:g}): the nodal gradients must be the "
                "derivatives dr/dx of the reference position with respect to the mesh's "
                "parameters")

    def _check_jacobian(self):
        """Ask :class:`~ancf_fem.mapping.MappingANCF` for J0 wherever the body evaluates it.

        At the points of the elastic rules, of the mass rule and at the nodes
        (on a plate's mid-surface): the mapping raises ValueError for a
        singular or inverted J0 (det J0 <= 1e-12 times the product of its
        columns' lengths). All elements at once, the points in batches of at
        most :data:`CHECK_BATCH` points x elements (the mapping keeps only
        what fits its cache).
        """
        n_elements = self.mesh.t.shape[1]
        step = max(1, CHECK_BATCH // n_elements)
        nodes = np.array(self.scalar_element.nodes, dtype=float).T
        for name, X in ([("the elastic rule", rule[0]) for _, rule in self.rules]
                        + [("the mass rule", self._mass_quadrature()[0]), ("the nodes", nodes)]):
            for first in range(0, X.shape[1], step):
                try:
                    self.mapping.detDF(X[:, first:first + step])
                except ValueError as error:
                    offset = f", local points counted from {first}" if first else ""
                    raise ValueError(f"{error} (checked at {name}{offset})") from None

    @property
    def mass_density(self):
        """rho: the rules integrate over the volume."""
        return self.material.rho

    def _mass_quadrature(self):
        return self._rule(*self.MASS_POINTS)

    def _line_quadrature(self):
        raise TypeError(f"line_load: a {type(self).__name__} has no centreline (edge loads are "
                        "not part of it yet); apply point_force or volume_load")

    def face(self, x1=None, x2=None, x3=None):
        """The boundary face on the parameter plane x_j = c, a
        :class:`~ancf_fem.model.bodies.solid_selection.Face`.

        Exactly one of ``x1``, ``x2`` (and for a brick ``x3``) is given: a
        brick's face, or a plate's edge x1 or x2 = c through its thickness
        (a plate's faces x3 = +-h / 2 are its surfaces, loaded by
        :mod:`~ancf_fem.model.loads.surface_loads`). The positions on the
        face depend only on r and the in-face gradients of its nodes, since
        the functions of the gradient normal to it vanish there (the
        conformity of :class:`~ancf_fem.elements.ElementBrickANCF3843`); a
        plate edge x1 = c is r(x2) + x3 r_x3(x2), from r, r_x2 and r_x3. The
        face's ``dofs`` are those coordinates: fixed
        (``System.clamp(body, face)``) they hold the whole face in place
        and leave the normal gradient free, so the material at the face may
        still stretch and shear across it, as a clamped continuum does (the
        node clamp also fixes r_x_j, a zero strain along x_j at the face
        nodes). ``nodes`` are the face's mesh nodes, ``positions`` their
        reference positions (3, n).
        """
        given = [(j, value) for j, value in enumerate((x1, x2, x3)) if value is not None]
        k = self.mesh.p.shape[0]
        if len(given) != 1 or given[0][0] >= k:
            names = ", ".join(f"x{j + 1}" for j in range(k))
            got = ", ".join(f"x{j + 1}={value!r}" for j, value in given) or "none"
            raise TypeError(f"face: expected exactly one of {names} (a parameter plane of the "
                            f"{type(self).__name__}'s mesh), got {got}")
        j, value = given[0]
        planes = [None] * 3
        planes[j] = value
        facets = select_facets(self.mesh, *planes, names=("x1", "x2", "x3"))
        nodes = np.unique(self.mesh.facets[:, facets])
        vectors = [k for k, name in enumerate(self.nodal_vectors) if name != f"r_x{j + 1}"]
        dofs = (self.node_size * nodes[:, None, None] + self.dim * np.array(vectors)[:, None]
                + np.arange(self.dim)).ravel()  # r and the in-face gradients
        positions = self._e0.reshape(-1, len(self.nodal_vectors), 3)[nodes, 0].T.copy()
        return Face(facets, np.sort(dofs), nodes, positions)

    def locate(self, point):
        """Element index and local coordinates (k,) in [0, 1] of the parameter point ``point`` (k,):
        :func:`locate_in_box_mesh`."""
        return locate_in_box_mesh(self.mesh, self.mapping.lengths, point)


def locate_in_box_mesh(mesh, sizes, point):
    """Element index and local coordinates (k,) in [0, 1] of ``point`` (k,) in a mesh of boxes.

    ``mesh`` a parameter mesh of axis-aligned boxes whose first vertex is
    each element's smallest corner (:func:`~ancf_fem.mapping.ordered_mesh`),
    ``sizes`` (n_elements, k) their extents. A point within round-off (8
    eps of the mesh extent) of an element is taken as in it.
    """
    p = mesh.p
    x = vector("point", point, p.shape[0])
    low = p[:, mesh.t[0]]  # the elements' smallest corners
    sizes = np.asarray(sizes).T
    slack = 8 * np.finfo(float).eps * np.abs(p).max()
    inside = np.all((low - slack <= x[:, None]) & (x[:, None] <= low + sizes + slack), axis=0)
    if not inside.any():
        bounds = ", ".join(f"[{a:g}, {b:g}]" for a, b in zip(p.min(axis=1), p.max(axis=1)))
        raise ValueError(f"point: expected a parameter point in the mesh ({bounds}), got "
                         f"{x.tolist()}")
    t = int(np.flatnonzero(inside)[0])
    return t, np.clip((x - low[:, t]) / sizes[:, t], 0.0, 1.0)


#: The laws of a plate: the locking-relieved split (default) and plain St. Venant-Kirchhoff.
ELASTICITY = ("ecm", "svk")
#: Where a plate integrates its thickness strain (:meth:`Plate._elastic_terms`).
THICKNESS_STRAIN = ("auto", "nodes", "gauss")
#: The one-dimensional rule of the element's corners (the trapezoid on [0, 1]).
CORNERS = (np.array([0.0, 1.0]), np.array([0.5, 0.5]))


def _thickness_strain(value, elasticity):
    """The plate's ``thickness_strain``: "auto" is "nodes" with "ecm", "gauss" with "svk"."""
    if value not in THICKNESS_STRAIN:
        raise ValueError(f"thickness_strain: expected one of {THICKNESS_STRAIN}, got {value!r}")
    if value == "auto":
        return "nodes" if elasticity == "ecm" else "gauss"
    if value == "nodes" and elasticity != "ecm":
        raise ValueError(
            f"thickness_strain: 'nodes' integrates the split of elasticity='ecm' (its thickness "
            f"strain is decoupled from the other strains), got elasticity={elasticity!r}: the "
            "plain law couples E33 to every normal strain, whose parts on different rules "
            "could make the tangent indefinite")
    return value


class Plate(IncompleteCubicBody):
    """A fully parameterized ANCF plate of 3443 elements on a parameter-space ``MeshQuad``.

    ``e0`` the reference nodal vectors [r, r_x1, r_x2, r_x3] (48 per element,
    shared nodes once; r_x1, r_x2 the derivatives of the mid-surface with
    respect to the parameters, r_x3 its unit normal:
    :mod:`ancf_fem.model.surfaces`), ``thickness`` h (x3 in [-h/2, h/2]),
    ``elasticity`` ``"ecm"`` (default: the Poisson-thickness locking relief
    of :func:`~ancf_fem.forms.plate_enhanced_continuum`, plane stress in the
    mid-surface) or ``"svk"`` (plain St. Venant-Kirchhoff, the Chrono
    element, which locks at nu > 0), ``n_points`` Gauss points per in-plane
    direction and ``n_thickness`` through the thickness (module docstring:
    the defaults are exact for undistorted elements), ``geometry_tolerance`` the allowed relative
    mismatch of an element edge's arc length against its nodal gradients
    (:meth:`~IncompleteCubicBody._check_edges`, default 1e-2 as the beams'),
    ``thickness_strain`` where the thickness strain is integrated:
    ``"nodes"`` (the curvature-thickness locking relief of
    :meth:`_elastic_terms`, only with ``"ecm"``), ``"gauss"`` (the full
    rule) or ``"auto"`` (default: ``"nodes"`` with ``"ecm"``, ``"gauss"``
    with ``"svk"``; :attr:`thickness_strain` says which).
    Points are (x1, x2) in parameter space and optionally x3.
    """

    element_class = ElementPlateANCF3443
    mesh_class = MeshQuad

    def __init__(self, mesh, e0, thickness, material, elasticity="ecm", n_points=7,
                 n_thickness=3, geometry_tolerance=1e-2, thickness_strain="auto"):
        self.thickness = positive("thickness", thickness)
        if elasticity not in ELASTICITY:
            raise ValueError(f"elasticity: expected one of {ELASTICITY}, got {elasticity!r}")
        self.elasticity = elasticity
        #: where the thickness strain E33 is integrated: "nodes" or "gauss" (:meth:`_elastic_terms`)
        self.thickness_strain = _thickness_strain(thickness_strain, elasticity)
        self._build(mesh, e0, material, n_points, n_thickness, geometry_tolerance)

    def _elastic_terms(self, n_points, n_thickness):
        """Plain St. Venant-Kirchhoff (``"svk"``) on the full rule, or the split of
        :func:`~ancf_fem.forms.plate_enhanced_continuum` (``"ecm"``): its full part on the
        full rule, its Poisson-thickness coupling on the mid-surface points (weight h).

        With ``thickness_strain="nodes"`` (the default of ``"ecm"``) the
        thickness-stretch energy E E33^2 of the full part is integrated at
        the element's corners instead (the corner rule of weights 1/4, times
        the thickness rule). Between nodes whose directors r_x3 differ by an
        angle Delta (a curved reference, or a bent plate) the bilinear r_x3
        is shorter than the nodal unit vectors, by cos(Delta / 2) at the
        midpoint: a spurious thickness strain of order -Delta^2 / 8 whose
        energy stiffens bending (curvature-thickness locking, Bischoff and
        Ramm 1997). At the nodes r_x3 is a nodal vector and E33 carries no
        interpolation error, as in the assumed thickness strain interpolated
        from the nodes (Betsch and Stein 1995). The mid-surface term stays on
        the Gauss points: it is not positive semi-definite on its own
        (isotropic minus plane stress), and moved to the corners it makes the
        tangent indefinite (measured: negative eigenvalues of the simply
        supported plate). Near a flat state E33 is bilinear and the corner
        rule of its square, a lumped mass matrix, bounds the exact integral
        from above (lumped minus consistent is semi-definite), so the
        stiffness is at least that of the Gauss rule: no zero-energy mode
        appears (a free plate keeps exactly its six rigid modes, tested).
        The price is the corner rule's O(l^2) error in the thickness-stretch
        energy: the strip converges at second order to its limit, and the
        lowest thickness-stretch frequency is 8 % high on a 4 x 4 plate
        (docs/howto/plates.md has the measured series).
        """
        if self.elasticity == "svk":
            return super()._elastic_terms(n_points, n_thickness)
        full, mid = forms.plate_enhanced_continuum(self.material.E, self.material.nu)
        line = gauss_rule(n_points)
        self.centre_terms = (1,)  # the mid term acts with the mid-surface strain
        mid_term = (mid, product_rule(line, line, (np.zeros(1), np.array([self.thickness]))))
        if self.thickness_strain == "gauss":
            return [(full, self._rule(n_points, n_thickness)), mid_term]
        rest, stretch = full.split([2])
        across = gauss_rule(n_thickness, -self.thickness / 2, self.thickness / 2)
        return [(rest, self._rule(n_points, n_thickness)), mid_term,
                (stretch, product_rule(CORNERS, CORNERS, across))]

    def _check_reference_geometry(self, tolerance):
        """Also: r_x3 = (r_x1 x r_x2) / |r_x1 x r_x2| at every node.

        The thickness coordinate x3 is then the distance from the
        mid-surface along its normal, so that the rule through [-h/2, h/2]
        integrates over the physical thickness h, and J0 = [r_x1, r_x2, r_x3]
        is right-handed at the nodes; allowed deviation
        ``GRADIENT_TOLERANCE`` (1e-6, the beams' for their unit gradients: the
        builders meet it to round-off, data of 7 significant digits pass).
        """
        J = self._e0.reshape(-1, 4, 3)
        normal = np.cross(J[:, 1], J[:, 2])
        area = np.linalg.norm(normal, axis=1)
        if not np.all(area > 0):  # NaN-safe
            k = int(np.flatnonzero(~(area > 0))[0])
            raise ValueError(f"e0: expected independent r_x1, r_x2 at every node (the "
                             f"tangents of the mid-surface), they are parallel or zero at "
                             f"node {k}")
        deviation = np.linalg.norm(J[:, 3] - normal / area[:, None], axis=1)
        if not np.all(deviation <= GRADIENT_TOLERANCE):
            k = int(np.argmax(deviation))
            raise ValueError(
                f"e0: expected r_x3 = (r_x1 x r_x2) / |r_x1 x r_x2| at every node (the unit "
                f"normal of the mid-surface, [r_x1, r_x2, r_x3] right-handed, so that x3 is "
                f"the distance from it), got |r_x3| = {np.linalg.norm(J[k, 3]):.6g} and "
                f"|r_x3 - n| = {deviation[k]:.3g} > {GRADIENT_TOLERANCE:g} at node {k}")
        super()._check_reference_geometry(tolerance)

    def element_extents(self, elements=None):
        """The sides (t, 2) of the parameter elements ``elements`` (all for None)."""
        return self.mapping.element_lengths(elements)

    def mid_surface_functions(self, X, elements):
        """N (t, n, q) and the derivatives dN (t, 3, n, q) with respect to (x1, x2, x3) of the
        scalar functions at the mid-surface points X (2, q) of ``elements``: d/dx_k = d/dxi_k /
        a_k in the plane; the third local coordinate is x3 itself."""
        local = np.vstack([X, np.zeros((1, X.shape[1]))])
        extents = self.element_extents(elements)
        element = self.scalar_element
        values, derivatives = zip(*(element.shape_function(i, local, extents)
                                    for i in range(element.n_shape_functions)))
        scale = np.vstack([extents.T, np.ones((1, len(extents)))])[:, :, None, None]
        return np.stack(values, axis=1), np.moveaxis(np.stack(derivatives, axis=2) / scale, 0, 1)

    def _rule(self, n, n_thickness):
        """In-plane Gauss n x n on [0, 1]^2 times Gauss through the thickness (physical x3)."""
        line = gauss_rule(n)
        across = gauss_rule(n_thickness, -self.thickness / 2, self.thickness / 2)
        return product_rule(line, line, across)

    def _local_point(self, xi, x3=0.0):
        """(xi1, xi2, x3): the mid-surface, or the thickness coordinate ``x3``."""
        return np.vstack([np.reshape(xi, (2, 1)), [[float(x3)]]])


class Brick(IncompleteCubicBody):
    """A fully parameterized ANCF solid of 3843 elements on a parameter-space ``MeshHex``.

    ``e0`` the reference nodal vectors [r, r_x1, r_x2, r_x3] (96 per
    element, shared nodes once; the derivatives of the reference position
    with respect to the parameters), ``n_points`` Gauss points per direction
    (module docstring), ``geometry_tolerance`` as the :class:`Plate`'s (on
    all twelve edges). Points are (x1, x2, x3) in parameter space.
    """

    element_class = ElementBrickANCF3843
    mesh_class = MeshHex

    def __init__(self, mesh, e0, material, n_points=7, geometry_tolerance=1e-2):
        self._build(mesh, e0, material, n_points, 1, geometry_tolerance)

    def _rule(self, n, _):
        """Gauss n x n x n on [0, 1]^3 (no thickness rule)."""
        line = gauss_rule(n)
        return product_rule(line, line, line)

    def _local_point(self, xi):
        return np.reshape(xi, (3, 1))
