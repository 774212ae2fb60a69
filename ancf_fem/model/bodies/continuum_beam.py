"""What the fully parameterized beams share (3243, 3333, planar 2232): Green-Lagrange section terms.

A fully parameterized beam carries the position and the gradients of the
section field at its nodes, so its strain is the continuum Green-Lagrange
strain of F = J J0^-1 (Shabana (2023), sec. 6.4), d x d with d = 3 (:class:`~ancf_fem.model.bodies.beam.Beam`)
or d = 2 in plane stress (:class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam`).
This base builds the elastic terms, each a law on its own rule (its
``rules``), from the options every such beam offers: plain St.
Venant-Kirchhoff on the full rule (``"svk"``), the locking-relieved split
(``"ecm"``, the element's law given by the subclass) or the Neo-Hookean law
on the full rule (``"neo-hookean"``: no locking remedy, a warning for nu > 0), the transverse strains
on the full rule or at the element's nodes (``"nodal"``); then their
compiled assembler (:class:`~ancf_fem.model.assembly.continuum.ContinuumAssembler`,
from the scalar element alone), the checks of the reference
geometry and of the rule, the stock form assembly (on vector bases built when
first used) and the positions at local points.
"""

import functools
import warnings

import numpy as np

from ... import forms
from ...errors import PoissonLockingWarning
from ...forms.materials import TRANSVERSE, TRANSVERSE_PLANAR
from ...mapping import MappingANCF
from ...quadrature import (axial_gauss, beam_quadrature, centreline_quadrature, mass_quadrature,
                          nodal_quadrature, tensor_rule)
from ...stability import inertia
from ...validation import positive
from .fully_parameterized import FullyParameterizedBody
from ..assembly.reference import assemble_elastic_forms
from ..assembly.continuum import ContinuumAssembler
from ..loads.thermal import temperature_at

ELASTICITY = ("svk", "ecm", "neo-hookean")
TRANSVERSE_RULES = ("gauss", "nodal")
#: Allowed deviation of the nodal gradients' lengths from 1 in e0.
GRADIENT_TOLERANCE = 1e-6


def check_options(elasticity, transverse, material, shear_name, shear_value):
    """Validate the options shared by the fully parameterized beams (ValueError naming each)."""
    if elasticity not in ELASTICITY:
        raise ValueError(f"elasticity: expected one of {ELASTICITY}, got {elasticity!r}")
    if transverse not in TRANSVERSE_RULES:
        raise ValueError(f"transverse: expected one of {TRANSVERSE_RULES}, got {transverse!r}")
    if transverse == "nodal" and elasticity == "neo-hookean":
        raise ValueError("transverse: 'nodal' integrates the transverse strains of a linear law "
                         "with their own rule, which a Neo-Hookean law cannot be split into; "
                         "pass transverse='gauss' with elasticity='neo-hookean'")
    if transverse == "nodal" and elasticity == "svk" and material.nu != 0:
        raise ValueError("transverse: 'nodal' needs the transverse strains decoupled from E11, "
                         "i.e. elasticity='ecm' or nu = 0, got elasticity='svk' with "
                         f"nu = {material.nu}; pass transverse='gauss' for the textbook "
                         "element")
    if shear_value is not None and elasticity != "ecm":
        raise ValueError(f"{shear_name}: only used with elasticity='ecm', "
                         f"got {shear_value!r} with elasticity={elasticity!r}")


class ContinuumBeam(FullyParameterizedBody):
    """Base of the fully parameterized beams (module docstring); not used on its own.

    A subclass validates its options (:func:`check_options`), sets
    ``section``, ``nodal_vectors`` and calls :meth:`_setup`, then
    :meth:`_reference` and :meth:`_elasticity`.
    """

    def _reference(self, geometry_tolerance):
        """The mapping X = S e0 and the checks of e0 against the mesh."""
        self.mapping = MappingANCF(self.mesh, self.scalar_element, self._e0, self.dofs)
        self._check_reference_geometry(positive("geometry_tolerance", geometry_tolerance))

    def _elasticity(self, elasticity, transverse, n_axial, n_section, ecm, extra=()):
        """Build the elastic terms [(law, quadrature)] and their compiled ``assembler``.

        ``ecm`` is the (full, centre) pair of the element's locking-relieved
        law, used with ``elasticity="ecm"``, and ``extra`` more (law,
        quadrature) terms of it (the torsion correction). With
        ``transverse="nodal"`` the transverse rows of the full-section law
        (E22, E33, 2 E23 in 3D; E22 in the plane) move to the element's nodal
        rule. A rule that leaves zero-energy modes is refused. The assembler
        (:class:`~ancf_fem.model.assembly.continuum.ContinuumAssembler`, the
        compiled kernels) works from the scalar element alone; the vector
        bases of :attr:`basis` and :attr:`terms` are built when first used.
        """
        full = beam_quadrature(self.section, n_axial, n_section)
        E, nu = self.material.E, self.material.nu
        if elasticity == "svk":
            laws = [(forms.st_venant_kirchhoff(E, nu, local=transverse == "nodal",
                                               plane_stress=self.dim == 2), full)]
        elif elasticity == "neo-hookean":
            laws = [(forms.NeoHookean(E, nu, plane_stress=self.dim == 2), full)]
            if nu > 0:
                warnings.warn(
                    f"elasticity='neo-hookean' with nu = {nu:g}: the law has no locking remedy "
                    "(the ECM split is defined for linear laws), so the section, whose "
                    "gradients cannot contract across it, locks in bending as plain St. "
                    "Venant-Kirchhoff does (small strain: tip deflection x "
                    f"{_locking_factor(nu, self.dim):.3g}); use nu = 0 or elasticity='ecm'",
                    PoissonLockingWarning, stacklevel=3)
        else:
            law, centre = ecm
            laws = [(law, full), (centre, centreline_quadrature(self.section, n_axial)), *extra]
        if transverse == "nodal":
            rest, block = laws[0][0].split(TRANSVERSE if self.dim == 3 else TRANSVERSE_PLANAR)
            laws[0] = (rest, full)
            laws.append((block, nodal_quadrature(self.section, self.scalar_element.nodal_rule,
                                                 n_section)))
        #: (law, quadrature (X, W)) of each elastic term; the first is on the full rule
        self.rules = laws
        #: terms that act with the strain of the section centre (the ECM centre term)
        self.centre_terms = (1,) if elasticity == "ecm" else ()
        self._thermal_strains = [None] * len(laws)
        self.temperature_change = 0.0
        limit = E / (3 * np.sqrt(3))  # min of the uniaxial SVK stress E l (l^2 - 1) / 2
        self.assembler = ContinuumAssembler(
            self.dofs.element_dofs, self.dofs.N, self.mapping.nodal, self.mapping.lengths,
            [(law, quadrature, self.scalar_element) for law, quadrature in laws],
            inadmissible_note=(
                "; a St. Venant-Kirchhoff type material carries at most E / (3 sqrt 3) = "
                f"{limit:.3g} Pa of uniaxial compression ({limit * self.section.area:.3g} N on "
                "this section): beyond it no admissible equilibrium exists"))
        self._check_rule(n_axial, n_section)

    @functools.cached_property
    def basis(self):
        """The vector basis ``ElementVector`` of the full elastic rule (the first term's).

        Built on first use (the kernels need none): it holds the values
        and gradients of all d n vector functions at every point, about 100
        kB per 3243 element at 5 x 3 x 3 points.
        """
        return self._basis(self.rules[0][1])

    @functools.cached_property
    def terms(self):
        """(law, vector basis, local frame at the basis points) of each elastic term.

        The stock form assembly of :attr:`rules` (:meth:`assemble_forms`, the
        reference path of the compiled kernels); built on first use, the first
        basis is :attr:`basis`.
        """
        bases = [self.basis] + [self._basis(quadrature) for _, quadrature in self.rules[1:]]
        return [(law, basis, self.mapping.frame(basis.X))
                for (law, _), basis in zip(self.rules, bases)]

    def set_temperature_change(self, change):
        """Heat the body by dT from the reference state: the thermal strain alpha_T dT of every term.

        ``change``: a number, one value per element, or a function dT(X) of the
        reference position (:func:`~ancf_fem.model.loads.thermal.temperature_at`);
        alpha_T is ``material.thermal_expansion``. The laws then take the
        mechanical strain E - alpha_T dT I (a Green-Lagrange eigenstrain: a free
        body stretches by sqrt(1 + 2 alpha_T dT)). The change holds until set
        again (0 returns to the reference state).
        """
        alpha = self.material.thermal_expansion
        self.temperature_change = change
        for k, (_, quadrature) in enumerate(self.rules):
            theta = alpha * temperature_at(change, self._basis(quadrature, self.scalar_element))
            self._thermal_strains[k] = theta
            self.assembler.set_thermal_strain(k, theta)

    def _check_reference_geometry(self, tolerance):
        """e0 against the mesh: unit nodal gradients, centreline arc length = element length.

        Also evaluates the reference Jacobian at the element's nodes
        (``scalar_element.nodal_rule``), where the interpolation is exact:
        :class:`~ancf_fem.mapping.MappingANCF` refuses a singular or inverted one.
        """
        lengths = np.linalg.norm(
            self._e0.reshape(-1, len(self.nodal_vectors), self.dim)[:, 1:], axis=-1)
        bad = ~(np.abs(lengths - 1) <= GRADIENT_TOLERANCE)  # NaN-safe
        if np.any(bad):
            point, j = np.argwhere(bad)[0]
            raise ValueError(
                f"e0: expected unit gradients {', '.join(self.nodal_vectors[1:])} at every "
                f"node (the mesh coordinate is the arc length, the others the physical section "
                f"coordinates), got |{self.nodal_vectors[j + 1]}| = {lengths[point, j]:.6g} "
                f"at {self.point_name(point)}")
        arc = self.mapping.centreline_lengths()
        mismatch = np.abs(arc - self.mapping.lengths) / self.mapping.lengths
        if np.any(mismatch > tolerance):
            t = int(np.argmax(mismatch))
            raise ValueError(
                f"e0: the reference centreline of element {t} is {arc[t]:.6g} long but the "
                f"mesh gives the element length {self.mapping.lengths[t]:.6g} (relative "
                f"mismatch {mismatch[t]:.3g} > geometry_tolerance {tolerance:g}): the mesh "
                "coordinate must be the arc length between the points")
        self.mapping.DF(nodal_quadrature(self.section, self.scalar_element.nodal_rule)[0])

    def _check_rule(self, n_axial, n_section):
        """Refuse a quadrature rule that leaves zero- or negative-energy modes (checked on element 0).

        An element at e0 has exactly d (d + 1) / 2 zero modes, its rigid-body
        motions (6 in 3D, 3 in the plane). A negative mode arises where a
        term of negative modulus (the torsion correction, c < 1) sees a
        slope that the full rule does not (n_section = 1).
        """
        rigid = self.dim * (self.dim + 1) // 2
        modes = inertia(self.assembler.element_tangent(self._e0, 0))
        extra = modes.zero + modes.negative - rigid
        if extra > 0:
            minimum = self.scalar_element.minimum_rule
            raise ValueError(
                f"n_axial, n_section: expected a rule that integrates the element stiffness "
                f"to full rank, got n_axial={n_axial}, n_section={n_section}, which leaves "
                f"{extra} zero- or negative-energy mode(s) per element besides the {rigid} rigid-body "
                f"motions; the {type(self.scalar_element).__name__} needs n_axial >= "
                f"{minimum[0]} and n_section >= {minimum[1]}")

    @property
    def mass_density(self):
        """rho: the section rule integrates over the section."""
        return self.material.rho

    def _mass_quadrature(self):
        return mass_quadrature(self.section)

    def _line_quadrature(self):
        """Axial Gauss points at the section centre with unit section weight (exact for S)."""
        return tensor_rule(axial_gauss(4), (np.zeros((self.dim - 1, 1)), np.ones(1)))

    def _local_point(self, xi, section_point=None):
        """(xi, section coordinates): the centre, or ``section_point`` checked by the section."""
        if section_point is None:
            return np.vstack([[xi], np.zeros((self.dim - 1, 1))])
        return np.vstack([[xi], np.reshape(self.section.section_point(section_point), (-1, 1))])

    def form_terms(self):
        """(law, vector basis, fixed keywords: frame and thermal strain) of each elastic term.

        The stock form assembly of the terms
        (:func:`~ancf_fem.model.assembly.reference.assemble_elastic_forms`), the
        reference of the compiled kernels; the bases are built on first use.
        """
        return [(law, basis, {"frame": frame,
                              **({} if theta is None else {"thermal_strain": theta})})
                for (law, basis, frame), theta in zip(self.terms, self._thermal_strains)]

    def assemble_forms(self, e, previous=None):
        """Internal force and tangent of ``terms`` by scikit-fem's stock assembly (reference path).

        With ``previous`` (e_n): the discrete gradient f(e_n, e) and its
        tangent, as :meth:`discrete_gradient_force_and_tangent`.
        """
        e = self._coordinates(e)
        previous = None if previous is None else self._coordinates(previous, "previous")
        return assemble_elastic_forms(self.form_terms(), e, previous)




def _locking_factor(nu, dim):
    """Small-strain tip deflection of the plain law over that of the beam theory.

    3D: (1 + nu)(1 - 2 nu) / (1 - nu) (docs/benchmarks.rst sec. 4); plane stress: 1 - nu^2.
    """
    return (1 + nu) * (1 - 2 * nu) / (1 - nu) if dim == 3 else 1 - nu**2
