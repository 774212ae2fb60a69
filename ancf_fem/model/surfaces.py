"""Builders of the reference nodal coordinates e0 of plates and shells (Shabana (2023), sec. 5.9, eq. 8).

A plate (:class:`~ancf_fem.model.bodies.plate_brick.Plate`) lives on a
parameter-space ``MeshQuad`` of (x1, x2); its geometry is e0 alone: at each
vertex the position r of the mid-surface r(x1, x2), its partial derivatives
r_x1 = dr/dx1, r_x2 = dr/dx2 (the exact tangents of the coordinate lines)
and the unit normal r_x3 = (r_x1 x r_x2) / |r_x1 x r_x2|, so that
J0 = [r_x1, r_x2, r_x3] is right-handed and the thickness coordinate x3 is
the distance from the mid-surface. A flat plate and a curved shell on the
same mesh differ only in these vectors (the flat one is
:func:`~ancf_fem.model.geometry.flat_coordinates`).

The parameters need not be arc lengths: the strain of the 3443 is that of
F = J J0^-1, whatever the parameterization (the stretches alpha_l of
Shabana (2023), eq. 8, are allowed). The element interpolates the surface
with the cubic Hermite data at its nodes, so its reference geometry is the
interpolant, not the exact surface: on the cylinder of radius R the
interpolated radius and the mid-surface area are off by O((h / R)^4)
(observed rates 3.9 to 4.0 in ``tests/test_surfaces.py``, as on the
sphere). The transverse gradient r_x3 of the 3443 is interpolated
bilinearly: it is the unit normal at the nodes only, and between two nodes
whose normals differ by the angle theta its length dips to cos(theta / 2),
so the thickness of a curved shell, hence its volume and mass, is short by
theta^2 / 12 on average: O(h^2) (observed 1.95 to 2.04; 1.3 % with 22.5
degrees per element).

:func:`surface_coordinates` takes any surface given by a function of the
parameters returning its points and its two tangents; :func:`cylinder` and
:func:`sphere` are two surfaces of revolution, :func:`hemisphere`
builds the mesh and e0 of a hemisphere with a polar hole.
"""

import numpy as np
from skfem import MeshQuad

from ..validation import instance, number_in, positive, positive_int
from .geometry import nodal_coordinates

#: Tangents whose cross product is below this fraction of the product of the largest tangent
#: lengths on the mesh are taken as singular: the level at which the reference Jacobian check
#: of :class:`~ancf_fem.mapping.MappingANCF` refuses det J0 relative to its columns.
SINGULAR = 1e-12


def _parameter_mesh(mesh):
    instance("mesh", mesh, MeshQuad, "a skfem.MeshQuad in the parameter space (x1, x2)")
    if mesh.p.shape[0] != 2:
        raise ValueError(f"mesh: expected two parameter coordinates (x1, x2), got "
                         f"{mesh.p.shape[0]}")
    return mesh


def _vertex(mesh, k):
    return f"vertex {k} (x1, x2) = ({mesh.p[0, k]:g}, {mesh.p[1, k]:g})"


def surface_coordinates(mesh, surface):
    """e0 of a plate whose mid-surface is the map (x1, x2) -> r of ``surface``.

    ``surface(x)`` takes the parameter points x (2, n) (the mesh vertices)
    and returns (r, r_x1, r_x2), each (3, n): the points of the surface and
    its partial derivatives with respect to x1 and x2. The normal is
    r_x3 = (r_x1 x r_x2) / |r_x1 x r_x2|. ValueError where the tangents are
    parallel or vanish (|r_x1 x r_x2| <= :data:`SINGULAR` max |r_x1| max
    |r_x2| over the vertices: the parameterization is singular there, det J0
    = 0).
    """
    mesh = _parameter_mesh(mesh)
    n = mesh.p.shape[1]
    values = surface(mesh.p.copy())
    arrays = [np.asarray(value, dtype=float) for value in values] if isinstance(
        values, (tuple, list)) else []
    if len(arrays) != 3 or any(a.shape != (3, n) or not np.all(np.isfinite(a)) for a in arrays):
        shapes = [np.shape(value) for value in values] if isinstance(values, (tuple, list)) \
            else type(values).__name__
        raise ValueError(f"surface: expected (r, r_x1, r_x2), three finite arrays of shape "
                         f"(3, {n}), got {shapes}")
    r, r_x1, r_x2 = arrays
    normal = np.cross(r_x1, r_x2, axis=0)
    area = np.linalg.norm(normal, axis=0)
    scale = np.linalg.norm(r_x1, axis=0).max() * np.linalg.norm(r_x2, axis=0).max()
    if not np.all(area > SINGULAR * scale):  # NaN-safe
        k = int(np.argmin(area))
        raise ValueError(f"surface: the tangents r_x1, r_x2 are parallel or vanish at "
                         f"{_vertex(mesh, k)} (|r_x1 x r_x2| = {area[k]:.3g}): the "
                         "parameterization is singular there and has no normal")
    J = np.stack([r_x1, r_x2, normal / area], axis=1)  # (3, 3, n): column j the vector r_xj
    return nodal_coordinates(mesh, lambda x: r, lambda x: J)


def cylinder(mesh, radius):
    """e0 of the flat plate (x1, x2, 0) rolled onto a cylinder of radius ``radius`` (a shell).

    x1 runs along the axis, x2 is the arc length around it (the angle
    phi = x2 / R): r = (x1, R sin phi, R (1 - cos phi)), about the axis
    parallel to x through (0, 0, R); r_x1 = (1, 0, 0), r_x2 = (0, cos phi,
    sin phi) are unit tangents and r_x3 = (0, -sin phi, cos phi) the normal,
    towards the axis (at x2 = 0 the plate touches the x-y plane with the
    flat plate's frame). A closed tube is x2 in [0, 2 pi R]: its nodes at
    x2 = 0 and 2 pi R coincide in space but are separate (a seam); tie each
    pair with :meth:`~ancf_fem.model.system.system.System.rigid_connection`
    (equal positions and gradients).
    """
    R = positive("radius", radius)

    def surface(x):
        phi = x[1] / R
        zero, one = np.zeros_like(phi), np.ones_like(phi)
        return (np.array([x[0], R * np.sin(phi), R * (1 - np.cos(phi))]),
                np.array([one, zero, zero]), np.array([zero, np.cos(phi), np.sin(phi)]))

    return surface_coordinates(mesh, surface)


def sphere(mesh, radius):
    """e0 of the sphere of radius ``radius`` about the origin in latitude and longitude.

    x1 = R lambda (the arc length along the equator, lambda the longitude),
    x2 = R beta (the arc length along a meridian from the equator, beta the
    latitude): r = R (cos beta cos lambda, cos beta sin lambda, sin beta).
    Both are arc lengths along a meridian, but x1 is not along a latitude
    circle, of radius R cos beta: r_x1 = cos beta (-sin lambda, cos lambda,
    0) has the length cos beta, r_x2 = (-sin beta cos lambda, -sin beta sin
    lambda, cos beta) is a unit vector, r_x3 = r / R the outward normal, so
    J0 has orthogonal columns of lengths (cos beta, 1, 1) and det J0 =
    cos beta. No parameters can be arc lengths along both families of
    orthogonal coordinate lines of a sphere: the metric would be dx1^2 +
    dx2^2, flat, whereas the sphere's Gaussian curvature is 1 / R^2 (Gauss's
    theorema egregium). The plate does not need them
    (:mod:`ancf_fem.model.bodies.plate_brick`).

    At a pole (|beta| = pi / 2) the latitude circle shrinks to a point:
    r_x1 = 0 and det J0 = 0, the whole edge x2 = +-pi R / 2 maps to one point
    and the element there is degenerate. So the mesh must keep off the poles
    (|x2| < pi R / 2 at every vertex: a polar hole), else ValueError. Near
    the hole the condition number of J0 grows as 1 / cos beta.
    """
    mesh = _parameter_mesh(mesh)
    R = positive("radius", radius)
    reach = np.abs(mesh.p[1]).max()
    if not reach < np.pi / 2 * R:
        k = int(np.argmax(np.abs(mesh.p[1])))
        raise ValueError(f"mesh: expected a sphere mesh off the poles, |x2| < pi R / 2 = "
                         f"{np.pi / 2 * R:g} (x2 = R latitude), got {_vertex(mesh, k)}: at a pole "
                         "r_x1 = 0 and det J0 = 0 (the latitude circle is a point); leave a "
                         "polar hole")

    def surface(x):
        lam, beta = x[0] / R, x[1] / R
        point = np.array([np.cos(beta) * np.cos(lam), np.cos(beta) * np.sin(lam), np.sin(beta)])
        along = np.cos(beta) * np.array([-np.sin(lam), np.cos(lam), np.zeros_like(lam)])
        meridian = np.array([-np.sin(beta) * np.cos(lam), -np.sin(beta) * np.sin(lam),
                             np.cos(beta)])
        return R * point, along, meridian

    return surface_coordinates(mesh, surface)


def hemisphere(radius, hole_angle, n_around, n_along):
    """Mesh and e0 of the upper hemisphere of radius ``radius`` with a polar hole (:func:`sphere`).

    The hole is the cap within ``hole_angle`` (radians, in (0, pi / 2)) of
    the north pole: x1 in [0, 2 pi R] around (``n_around`` elements, a seam
    at x1 = 0 and 2 pi R whose nodes are separate), x2 in [0, R (pi / 2 -
    hole_angle)] from the equator (``n_along`` elements). Returns
    ``(mesh, e0)``.
    """
    R = positive("radius", radius)
    hole = number_in("hole_angle", hole_angle, 0.0, np.pi / 2)
    if hole == np.pi / 2:
        raise ValueError(f"hole_angle: expected an angle in (0, pi / 2), got {hole_angle!r} "
                         "(no hemisphere left)")
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 2 * np.pi * R, positive_int("n_around",
                                                                             n_around) + 1),
                                np.linspace(0.0, R * (np.pi / 2 - hole),
                                            positive_int("n_along", n_along) + 1))
    return mesh, sphere(mesh, R)
