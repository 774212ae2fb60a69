"""The Scordelis-Lo roof: the thin plate 3433 and the plate 3443 as shells, a mesh series.

A cylindrical roof of radius R = 25, length L = 50 and half-angle 40 deg,
thickness t = 0.25, E = 4.32e8, nu = 0, under its dead weight of 90 per
unit mid-surface area, supported at its curved ends by rigid diaphragms
and free along its straight edges. The reference is the vertical
deflection of the midpoint of a free edge, 0.3024 (linear thin-shell
theory; MacNeal and Harder 1985, the value the issue gives).

The model is the quarter x1 in [0, L/2] (x1 = 0 the diaphragm, x1 = L/2 the
roof's middle), x2 in [0, R 40 deg] (x2 = 0 the crown, x2 = R 40 deg the free
edge), on :func:`~ancf_fem.model.surfaces.cylinder`: r = (x1, R sin phi,
R (1 - cos phi)), phi = x2 / R, the axis above the crown at z = R, so the
roof's "down" is +z (towards the axis) and the weight is +z. The supports in
ANCF coordinates (each fixes the components at their reference values):

* diaphragm x1 = 0 (rigid in its plane y-z): y, z of r and of r_x2 (the
  edge stays in place in its plane); with the 3443 also y, z of r_x3 (the
  hard diaphragm of the whole end face, as the plate benchmarks' support);
* symmetry x1 = L/2 (the plane x = L/2): x of r and r_x2 (no displacement
  across the plane), y, z of r_x1 (the slope across it vanishes); the 3443
  also x of r_x3;
* symmetry at the crown x2 = 0 (the plane y = 0): y of r and r_x1, x, z of
  r_x2 (the slope across it); the 3443 also y of r_x3.

The load 90 per area is scaled by :data:`LOAD_SCALE` so that the solve is
linear (rotations of 1e-5: the nonlinear terms are 1e-5 relative), and the
deflection scaled back. The dead load is ``volume_load`` of 90 / t along z:
over the thickness h int (90 / h) dx3 = 90 per mid-surface area (the
3443's det J0 is linear in x3, whose part integrates to zero).
"""

import time

import numpy as np
from skfem import MeshQuad

from ..model.bodies.plate_brick import Plate
from ..model.bodies.thin_plate import ThinPlate, thin_plate_coordinates
from ..model.material import Material
from ..model.surfaces import cylinder
from ..model.system.system import System
from ..solvers.static import solve_static
from ..validation import positive_int
from .harness import Reference, observed_orders
from .plate_strip import edge_nodes

RADIUS, LENGTH, HALF_ANGLE, THICKNESS = 25.0, 50.0, np.radians(40.0), 0.25
MATERIAL = Material(E=4.32e8, nu=0.0, rho=1.0)
WEIGHT = 90.0  # per unit mid-surface area
REFERENCE = 0.3024
LOAD_SCALE = 1e-4
MESHES = (2, 4, 8, 16)
#: The elements of the series: their bodies.
ELEMENTS = ("3433", "3443")

#: Supports as {edge: ((nodal vector, components), ...)}; an edge is (axis, "low"|"high").
SUPPORTS = {(0, "low"): (("r", "yz"), ("r_x2", "yz"), ("r_x3", "yz")),
            (0, "high"): (("r", "x"), ("r_x2", "x"), ("r_x1", "yz"), ("r_x3", "x")),
            (1, "low"): (("r", "y"), ("r_x1", "y"), ("r_x2", "xz"), ("r_x3", "y"))}


def roof(n_elements, element="3433"):
    """(system, body) of the quarter roof on n x n elements of ``element`` (module docstring)."""
    n = positive_int("n_elements", n_elements)
    if element not in ELEMENTS:
        raise ValueError(f"element: expected one of {ELEMENTS}, got {element!r}")
    mesh = MeshQuad.init_tensor(np.linspace(0.0, LENGTH / 2, n + 1),
                                np.linspace(0.0, RADIUS * HALF_ANGLE, n + 1))
    e0 = cylinder(mesh, RADIUS)
    body = (ThinPlate(mesh, thin_plate_coordinates(e0), THICKNESS, MATERIAL) if element == "3433"
            else Plate(mesh, e0, THICKNESS, MATERIAL))
    system = System()
    system.add(body)
    system.fix(body, support_dofs(body))
    return system, body


def support_dofs(body):
    """The sorted coordinates of ``body`` that :data:`SUPPORTS` fix (those of its nodal vectors)."""
    extents = body.mesh.p.max(axis=1)
    fixed = []
    for (axis, side), held in SUPPORTS.items():
        offsets = [body.dim * body.nodal_vectors.index(vector) + "xyz".index(c)
                   for vector, components in held if vector in body.nodal_vectors
                   for c in components]
        fixed += [body.node_size * int(node) + np.array(offsets)
                  for node in edge_nodes(body, axis, extents[axis] if side == "high" else 0.0)]
    return np.unique(np.concatenate(fixed))


def solve_roof(n_elements, element="3433"):
    """The deflection of the free edge's midpoint: a dict with ``element``, ``mesh``,
    ``n_dofs``, ``deflection`` (along +z, towards the axis: the roof's down), ``error``
    (deflection / 0.3024 - 1) and ``seconds`` (build and solve)."""
    start = time.perf_counter()
    system, body = roof(n_elements, element)
    system.add_load(body.volume_load((0.0, 0.0, LOAD_SCALE * WEIGHT / THICKNESS)), body)
    result = solve_static(system)
    point = (LENGTH / 2, RADIUS * HALF_ANGLE)
    deflection = (result.body(body).position(point)[2] - body.position(body.e0, point)[2])
    deflection /= LOAD_SCALE
    return {"element": element, "mesh": [int(n_elements)] * 2, "n_dofs": int(body.n_dofs),
            "deflection": float(deflection), "error": float(deflection / REFERENCE - 1),
            "seconds": time.perf_counter() - start}


def roof_series(meshes=MESHES, element="3433"):
    """Rows of :func:`solve_roof` over ``meshes`` and a summary: (rows, summary).

    Each row gets the observed ``order`` of |error| and, with three meshes
    or more, ``error_to_limit`` (deflection / limit - 1) and its
    ``order_to_limit`` against the Richardson limit of the three finest
    (:meth:`~ancf_fem.studies.harness.Reference.richardson`): the element's
    own converged deflection, whose distance to 0.3024 is the model's. The
    summary has the ``limit``, the fitted ``limit_order`` and the
    ``model_difference`` limit / 0.3024 - 1 (None below three meshes).
    """
    rows = [solve_roof(n, element) for n in meshes]
    h = 1.0 / np.array(meshes, dtype=float)
    for row, order in zip(rows, observed_orders([abs(row["error"]) for row in rows], h)):
        row["order"] = float(order)
    fit = (Reference.richardson([row["deflection"] for row in rows[-3:]], h[-3:])
           if len(rows) >= 3 else None)
    limit = None if fit is None else float(fit.value)
    if limit is not None:
        errors = [row["deflection"] / limit - 1 for row in rows]
        for row, error, order in zip(rows, errors, observed_orders(np.abs(errors), h)):
            row.update(error_to_limit=float(error), order_to_limit=float(order))
    summary = {"element": element, "summary": "limit", "reference": REFERENCE, "limit": limit,
               "limit_order": None if fit is None else float(fit.order),
               "model_difference": None if limit is None else limit / REFERENCE - 1}
    return rows, summary
