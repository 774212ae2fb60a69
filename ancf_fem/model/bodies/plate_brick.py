"""The fully parameterized plate 3443 and brick 3843 as bodies: the continuum strain on the generic kernel.

Both carry the position and the three gradients at each node
(:mod:`ancf_fem.elements.incomplete_cubic`), so their strain is the
Green-Lagrange strain of F = J J0^-1 (Shabana (2023), sec. 6.4) as for the
fully parameterized beams, and the same compiled continuum kernels evaluate
it from the scalar element alone (the element extents a, b (and c) scale
the gradient functions: ``size_powers``). The mesh lives in parameter space
(a :class:`skfem.MeshQuad` of the plate's (x1, x2), a :class:`skfem.MeshHex`
of the brick's (x1, x2, x3)) with axis-aligned elements, whose vertices are
put in the element's corner order (:func:`~ancf_fem.mapping.ordered_mesh`);
the geometry is that of e0 alone (Shabana (2023), sec. 5.9): a flat plate
and a curved shell differ only in their nodal vectors.

The law is plain St. Venant-Kirchhoff on a tensor Gauss rule. The defaults
integrate the elastic forms of an undistorted element exactly (degree 12
in each in-plane coordinate, 7 points; the plate's thickness, degree 4, 3
points), the rule of the Chrono unit-test matrices that the tests match;
the mass rule is exact for every geometry given by the element's functions
(degree 6 per direction, 4 points; the plate's thickness, degree 2, 2
points). Locking relief, surface loads and the other loads of the issue
list are not part of these bodies yet.
"""

import numpy as np
from skfem import ElementVector, MeshHex, MeshQuad

from ... import forms
from ...elements import ElementBrickANCF3843, ElementPlateANCF3443
from ...mapping import MappingANCF, ordered_mesh
from ...validation import instance, positive, positive_int, vector
from ..assembly.continuum import ContinuumAssembler
from ..material import Material
from .fully_parameterized import FullyParameterizedBody


def gauss_rule(n, low=0.0, high=1.0):
    """Gauss-Legendre points (n,) and weights (n,) on [low, high]."""
    x, w = np.polynomial.legendre.leggauss(positive_int("n", n))
    return 0.5 * (high - low) * x + 0.5 * (high + low), 0.5 * (high - low) * w


def product_rule(*rules):
    """Tensor product of one-dimensional rules (points (n_k,), weights (n_k,)): (points (k, N), weights (N,))."""
    points = np.meshgrid(*[x for x, _ in rules], indexing="ij")
    weights = np.prod(np.meshgrid(*[w for _, w in rules], indexing="ij"), axis=0)
    return np.array([x.ravel() for x in points]), weights.ravel()


class IncompleteCubicBody(FullyParameterizedBody):
    """Base of :class:`Plate` and :class:`Brick` (module docstring); not used on its own.

    A subclass gives ``element_class``, ``mesh_class``,
    :meth:`_rule` (the tensor Gauss rule of n points per parameter
    direction, and of ``n_thickness`` through a plate) and
    :meth:`_local_point`.
    """

    element_class = None
    mesh_class = None
    nodal_vectors = ("r", "r_x1", "r_x2", "r_x3")
    #: Gauss points per direction of the mass rule (exact: degree 6 per direction) and through
    #: a plate's thickness (degree 2).
    MASS_POINTS = (4, 2)

    def _build(self, mesh, e0, material, n_points, n_thickness):
        instance("mesh", mesh, self.mesh_class, f"a skfem.{self.mesh_class.__name__} in "
                 "parameter space")
        instance("material", material, Material, "an ancf_fem.Material")
        element = self.element_class()
        self._setup(ordered_mesh(mesh, element), e0, ElementVector(element, dim=3), element,
                    material)
        self.mapping = MappingANCF(self.mesh, element, self._e0, self.dofs)
        self.law = forms.st_venant_kirchhoff(material.E, material.nu)
        #: (law, quadrature (X, W)) of the elastic term
        self.rules = [(self.law, self._rule(positive_int("n_points", n_points),
                                            positive_int("n_thickness", n_thickness)))]
        self.temperature_change = 0.0
        self.assembler = ContinuumAssembler(
            self.dofs.element_dofs, self.dofs.N, self.mapping.nodal, self.mapping.lengths,
            [(law, rule, element) for law, rule in self.rules])

    @property
    def mass_density(self):
        """rho: the rules integrate over the volume."""
        return self.material.rho

    def _mass_quadrature(self):
        return self._rule(*self.MASS_POINTS)

    def _line_quadrature(self):
        raise TypeError(f"line_load: a {type(self).__name__} has no centreline (edge loads are "
                        "not part of it yet); apply point_force or volume_load")

    def locate(self, point):
        """Element index and local coordinates (k,) in [0, 1] of the parameter point ``point`` (k,).

        A point within round-off (8 eps of the mesh extent) of an element is taken as in it.
        """
        p = self.mesh.p
        x = vector("point", point, p.shape[0])
        low = p[:, self.mesh.t[0]]  # the elements' smallest corners (an ordered mesh)
        sizes = self.mapping.lengths.T
        slack = 8 * np.finfo(float).eps * np.abs(p).max()
        inside = np.all((low - slack <= x[:, None]) & (x[:, None] <= low + sizes + slack), axis=0)
        if not inside.any():
            bounds = ", ".join(f"[{a:g}, {b:g}]" for a, b in zip(p.min(axis=1), p.max(axis=1)))
            raise ValueError(f"point: expected a parameter point in the mesh ({bounds}), got "
                             f"{x.tolist()}")
        t = int(np.flatnonzero(inside)[0])
        return t, np.clip((x - low[:, t]) / sizes[:, t], 0.0, 1.0)


class Plate(IncompleteCubicBody):
    """A fully parameterized ANCF plate of 3443 elements on a parameter-space ``MeshQuad``.

    ``e0`` the reference nodal vectors [r, r_x1, r_x2, r_x3] (48 per element,
    shared nodes once; r_x3 the unit normal of a mid-surface parameterized by
    arc lengths), ``thickness`` h (x3 in [-h/2, h/2]), ``n_points`` Gauss
    points per in-plane direction and ``n_thickness`` through the thickness
    (module docstring: the defaults are exact for undistorted elements).
    Points are (x1, x2) in parameter space and optionally x3.
    """

    element_class = ElementPlateANCF3443
    mesh_class = MeshQuad

    def __init__(self, mesh, e0, thickness, material, n_points=7, n_thickness=3):
        self.thickness = positive("thickness", thickness)
        self._build(mesh, e0, material, n_points, n_thickness)

    def _rule(self, n, n_thickness):
        """In-plane Gauss n x n on [0, 1]^2 times Gauss through the thickness (physical x3)."""
        line = gauss_rule(n)
        across = gauss_rule(n_thickness, -self.thickness / 2, self.thickness / 2)
        return product_rule(line, line, across)

    def _local_point(self, xi, x3=0.0):
        """(xi1, xi2, x3): the mid-surface, or the thickness coordinate ``x3``."""
        return np.vstack([np.reshape(xi, (2, 1)), [[float(x3)]]])


class Brick(IncompleteCubicBody):
    """A fully parameterized ANCF solid of 3843 elements on a parameter-space ``MeshHex``.

    ``e0`` the reference nodal vectors [r, r_x1, r_x2, r_x3] (96 per
    element, shared nodes once), ``n_points`` Gauss points per direction
    (module docstring). Points are (x1, x2, x3) in parameter space.
    """

    element_class = ElementBrickANCF3843
    mesh_class = MeshHex

    def __init__(self, mesh, e0, material, n_points=7):
        self._build(mesh, e0, material, n_points, 1)

    def _rule(self, n, _):
        """Gauss n x n x n on [0, 1]^3 (no thickness rule)."""
        line = gauss_rule(n)
        return product_rule(line, line, line)

    def _local_point(self, xi):
        return np.reshape(xi, (3, 1))
