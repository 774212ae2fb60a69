"""A planar 2232 ANCF beam model: plane stress in the x-y plane, section, material, forms."""

from skfem import ElementVector, MeshLine1

from ... import forms
from ...elements import ElementBeamANCF2232
from ...quadrature import ELASTIC_POINTS
from ...validation import instance, positive
from .continuum_beam import ContinuumBeam, check_options
from ..material import Material
from ..sections.rectangle import PlanarSection, RectangularSection


class PlanarBeam(ContinuumBeam):
    """A planar beam of :class:`~ancf_fem.elements.ElementBeamANCF2232` elements in plane stress.

    The beam lies in the x-y plane; its section has the height h in the
    plane (x2 in [-h/2, h/2]) and the thickness b out of it. F = J J0^-1 is
    2 x 2, E = (F^T F - I) / 2 (Shabana (2023), sec. 6.4) with Voigt strains (E11, E22,
    2 E12) in the local beam frame [t, n] of the reference (t along r_x1).

    Parameters
    ----------
    mesh
        ``skfem.MeshLine1`` in parameter space: node coordinates are the
        reference arc length x1 (elements must not overlap).
    e0
        Reference coordinates [r, r_x1, r_x2] per node, 2 components each
        (:func:`~ancf_fem.model.geometry.straight_planar_beam`,
        :func:`~ancf_fem.model.geometry.curved_planar_beam`): unit
        gradients, right-handed (det [r_x1, r_x2] > 0), and a centreline
        whose arc length in each element matches the mesh
        (``geometry_tolerance``). The beam keeps a read-only copy.
    section
        :class:`~ancf_fem.model.sections.rectangle.RectangularSection` with the
        ``height`` h in the plane and the ``width`` b (the thickness), as for
        a 3243 :class:`~ancf_fem.model.bodies.beam.Beam` whose section axis x2 lies in
        the plane; kept as its :class:`~ancf_fem.model.sections.rectangle.PlanarSection`.
    material
        :class:`~ancf_fem.model.material.Material`.
    elasticity
        ``"ecm"`` (default): :func:`ancf_fem.forms.planar_enhanced_continuum`,
        diag(E, E, k G) over the section plus the plane-stress coupling of
        E11 and E22 at the centre, free of Poisson locking; ``"svk"``: the
        plane-stress St. Venant-Kirchhoff law on the full rule, which locks in
        bending for nu > 0 (its bending modulus is E / (1 - nu^2), tip
        deflection x (1 - nu^2), 0.91 at nu = 0.3); ``"neo-hookean"``: the
        plane-stress Neo-Hookean law on the full rule, with
        ``transverse="gauss"`` (it locks like ``"svk"`` for nu > 0 and warns).
    shear_factor
        Timoshenko factor k of 2 E12 in the ECM law; default the section's
        (Cowper's 10 (1 + nu) / (12 + 11 nu)). Only with ``elasticity="ecm"``.
    transverse
        Integration of the transverse strain E22 (beam frame): ``"nodal"``
        (default) with the two-point Lobatto rule at the nodes, ``"gauss"``
        with the full rule. As for the 3243, r_x2 is interpolated linearly,
        so under a rotation by dtheta between two nodes it shrinks by
        cos(dtheta / 2) inside the element and E22 stores spurious energy that
        locks large-deflection bending; at the nodes the interpolation is
        exact. Only the full-section part is split (the ECM centre term keeps
        its rule); with ``"svk"`` it needs nu = 0 (no coupling of E22 to E11).
    n_axial, n_section
        Gauss points along the axis and across the height of the elastic
        forms (default 5 x 3, exact on straight references: the integrands
        have degree 8 in xi and 4 in x2). A rule that leaves zero-energy modes
        besides the three planar rigid-body motions is refused (the 2232
        needs at least 3 x 2).
    geometry_tolerance
        Allowed relative mismatch between the arc length of the reference
        centreline in an element and the element's length in the mesh.

    Loads and points: ``point_force(s, force, x2)``, ``position(e, s, x2)``
    with 2-component forces, ``gravity(g)`` with g in the x-y plane (3
    components, g_z = 0, as a :class:`~ancf_fem.model.system.system.System` passes
    it). The compiled kernels (:meth:`internal_force_and_tangent`) reproduce the
    form assembly (:meth:`assemble_forms`).
    """

    nodal_vectors = ElementBeamANCF2232.nodal_vectors

    def __init__(self, mesh, e0, section, material, elasticity="ecm", shear_factor=None,
                 transverse="nodal", n_axial=ELASTIC_POINTS[0], n_section=ELASTIC_POINTS[1],
                 geometry_tolerance=1e-2):
        instance("mesh", mesh, MeshLine1, "a skfem.MeshLine1")
        instance("section", section, RectangularSection, "an ancf_fem.RectangularSection")
        instance("material", material, Material, "an ancf_fem.Material")
        check_options(elasticity, transverse, material, "shear_factor", shear_factor)
        self.section = PlanarSection(section)
        scalar = ElementBeamANCF2232()
        self._setup(mesh, e0, ElementVector(scalar, dim=2), scalar, material)
        self._reference(geometry_tolerance)
        ecm = None
        if elasticity == "ecm":
            k = positive("shear_factor", self.section.shear_factor(material.nu)
                         if shear_factor is None else shear_factor)
            ecm = forms.planar_enhanced_continuum(material.E, material.nu, k)
        self._elasticity(elasticity, transverse, n_axial, n_section, ecm)
