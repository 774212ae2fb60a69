"""Cylindrical shell benchmarks of the thin plate 3433 and the plate 3443: mesh series.

Both scenes are panels of :func:`~ancf_fem.model.surfaces.cylinder`:
r = (x1, R sin phi, R (1 - cos phi)), phi = x2 / R, the axis parallel to x
through z = R, so that +z at phi = 0 points towards the axis. A panel is
x1 in [0, L/2] (x1 = 0 a rigid diaphragm, x1 = L/2 the plane of symmetry
across the middle) and x2 in [0, R phi_1] (x2 = 0 the plane of symmetry
y = 0); its supports are written in ANCF coordinates, each fixing the
listed components at their reference values (:data:`DIAPHRAGM`,
:data:`MIDDLE`, :data:`CROWN`; the 3443's r_x3 entries apply to it alone):

* diaphragm x1 = 0 (rigid in its plane y-z): y, z of r and of r_x2 (the edge
  stays in place in its plane); the 3443 also y, z of r_x3 (the hard
  diaphragm of the whole end face, as in the plate benchmarks);
* symmetry x1 = L/2 (the plane x = L/2): x of r and r_x2 (no displacement
  across the plane), y, z of r_x1 (the slope across it vanishes); the 3443
  also x of r_x3;
* symmetry x2 = 0 (the plane y = 0): y of r and r_x1, x, z of r_x2; the 3443
  also y of r_x3.

**The Scordelis-Lo roof** (:func:`solve_roof`): R = 25, L = 50, half-angle
40 deg, t = 0.25, E = 4.32e8, nu = 0, its dead weight 90 per unit
mid-surface area, the straight edge x2 = R 40 deg free. The crown is at
phi = 0 with the axis above it, so the roof's "down" is +z. Reference: the
vertical deflection of the free edge's midpoint, 0.3024 (MacNeal and Harder
1985). The weight is ``volume_load`` of 90 / t along z: over the thickness
h int (90 / h) dx3 = 90 per mid-surface area (the 3443's det J0 is linear in
x3, whose part integrates to zero).

**The pinched cylinder** (:func:`solve_pinched`): R = 300, L = 600, t = 3,
E = 3e6, nu = 0.3, rigid diaphragms at both ends, pinched by two opposite
radial loads P = 1 at the middle (phi = 0 and pi). Reference: the radial
deflection under a load, 1.8248e-5 (linear thin-shell theory, the value the
issue gives). The octant phi in [0, pi/2] adds the symmetry plane z = R at
x2 = R pi / 2 (:data:`EQUATOR`: z of r and r_x1, x, y of r_x2; the 3443 also
z of r_x3) and carries P / 4 at (L/2, 0), along +z (towards the axis). A
point load has a logarithmic singularity in a shear-deformable shell (the
3443), so its meshes stay far coarser than t (the finest element, 300 / 32
= 9.4, is 3 t).

Both solves are linear: the loads are scaled by :data:`LOAD_SCALE`
(rotations of 1e-5 and less, nonlinear terms of that relative size) and the
deflections scaled back.
"""

import time

import numpy as np
from skfem import MeshQuad

from ..model.material import Material
from ..model.surfaces import cylinder
from ..model.system.system import System
from ..solvers.static import solve_static
from ..validation import positive_int
from .harness import Reference, observed_orders
from .plate_strip import edge_nodes
from .surface_bodies import surface_body

LOAD_SCALE = 1e-4
MESHES = (2, 4, 8, 16, 32)

#: Supports, each ((nodal vector, components), ...) on one edge of the panel (module docstring).
DIAPHRAGM = (("r", "yz"), ("r_x2", "yz"), ("r_x3", "yz"))
MIDDLE = (("r", "x"), ("r_x2", "x"), ("r_x1", "yz"), ("r_x3", "x"))
CROWN = (("r", "y"), ("r_x1", "y"), ("r_x2", "xz"), ("r_x3", "y"))
EQUATOR = (("r", "z"), ("r_x1", "z"), ("r_x2", "xy"), ("r_x3", "z"))

ROOF = {"radius": 25.0, "length": 50.0, "angle": np.radians(40.0), "thickness": 0.25,
        "material": Material(E=4.32e8, nu=0.0, rho=1.0), "reference": 0.3024,
        "supports": {(0, "low"): DIAPHRAGM, (0, "high"): MIDDLE, (1, "low"): CROWN}}
ROOF_WEIGHT = 90.0  # per unit mid-surface area
PINCHED = {"radius": 300.0, "length": 600.0, "angle": np.pi / 2, "thickness": 3.0,
           "material": Material(E=3e6, nu=0.3, rho=1.0), "reference": 1.8248e-5,
           "supports": {(0, "low"): DIAPHRAGM, (0, "high"): MIDDLE, (1, "low"): CROWN,
                        (1, "high"): EQUATOR}}
PINCH = 1.0


def panel(scene, n_elements, element="3433", **options):
    """(system, body): the panel of ``scene`` (:data:`ROOF`, :data:`PINCHED`) on n x n elements
    (``options`` those of the element's body:
    :func:`~ancf_fem.studies.surface_bodies.surface_body`)."""
    n = positive_int("n_elements", n_elements)
    R = scene["radius"]
    mesh = MeshQuad.init_tensor(np.linspace(0.0, scene["length"] / 2, n + 1),
                                np.linspace(0.0, R * scene["angle"], n + 1))
    body = surface_body(element, mesh, cylinder(mesh, R), scene["thickness"], scene["material"],
                        **options)
    system = System()
    system.add(body)
    system.fix(body, support_dofs(body, scene["supports"]))
    return system, body


def support_dofs(body, supports):
    """The sorted coordinates of ``body`` that ``supports`` fix (those of its nodal vectors).

    ``supports`` maps an edge (axis, "low" | "high"), the line x_axis = 0 or
    its largest value, to ((nodal vector, components), ...).
    """
    extents = body.mesh.p.max(axis=1)
    fixed = []
    for (axis, side), held in supports.items():
        offsets = [body.dim * body.nodal_vectors.index(vector) + "xyz".index(c)
                   for vector, components in held if vector in body.nodal_vectors
                   for c in components]
        fixed += [body.node_size * int(node) + np.array(offsets)
                  for node in edge_nodes(body, axis, extents[axis] if side == "high" else 0.0)]
    return np.unique(np.concatenate(fixed))


def _deflection(scene, n_elements, element, options, load, point):
    """The linear deflection along +z of the panel's ``point`` under ``load(body)``: a row."""
    start = time.perf_counter()
    system, body = panel(scene, n_elements, element, **options)
    system.add_load(LOAD_SCALE * load(body), body)
    result = solve_static(system)
    deflection = (result.body(body).position(point)[2]
                  - body.position(body.e0, point)[2]) / LOAD_SCALE
    return {"element": element, "mesh": [int(n_elements)] * 2, "n_dofs": int(body.n_dofs),
            "deflection": float(deflection), "reference": scene["reference"],
            "error": float(deflection / scene["reference"] - 1),
            "seconds": time.perf_counter() - start}


def solve_roof(n_elements, element="3433", **options):
    """The roof's free-edge midpoint deflection (+z, the roof's down): a dict with ``element``,
    ``mesh``, ``n_dofs``, ``deflection``, ``error`` (deflection / 0.3024 - 1), ``seconds``
    (``options`` the body's: :func:`~ancf_fem.studies.surface_bodies.surface_body`)."""
    h = ROOF["thickness"]
    return _deflection(ROOF, n_elements, element, options,
                       lambda body: body.volume_load((0.0, 0.0, ROOF_WEIGHT / h)),
                       (ROOF["length"] / 2, ROOF["radius"] * ROOF["angle"]))


def solve_pinched(n_elements, element="3433", **options):
    """The pinched cylinder's radial deflection under the load (+z, towards the axis): a dict as
    :func:`solve_roof`'s, the error against 1.8248e-5."""
    point = (PINCHED["length"] / 2, 0.0)
    return _deflection(PINCHED, n_elements, element, options,
                       lambda body: body.point_force(point, (0.0, 0.0, PINCH / 4)), point)


def series(solve, meshes=MESHES, element="3433", extrapolate=True, **options):
    """Rows of ``solve`` (:func:`solve_roof`, :func:`solve_pinched`) over ``meshes`` and a summary.

    Each row gets the observed ``order`` of |error| and, with three meshes
    or more and ``extrapolate``, ``error_to_limit`` (deflection / limit - 1) and its
    ``order_to_limit`` against the Richardson limit of the three finest
    (:meth:`~ancf_fem.studies.harness.Reference.richardson`): the element's
    own converged deflection, whose distance to the reference is the
    model's. The summary has the ``limit``, the fitted ``limit_order`` and
    the ``model_difference`` limit / reference - 1, or None for each and in
    ``no_limit`` the reason (not asked, fewer than three meshes, or the
    three finest not converging as C h^p: the extrapolation's message; a
    fit through coarse, pre-asymptotic meshes can also succeed with a
    meaningless order, so quick runs do not ask). ``options`` go to the body
    (:func:`~ancf_fem.studies.surface_bodies.surface_body`). Returns (rows, summary).
    """
    rows = [solve(n, element, **options) for n in meshes]
    h = 1.0 / np.array(meshes, dtype=float)
    for row, order in zip(rows, observed_orders([abs(row["error"]) for row in rows], h)):
        row["order"] = float(order)
    fit, unfit = None, ("not asked" if not extrapolate else
                        "fewer than three meshes" if len(rows) < 3 else None)
    if unfit is None:
        try:
            fit = Reference.richardson([row["deflection"] for row in rows[-3:]], h[-3:])
        except ValueError as error:  # the coarse meshes of a quick run: no asymptotic range yet
            unfit = str(error)
    limit = None if fit is None else float(fit.value)
    if limit is not None:
        errors = [row["deflection"] / limit - 1 for row in rows]
        for row, error, order in zip(rows, errors, observed_orders(np.abs(errors), h)):
            row.update(error_to_limit=float(error), order_to_limit=float(order))
    reference = rows[0]["reference"]
    summary = {"element": element, "summary": "limit", "reference": reference,
               "limit": limit, "limit_order": None if fit is None else float(fit.order),
               "model_difference": None if limit is None else limit / reference - 1,
               "no_limit": unfit}
    return rows, summary
