"""Load-step control of :func:`ancf_fem.solvers.static.solve_static` on three hard static cases.

All cases are 3243 beams of the default model (ECM, nodal transverse
strains, the section's Timoshenko shear factors), E = 2.1e11, nu = 0.3,
fully clamped at s = 0 and loaded by a dead tip force:

* ``arc_in_plane``: semicircle R = 1 (16 elements, square section h = 0.01),
  tip force (0, -P, 0) closing the arc, P R^2 / EI = 10 with
  EI = E I3 (``second_moments[1]``, bending about the out-of-plane axis x3);
* ``arc_out_of_plane``: the same arc, tip force (0, 0, P) normal to its plane,
  P R^2 / EI = 100 with EI = E I2 (``second_moments[0]``, bending about the
  in-plane section axis x2; equal to I3 for the square section);
* ``cantilever_slender``: straight beam L = 1 (16 elements, h = 1e-4, L/h = 1e4),
  tip force (0, -P, 0), P L^2 / EI = 3 with EI = E I3, once with
  ``transverse="nodal"`` and once with ``transverse="gauss"``.

One extra row, ``arc_out_of_plane`` with ``shear_factors=(1, 1)`` (the
foundation's default), has a path that reaches a critical point near load
level 0.527 (the lowest eigenvalue of K_ff goes to zero), which load control
cannot follow: it stops there, or steps over it to another branch.

Prints one JSON object per (case, variant): load steps accepted, rejected
steps, total Newton iterations, convergence, the load level reached (1.0, or
``ConvergenceError.load_level``), the tip position, the number of negative
eigenvalues of the converged free tangent, and the median wall time of 3
runs (1 run with ``--quick``).

    python benchmarks/bench_load_stepping.py [--quick] [--label NAME] [--case NAME ...]
"""

import argparse
import json
import statistics
import time

import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, circular_arc, straight_beam
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers.static import ConvergenceError, solve_static

MATERIAL = Material(E=2.1e11, nu=0.3, rho=7850.0)
N_ELEMENTS = 16
CASES = ("arc_in_plane", "arc_out_of_plane", "cantilever_slender")
#: Beam keywords of the rows of each case (empty: the default model)
VARIANTS = {"arc_in_plane": ({},),
            "arc_out_of_plane": ({}, {"shear_factors": (1.0, 1.0)}),
            "cantilever_slender": ({}, {"transverse": "gauss"})}


def build(case, n_elements=N_ELEMENTS, **model):
    """(beam, free DOFs, load vector, tip arc length) of a benchmark case."""
    if case not in CASES:
        raise ValueError(f"case: expected one of {CASES}, got {case!r}")
    if case.startswith("arc"):
        mesh, e0 = circular_arc(1.0, np.pi, n_elements)
        section, s_tip = RectangularSection(0.01, 0.01), np.pi
    else:
        mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
        e0, section, s_tip = straight_beam(mesh), RectangularSection(1e-4, 1e-4), 1.0
    I2, I3 = section.second_moments  # about x2 (in-plane section axis) and x3 (normal)
    force = {"arc_in_plane": (0.0, -10.0 * MATERIAL.E * I3, 0.0),
             "arc_out_of_plane": (0.0, 0.0, 100.0 * MATERIAL.E * I2),
             "cantilever_slender": (0.0, -3.0 * MATERIAL.E * I3, 0.0)}[case]  # R = L = 1
    beam = Beam(mesh, e0, section, MATERIAL, **model)
    return beam, free_coordinates(beam, clamp(beam, 0)), beam.point_force(s_tip, force), s_tip


def run(case, repeats, n_elements=N_ELEMENTS, **model):
    """Solve one case ``repeats`` times; returns the JSON row (dict)."""
    beam, free, load, s_tip = build(case, n_elements, **model)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        try:
            result = solve_static(beam.internal_force_and_tangent, beam.e0, free, load)
            outcome = dict(load_steps=len(result.load_levels),
                           rejected_steps=result.rejected_steps,
                           newton_iterations=result.total_iterations, converged=True,
                           load_level_reached=1.0,
                           tip=[float(x) for x in beam.position(result.e, s_tip)],
                           negative_eigenvalues=result.stability.negative)
        except ConvergenceError as error:
            outcome = dict(load_steps=error.accepted_steps, rejected_steps=error.rejected_steps,
                           newton_iterations=error.total_iterations, converged=False,
                           load_level_reached=float(error.load_level), tip=None,
                           reason=error.reason)
        times.append(time.perf_counter() - start)
    variant = ",".join(f"{key}={value}" for key, value in model.items()) or "default"
    return {"case": case, "variant": variant, "n_elements": n_elements,
            **outcome, "seconds": statistics.median(times)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one run per case instead of 3")
    parser.add_argument("--label", default=None, help="add a 'label' key to every row")
    parser.add_argument("--case", action="append", choices=CASES, help="run only these cases")
    args = parser.parse_args()
    repeats = 1 if args.quick else 3
    for case in args.case or CASES:
        for model in VARIANTS[case]:
            row = run(case, repeats, **model)
            if args.label is not None:
                row = {"label": args.label, **row}
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
