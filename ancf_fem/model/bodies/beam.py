"""A fully parameterized 3D ANCF beam model (3243 or 3333): mesh, reference geometry, section, material, forms."""

import numpy as np
from skfem import ElementVector, MeshLine1

from ... import forms
from .continuum_beam import ContinuumBeam, check_options
from ..system.rigid_modes import rigid_motion_modes, skew
from ...elements import ElementBeamANCF3243
from ...elements.beam_element import ElementBeamANCF
from ..material import Material
from ...quadrature import ELASTIC_POINTS, axial_gauss, tensor_rule
from ...validation import instance, positive, real

TORSION = ("auto", "saint-venant", "element")
_SECTION = ("area", "quadrature", "section_point")
_TORSION_SECTION = ("torsion_constant", "second_moments", "slope_rule")


class Beam(ContinuumBeam):
    """A beam of fully parameterized 3D elements: the 3243 (default) or the 3333.

    Parameters
    ----------
    mesh
        ``skfem.MeshLine1`` in parameter space: node coordinates are the
        reference arc length x1 (elements must not overlap).
    e0
        Reference nodal coordinates (see :mod:`ancf_fem.model.geometry`, whose
        builders take the ``element``): unit gradients at the element's points
        (r_x1, r_x2, r_x3 at the nodes of the 3243; r_x2, r_x3 at the nodes and
        middle nodes of the 3333), and a centreline whose arc length in each
        element matches the mesh (``geometry_tolerance``). The beam keeps a
        read-only copy.
    section
        Cross-section in centroidal principal coordinates (x2, x3) along r_x2
        and r_x3 of the reference state: a
        :class:`~ancf_fem.model.sections.rectangle.RectangularSection`,
        :class:`~ancf_fem.model.sections.circle.CircularSection`,
        :class:`~ancf_fem.model.sections.circle.HollowCircularSection`,
        :class:`~ancf_fem.model.sections.circle.EllipticalSection`,
        :class:`~ancf_fem.model.sections.polygon.PolygonSection` or
        :class:`~ancf_fem.model.sections.mesh_section.MeshSection`, or any
        object with ``area``, ``quadrature`` and ``section_point`` (every
        law), ``centre`` and ``shear_factors`` (the ECM law; the latter
        unless ``shear_factors`` is given) and ``torsion_constant``,
        ``second_moments`` and ``slope_rule`` (the Saint-Venant torsion).
    material
        :class:`~ancf_fem.model.material.Material`.
    elasticity
        ``"ecm"`` (default): the enhanced continuum split of
        :func:`ancf_fem.forms.enhanced_continuum`, free of Poisson locking;
        ``"svk"``: plain St. Venant-Kirchhoff on the full section quadrature,
        the textbook element, which locks in bending for nu > 0 (tip
        deflection x 0.743 at nu = 0.3); ``"neo-hookean"``: the compressible
        Neo-Hookean law (:class:`~ancf_fem.forms.NeoHookean`) on the full
        rule, with ``transverse="gauss"``; no locking remedy exists for it,
        so for nu > 0 it locks as plain SVK does and warns
        (:class:`~ancf_fem.errors.PoissonLockingWarning`).
    shear_factors
        Timoshenko factors (k2, k3) of the ECM shear terms; default the
        section's (:meth:`~ancf_fem.model.sections.rectangle.RectangularSection.shear_factors`,
        Cowper's 10 (1 + nu) / (12 + 11 nu) for a rectangle). Only with
        ``elasticity="ecm"``.
    transverse
        Integration of the transverse strains E22, E33, 2 E23 (beam frame):
        ``"nodal"`` (default) with the two-point Lobatto rule at the nodes,
        ``"gauss"`` with the full rule (the textbook element). The 3243
        interpolates r_x2, r_x3 linearly, so under a rotation by dtheta
        between two nodes they shrink by cos(dtheta/2) inside the element
        and these strains store spurious energy that locks large-deflection
        bending (1 % of the strain energy at 16 elements in the k = 3
        cantilever); at the nodes the interpolation is exact, so ``"nodal"``
        removes it. Only the D0 (full-section) part is split, the ECM centre
        term keeps its rule; with ``"svk"`` it needs nu = 0 (no coupling of
        E22, E33 to E11).
    n_axial, n_section
        Gauss points along the axis and per section direction of the elastic
        forms (default 5 x 3 x 3, exact on straight references). A rule that
        leaves zero- or negative-energy modes in an element besides its six rigid-body
        motions is refused (the 3243 needs at least 3 x 2 x 2, the 3333 2 x 2 x 2).
    geometry_tolerance
        Allowed relative mismatch between the arc length of the reference
        centreline in an element and the element's length in the mesh
        (default 1e-2; a quarter circle on one element is off by 7.7e-3).
    torsion
        ``"saint-venant"``: the energy of the cross slopes of the shear
        strains, which carry the twist, gets the factor J / (k3 I2 + k2 I3)
        with the section's Saint-Venant J
        (:func:`ancf_fem.forms.materials.torsion_correction`, two more terms
        of three points per axial point), so that a twist rate costs G J;
        bending and transverse shear do not change. Only with
        ``elasticity="ecm"`` and a section with ``torsion_constant``,
        ``second_moments`` and ``slope_rule``. ``"element"``: the element's
        own torsional stiffness G (k3 I2 + k2 I3), which lacks the relief by
        warping (with Cowper's factors at nu = 0.3 a 4:1 rectangle twists
        0.233 times the Saint-Venant T L / (G J), a square 0.993 times); the
        textbook element (the Chrono reference). ``"auto"`` (default):
        ``"saint-venant"`` where the law and the section support it,
        ``"element"`` otherwise; :attr:`torsion` says which was used.
    element
        The scalar element: :class:`~ancf_fem.elements.ElementBeamANCF3243`
        (default; cubic Hermite centreline, C1 slopes, 2 nodes) or
        :class:`~ancf_fem.elements.ElementBeamANCF3333` (quadratic, 3 nodes,
        slopes C0 between elements). With ``transverse="nodal"`` the
        transverse strains are integrated at the element's nodes
        (``element.nodal_rule``: two-point Lobatto for the 3243, the
        three-point rule at the 3333's three nodes).

    The section field of the elements is linear in (x2, x3): the section
    does not warp, and the shear resultant of the section acts at the
    centroid, the origin of (x2, x3). For a section whose shear centre is
    off the centroid (a channel, an angle, a semicircle:
    ``section.shear_centre`` of a polygon or mesh section) a transverse
    force F through the centroid therefore bends the model without
    twisting it, while the real beam twists by the torque
    (x_c - x_s) x F of the force about the shear centre x_s; a force
    through the shear centre twists the model by that torque and the real
    beam not at all. Add the torque explicitly where it matters (a channel
    of 16 elements under a tip force through the centroid: zero twist to
    round-off, tests/test_sections.py).

    Coordinates ``e`` are absolute nodal positions and gradients (``e0`` in
    the reference state). The compiled kernels (:meth:`internal_force_and_tangent`)
    reproduce the form assembly (:meth:`assemble_forms`); they raise
    :class:`~ancf_fem.errors.InadmissibleStateError` for a state with
    det F <= 0 at a quadrature point.
    """

    def __init__(self, mesh, e0, section, material, elasticity="ecm",
                 shear_factors=None, transverse="nodal", n_axial=ELASTIC_POINTS[0],
                 n_section=ELASTIC_POINTS[1], geometry_tolerance=1e-2, torsion="auto",
                 element=None):
        instance("mesh", mesh, MeshLine1, "a skfem.MeshLine1")
        scalar = ElementBeamANCF3243() if element is None else instance(
            "element", element, ElementBeamANCF,
            "a fully parameterized 3D beam element such as ElementBeamANCF3243()")
        needed = _SECTION + (("centre",) if elasticity == "ecm" else ()) + (
            ("shear_factors",) if elasticity == "ecm" and shear_factors is None else ())
        missing = [name for name in needed if not hasattr(section, name)]
        if missing:
            raise TypeError("section: expected a cross-section such as RectangularSection, "
                            f"got {type(section).__name__} without {', '.join(missing)}")
        instance("material", material, Material, "an ancf_fem.Material")
        check_options(elasticity, transverse, material, "shear_factors", shear_factors)
        #: the torsion variant used, "saint-venant" or "element" (``torsion="auto"`` resolved)
        self.torsion = _torsion(torsion, elasticity, section)
        self.section = section
        self.nodal_vectors = scalar.nodal_vectors
        self._setup(mesh, e0, ElementVector(scalar, dim=3), scalar, material)
        self._reference(geometry_tolerance)
        ecm, extra = None, []
        if elasticity == "ecm":
            E, nu = material.E, material.nu
            k2, k3 = (positive(f"shear_factors[{k}]", f) for k, f in enumerate(
                _pair("shear_factors",
                      section.shear_factors(nu) if shear_factors is None else shear_factors)))
            ecm = forms.enhanced_continuum(E, nu, k2, k3)
            if self.torsion == "saint-venant":
                corrections = forms.materials.torsion_correction(
                    E, nu, section.torsion_constant, section.second_moments, k2, k3)
                extra = [(law, tensor_rule(axial_gauss(n_axial), section.slope_rule(axis)))
                         for law, axis in zip(corrections, (2, 3))]
        self._elasticity(elasticity, transverse, n_axial, n_section, ecm, extra)

    def force_couple(self, s, force, section_point):
        """Generalized force of the couple F at ``section_point`` and -F at its mirror (Shabana (2023), eq. 15).

        At a node with section_point (0, x3) it is 2 x3 F on r_x3: a load on
        the section's transverse gradient, not a moment on the rotation
        (dead forces keep their direction while the section turns).
        """
        offset = np.asarray(self.section.section_point(section_point))
        return self.point_force(s, force, offset) - self.point_force(s, force, -offset)

    def face_load(self, s, traction, n_section=2):
        """Generalized force int_A S(s, x2, x3)^T t dA of a uniform traction t on the section at ``s``.

        Integrated with the section's ``n_section`` x ``n_section`` Gauss rule
        (sum_k w_k S(s, x_k)^T t), exact for section fields up to cubic in
        each coordinate; the fully parameterized elements are linear in
        (x2, x3): r = r(s) + x2 r_x2(s) + x3 r_x3(s). On a centred section
        (int x2 dA = int x3 dA = 0) it therefore equals the point force
        S(s, 0, 0)^T (t A) of the resultant at the centre: nothing acts on
        the gradients. t is force per unit reference area.
        """
        t = self._vector("traction", traction)
        points, weights = self.section.quadrature(n_section)
        return sum(w * self.point_force(s, t, x) for x, w in zip(points.T, weights))

    def rigid_body_modes(self, e=None):
        """The six infinitesimal rigid motions at the state ``e`` (default e0): (N, 6).

        Columns 0-2 translate along x, y, z (positions only); columns 3-5
        rotate about the x, y, z axes through the origin: every nodal vector
        v, position or gradient, changes by omega x v.
        """
        return rigid_motion_modes(self._e0 if e is None else self._coordinates(e),
                                  len(self.nodal_vectors))

    def describe_modes(self, modes):
        """Words for a set of zero-stiffness modes (N, k), orthonormal, e.g. from the solver.

        Splits their span into rigid-body motions (translations, rotations
        about an axis, located where the motion fixes a point) and modes that
        deform the beam (named by their largest coordinate).
        """
        modes = np.asarray(modes, dtype=float).reshape(self.n_dofs, -1)
        Q, T = np.linalg.qr(self.rigid_body_modes())
        U, cosines, Vt = np.linalg.svd(modes.T @ Q)
        n_rigid = int(np.count_nonzero(cosines > 1 - 1e-8))
        words = []
        if n_rigid:
            words.append(_rigid_motions(np.linalg.solve(T, Vt[:n_rigid].T)))
        for mode in (modes @ U[:, n_rigid:]).T:
            words.append(f"a mode that deforms the beam, largest at {self.dof_label(np.argmax(abs(mode)))}")
        return "; ".join(words)


def _torsion(torsion, elasticity, section):
    """The torsion variant of the ``torsion`` option (see :class:`Beam`), checked against the law and section."""
    if not isinstance(torsion, str) or torsion not in TORSION:
        hint = ("; None, the element's own stiffness before, is now named 'element'"
                if torsion is None else "")
        raise ValueError(f"torsion: expected one of {TORSION}, got {torsion!r}{hint}")
    supported = elasticity == "ecm" and all(hasattr(section, name) for name in _TORSION_SECTION)
    if torsion == "auto":
        return "saint-venant" if supported else "element"
    if torsion == "saint-venant" and elasticity != "ecm":
        raise ValueError(f"torsion: 'saint-venant' is only used with elasticity='ecm', got "
                         f"elasticity={elasticity!r}; pass torsion='element' or 'auto'")
    if torsion == "saint-venant" and not supported:
        raise TypeError("section: expected a cross-section with torsion_constant, "
                        "second_moments and slope_rule (such as RectangularSection, "
                        "CircularSection or PolygonSection) for "
                        f"torsion='saint-venant', got {type(section).__name__}")
    return torsion


def _pair(name, value):
    """``value`` as a pair of numbers (TypeError for a non-sequence, ValueError for another length)."""
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__"):
        raise TypeError(f"{name}: expected a pair of numbers (k2, k3), got {type(value).__name__}")
    if len(value) != 2:
        raise ValueError(f"{name}: expected a pair of numbers (k2, k3), got {len(value)} values")
    return tuple(real(f"{name}[{k}]", v) for k, v in enumerate(value))


def _vector_text(v):
    v = np.where(np.abs(v) < 5e-4, 0.0, v)
    return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"


def _rigid_motions(coefficients):
    """Words for rigid velocity fields u(x) = t + omega x x, columns [t; omega] (6, r)."""
    t, omega = coefficients[:3], coefficients[3:]
    U, sizes, Vt = np.linalg.svd(omega)
    n_rotations = int(np.count_nonzero(sizes > 1e-8 * max(1.0, np.abs(t).max())))
    translations = t @ Vt[n_rotations:].T  # fields with omega = 0
    words = []
    if translations.shape[1] == 3:
        words.append("translation in every direction")
    elif translations.shape[1]:
        directions = np.linalg.qr(translations)[0].T
        words.append("translation along " + " and ".join(_vector_text(d) for d in directions))
    if n_rotations:
        rotating = coefficients @ Vt[:n_rotations].T
        axes = [w / np.linalg.norm(w) for w in rotating[3:].T]
        text = ("rotation about every axis" if n_rotations == 3 else
                "rotation about the axis along " + " and ".join(_vector_text(a) for a in axes))
        if not translations.shape[1]:
            # All the rotations fix the points c with t + omega x c = 0: locate one.
            A = np.vstack([skew(w) for w in rotating[3:].T])
            c = np.linalg.lstsq(A, -rotating[:3].T.ravel(), rcond=None)[0]
            text += f" through {_vector_text(c)}"
        words.append(text)
    count = coefficients.shape[1]
    return f"{count} rigid-body motion{'s' if count > 1 else ''}: " + ", ".join(words)
