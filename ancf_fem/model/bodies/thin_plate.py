"""The gradient-deficient thin plate 3433 as a body: Kirchhoff-Love strains of eq. 14.

The plate is its mid-surface r(x1, x2) = S(x1, x2) e over a parameter-space
``MeshQuad`` of axis-aligned rectangles (:class:`~ancf_fem.elements.ElementPlateANCF3433`,
nodal r, r_x1, r_x2). Its J_def = [r_x1, r_x2, n] (Shabana (2023), eq. 14)
has no gradient across the thickness, so only plate theory applies: the
strain energy is the membrane and bending energy of
:mod:`ancf_fem.forms.thin_plate` (the metric and the curvature of the
mid-surface against the reference's), integrated over the reference area.
The mesh's parameters need not be arc lengths: the forms measure the
strains in an orthonormal frame of the reference tangent plane, and the
mass per parameter area is rho h |R_x1 x R_x2|.

Force, tangent and energy come from :class:`~ancf_fem.model.assembly.thin_plate.ThinPlateAssembler`
(the compiled kernels of :mod:`ancf_fem.kernels.thin_plate`), which
reproduces the stock assembly of the forms (:meth:`ThinPlate.assemble_forms`). The energy is not a quadratic
function of a quadratic strain (the unit normal), so the plate has no exact
discrete gradient: the energy-conserving scheme refuses it.
"""

import functools

import numpy as np
from skfem import BilinearForm, ElementVector, MeshQuad, asm

from ... import forms
from ...forms import thin_plate as plate_forms
from ...elements import ElementPlateANCF3433
from ...mapping import ordered_mesh
from ...validation import instance, positive, positive_int
from ..assembly.reference import FormAssembler
from ..assembly.thin_plate import ThinPlateAssembler
from ..material import Material
from .ancf_body import ANCFBody
from .plate_brick import gauss_rule, locate_in_box_mesh, product_rule

#: Why the thin plate has no discrete gradient (the energy-conserving scheme's error message).
NO_DISCRETE_GRADIENT = ("and the thin plate's has none (its curvature measures the unit normal "
                        "r_x1 x r_x2 / |r_x1 x r_x2|, not a polynomial of e)")
#: Gauss points per direction of the elastic and mass rules: exact for the linear stiffness and
#: the mass of an undistorted flat element (degree 6 per direction).
N_POINTS = 4


class ThinPlate(ANCFBody):
    """A thin plate of :class:`~ancf_fem.elements.ElementPlateANCF3433` elements (module docstring).

    ``mesh`` a ``skfem.MeshQuad`` of axis-aligned rectangles in parameter
    space (reordered to the element's corner order), ``e0`` the reference
    nodal vectors [r, r_x1, r_x2] (36 per element; :func:`thin_plate_coordinates`
    takes them from the plates' builders), ``thickness`` h, ``material`` (E, nu,
    rho), ``n_points`` Gauss points per direction (default
    :data:`N_POINTS`). Points are (x1, x2) in parameter space.
    """

    nodal_vectors = ("r", "r_x1", "r_x2")

    def __init__(self, mesh, e0, thickness, material, n_points=N_POINTS):
        instance("mesh", mesh, MeshQuad, "a skfem.MeshQuad in parameter space")
        instance("material", material, Material, "an ancf_fem.Material")
        self.thickness = positive("thickness", thickness)
        element = ElementPlateANCF3433()
        self._setup(ordered_mesh(mesh, element), e0, ElementVector(element, dim=3), element,
                    material)
        self._check_normals()
        line = gauss_rule(positive_int("n_points", n_points))
        self.rule = product_rule(line, line)
        basis = self._basis(self.rule)
        E, nu, h = material.E, material.nu, self.thickness
        self.temperature_change = 0.0
        #: The stock assembly of the forms: the definition (:meth:`assemble_forms`).
        self.form_assembler = FormAssembler(
            [(basis, {"force": forms.thin_plate_force(h, E, nu),
                      "tangent": forms.thin_plate_tangent(h, E, nu),
                      "energy": forms.thin_plate_energy(h, E, nu)},
              {"reference": basis.interpolate(self._e0)})], NO_DISCRETE_GRADIENT)
        self.assembler = ThinPlateAssembler(basis, self._e0, h, E, nu, NO_DISCRETE_GRADIENT)

    def assemble_forms(self, e):
        """Internal force and tangent by scikit-fem's stock form assembly (the definition)."""
        return self.form_assembler.internal_force_and_tangent(self._coordinates(e))

    def _check_normals(self):
        """r_x1 x r_x2 != 0 at every node: a regular reference surface."""
        J = self._e0.reshape(-1, 3, 3)
        area = np.linalg.norm(np.cross(J[:, 1], J[:, 2]), axis=1)
        scale = np.linalg.norm(J[:, 1], axis=1) * np.linalg.norm(J[:, 2], axis=1)
        if not np.all(area > 1e-12 * scale):  # NaN-safe
            k = int(np.flatnonzero(~(area > 1e-12 * scale))[0])
            raise ValueError(f"e0: expected independent r_x1, r_x2 at every node (the tangents of "
                             f"the mid-surface), they are parallel or zero at node {k}")

    @property
    def mass_density(self):
        """rho h per reference area (the mass rule weighs it by |R_x1 x R_x2|)."""
        return self.material.rho * self.thickness

    @functools.cached_property
    def _scalar_mass(self):
        """int rho h s_i s_j dA0, dA0 = |R_x1 x R_x2| dx1 dx2 (the parameter area dx)."""
        basis = self._basis(self._mass_quadrature())
        field = basis.interpolate(self._e0)
        area = plate_forms.area_ratio(plate_forms.surface_jet(field.grad, field.hess))
        scalar = self._basis(self._mass_quadrature(), self.scalar_element)
        return asm(_weighted_mass, scalar, density=self.mass_density * area).tocsr()

    def _mass_quadrature(self):
        return self.rule

    def _line_quadrature(self):
        raise TypeError(f"line_load: a {type(self).__name__} has no centreline; apply point_force, "
                        "volume_load or an edge load")

    def element_extents(self, elements=None):
        """The sides (t, 2) of the parameter elements ``elements`` (all for None)."""
        return self.scalar_element.element_sizes(self.mapping, elements)

    def mid_surface_functions(self, X, elements):
        """N (t, n, q) and the derivatives dN (t, 2, n, q) with respect to (x1, x2) of the scalar
        functions at the local points X (2, q) of ``elements`` (the loads of
        :mod:`ancf_fem.model.loads.surface_loads`)."""
        extents = self.element_extents(elements)
        element = self.scalar_element
        values, gradients, _ = zip(*(element.parameter_basis(i, X, extents)
                                     for i in range(element.n_shape_functions)))
        return np.stack(values, axis=1), np.moveaxis(np.stack(gradients, axis=2), 0, 1)

    def moment(self, node, moment, kind="dead"):
        """A moment at ``node`` (a vector) as a ``state_load``, through J_def = [r_x1 r_x2 n]
        (Shabana (2023), eqs. 14, 19): :func:`~ancf_fem.model.loads.surface_loads.node_moment`."""
        from ..loads.surface_loads import node_moment  # on use: the loads module imports this one
        return node_moment(self, node, moment, kind)

    def locate(self, point):
        """Element index and local coordinates (2,) in [0, 1] of the parameter point ``point``."""
        return locate_in_box_mesh(self.mesh, self.element_extents(), point)

    def _local_point(self, xi):
        return np.reshape(xi, (2, 1))


def thin_plate_coordinates(e0):
    """The thin plate's e0 [r, r_x1, r_x2] per node from a 3443's [r, r_x1, r_x2, r_x3]
    (:func:`~ancf_fem.model.geometry.flat_coordinates`, :mod:`ancf_fem.model.surfaces`)."""
    e0 = np.asarray(e0, dtype=float)
    if e0.ndim != 1 or e0.size % 12:
        raise ValueError(f"e0: expected the 3443 coordinates, 12 per node, got shape {e0.shape}")
    return e0.reshape(-1, 4, 3)[:, :3].ravel()


@BilinearForm
def _weighted_mass(u, v, w):
    return w["density"] * u * v
