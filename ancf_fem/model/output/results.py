"""Strains and stresses at a material point: what a user looks at instead of coordinates.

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
tangent t, k the change of the curvature vector), eps the cable's axial
measure less the thermal strain, and the stress E times it (shear and
section strains are not part of the model).
"""

import numpy as np
from skfem import CellBasis

from ...errors import InadmissibleStateError
from ...forms.cable import axial_strain, curvature
from ...validation import vector, vector3
from ...forms.elasticity import mechanical_strain
from ..bodies.cable import Cable
from ..bodies.continuum_beam import ContinuumBeam
from ..bodies.solid import SolidBody
from ..loads.thermal import temperature_at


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


def _admissible(F, where):
    """Raise InadmissibleStateError unless det F > 0 at the point (the rule of the forces)."""
    det = float(np.linalg.det(np.asarray(F, dtype=float)[..., 0, 0]))
    if not det > 0:  # NaN-safe
        raise InadmissibleStateError(f"e: not an admissible state: det F = {det:.3g} <= 0 at "
                                     f"{where} (the material is inverted or collapsed there)")


def _results(F, S):
    sigma = cauchy_stress(F, S)
    return {"strain": 0.5 * (np.einsum('ki...,kj...->ij...', F, F)
                             - np.eye(F.shape[0]).reshape(F.shape[:2] + (1,) * (F.ndim - 2))),
            "stress": S, "cauchy": sigma, "von_mises": von_mises(sigma)}


def _squeeze(results):
    return {name: np.asarray(value)[..., 0, 0] for name, value in results.items()}


def _beam_point(body, e, s, section_point):
    e = body._coordinates(e)
    basis = body.point_basis(s, section_point)
    centre = body.point_basis(s)
    F = basis.interpolate(e).grad
    _admissible(F, f"s = {s!r}" + ("" if section_point is None else
                                   f", section point {section_point!r}"))
    frames = {"point": body.mapping.frame(basis.X, tind=basis.tind),
              "centre": body.mapping.frame(centre.X, tind=centre.tind)}
    gradients = {"point": F, "centre": centre.interpolate(e).grad}
    alpha = body.material.thermal_expansion
    theta = {name: alpha * temperature_at(body.temperature_change, b)
             for name, b in (("point", basis), ("centre", centre))}
    S = 0.0
    for k, (law, _) in enumerate(body.rules):
        where = "centre" if k in body.centre_terms else "point"
        E = mechanical_strain(gradients[where], theta[where])
        S = S + law.stress(E, frames[where])
    return _squeeze(_results(F, S))


def _solid_point(body, e, X):
    X = vector3("X", X).reshape(3, 1)
    try:
        element = body.mesh.element_finder()(*X)
    except ValueError:  # scikit-fem: "Point is outside of the mesh."
        raise ValueError(f"X: expected a reference position inside the body, got "
                         f"{X.ravel().tolist()}") from None
    local = body.mesh.mapping().invF(X[:, :, None], tind=element)[:, 0]
    basis = CellBasis(body.mesh, body.element, quadrature=(local, np.ones(1)), elements=element)
    F = basis.interpolate(vector("e", e, body.n_dofs)).grad
    _admissible(F, f"X = {X.ravel().tolist()}")
    theta = body.material.thermal_expansion * temperature_at(body.temperature_change, basis)
    return _squeeze(_results(F, body.law.stress(mechanical_strain(F, theta))))


def _cable_point(body, e, s, offset):
    """Axial strain and stress of the fibre at ``offset`` (a number y in the plane, a 3-vector in 3D)."""
    e = body._coordinates(e)
    basis = body.point_basis(s)
    field, reference = basis.interpolate(e), basis.interpolate(body.e0)
    tangent = np.linalg.norm(field.grad[:, 0, 0, 0])
    if not tangent > 0:  # NaN-safe; the kernels' rule (a cable collapsed to a point)
        raise InadmissibleStateError(f"e: not an admissible state: |r'| = {tangent:.3g} at "
                                     f"s = {s!r} (the cable is collapsed to a point there)")
    theta = body.material.thermal_expansion * temperature_at(body.temperature_change, basis)
    eps = (axial_strain(field, body.axial) - axial_strain(reference, body.axial) - theta)[0, 0]
    kappa = (curvature(field, body.curvature) - curvature(reference, body.curvature))[:, 0, 0]
    if body.dim == 2:
        fibre = eps - float(offset) * kappa[0]
    else:  # the offset y (normal to the tangent) shortens by y . (t x kappa) under bending
        t = field.grad[:, 0, 0, 0] / np.linalg.norm(field.grad[:, 0, 0, 0])
        fibre = eps - np.asarray(offset, dtype=float) @ np.cross(kappa, t)
    stress = body.material.E * fibre
    return {"axial_strain": float(fibre), "stress": float(stress), "von_mises": abs(stress)}


def material_point(body, e, *where):
    """Strain and stresses at a material point of ``body`` in the state ``e`` (module docstring).

    ``where``: for a beam (``Beam``, ``PlanarBeam``) the axial coordinate s
    and optionally the section point ((x2, x3), or x2 in the plane); for a
    ``SolidBody`` the reference position X (3,); for a ``Cable`` s and
    optionally the fibre offset (y, or a 3-vector normal to the tangent in
    3D), where the result holds the fibre's ``axial_strain``, ``stress`` and
    ``von_mises`` = |stress|.
    """
    if not where:
        raise TypeError("where: expected the point (s, and optionally the section point or "
                        "offset, for a beam or cable; X for a solid), got nothing")
    if isinstance(body, ContinuumBeam):
        s, *section = where
        return _beam_point(body, e, s, section[0] if section else None)
    if isinstance(body, SolidBody):
        return _solid_point(body, e, *where)
    if isinstance(body, Cable):
        s, *offset = where
        default = 0.0 if body.dim == 2 else np.zeros(3)
        return _cable_point(body, e, s, offset[0] if offset else default)
    raise TypeError(f"body: expected a Beam, PlanarBeam, Cable or SolidBody, got "
                    f"{type(body).__name__}")
