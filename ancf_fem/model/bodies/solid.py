"""A scikit-fem Lagrange solid as a body: nodal positions as coordinates, the same forms.

The coordinates of ``ElementVector(ElementHex2())`` (or any vector Lagrange
element) on a 3D mesh are absolute nodal positions, like the position
coordinates of ANCF elements; the elastic forms of :mod:`ancf_fem.forms` and
the compiled continuum kernels (:mod:`ancf_fem.model.assembly.continuum`)
assemble on it unchanged (the kernels from the scalar element alone).
"""

import functools

import numpy as np
import scipy.sparse as sp
from skfem import Basis, CellBasis, ElementHex2, ElementVector, FacetBasis, MeshHex, asm
from skfem.assembly import Dofs
from skfem.quadrature import get_quadrature

from ... import forms
from ...mapping import nodal_vectors
from ...validation import instance, positive_int, vector, vector3
from ..assembly.reference import assemble_elastic_forms
from ..assembly.chunked import assemble_in_chunks, uniform_load, vector_matrix
from ..assembly.continuum import ContinuumAssembler
from ..material import Material
from ..loads.thermal import temperature_at
from .solid_selection import Face, face_of, select_facets
from .elastic_body import ElasticBody


#: The laws of a solid by name.
LAWS = ("svk", "neo-hookean")


def _check_mesh(mesh):
    """ValueError for a repeated element or a tangled one: det DF must have one strict sign at
    every element's corners and quadrature points (a zero or a change of sign within an element
    is a fold, whose stiffness and mass would be wrong)."""
    corners = np.sort(mesh.t, axis=0)
    _, first, counts = np.unique(corners, axis=1, return_index=True, return_counts=True)
    if np.any(counts > 1):
        nodes = corners[:, first[np.argmax(counts > 1)]]
        repeats = np.flatnonzero(np.all(corners == nodes[:, None], axis=0))
        raise ValueError(f"mesh: expected each element once, got elements "
                         f"{repeats.tolist()} on the same nodes {sorted(nodes.tolist())}")
    points = np.hstack([mesh.init_refdom().p, get_quadrature(mesh.refdom, 2)[0]])
    det = mesh.mapping().detDF(points)  # (elements, points)
    sign = np.sign(det[0, 0])
    folded = np.flatnonzero(~np.all(det * sign > 0, axis=1))  # NaN-safe
    if sign == 0 or folded.size:
        t = 0 if sign == 0 else int(folded[0])
        raise ValueError(f"mesh: expected det DF of one strict sign in every element, got "
                         f"values from {det[t].min():.3g} to {det[t].max():.3g} at the corners "
                         f"and quadrature points of element {t} (a tangled or collapsed "
                         f"hexahedron){'' if sign == 0 else ', against the sign of element 0'}")


class SolidBody(ElasticBody):
    """A hyperelastic solid on a scikit-fem mesh (default ``ElementVector(ElementHex2())``).

    ``law``: ``"svk"`` (St. Venant-Kirchhoff, default) or ``"neo-hookean"``
    (:class:`~ancf_fem.forms.materials.NeoHookean`). ``intorder`` is the
    quadrature order of scikit-fem's default rule (4 is exact for the Hex2
    mass matrix on parallelepipeds). The reference coordinates are the nodal
    positions of the mesh. The vector basis :attr:`basis` is built on first
    use (the stock forms); the kernels, the mass matrix and gravity need none.
    """

    def __init__(self, mesh, material, element=None, intorder=4, law="svk"):
        instance("mesh", mesh, MeshHex, "a skfem.MeshHex")
        self.material = instance("material", material, Material, "an ancf_fem.Material")
        if law not in LAWS:
            raise ValueError(f"law: expected one of {LAWS}, got {law!r}")
        _check_mesh(mesh)
        self.mesh = mesh
        self.element = instance("element", element or ElementVector(ElementHex2()),
                                ElementVector, "a vector element such as "
                                "ElementVector(ElementHex2())")
        if self.element.elem.refdom is not mesh.refdom:
            raise TypeError(f"element: expected a vector element of the mesh's cell "
                            f"({mesh.refdom.__name__}), got one of "
                            f"{type(self.element.elem).__name__} "
                            f"({self.element.elem.refdom.__name__})")
        #: the rule (X, W) of scikit-fem's Gauss rule of order ``intorder``
        self.quadrature_order = positive_int("intorder", intorder)
        self.quadrature = get_quadrature(mesh.refdom, self.quadrature_order)
        self.dofs = Dofs(mesh, self.element)
        self._e0 = self._nodal_positions()
        self._e0.flags.writeable = False
        self.law = (forms.st_venant_kirchhoff(material.E, material.nu) if law == "svk"
                    else forms.NeoHookean(material.E, material.nu))
        n_elements, n_scalar = mesh.t.shape[1], self.element.elem.doflocs.shape[0]
        self.assembler = ContinuumAssembler(
            self.dofs.element_dofs, self.dofs.N,
            nodal_vectors(self._e0, self.dofs.element_dofs, n_scalar), np.ones(n_elements),
            [(self.law, self.quadrature, self.element.elem)])
        self.thermal_strain = None
        self.temperature_change = 0.0
        self._mass = None

    @functools.cached_property
    def basis(self):
        """The vector basis of ``element`` on :attr:`quadrature`, built on first use."""
        return Basis(self.mesh, self.element, quadrature=self.quadrature, dofs=self.dofs)

    def _nodal_positions(self):
        """e0: the reference position of each DOF's node, component by component.

        Local vector function j of ``ElementVector(s, d)`` is component j % d
        of the scalar function j // d, whose node is at the scalar element's
        ``doflocs``. Exact (the L2 projection of X -> X on the Lagrange space
        gives the same to round-off, but needs the vector basis).
        """
        X = self.mesh.mapping().F(self.element.elem.doflocs.T)  # (d, t, n_scalar)
        e0 = np.empty(self.dofs.N)
        e0[self.dofs.element_dofs] = np.moveaxis(X, 0, -1).reshape(X.shape[1], -1).T
        return e0

    def set_temperature_change(self, change):
        """Heat the solid by dT: the law takes E - alpha_T dT I (:func:`ancf_fem.forms.mechanical_strain`).

        ``change`` as in :func:`~ancf_fem.model.loads.thermal.temperature_at`; the
        field theta = alpha_T dT at the quadrature points is ``thermal_strain``
        (the keyword of the forms).
        """
        self.temperature_change = change
        scalar = Basis(self.mesh, self.element.elem, quadrature=self.quadrature)
        self.thermal_strain = self.material.thermal_expansion * temperature_at(change, scalar)
        self.assembler.set_thermal_strain(0, self.thermal_strain)

    @property
    def n_dofs(self):
        return self.dofs.N

    @property
    def e0(self):
        """Reference nodal positions (read-only)."""
        return self._e0

    def mass_matrix(self):
        """Constant mass matrix int rho u . v dV (CSR): kron(M_scalar, I_3) on the scalar basis."""
        if self._mass is None:
            self._mass = vector_matrix(self._scalar_mass, 3)
        return self._mass

    @functools.cached_property
    def _scalar_mass(self):
        """The scalar mass matrix int rho s_i s_j (chunk by chunk of elements)."""
        dofs = Dofs(self.mesh, self.element.elem)  # once, not per chunk
        return assemble_in_chunks(forms.mass(self.material.rho), lambda elements: Basis(
            self.mesh, self.element.elem, quadrature=self.quadrature, elements=elements,
            dofs=dofs), self.mesh.t.shape[1])

    def gravity(self, g):
        """Generalized gravity force int rho g . v dV = (M_s 1) (x) g (Lagrange functions sum to 1)."""
        return uniform_load(self._scalar_mass, np.ones(self.n_dofs // 3), vector3("g", g))

    def form_terms(self):
        """[(law, vector basis, fixed keywords: the thermal strain)]: the stock form assembly.

        The reference of the compiled kernels
        (:func:`~ancf_fem.model.assembly.reference.assemble_elastic_forms`); builds
        :attr:`basis` on first use.
        """
        keywords = {} if self.thermal_strain is None else {"thermal_strain": self.thermal_strain}
        return [(self.law, self.basis, keywords)]

    def assemble_forms(self, e, previous=None):
        """Internal force and tangent by scikit-fem's stock assembly of the forms (reference path).

        With ``previous`` (e_n): the discrete gradient and its tangent.
        """
        previous = None if previous is None else np.asarray(previous, dtype=float)
        return assemble_elastic_forms(self.form_terms(), np.asarray(e, dtype=float), previous)

    def internal_force(self, e):
        """Internal force (compiled kernels)."""
        return self.assembler.internal_force(np.asarray(e, dtype=float))

    def internal_force_and_tangent(self, e):
        """Internal force and tangent (compiled kernels)."""
        return self.assembler.internal_force_and_tangent(np.asarray(e, dtype=float))

    def compiled_static_model(self, e, free):
        """(:class:`~ancf_fem.model.assembly.compiled_model.CompiledModel`, "") of
        :meth:`internal_force_and_tangent` on the ``free`` coordinates, the others held at ``e``,
        or (None, the reason it cannot be compiled): for the compiled static Newton
        (:mod:`ancf_fem.solvers.compiled_static`)."""
        from ..assembly.compiled_model import compiled_body  # imported on first use
        return compiled_body(self, e, free)

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Energy-conserving force f(e_n, e) and its tangent d f / d e (compiled kernels)."""
        return self.assembler.discrete_gradient_force_and_tangent(
            np.asarray(previous, dtype=float), np.asarray(e, dtype=float))

    def strain_energy(self, e):
        """Elastic strain energy (compiled kernels; :func:`forms.strain_energy` is the reference)."""
        return self.assembler.strain_energy(np.asarray(e, dtype=float))

    # Points, faces and loads ----------------------------------------------------------------

    def locate(self, X):
        """(element index array (1,), local coordinates (3, 1)) of the reference position ``X``;
        ValueError if it is outside the mesh."""
        X = vector3("X", X).reshape(3, 1)
        try:
            element = self.mesh.element_finder()(*X)
        except ValueError:  # scikit-fem: "Point is outside of the mesh."
            raise ValueError(f"X: expected a reference position inside the body, got "
                             f"{X.ravel().tolist()}") from None
        return element, self.mesh.mapping().invF(X[:, :, None], tind=element)[:, 0]

    def point_basis(self, X):
        """Basis with the single material point at the reference position ``X`` (3,), dx = 1."""
        element, local = self.locate(X)
        detDF = self.mesh.mapping().detDF(local, tind=element)[0, 0]
        return CellBasis(self.mesh, self.element, quadrature=(local, np.array([1 / abs(detDF)])),
                         elements=element, dofs=self.dofs)

    def point_force(self, X, force):
        """Generalized force S(X)^T F of a force at the material point ``X`` (Shabana (2023), sec. 4.1)."""
        return asm(forms.point_force(vector3("force", force)), self.point_basis(X))

    def point_matrix(self, X):
        """S(X) (3, N), sparse: x(X) = S(X) e, the rows of the point forces of the unit vectors."""
        basis = self.point_basis(X)
        return sp.csr_matrix(np.array([asm(forms.point_force(unit), basis)
                                       for unit in np.eye(3)]))

    def position(self, e, X):
        """Position x = S(X) e of the material point at the reference position ``X``."""
        return self.point_matrix(X) @ vector("e", e, self.n_dofs)

    def point_rows(self, point):
        """Rows (3, N) that pick the position of ``point`` from e, for joints: a vertex index
        of the mesh, or a reference position X (3,) anywhere in the body (interpolated)."""
        if np.ndim(point) == 0:
            n = self.mesh.p.shape[1]
            node = int(point)
            if not 0 <= node < n or node != point:
                raise ValueError(f"point: expected a vertex index in [0, {n - 1}] or a "
                                 f"reference position X (3,), got {point!r}")
            dofs = self.dofs.nodal_dofs[:, node]
            return sp.csr_matrix((np.ones(3), (np.arange(3), dofs)), shape=(3, self.n_dofs))
        return self.point_matrix(point)

    def face(self, x=None, y=None, z=None, where=None):
        """The :class:`~ancf_fem.model.bodies.solid_selection.Face` of the boundary facets on
        the coordinate planes ``x``, ``y``, ``z`` and/or where ``where(X)`` holds at every vertex
        (:func:`~ancf_fem.model.bodies.solid_selection.select_facets`)."""
        return face_of(self, select_facets(self.mesh, x, y, z, where))

    def _face(self, face):
        if not isinstance(face, Face):
            raise TypeError(f"face: expected a Face of this solid (solid.face(x=...)), got "
                            f"{type(face).__name__}")
        return face

    def surface_load(self, face, traction):
        """Generalized force int_face t . v dA of a dead traction ``t`` (force per reference area)."""
        basis = FacetBasis(self.mesh, self.element, facets=self._face(face).facets,
                           quadrature=get_quadrature(self.mesh.brefdom, self.quadrature_order),
                           dofs=self.dofs)
        return asm(forms.traction(vector3("traction", traction)), basis)

    def volume_load(self, b):
        """Generalized force int b . v dV of a dead force ``b`` per reference volume (gravity is
        rho g): (M_s / rho) 1 (x) b on the scalar mass matrix."""
        return uniform_load(self._scalar_mass / self.material.rho, np.ones(self.n_dofs // 3),
                            vector3("b", b))

    @property
    def position_vectors(self):
        """One flag per 3-vector of e: True, every coordinate triple is a nodal position."""
        return np.ones(self.n_dofs // 3, dtype=bool)
