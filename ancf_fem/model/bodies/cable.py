"""An ANCF cable body: planar (2222) or 3D (3223) gradient-deficient Euler-Bernoulli cable."""

import numpy as np

from ... import forms
from ...elements import ElementCableANCF2222, ElementCableANCF3223, cable_quadrature
from ...forms.cable import AXIAL_STRAINS, CURVATURES
from ...mapping import check_line_mesh
from ...validation import instance
from .ancf_body import ANCFBody
from ..assembly.reference import FormAssembler
from ..assembly.cable import CableAssembler
from ..material import Material
from ..loads.thermal import temperature_at
from ..system.supports import node_index

#: Allowed deviation of |r_x| from 1 at the nodes of e0 (x is the arc length).
TANGENT_TOLERANCE = 1e-6
#: Why a cable has no discrete gradient (the energy-conserving scheme's error message).
NO_DISCRETE_GRADIENT = "and the cable's has none (|r'| and its curvature are not polynomials of e)"
#: Relative difference of I2 and I3 up to which a 3D cable's section bends alike in every plane.
ISOTROPY_TOLERANCE = 1e-12


class Cable(ANCFBody):
    """A cable of :class:`~ancf_fem.elements.ElementCableANCF2222` (planar) or ``3223`` (3D) elements.

    Parameters
    ----------
    mesh
        ``skfem.MeshLine1`` in parameter space: the reference arc length x.
    e0
        Reference coordinates [r, r_x] per node with unit r_x, 2 or 3
        components each (planar or 3D:
        :func:`~ancf_fem.elements.cable_coordinates`); a planar cable lies in
        the x-y plane. The cable keeps a read-only copy.
    section
        Cross-section with ``area`` and ``second_moments`` (I2, I3), e.g.
        :class:`~ancf_fem.model.sections.rectangle.RectangularSection` or
        :class:`~ancf_fem.model.sections.circle.CircularSection` (any section
        of :mod:`ancf_fem.model.sections`): a planar cable
        bends in its plane with EI = E I3 (the section height in the plane,
        as for :class:`~ancf_fem.model.bodies.beam.Beam` with the section axis x2 in
        the plane); a 3D cable has one bending stiffness and needs I2 = I3.
    material
        :class:`~ancf_fem.model.material.Material` (nu is not used).
    axial, curvature
        Strain measures of :mod:`ancf_fem.forms.cable`: ``"engineering"``
        (default) or ``"green"`` axial strain, ``"elastica"`` (default) or
        ``"geometric"`` curvature. The defaults converge to the extensible
        elastica of docs/benchmarks.rst sec. 1.
    axial_rule
        The quadrature of the axial term, one of
        :data:`~ancf_fem.elements.hermite_cubic.AXIAL_RULES`:
        ``"lobatto3"`` (default; 3 Gauss-Lobatto points), ``"gauss3"`` or
        ``"gauss5"`` (3 or 5 Gauss points); the bending term always has 3
        Gauss points (:func:`~ancf_fem.elements.cable_quadrature` gives the
        rules and the measurements).

    Which axial rule: ``"lobatto3"`` for statics of slender cables: it does
    not lock (the cantilever's tip error is the same at L/h = 20 and 1e4 and
    converges at O(h^4)), where the Gauss rules are 1200 times less accurate
    at L/h = 1e4 and 16 elements. ``"gauss5"`` (Exudyn's default) for
    moderately slender cables that stretch a lot in dynamics: measured on
    the 16-element flexible pendulum (L/h ~ 133, 35-50 % axial strain at
    the whip), the Lobatto rule makes the upper axial branch 30-60 % too
    stiff (largest frequency 1935 rad/s against 1431; continuum 750-956)
    and excites 4 to 6 times the high-frequency content at the whip;
    generalized-alpha's (rho_inf = 0.8) tip error at t = 1 s stalls at
    3.4e-3, 2.4e-3, 2.0e-3 L for h = 1e-3, 5e-4, 2.5e-4 s, against 8.0e-4,
    4.8e-4, 1.6e-4 L with ``"gauss5"``, and the spatial error of the tip at
    t = 1 s (against 128 elements) at 16, 32, 64 elements is 1.22e-2,
    4.14e-3, 3.88e-4 L (Lobatto) against 6.80e-3, 1.74e-3, 6.14e-5 L
    (5 Gauss).

    A clamp fixes r and r_x of a node; see :mod:`ancf_fem.forms.cable` for
    the root stretch it imposes under an axial force. The strain energy is
    not quadratic in e, so the cable has no exact discrete gradient (the
    energy-conserving scheme refuses it). Force, tangent and energy come
    from the compiled kernels of :mod:`ancf_fem.kernels.cable`
    (:class:`~ancf_fem.model.assembly.cable.CableAssembler`, whose tables
    come from the two bases, so they follow the axial rule); they reproduce
    the stock form assembly (:meth:`assemble_forms`, ``form_assembler``) to
    round-off.
    """

    nodal_vectors = ("r", "r_x")

    def __init__(self, mesh, e0, section, material, axial="engineering", curvature="elastica",
                 axial_rule="lobatto3"):
        check_line_mesh(mesh)
        if not all(hasattr(section, name) for name in ("area", "second_moments")):
            raise TypeError("section: expected a cross-section with area and second_moments "
                            "such as RectangularSection or CircularSection, got "
                            f"{type(section).__name__}")
        instance("material", material, Material, "an ancf_fem.Material")
        if axial not in AXIAL_STRAINS:
            raise ValueError(f"axial: expected one of {AXIAL_STRAINS}, got {axial!r}")
        if curvature not in CURVATURES:
            raise ValueError(f"curvature: expected one of {tuple(CURVATURES)}, got {curvature!r}")
        rules = {term: cable_quadrature(term, axial_rule) for term in ("axial", "bending")}
        size = np.size(e0) / (2 * mesh.p.shape[1])
        if size not in (2, 3):
            raise ValueError(f"e0: expected [r, r_x] with 2 or 3 components per node, "
                             f"{4 * mesh.p.shape[1]} or {6 * mesh.p.shape[1]} values, "
                             f"got {np.size(e0)}")
        element = ElementCableANCF2222() if size == 2 else ElementCableANCF3223()
        self._setup(mesh, e0, element, element.elem, material)
        self.section = section
        I2, I3 = section.second_moments
        if self.dim == 3 and abs(I2 - I3) > ISOTROPY_TOLERANCE * max(I2, I3):
            raise ValueError(f"section: expected I2 = I3 for a 3D cable (one bending stiffness), "
                             f"got I2 = {I2:.6g}, I3 = {I3:.6g}")
        self._check_tangents()
        E = material.E
        EA, EI = E * section.area, E * I3
        self.axial, self.curvature, self.axial_rule = axial, curvature, axial_rule
        terms = []
        for term, measure, factories in (
                ("axial", axial, (forms.axial_internal_force, forms.axial_tangent,
                                  forms.axial_strain_energy, EA)),
                ("bending", curvature, (forms.bending_internal_force, forms.bending_tangent,
                                        forms.bending_strain_energy, EI))):
            basis = self._basis(rules[term])
            force, tangent, energy, stiffness = factories
            terms.append((basis, {"force": force(stiffness, measure),
                                  "tangent": tangent(stiffness, measure),
                                  "energy": energy(stiffness, measure)},
                          {"reference": basis.interpolate(self._e0)}))
        self.temperature_change = 0.0
        #: The stock assembly of the forms: the reference path (:meth:`assemble_forms`).
        self.form_assembler = FormAssembler(terms, NO_DISCRETE_GRADIENT)
        self.assembler = CableAssembler(self._e0, terms[0][0], terms[1][0], EA, EI, axial,
                                        curvature, NO_DISCRETE_GRADIENT)

    def set_temperature_change(self, change):
        """Heat the cable by dT: the axial strain becomes eps - alpha_T dT (see :mod:`ancf_fem.forms.cable`).

        ``change`` as in :func:`~ancf_fem.model.loads.thermal.temperature_at`;
        alpha_T is ``material.thermal_expansion``. A free cable stretches by
        1 + alpha_T dT with the engineering strain (the default), by
        sqrt(1 + 2 alpha_T dT) with the Green strain; bending is unchanged (a
        uniform temperature across the section).
        """
        self.temperature_change = change
        basis, _, keywords = self.form_assembler.terms[0]
        theta = self.material.thermal_expansion * temperature_at(change, basis)
        keywords["thermal_strain"] = theta
        self.assembler.set_thermal_strain(theta)

    def moment(self, node, moment):
        """A dead moment on the tangent r' of ``node`` as a ``state_load``
        (:func:`~ancf_fem.model.loads.moments.tangent_moment`; in the plane a scalar about z)."""
        from ..loads.moments import tangent_moment  # on use: the moments module checks for a Cable
        k = node_index(self, node, None)
        return tangent_moment(self.node_size * k + self.dim + np.arange(self.dim), self.n_dofs,
                              moment)

    def assemble_forms(self, e):
        """Internal force and tangent by scikit-fem's stock form assembly (reference path)."""
        return self.form_assembler.internal_force_and_tangent(self._coordinates(e))

    def _check_tangents(self):
        """Unit nodal tangents r_x: the mesh coordinate is the arc length."""
        lengths = np.linalg.norm(self._e0.reshape(self.n_nodes, 2, self.dim)[:, 1], axis=1)
        node = int(np.argmax(np.abs(lengths - 1)))
        if not abs(lengths[node] - 1) <= TANGENT_TOLERANCE:  # NaN-safe
            raise ValueError(f"e0: expected unit tangents r_x at every node (the mesh coordinate "
                             f"is the arc length), got |r_x| = {lengths[node]:.6g} at node {node}")

    @property
    def mass_density(self):
        """rho A per unit length."""
        return self.material.rho * self.section.area

    def _mass_quadrature(self):
        return cable_quadrature("mass")

    def _line_quadrature(self):
        return cable_quadrature("mass")

    def _local_point(self, xi):
        return np.array([[xi]])
