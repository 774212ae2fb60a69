"""The pinched hemisphere with an 18-degree hole: the thin plate 3433 and the plate 3443.

The scene (MacNeal and Harder 1985): a hemisphere of radius R = 10, t = 0.04,
E = 6.825e7, nu = 0.3, with a hole of 18 deg about the pole, loaded at the
equator by two pairs of opposite radial point loads of magnitude 2,
alternately outward and inward 90 deg apart; the equator and the hole's
edge are free. The quantity is the radial deflection under a load; the
reference :data:`REFERENCE` = 0.094 is MacNeal and Harder's rounded value
(later converged solutions are a little lower), and the measured Richardson
limit of each element is compared with it (``series``).

The surface is :func:`~ancf_fem.model.surfaces.sphere`:
r = R (cos beta cos lambda, cos beta sin lambda, sin beta), x1 = R lambda,
x2 = R beta, r_x1 = cos beta (-sin lambda, cos lambda, 0), r_x2 = (-sin beta
cos lambda, -sin beta sin lambda, cos beta), r_x3 = r / R. The model is a
quadrant (:func:`quadrant`): lambda in [0, pi / 2], beta in [0, 72 deg], on
n x n elements of the parameter rectangle [0, R pi / 2] x [0, R 2 pi / 5].

**Loads on the quadrant.** Each load point lies on one symmetry plane, so
the quadrant carries half of it, F = 1 (:data:`FORCE`): outward (+x) at
(lambda, beta) = (0, 0), the point (R, 0, 0), and inward (-y) at
(pi / 2, 0), the point (0, R, 0). The reported ``deflection`` is the
outward radial displacement at the first (along its load, positive);
by the mirror symmetry about the plane x = y (lambda -> pi / 2 - lambda,
the loads reversed) the outward radial displacement at the second is its
negative (:func:`radial_deflections`).

**Symmetry planes in ANCF coordinates.** A symmetric deformation of a mirror
plane with unit normal m, P = I - 2 m m^T, satisfies r(x1*, x2) = P r(x1, x2)
with x1* the mirrored parameter: lambda -> -lambda about lambda = 0, where
the plane is y = 0 (m = e_y), and lambda -> pi - lambda about lambda = pi / 2,
where it is x = 0 (m = e_x). On the plane (x1* = x1) this gives m . r = 0;
its derivative along the plane's parameter x2 gives m . r_x2 = 0; its
derivative across, d x1* / d x1 = -1, gives -r_x1 = P r_x1, so r_x1 is along
m (the reference r_x1, cos beta (0, 1, 0) at lambda = 0 and cos beta
(-1, 0, 0) at pi / 2, is normal to the plane; only its length is free); the
3443's r_x3 maps to P r_x3, so m . r_x3 = 0. Every fixed component is zero
in the reference, and fixed there (:meth:`~ancf_fem.model.system.system.System.fix`):

* lambda = 0, the plane y = 0 (:data:`PLANE_Y`): y of r, r_x2 (and r_x3);
  x, z of r_x1;
* lambda = pi / 2, the plane x = 0 (:data:`PLANE_X`): x of r, r_x2 (and
  r_x3); y, z of r_x1.

Both planes contain the z axis, so the one rigid motion they leave is the
translation along z (a rotation about z moves the plane y = 0, one about x
or y breaks a plane's symmetry). The loads have no z resultant, so pinning
z of r at one node (:data:`PIN`, by default the hole's edge at lambda = 0)
removes it with a zero reaction and changes no horizontal displacement:
the test moves the pin to the equator and finds the same deflection.

The solve is linear: the loads are scaled by
:data:`~ancf_fem.studies.cylinder_shells.LOAD_SCALE` and the displacements
scaled back.
"""

import time

import numpy as np
from skfem import MeshQuad

from ..model.material import Material
from ..model.surfaces import sphere
from ..model.system.system import System
from ..solvers.static import solve_static
from ..validation import positive_int
from .cylinder_shells import LOAD_SCALE, support_dofs
from .surface_bodies import surface_body

RADIUS = 10.0
THICKNESS = 0.04
MATERIAL = Material(E=6.825e7, nu=0.3, rho=1.0)
HOLE = np.radians(18.0)
#: MacNeal and Harder's (1985) rounded radial deflection under a load (module docstring).
REFERENCE = 0.094
#: The load on the quadrant: half of the load 2 at a point of a symmetry plane.
FORCE = 1.0
MESHES = (4, 8, 16, 32)

#: Supports, each ((nodal vector, components), ...) on one edge (module docstring).
PLANE_Y = (("r", "y"), ("r_x2", "y"), ("r_x1", "xz"), ("r_x3", "y"))
PLANE_X = (("r", "x"), ("r_x2", "x"), ("r_x1", "yz"), ("r_x3", "x"))
SUPPORTS = {(0, "low"): PLANE_Y, (0, "high"): PLANE_X}
#: The default node, in parameters (x1, x2), whose z of r is pinned: the hole's edge at lambda = 0.
PIN = (0.0, RADIUS * (np.pi / 2 - HOLE))
#: The load points (x1, x2) and their outward radial unit vectors.
OUTWARD_POINT, OUTWARD = (0.0, 0.0), np.array([1.0, 0.0, 0.0])
INWARD_POINT, INWARD_RADIAL = (RADIUS * np.pi / 2, 0.0), np.array([0.0, 1.0, 0.0])


def quadrant(n_elements, element="3433", pin=PIN, **options):
    """(system, body): the quadrant on n x n elements, its symmetry planes and the z pin at ``pin``
    (``options`` the body's: :func:`~ancf_fem.studies.surface_bodies.surface_body`)."""
    n = positive_int("n_elements", n_elements)
    mesh = MeshQuad.init_tensor(np.linspace(0.0, RADIUS * np.pi / 2, n + 1),
                                np.linspace(0.0, RADIUS * (np.pi / 2 - HOLE), n + 1))
    body = surface_body(element, mesh, sphere(mesh, RADIUS), THICKNESS, MATERIAL, **options)
    p = body.mesh.p
    at = np.flatnonzero(np.hypot(p[0] - pin[0], p[1] - pin[1]) <= 1e-9 * RADIUS)
    if at.size != 1:
        raise ValueError(f"pin: expected a mesh node (x1, x2), got {pin!r}")
    system = System()
    system.add(body)
    system.fix(body, np.union1d(support_dofs(body, SUPPORTS), [body.node_size * int(at[0]) + 2]))
    return system, body


def _solve(n_elements, element, pin, options):
    """(body, (outward, inward)): the body and the outward radial displacements (linear) at the
    outward and the inward load point."""
    system, body = quadrant(n_elements, element, pin, **options)
    system.add_load(LOAD_SCALE * (body.point_force(OUTWARD_POINT, FORCE * OUTWARD)
                                  - body.point_force(INWARD_POINT, FORCE * INWARD_RADIAL)), body)
    result = solve_static(system).body(body)
    return body, tuple(float(radial @ (result.position(point) - body.position(body.e0, point))
                             / LOAD_SCALE)
                       for point, radial in ((OUTWARD_POINT, OUTWARD),
                                             (INWARD_POINT, INWARD_RADIAL)))


def radial_deflections(n_elements, element="3433", pin=PIN, **options):
    """(outward, inward): the outward radial displacements (linear) at the outward load point
    (+x at (0, 0)) and at the inward one (-y at (R pi / 2, 0)); by symmetry inward = -outward."""
    return _solve(n_elements, element, pin, options)[1]


def solve_hemisphere(n_elements, element="3433", **options):
    """The radial deflection under the outward load: a dict with ``element``, ``mesh``,
    ``n_dofs``, ``deflection``, ``reference``, ``error`` (deflection / 0.094 - 1), ``seconds``
    (as :func:`~ancf_fem.studies.cylinder_shells.solve_roof`'s; for ``series``)."""
    start = time.perf_counter()
    body, (deflection, _) = _solve(n_elements, element, PIN, options)
    return {"element": element, "mesh": [int(n_elements)] * 2, "n_dofs": int(body.n_dofs),
            "deflection": deflection, "reference": REFERENCE,
            "error": deflection / REFERENCE - 1, "seconds": time.perf_counter() - start}
