"""Locking of the 3443 on a curved reference: the quarter ring, a mesh series against the thin ring.

A strip of width b and thickness h bent to a quarter cylinder of radius R
(:func:`~ancf_fem.model.surfaces.cylinder`: x1 across the width, x2 the arc
length), clamped at the arc's start (every vector of the root nodes,
``System.clamp`` at each node) and loaded at its tip by a small dead force F
across the tip tangent (a line load F / b on the tip edge,
:func:`~ancf_fem.model.loads.surface_loads.edge_load`). The thin curved
beam's Castigliano solution is

    delta = pi F R^3 / (4 EI)     along F,     -F R^3 / (2 EI)     across it,

EI = E b h^3 / 12 at nu = 0 (the strip bends cylindrically); the membrane
and transverse-shear energies add O((h / R)^2) = 1e-4 at R / h = 100. The
force gives rotations of 1e-6, so the solve is linear to 1e-6.

The series measures the curvature-thickness locking of the bilinear director
(:meth:`~ancf_fem.model.bodies.plate_brick.Plate._elastic_terms`) and its
relief by the nodal thickness strain (``thickness_strain="nodes"``, the
default of the split law) against the Gauss rule (``"gauss"``).
"""

import time

import numpy as np
from skfem import MeshQuad

from ..model.bodies.plate_brick import Plate
from ..model.loads.surface_loads import edge_load
from ..model.material import Material
from ..model.surfaces import cylinder
from ..model.system.system import System
from ..solvers.static import solve_static
from ..validation import positive_int
from .harness import observed_orders

RADIUS, WIDTH, THICKNESS = 1.0, 0.1, 0.01  # R / h = 100
MATERIAL = Material(E=1.0e7, nu=0.0, rho=1.0)
EI = MATERIAL.E * WIDTH * THICKNESS**3 / 12
#: Tip force over EI / R^2: rotations of 1e-6 (a linear solve).
LOAD = 1e-6
MESHES = (2, 4, 8, 16, 32)


def _root_nodes(plate):
    return np.flatnonzero(plate.mesh.p[1] == 0.0)


def quarter_ring(n_elements, plate_class=Plate, **options):
    """The quarter ring of 1 x ``n_elements`` 3443's (module docstring); ``options`` the Plate's.

    ``plate_class`` is :class:`~ancf_fem.model.bodies.plate_brick.Plate` or a
    subclass (``benchmarks/bench_plate_locking.py`` measures the rejected
    reduced rules with one).

    A dict: ``mesh``, ``thickness_strain``, ``n_dofs``, ``ratio`` (the tip
    deflection along F over pi F R^3 / (4 EI)), ``cross_ratio`` (across F,
    over -F R^3 / (2 EI)) and ``seconds`` (build and solve).
    """
    start = time.perf_counter()
    arc = np.pi * RADIUS / 2
    mesh = MeshQuad.init_tensor(np.linspace(0.0, WIDTH, 2),
                                np.linspace(0.0, arc, positive_int("n_elements", n_elements) + 1))
    plate = plate_class(mesh, cylinder(mesh, RADIUS), THICKNESS, MATERIAL, **options)
    system = System()
    system.add(plate)
    for node in _root_nodes(plate):
        system.clamp(plate, int(node))
    force = LOAD * EI / RADIUS**2
    system.add_load(edge_load(plate, (0.0, force / WIDTH, 0.0), x2=arc), plate)
    tip = solve_static(system).body(plate).position((WIDTH / 2, arc)) - (WIDTH / 2, RADIUS, RADIUS)
    scale = force * RADIUS**3 / EI
    return {"mesh": [1, int(n_elements)], "thickness_strain": plate.thickness_strain,
            "n_dofs": int(plate.n_dofs), "ratio": float(tip[1] / (np.pi / 4 * scale)),
            "cross_ratio": float(tip[2] / (-scale / 2)), "seconds": time.perf_counter() - start}


def quarter_ring_series(meshes=MESHES, plate_class=Plate, **options):
    """:func:`quarter_ring` rows over ``meshes`` with ``error`` |ratio - 1| and its observed ``order``."""
    rows = [quarter_ring(n, plate_class, **options) for n in meshes]
    errors = [abs(row["ratio"] - 1) for row in rows]
    for row, error, order in zip(rows, errors, observed_orders(errors, 1.0 / np.array(meshes))):
        row.update(error=float(error), order=float(order))
    return rows
