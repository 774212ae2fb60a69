"""The shell 3423 as a body: assumed natural strains on a bilinear mid-surface and director.

The shell is a :class:`~ancf_fem.model.bodies.plate_brick.Plate` whose
elements carry r and r_x3 only (:class:`~ancf_fem.elements.ElementShellANCF3423`):
24 coordinates per element against the 3443's 48. Plain continuum strains
of its bilinear field lock in transverse shear, in the thickness strain and
in in-plane bending (measured in ``docs/howto/shells.md``); its strains are
the assumed natural strains of :mod:`ancf_fem.forms.assumed_strain` (the
transverse shears tied to the edge midpoints, the thickness strain to the
corners) and its four enhanced membrane strains, condensed element by
element, in the frame of the reference, with the Poisson-thickness split of
the plate (``elasticity="ecm"``, default) or plain St. Venant-Kirchhoff
(``"svk"``). The laws are linear in the strain, so the condensation is
exact in one step and the discrete gradient of the energy-conserving scheme
is exact.
Loads on the mid-surface and edges are those of the plates
(:mod:`ancf_fem.model.loads.surface_loads`).

The default rule, 2 x 2 in the plane and 3 through the thickness, integrates
the linear stiffness of an undistorted flat element exactly (its assumed
strains are linear along each direction: degree 2) and the quadratic terms
of large strains (degree 4 in x3); the mass rule is the plates'.
"""

from dataclasses import replace

import numpy as np

from ... import forms
from ...elements import ElementShellANCF3423
from ...forms import assumed_strain
from ...validation import flag, positive
from ..assembly.shell import ShellAssembler
from .plate_brick import ELASTICITY, Plate, gauss_rule, product_rule


#: The strains of a shell: the assumed natural strains, or the plain continuum strain.
TYING = {"assumed": assumed_strain.shell_tying, "plain": assumed_strain.pointwise_tying}


class Shell(Plate):
    """An ANCF shell of 3423 elements on a parameter-space ``MeshQuad`` (module docstring).

    ``e0`` the reference nodal vectors [r, r_x3] (24 per element, shared
    nodes once; r_x3 a unit director, typically the mid-surface's normal:
    :func:`shell_coordinates` takes them from the plates' builders),
    ``thickness`` h (x3 in [-h/2, h/2]), ``material``, ``elasticity``
    ``"ecm"`` (default) or ``"svk"`` (the :class:`Plate`'s), ``n_points``
    Gauss points per in-plane direction and ``n_thickness`` through the
    thickness (module docstring), ``director_tolerance`` the allowed
    deviation of |r_x3| from 1 at the nodes, ``strains`` ``"assumed"``
    (default: the assumed natural strains) or ``"plain"`` (the continuum
    strain at every point, which locks: for comparisons), ``enhanced`` the
    enhanced membrane strains (default True; False leaves the in-plane
    bending locking of the bilinear membrane); :attr:`thickness_strain` says
    which thickness strain that is. Points are
    (x1, x2) in parameter space and optionally x3.
    """

    element_class = ElementShellANCF3423
    nodal_vectors = ElementShellANCF3423.nodal_vectors

    def __init__(self, mesh, e0, thickness, material, elasticity="ecm", n_points=2,
                 n_thickness=3, director_tolerance=1e-6, strains="assumed", enhanced=True):
        self.thickness = positive("thickness", thickness)
        if elasticity not in ELASTICITY:
            raise ValueError(f"elasticity: expected one of {ELASTICITY}, got {elasticity!r}")
        if strains not in TYING:
            raise ValueError(f"strains: expected one of {tuple(TYING)}, got {strains!r}")
        self.elasticity, self.strains = elasticity, strains
        #: the four enhanced membrane strains (condensed per element) are on
        self.enhanced = flag("enhanced", enhanced)
        #: "assumed" (from the corners) or "gauss" (at every point), as the Plate's attribute
        self.thickness_strain = "assumed" if strains == "assumed" else "gauss"
        self._build(mesh, e0, material, n_points, n_thickness,
                    positive("director_tolerance", director_tolerance))

    def _elastic_terms(self, n_points, n_thickness):
        """St. Venant-Kirchhoff in the reference frame on the full rule (``"svk"``), or the
        split of :func:`~ancf_fem.forms.plate_enhanced_continuum` (``"ecm"``): its full part on
        the full rule, its Poisson-thickness coupling on the mid-surface points (weight h)."""
        full_rule = self._rule(n_points, n_thickness)
        if self.elasticity == "svk":
            return [(forms.st_venant_kirchhoff(self.material.E, self.material.nu, local=True),
                     full_rule)]
        full, mid = forms.plate_enhanced_continuum(self.material.E, self.material.nu)
        line = gauss_rule(n_points)
        self.centre_terms = (1,)  # the mid term acts with the mid-surface strain
        return [(full, full_rule),
                (mid, product_rule(line, line, (np.zeros(1), np.array([self.thickness]))))]

    def _assembler(self):
        """The compiled kernels of the assumed (and enhanced) strains of :attr:`rules`."""
        terms = []
        for law, (X, W) in self.rules:
            DF = np.moveaxis(self.mapping.DF(X), (0, 1), (2, 3))
            Q = np.moveaxis(self.mapping.frame(X), (0, 1), (2, 3))
            term = assumed_strain.quadratic_strain_term(law.voigt, self.scalar_element, (X, W),
                                                        DF, Q, TYING[self.strains])
            if self.enhanced:
                term = replace(term, G=assumed_strain.membrane_enhancement(
                    X, DF, *self._centre_frames()))
            terms.append(term)
        return ShellAssembler(self.dofs.element_dofs, self.dofs.N, self.mapping.nodal,
                              assumed_strain.merged(terms))

    def _centre_frames(self):
        """(DF, Q) (t, 3, 3) at the elements' centres (xi = 1/2, x3 = 0)."""
        centre = np.array([[0.5], [0.5], [0.0]])
        return (self.mapping.DF(centre)[..., 0].transpose(2, 0, 1),
                self.mapping.frame(centre)[..., 0].transpose(2, 0, 1))

    def assemble_forms(self, e):
        """Internal force and tangent by the numpy definition of the assumed strains."""
        _, f, K = self.assembler.reference_forces(self._coordinates(e))
        return f, K

    def _check_reference_geometry(self, tolerance):
        """|r_x3| = 1 at every node (to ``tolerance``), and J0 regular and right-handed wherever
        the body evaluates it (:meth:`~IncompleteCubicBody._check_jacobian`).

        With a unit director the thickness coordinate x3 is the distance
        from the mid-surface along it. The director need not be normal to
        the bilinear mid-surface (the chords of a curved reference are not
        normal to its exact normals).
        """
        length = np.linalg.norm(self._e0.reshape(-1, 2, 3)[:, 1], axis=1)
        if not np.all(np.abs(length - 1.0) <= tolerance):  # NaN-safe
            k = int(np.flatnonzero(~(np.abs(length - 1.0) <= tolerance))[0])
            raise ValueError(f"e0: expected a unit director r_x3 at every node, got |r_x3| = "
                             f"{length[k]:.6g} at node {k} (director_tolerance {tolerance:g})")
        self._check_jacobian()


def shell_coordinates(e0):
    """The shell's e0 [r, r_x3] per node from a 3443's [r, r_x1, r_x2, r_x3]
    (:func:`~ancf_fem.model.geometry.flat_coordinates`, :mod:`ancf_fem.model.surfaces`)."""
    e0 = np.asarray(e0, dtype=float)
    if e0.ndim != 1 or e0.size % 12:
        raise ValueError(f"e0: expected the 3443 coordinates, 12 per node, got shape {e0.shape}")
    return e0.reshape(-1, 4, 3)[:, ::3].ravel()
