"""A 3243 ANCF beam model: mesh, reference geometry, section, material, forms."""

import numpy as np
from scipy.sparse import csr_matrix, kron, identity
from skfem import CellBasis, ElementVector, MeshLine1, asm
from skfem.assembly import Dofs

from . import forms
from .assembly import StructuredAssembler
from .elements import ElementBeamANCF3243
from .mapping import MappingANCF, nodal_vectors
from .quadrature import (ELASTIC_POINTS, beam_quadrature, centreline_quadrature,
                         mass_quadrature, nodal_quadrature)
from .validation import positive, vector3

ELASTICITY = ("svk", "ecm")
TRANSVERSE = ("gauss", "nodal")


class Beam:
    """A beam of :class:`~ancf_fem.elements.ElementBeamANCF3243` elements.

    Parameters
    ----------
    mesh
        ``skfem.MeshLine1`` in parameter space: node coordinates are the
        reference arc length x1.
    e0
        Reference nodal coordinates (12 per node, see :mod:`ancf_fem.geometry`).
    section
        Cross-section, e.g. :class:`~ancf_fem.section.RectangularSection`.
    material
        :class:`~ancf_fem.material.Material`.
    elasticity
        ``"svk"``: St. Venant-Kirchhoff on the full section quadrature (locks
        in bending for nu > 0); ``"ecm"``: the enhanced continuum split of
        :func:`ancf_fem.forms.enhanced_continuum`, free of Poisson locking.
    shear_factors
        Timoshenko factors (k2, k3) of the ECM shear terms, default (1, 1);
        only with ``elasticity="ecm"``.
    transverse
        Integration of the transverse strains E22, E33, 2 E23 (beam frame):
        ``"gauss"`` with the full rule (the textbook element), ``"nodal"``
        with the two-point Lobatto rule at the nodes. The 3243 interpolates
        r_x2, r_x3 linearly, so under a rotation by dtheta between two nodes
        they shrink by cos(dtheta/2) inside the element and these strains
        store spurious energy that locks large-deflection bending (1 % of
        the strain energy at 16 elements in the k = 3 cantilever); at the
        nodes the interpolation is exact, so ``"nodal"`` removes it. Only the
        D0 (full-section) part is split, the ECM centre term keeps its rule;
        with ``"svk"`` it needs nu = 0 (no coupling of E22, E33 to E11).
    n_axial, n_section
        Gauss points along the axis and per section direction of the elastic
        forms (default 5 x 3 x 3, exact on straight references).

    Coordinates ``e`` are absolute nodal positions and gradients (``e0`` in
    the reference state). The fast path (:meth:`internal_force_and_tangent`)
    reproduces the form assembly (:meth:`assemble_forms`).
    """

    def __init__(self, mesh, e0, section, material, elasticity="svk",
                 shear_factors=None, transverse="gauss", n_axial=ELASTIC_POINTS[0],
                 n_section=ELASTIC_POINTS[1]):
        if not isinstance(mesh, MeshLine1):
            raise TypeError(f"mesh: expected a skfem.MeshLine1, got {type(mesh).__name__}")
        if elasticity not in ELASTICITY:
            raise ValueError(f"elasticity: expected one of {ELASTICITY}, got {elasticity!r}")
        if transverse not in TRANSVERSE:
            raise ValueError(f"transverse: expected one of {TRANSVERSE}, got {transverse!r}")
        if transverse == "nodal" and elasticity == "svk" and material.nu != 0:
            raise ValueError("transverse: 'nodal' needs strains E22, E33 decoupled from E11, "
                             "i.e. elasticity='ecm' or nu = 0, got elasticity='svk' with "
                             f"nu = {material.nu}")
        if shear_factors is not None and elasticity != "ecm":
            raise ValueError("shear_factors: only used with elasticity='ecm', "
                             f"got {shear_factors!r} with elasticity={elasticity!r}")
        self.mesh, self.section, self.material = mesh, section, material
        self.scalar_element = ElementBeamANCF3243()
        self.element = ElementVector(self.scalar_element, dim=3)
        self.dofs = Dofs(mesh, self.element)
        self.e0 = np.asarray(e0, dtype=float)
        self.mapping = MappingANCF(mesh, self.scalar_element, self.e0, self.dofs)
        self.basis = self._basis(beam_quadrature(section, n_axial, n_section))
        E, nu = material.E, material.nu
        if elasticity == "svk":
            laws = [(forms.st_venant_kirchhoff(E, nu, local=transverse == "nodal"), self.basis)]
        else:
            k2, k3 = (positive(f"shear_factors[{k}]", f)
                      for k, f in enumerate(shear_factors or (1.0, 1.0)))
            full, centre = forms.enhanced_continuum(E, nu, k2, k3)
            laws = [(full, self.basis),
                    (centre, self._basis(centreline_quadrature(section, n_axial)))]
        if transverse == "nodal":
            rest, block = laws[0][0].split(forms.materials.TRANSVERSE)
            laws[0] = (rest, self.basis)
            laws.append((block, self._basis(nodal_quadrature(section, n_section))))
        #: (law, basis, local frame at the basis points) of each elastic term
        self.terms = [(law, basis, self.mapping.frame(basis.X)) for law, basis in laws]
        self.assembler = StructuredAssembler(self.terms)
        self._mass = None

    def _basis(self, quadrature, element=None, **kwargs):
        element = element or self.element
        dofs = self.dofs if element is self.element else None
        return CellBasis(self.mesh, element, mapping=self.mapping,
                         quadrature=quadrature, dofs=dofs, **kwargs)

    @property
    def n_dofs(self):
        return self.dofs.N

    @property
    def n_nodes(self):
        return self.mesh.p.shape[1]

    def mass_matrix(self):
        """Constant mass matrix rho int S^T S dV, kron(M_scalar, I3), exact rule."""
        if self._mass is None:
            scalar = self._basis(mass_quadrature(self.section), self.scalar_element)
            M = asm(forms.mass(self.material.rho), scalar)
            self._mass = csr_matrix(kron(M, identity(3)))
        return self._mass

    def gravity(self, g):
        """Generalized gravity force int rho S^T g dV for the acceleration ``g``."""
        return asm(forms.gravity(self.material.rho, vector3("g", g)), self.basis)

    def assemble_forms(self, e):
        """Internal force and tangent by scikit-fem's stock form assembly (reference path)."""
        e = self._coordinates(e)
        f, K = 0.0, 0.0
        for law, basis, frame in self.terms:
            keywords = {"position": basis.interpolate(e), "frame": frame}
            f = f + asm(forms.internal_force(law), basis, **keywords)
            K = K + asm(forms.tangent(law), basis, **keywords)
        return f, K

    def internal_force(self, e):
        """Internal force vector (fast path)."""
        return self.assembler.internal_force(self._coordinates(e))

    def internal_force_and_tangent(self, e):
        """Internal force and tangent stiffness (fast path, fixed CSR pattern)."""
        return self.assembler.internal_force_and_tangent(self._coordinates(e))

    def strain_energy(self, e):
        """Elastic strain energy (form assembly)."""
        e = self._coordinates(e)
        return sum(asm(forms.strain_energy(law), basis, position=basis.interpolate(e), frame=frame)
                   for law, basis, frame in self.terms)

    def _coordinates(self, e):
        e = np.asarray(e, dtype=float)
        if e.shape != (self.n_dofs,):
            raise ValueError(f"e: expected a vector of shape ({self.n_dofs},), got shape {e.shape}")
        return e

    def locate(self, s):
        """Element index and local xi in [0, 1] of the axial coordinate ``s``."""
        p = self.mesh.p[0]
        start, end = p[self.mesh.t[0]], p[self.mesh.t[1]]
        inside = np.flatnonzero((start <= s) & (s <= end))
        if len(inside) == 0:
            raise ValueError(f"s: expected an axial coordinate in [{p.min()}, {p.max()}], got {s!r}")
        t = int(inside[0])
        return t, (s - start[t]) / (end[t] - start[t])

    def point_basis(self, s, section_point=(0.0, 0.0)):
        """Basis with the single point (s, x2, x3) and dx = 1: S(x_P) as a basis."""
        t, xi = self.locate(s)
        X = np.array([[xi], [section_point[0]], [section_point[1]]], dtype=float)
        detDF = self.mapping.detDF(X, tind=np.array([t]))[0, 0]
        return self._basis((X, np.array([1.0 / abs(detDF)])), elements=np.array([t]))

    def point_force(self, s, force, section_point=(0.0, 0.0)):
        """Generalized force S(x_P)^T F of a force at (s, x2, x3) (seed sec. 4.1)."""
        return asm(forms.point_force(vector3("force", force)),
                   self.point_basis(s, section_point))

    def position(self, e, s, section_point=(0.0, 0.0)):
        """Position r = S(x_P) e of the material point (s, x2, x3)."""
        field = self.point_basis(s, section_point).interpolate(self._coordinates(e))
        return np.asarray(field)[:, 0, 0]

    def positions(self, e, X):
        """Positions at local points ``X`` (3, n_points) in every element: (3, n_elements, n_points)."""
        nodal = nodal_vectors(self._coordinates(e), self.dofs.element_dofs,
                              self.scalar_element.n_shape_functions)
        return self.mapping.evaluate(nodal, np.asarray(X, dtype=float))[0]
