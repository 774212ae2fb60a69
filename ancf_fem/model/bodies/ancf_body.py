"""What every ANCF body shares, whatever its element: the body side of the element family.

An ANCF body is a mesh in parameter space (``MeshLine1``: the reference arc
length), a vector element ``ElementVector(scalar, dim)`` whose nodes carry
the position r and gradient vectors (r first), reference coordinates e0, a
material, a constant mass matrix and an assembler of its elastic terms. The
element family supplies its specifics in a subclass: the names of the nodal
vectors, the quadrature rules, the local point of a body point (the section
coordinates of a beam), the mass density per parameter volume and the
assembler: :class:`~ancf_fem.model.bodies.cable.Cable` for the cables, and the
fully parameterized beams of :mod:`ancf_fem.model.bodies.continuum_beam`
(:class:`~ancf_fem.model.bodies.beam.Beam` for the 3243 and the 3333,
:class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` for the planar 2232).
"""

import functools

import numpy as np
import scipy.sparse as sp
from skfem import CellBasis, asm
from skfem.assembly import Dofs

from ... import forms
from ...validation import float_array, real, vector, vector3
from ..assembly.chunked import assemble_in_chunks, uniform_load, unit_field, vector_matrix
from ..system.supports import node_index
from .elastic_body import ElasticBody


class ANCFBody(ElasticBody):
    """Base of the ANCF bodies (module docstring); not used on its own.

    Subclasses set ``nodal_vectors`` (names in DOF order, the position
    first) and call :meth:`_setup`, then set ``assembler`` (internal force,
    tangent and strain energy of e) and implement :meth:`_local_point`,
    :meth:`_mass_quadrature`, :meth:`_line_quadrature` (the centreline, unit
    weight per length) and the property ``mass_density``.
    """

    nodal_vectors: tuple = ()

    def _setup(self, mesh, e0, element, scalar_element, material):
        """Mesh, Dofs, a read-only copy of e0 (checked against the Dofs) and the mesh's mapping.

        A subclass whose geometry lives in e0 replaces ``mapping`` afterwards
        (the 3243's :class:`~ancf_fem.mapping.MappingANCF` needs the Dofs).
        """
        self.mesh, self.material = mesh, material
        self.element, self.scalar_element = element, scalar_element
        self.dim = element.dim
        self.dofs = Dofs(mesh, element)
        e0 = float_array("e0", e0)
        if e0.shape != (self.dofs.N,):
            raise ValueError(f"e0: expected a vector of shape ({self.dofs.N},) "
                             f"({len(self.nodal_vectors)} {self.dim}-vectors per node), got shape "
                             f"{e0.shape}")
        if not np.all(np.isfinite(e0)):
            raise ValueError("e0: expected finite coordinates, got non-finite entries")
        self._e0 = e0
        self._e0.flags.writeable = False
        self.mapping = mesh.mapping()
        self._mass = None

    @property
    def e0(self):
        """Reference coordinates (a read-only copy of the ``e0`` given)."""
        return self._e0

    @property
    def n_dofs(self):
        return self.dofs.N

    @property
    def n_nodes(self):
        return self.mesh.p.shape[1]

    @property
    def node_size(self):
        """Coordinates per node: nodal vectors x dimension."""
        return len(self.nodal_vectors) * self.dim

    def _basis(self, quadrature, element=None, **kwargs):
        """A scikit-fem basis on ``quadrature`` (X, W) with the body's mapping.

        Of the vector ``element`` (sharing the body's Dofs) by default, or of
        another element such as ``scalar_element`` (the scalar Dofs, built
        once: scikit-fem numbers the whole mesh for each Dofs, which a basis of
        a chunk of elements would otherwise repeat).
        """
        element = element or self.element
        dofs = (self.dofs if element is self.element else
                self._scalar_dofs if element is self.scalar_element else None)
        return CellBasis(self.mesh, element, mapping=self.mapping,
                         quadrature=quadrature, dofs=dofs, **kwargs)

    @functools.cached_property
    def _scalar_dofs(self):
        """The Dofs of the scalar element on the mesh."""
        return Dofs(self.mesh, self.scalar_element)

    def _coordinates(self, e, name="e"):
        e = float_array(name, e)
        if e.shape != (self.n_dofs,):
            raise ValueError(f"{name}: expected a vector of shape ({self.n_dofs},), got shape "
                             f"{e.shape}")
        if not np.all(np.isfinite(e)):
            raise ValueError(f"{name}: expected finite coordinates, got "
                             f"{np.count_nonzero(~np.isfinite(e))} non-finite entries")
        return e

    def _vector(self, name, value):
        """A body-space vector: ``dim`` components."""
        return vector3(name, value) if self.dim == 3 else vector(name, value, self.dim)

    # Inertia and loads ---------------------------------------------------------------------

    def mass_matrix(self):
        """Constant mass matrix int rho S^T S, kron(M_scalar, I_dim) on the scalar basis (exact rule)."""
        if self._mass is None:
            self._mass = vector_matrix(self._scalar_mass, self.dim)
        return self._mass

    @functools.cached_property
    def _scalar_mass(self):
        """The scalar mass matrix int rho s_i s_j of the mass rule (chunk by chunk of elements)."""
        return assemble_in_chunks(forms.mass(self.mass_density), self._scalar_basis_of(
            self._mass_quadrature()), self.mesh.t.shape[1])

    def _scalar_basis_of(self, quadrature):
        """A function of element indices returning the scalar basis of those elements on ``quadrature``."""
        return lambda elements: self._basis(quadrature, self.scalar_element, elements=elements)

    def _unit_field(self):
        """Scalar coordinates of the constant field 1 (1 on the position functions)."""
        return unit_field(self.n_dofs // self.node_size, len(self.nodal_vectors))

    def gravity(self, g):
        """Generalized gravity force int rho S^T g for the acceleration ``g`` (3 components).

        Computed as (M_s c) (x) g with the scalar mass matrix and the scalar
        coordinates c of the constant field (exact with the mass rule). A
        planar body lies in the x-y plane: g must have no z component.
        """
        g = vector3("g", g)
        if self.dim == 2 and g[2] != 0:
            raise ValueError(f"g: expected no z component for a planar body (it lies in the x-y "
                             f"plane), got {tuple(g)}")
        return uniform_load(self._scalar_mass, self._unit_field(), g[:self.dim])

    def line_load(self, q):
        """Generalized force int q . S dx of a dead force ``q`` per unit length along the centreline.

        ``dx`` is the reference arc length (the mesh coordinate); a beam
        carries the load at the section centre. Computed as (M_l c) (x) q with
        the centreline's unit-density scalar mass matrix M_l.
        """
        q = self._vector("q", q)
        M = assemble_in_chunks(forms.mass(1.0), self._scalar_basis_of(self._line_quadrature()),
                               self.mesh.t.shape[1])
        return uniform_load(M, self._unit_field(), q)

    def volume_load(self, b):
        """Generalized force int b . S dV of a dead force ``b`` per reference volume (``dim``
        components; gravity is rho g): the scalar mass matrix without the density, (M_s / rho)
        c (x) b (for a cable the volume is the section area times the arc length)."""
        return uniform_load(self._scalar_mass / self.material.rho, self._unit_field(),
                            self._vector("b", b))

    # The elastic terms ----------------------------------------------------------------------

    def internal_force(self, e):
        """Internal force vector."""
        return self.assembler.internal_force(self._coordinates(e))

    def internal_force_and_tangent(self, e):
        """Internal force and tangent stiffness."""
        return self.assembler.internal_force_and_tangent(self._coordinates(e))

    def compiled_static_model(self, e, free):
        """(:class:`~ancf_fem.model.assembly.compiled_model.CompiledModel`, "") of
        :meth:`internal_force_and_tangent` on the ``free`` coordinates, the others held at ``e``,
        or (None, the reason it cannot be compiled): for the compiled static Newton
        (:mod:`ancf_fem.solvers.compiled_static`)."""
        from ..assembly.compiled_model import compiled_body  # imported on first use
        return compiled_body(self, e, free)

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Energy-conserving force f(e_n, e), U(e) - U(e_n) = f . (e - e_n), and its tangent d f / d e."""
        return self.assembler.discrete_gradient_force_and_tangent(
            self._coordinates(previous, "previous"), self._coordinates(e))

    def strain_energy(self, e):
        """Elastic strain energy."""
        return self.assembler.strain_energy(self._coordinates(e))

    # Points ---------------------------------------------------------------------------------

    def locate(self, s):
        """Element index and local xi in [0, 1] of the axial coordinate ``s``.

        ``s`` within round-off (8 eps of the mesh extent) outside the ends is
        taken as the end.
        """
        s = real("s", s)
        p = self.mesh.p[0]
        low, high = p.min(), p.max()
        slack = 8 * np.finfo(float).eps * max(abs(low), abs(high))
        if not low - slack <= s <= high + slack:
            raise ValueError(f"s: expected an axial coordinate in [{low}, {high}], got {s!r}")
        s = min(max(s, low), high)
        start, end = p[self.mesh.t[0]], p[self.mesh.t[1]]
        t = int(np.flatnonzero((start <= s) & (s <= end))[0])
        return t, (s - start[t]) / (end[t] - start[t])

    def point_basis(self, s, *local, **named):
        """Basis with the single body point at ``s`` (and ``local``, e.g. section coordinates), dx = 1."""
        t, xi = self.locate(s)
        X = self._local_point(xi, *local, **named)
        detDF = self.mapping.detDF(X, tind=np.array([t]))[0, 0]
        return self._basis((X, np.array([1.0 / abs(detDF)])), elements=np.array([t]))

    def point_force(self, s, force, *local, **named):
        """Generalized force S(x_P)^T F of a force at the body point (Shabana (2023), sec. 4.1)."""
        return asm(forms.point_force(self._vector("force", force)),
                   self.point_basis(s, *local, **named))

    def point_matrix(self, s, *local, **named):
        """S(x_P) (dim, N), sparse: r = S(x_P) e; its rows are the point forces of the unit vectors."""
        basis = self.point_basis(s, *local, **named)
        return sp.csr_matrix(np.array([asm(forms.point_force(unit), basis)
                                       for unit in np.eye(self.dim)]))

    def position(self, e, s, *local, **named):
        """Position r = S(x_P) e of the body point at ``s``."""
        field = self.point_basis(s, *local, **named).interpolate(self._coordinates(e))
        return np.asarray(field)[:, 0, 0]

    @property
    def position_vectors(self):
        """One flag per ``dim``-vector of e: True for the nodal positions r, False for the gradients."""
        node = np.arange(len(self.nodal_vectors)) == 0
        return np.tile(node, self.n_dofs // self.node_size)

    def point_rows(self, node):
        """Rows (dim, N) that pick the position r of ``node`` from e: r = rows @ e (for joints)."""
        k = node_index(self, node, None)
        return sp.csr_matrix((np.ones(self.dim), (np.arange(self.dim),
                                                  self.node_size * k + np.arange(self.dim))),
                             shape=(self.dim, self.n_dofs))

    def point_name(self, point):
        """``"node 3"``, or for a point after the mesh nodes (the interior DOFs of the
        3333: one middle node per element) ``"the middle node of element 0"``."""
        if point < self.n_nodes:
            return f"node {point}"
        return f"the middle node of element {point - self.n_nodes}"

    def dof_label(self, dof):
        """``"node 3 r_x.y"``: the node, nodal vector and component of a global DOF."""
        point, rest = divmod(int(dof), self.node_size)
        return (f"{self.point_name(point)} {self.nodal_vectors[rest // self.dim]}."
                f"{'xyz'[rest % self.dim]}")
