"""Strains and stresses at material points: what a user looks at instead of coordinates.

:func:`material_point` returns, at a point of a body in the state e,

- ``strain``: the Green-Lagrange strain E = (F^T F - I)/2 (d x d, F the
  deformation gradient at the point; Shabana (2023), sec. 6.4),
- ``stress``: the second Piola-Kirchhoff stress S of the body's law at the
  mechanical strain E - alpha_T dT I,
- ``cauchy``: sigma = F S F^T / det F,
- ``von_mises``: sqrt(3 J2) of the deviator of sigma (in plane stress with
  sigma_33 = 0: sqrt(s11^2 - s11 s22 + s22^2 + 3 s12^2)).

A fully parameterized beam (3243, 3333, 2232) evaluates each of its terms'
laws at the point, except the ECM centre term, which acts with the strain
of the section centre at the same axial coordinate (the stress whose work
the element integrates; the nodal transverse rule and the torsion terms
are laws at the point as well). A solid is evaluated at a reference
position X. A cable (Euler-Bernoulli) has a uniaxial state: the fibre at
the section offset y has the axial strain eps - y kappa in the plane (y
along the normal, the tangent turned by +90 degrees; kappa the signed
curvature change) and eps - y . (k x t) in 3D (y a vector normal to the
tangent t, k = kappa - |kappa_0| kappa / |kappa| the change of the curvature
vector that the bending energy measures, zero under a rigid rotation:
:func:`ancf_fem.forms.cable.bending_change`), eps the cable's axial
measure less the thermal strain, and the stress E times it (shear and
section strains are not part of the model).

The evaluation is vectorized: :class:`BeamPoints`, :class:`SolidPoints` and
:class:`CablePoints` hold the same local points in many elements, with the
scikit-fem bases there built once, and evaluate them all at once at any
state; the drawings of :mod:`ancf_fem.model.output.vtu` use them, and
:func:`material_point` is their use at one point. A state with det F <= 0 (|r'| = 0 for a cable) at
an evaluated point is refused as the forces refuse it.
"""

import numpy as np
from skfem import CellBasis

from ...errors import InadmissibleStateError
from ...forms.cable import axial_strain, bending_change, curvature
from ...validation import index_array, real, vector, vector3
from ...forms.elasticity import mechanical_strain
from ...mapping import nodal_vectors
from ..bodies.cable import Cable
from ..bodies.fully_parameterized import FullyParameterizedBody
from ..bodies.solid import SolidBody
from ..loads.thermal import temperature_at

#: The fields of a fully parameterized beam or a solid (tensors d x d, von Mises a scalar).
TENSOR_FIELDS = ("strain", "stress", "cauchy", "von_mises")
#: The fields of a cable's fibre (scalars).
FIBRE_FIELDS = ("axial_strain", "stress", "von_mises")


def field_names(body):
    """The names of the fields that :func:`material_point` gives for ``body``."""
    if isinstance(body, Cable):
        return FIBRE_FIELDS
    if isinstance(body, (FullyParameterizedBody, SolidBody)):
        return TENSOR_FIELDS
    raise TypeError(f"body: expected a Beam, PlanarBeam, Plate, Brick, Cable or SolidBody, got "
                    f"{type(body).__name__}")


def von_mises(sigma):
    """sqrt(3 J2) of a stress (d, d, ...): 3D, or plane stress (d = 2, sigma_33 = 0)."""
    sigma = np.asarray(sigma, dtype=float)
    if sigma.shape[0] == 2:
        s11, s22, s12 = sigma[0, 0], sigma[1, 1], sigma[0, 1]
        return np.sqrt(s11**2 - s11 * s22 + s22**2 + 3 * s12**2)
    trace = np.trace(sigma, axis1=0, axis2=1)
    deviator = sigma - trace / 3 * np.eye(3).reshape((3, 3) + (1,) * (sigma.ndim - 2))
    return np.sqrt(1.5 * np.einsum('ij...,ij...->...', deviator, deviator))


def cauchy_stress(F, S):
    """sigma = F S F^T / det F for F, S (d, d, ...)."""
    F = np.asarray(F, dtype=float)
    det = np.linalg.det(np.moveaxis(F, (0, 1), (-2, -1)))
    return np.einsum('ia...,ab...,jb...->ij...', F, S, F) / det


def _tensors(F, S):
    """The tensor fields (:data:`TENSOR_FIELDS`) of F and S (d, d, ...)."""
    sigma = cauchy_stress(F, S)
    identity = np.eye(F.shape[0]).reshape(F.shape[:2] + (1,) * (F.ndim - 2))
    return {"strain": 0.5 * (np.einsum('ki...,kj...->ij...', F, F) - identity),
            "stress": S, "cauchy": sigma, "von_mises": von_mises(sigma)}


def _refuse_where(admissible, message):
    """Raise InadmissibleStateError(message(t, q)) at the first (element, point) where
    ``admissible`` (n_elements, n_points) is False (NaN compares False, so it is refused too)."""
    bad = np.argwhere(~admissible)
    if bad.size:
        raise InadmissibleStateError(message(*bad[0]))


def _refuse_inverted(F, location):
    """Raise unless det F > 0 at every point of F (d, d, n_elements, n_points): the forces' rule."""
    det = np.linalg.det(np.moveaxis(F, (0, 1), (-2, -1)))
    _refuse_where(det > 0, lambda t, q: (
        f"e: not an admissible state: det F = {det[t, q]:.3g} <= 0 at {location(t, q)} (the "
        "material is inverted or collapsed there)"))


def _numbers(values):
    """``values`` as a list of floats with 6 significant digits, for messages."""
    return [float(f"{v:.6g}") for v in np.ravel(values)]


def _line_location(body, element, xi, section=()):
    """``"s = 0.5, section point [x2, x3]"``: a line body's point given by local coordinates."""
    start, end = body.mesh.p[0, body.mesh.t[:, element]]
    place = f"s = {start + xi * (end - start):.6g}"
    return place + (f", section point {_numbers(section)}" if len(section) else "")


def _elements(body, elements):
    """``elements`` as checked element indices of ``body``'s mesh (all of them if None)."""
    n_elements = body.mesh.t.shape[1]
    return np.arange(n_elements) if elements is None else index_array("elements", elements,
                                                                      n_elements)


def _gradient_table(basis):
    """The material gradients of a scalar basis' functions at its points: (n_functions, d,
    n_elements, n_points)."""
    return np.array([phi[0].grad for phi in basis.basis])


def _deformation_gradient(nodal, table):
    """F = sum_i x_i (x) grad s_i of the nodal vectors x_i (n_elements, n_functions, d) and the
    gradient table of :func:`_gradient_table`: (d, d, n_elements, n_points)."""
    return np.einsum('tia,ibtq->abtq', nodal, table)


def _thermal_strain(body, basis):
    """theta = alpha_T dT at the points of ``basis`` (the body's current temperature change)."""
    return body.material.thermal_expansion * temperature_at(body.temperature_change, basis)


class BeamPoints:
    """Local points of a fully parameterized beam, where its strain and stresses are evaluated.

    ``X``: local points (dim, n), rows (xi, x2, x3) (planar (xi, x2)), the
    same in each of ``elements`` (indices, default all); a plate's
    (xi1, xi2, x3), a brick's xi. Built once: the scalar basis at X and at
    the section centres (xi, 0, 0) (a plate's mid-surface), their gradient
    tables and beam frames, so that :meth:`fields` at a state costs the
    interpolation and the laws only.
    """

    def __init__(self, body, X, elements=None):
        self.body, self.X = body, np.asarray(X, dtype=float)
        self.elements = _elements(body, elements)
        self.point = self._point_set(self.X)
        k = body.mesh.p.shape[0]  # the parameter rows: a beam's xi, a plate's (xi1, xi2)
        centre = np.vstack([self.X[:k], np.zeros_like(self.X[k:])])
        self.centre = self._point_set(centre) if body.centre_terms else None

    def _point_set(self, X):
        """(scalar basis, gradient table, frame [t, n2, n3]) at the local points X."""
        basis = self.body._basis((X, np.ones(X.shape[1])), self.body.scalar_element,
                                 elements=self.elements)
        return basis, _gradient_table(basis), self.body.mapping.frame(X, tind=self.elements)

    def fields(self, e):
        """The :data:`TENSOR_FIELDS` at the state ``e``: tensors (d, d, n_elements, n), von
        Mises (n_elements, n).

        S = sum_k S_k(E_k, Q_k) over the body's elastic terms (``body.rules``):
        the ECM centre term (``body.centre_terms``) takes the mechanical strain
        E - alpha_T dT I and frame Q of the section centre, every other term
        those at the point.
        """
        body = self.body
        nodal = nodal_vectors(body._coordinates(e), body.dofs.element_dofs[:, self.elements],
                              body.scalar_element.n_shape_functions)
        F, at_point = self._strain(nodal, self.point)
        _refuse_inverted(F, lambda t, q: _line_location(body, self.elements[t], self.X[0, q],
                                                        self.X[1:, q]))
        at_centre = self._strain(nodal, self.centre)[1] if self.centre else None
        S = sum(law.stress(*(at_centre if k in body.centre_terms else at_point))
                for k, (law, _) in enumerate(body.rules))
        return _tensors(F, S)

    def _strain(self, nodal, point_set):
        """(F, (mechanical strain, frame)) at the points of ``point_set``."""
        basis, table, frame = point_set
        F = _deformation_gradient(nodal, table)
        return F, (mechanical_strain(F, _thermal_strain(self.body, basis)), frame)


class SolidPoints:
    """Local points of a :class:`~ancf_fem.model.bodies.solid.SolidBody`, where its strain and
    stresses are evaluated.

    ``X``: points (3, n) of the reference cell, the same in each of
    ``elements`` (indices, default all). Built once: the scalar basis at X
    and its gradient table.
    """

    def __init__(self, body, X, elements=None):
        self.body = body
        self.elements = _elements(body, elements)
        X = np.asarray(X, dtype=float)
        self.basis = CellBasis(body.mesh, body.element.elem, quadrature=(X, np.ones(X.shape[1])),
                               elements=self.elements)
        self.gradients = _gradient_table(self.basis)

    def fields(self, e):
        """The :data:`TENSOR_FIELDS` at the state ``e`` (the law at E - alpha_T dT I): tensors
        (3, 3, n_elements, n), von Mises (n_elements, n)."""
        body = self.body
        nodal = nodal_vectors(vector("e", e, body.n_dofs), body.dofs.element_dofs[:, self.elements],
                              len(self.gradients))
        F = _deformation_gradient(nodal, self.gradients)
        _refuse_inverted(F, lambda t, q: "X = " + str(_numbers(self.basis.mapping.F(
            self.basis.X[:, q, None], tind=self.elements[t:t + 1]))))
        theta = _thermal_strain(body, self.basis)
        return _tensors(F, body.law.stress(mechanical_strain(F, theta)))


class CablePoints:
    """Centreline points of a cable, where the axial strain and stress of its fibres are evaluated.

    ``xi``: local axial points (k,), the same in each of ``elements``
    (indices, default all). Built once: the vector basis at xi (r, r', r'')
    and the reference axial measure and curvature there.
    """

    def __init__(self, body, xi, elements=None):
        self.body, self.xi = body, np.asarray(xi, dtype=float)
        self.elements = _elements(body, elements)
        self.basis = body._basis((self.xi[None], np.ones(self.xi.size)), elements=self.elements)
        reference = self.basis.interpolate(body.e0)
        self.reference = (axial_strain(reference, body.axial),
                          curvature(reference, body.curvature))
        p, t = body.mesh.p[0], body.mesh.t[:, self.elements]
        self.lengths = (p[t[1]] - p[t[0]])[:, None]  # the element lengths, (n_elements, 1)

    def fields(self, e, offsets):
        """The :data:`FIBRE_FIELDS` at the state ``e`` of the fibres at ``offsets``, each
        (n_elements, k, c).

        ``offsets`` (m, n_elements, k, c): c fibres at each point, y as one
        row in the plane (along the normal) or as 3-vectors normal to the
        tangent in 3D. The fibre strain is eps - y . g with eps the axial
        measure less its reference value and the thermal strain, and
        g = kappa (the curvature change) in the plane, g = kappa x t in 3D
        (module docstring); stress = E (eps - y . g).
        """
        body = self.body
        field = self.basis.interpolate(body._coordinates(e))
        tangent = field.grad[:, 0]
        length = np.linalg.norm(tangent, axis=0)
        _refuse_where(length > 0, lambda t, q: (  # the kernels' rule (a cable collapsed to a point)
            f"e: not an admissible state: |r'| = {length[t, q]:.3g} at "
            f"{_line_location(body, self.elements[t], self.xi[q])} (the cable is collapsed to a "
            "point there)"))
        eps = (axial_strain(field, body.axial) - self.reference[0]
               - _thermal_strain(body, self.basis))
        kappa = bending_change(curvature(field, body.curvature), self.reference[1], self.lengths)
        g = kappa if body.dim == 2 else np.cross(kappa, tangent / length, axis=0)
        fibre = eps[..., None] - np.einsum('i...,i...c->...c', g, np.asarray(offsets, dtype=float))
        stress = body.material.E * fibre
        return {"axial_strain": fibre, "stress": stress, "von_mises": np.abs(stress)}


def _fibre_offset(body, offset=None):
    """A fibre offset as :meth:`CablePoints.fields` takes it, (m, 1, 1, 1): y in the plane, a
    3-vector in 3D; the centreline (zero) if None."""
    if body.dim == 2:
        return np.full((1, 1, 1, 1), 0.0 if offset is None else real("offset", offset))
    return (np.zeros(3) if offset is None else vector3("offset", offset)).reshape(3, 1, 1, 1)


def material_point(body, e, *where):
    """Strain and stresses at a material point of ``body`` in the state ``e`` (module docstring).

    ``where``: for a beam (``Beam``, ``PlanarBeam``) the axial coordinate s
    and optionally the section point ((x2, x3), or x2 in the plane); for a
    ``SolidBody`` the reference position X (3,); for a ``Cable`` s and
    optionally the fibre offset (y, or a 3-vector normal to the tangent in
    3D), where the result holds the fibre's ``axial_strain``, ``stress`` and
    ``von_mises`` = |stress| as floats. ``point_fields(body, *where)(e)``.
    """
    return point_fields(body, *where)(e)


def point_fields(body, *where):
    """The function e -> :func:`material_point` (body, e, *where), its bases built once (for
    many states of one point): one point of :class:`BeamPoints`, :class:`SolidPoints` or
    :class:`CablePoints`."""
    field_names(body)  # refuses a body without material fields
    if not where:
        raise TypeError("where: expected the point (s, and optionally the section point or "
                        "offset, for a beam or cable; X for a solid), got nothing")
    if isinstance(body, SolidBody):
        if len(where) != 1:
            raise TypeError(f"where: expected the reference position X of a solid, got "
                            f"{len(where)} values")
        element, local = body.locate(*where)
        points = SolidPoints(body, local, element)
        return lambda e: {name: value[..., 0, 0] for name, value in points.fields(e).items()}
    s, *local = where
    if len(local) > 1:
        raise TypeError(f"where: expected s and at most one section point or offset, got "
                        f"{len(where)} values")
    t, xi = body.locate(s)
    if isinstance(body, Cable):
        offset, points = _fibre_offset(body, *local), CablePoints(body, [xi], [t])
        return lambda e: {name: float(value[0, 0, 0])
                          for name, value in points.fields(e, offset).items()}
    points = BeamPoints(body, body._local_point(xi, *local), [t])
    return lambda e: {name: value[..., 0, 0] for name, value in points.fields(e).items()}
