"""A scikit-fem Lagrange solid as a body: nodal positions as coordinates, the same forms.

The coordinates of ``ElementVector(ElementHex2())`` (or any vector Lagrange
element) on a 3D mesh are absolute nodal positions, like the position
coordinates of ANCF elements; the elastic forms of :mod:`ancf_fem.forms` and
the structured fast path assemble on it unchanged.
"""

import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementHex2, ElementVector, MeshHex, asm

from .. import forms
from ..validation import instance, positive_int, vector3
from .assembly import StructuredAssembler
from .material import Material
from .thermal import temperature_at


#: The laws of a solid by name.
LAWS = ("svk", "neo-hookean")


class SolidBody:
    """A hyperelastic solid on a scikit-fem mesh (default ``ElementVector(ElementHex2())``).

    ``law``: ``"svk"`` (St. Venant-Kirchhoff, default) or ``"neo-hookean"``
    (:class:`~ancf_fem.forms.materials.NeoHookean`). ``intorder`` is the
    quadrature order of scikit-fem's default rule (4 is exact for the Hex2
    mass matrix on parallelepipeds). The reference coordinates are the nodal
    positions of the mesh.
    """

    def __init__(self, mesh, material, element=None, intorder=4, law="svk"):
        instance("mesh", mesh, MeshHex, "a skfem.MeshHex")
        self.material = instance("material", material, Material, "an ancf_fem.Material")
        if law not in LAWS:
            raise ValueError(f"law: expected one of {LAWS}, got {law!r}")
        self.mesh = mesh
        self.basis = Basis(mesh, element or ElementVector(ElementHex2()),
                           intorder=positive_int("intorder", intorder))
        self._e0 = self.basis.project(lambda x: x)  # exact: X is in the Lagrange space
        self._e0.flags.writeable = False
        self.law = (forms.st_venant_kirchhoff(material.E, material.nu) if law == "svk"
                    else forms.NeoHookean(material.E, material.nu))
        self.assembler = StructuredAssembler([(self.law, self.basis, None)])
        self.thermal_strain = None
        self.temperature_change = 0.0
        self._mass = None

    def set_temperature_change(self, change):
        """Heat the solid by dT: the law takes E - alpha_T dT I (:func:`ancf_fem.forms.mechanical_strain`).

        ``change`` as in :func:`~ancf_fem.model.thermal.temperature_at`; the
        field theta = alpha_T dT at the quadrature points is ``thermal_strain``
        (the keyword of the forms).
        """
        self.temperature_change = change
        self.thermal_strain = self.material.thermal_expansion * temperature_at(change, self.basis)
        self.assembler.terms[0].thermal = self.thermal_strain[..., None, None]

    @property
    def n_dofs(self):
        return self.basis.N

    @property
    def e0(self):
        """Reference nodal positions (read-only)."""
        return self._e0

    def mass_matrix(self):
        """Constant mass matrix int rho u . v dV (CSR)."""
        if self._mass is None:
            self._mass = sp.csr_matrix(asm(forms.mass(self.material.rho), self.basis))
        return self._mass

    def gravity(self, g):
        """Generalized gravity force int rho g . v dV."""
        return asm(forms.gravity(self.material.rho, vector3("g", g)), self.basis)

    def internal_force(self, e):
        """Internal force (structured fast path)."""
        return self.assembler.internal_force(np.asarray(e, dtype=float))

    def internal_force_and_tangent(self, e):
        """Internal force and tangent (structured fast path)."""
        return self.assembler.internal_force_and_tangent(np.asarray(e, dtype=float))

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Energy-conserving force f(e_n, e) and its tangent d f / d e (structured fast path)."""
        return self.assembler.discrete_gradient_force_and_tangent(
            np.asarray(previous, dtype=float), np.asarray(e, dtype=float))

    def strain_energy(self, e):
        """Elastic strain energy (fast path; :func:`forms.strain_energy` is the reference)."""
        return self.assembler.strain_energy(np.asarray(e, dtype=float))

    def point_rows(self, node):
        """Rows (3, N) that pick the position of mesh vertex ``node`` from e."""
        n = self.mesh.p.shape[1]
        node = int(node)
        if not 0 <= node < n:
            raise ValueError(f"node: expected a vertex index in [0, {n - 1}], got {node}")
        dofs = self.basis.nodal_dofs[:, node]
        return sp.csr_matrix((np.ones(3), (np.arange(3), dofs)), shape=(3, self.n_dofs))
