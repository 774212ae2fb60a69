"""Compiled cable kernels (ancf_fem.kernels.cable via CableAssembler) vs the stock assembly of the cable forms.

Prints one JSON object per line:

- ``assembly_cable`` (one per (dim, n_elements)): the median wall time of one
  internal force and tangent by the stock form assembly (``t_forms_s``:
  ``Cable.assemble_forms``, the axial and bending forms on their two bases)
  and by the compiled path (``t_fast_s``: ``Cable.internal_force_and_tangent``,
  the kernel call and the CSR matrix), their ratio (``speedup``), the kernel
  call alone into preallocated arrays (``t_kernel_s``), the force alone
  (``t_force_s``: ``Cable.internal_force``), and the relative difference of
  the two paths (the largest of force and tangent, each relative to its
  largest entry);
- ``start_up_cable`` (one per dim, not in ``--quick``): in a fresh process
  with an empty numba cache, the build of a cable (``build_s``: the pattern
  and the reference-measure kernels compile) and its first force and tangent
  (``compile_s``: the force kernel compiles), and the same first call in a
  second fresh process on the filled cache (``cached_s``).

The cable is the planar or 3D steel cantilever of docs/benchmarks.rst sec. 1 (L =
2, square section 0.1, engineering strain and elastica curvature) in a
deformed state: the reference plus a random perturbation of 1 % of the
element length.

    python benchmarks/bench_cable_assembly.py [--quick]

``--quick`` runs fewer repetitions and no start-up rows (the same sizes).
"""

import argparse
import json
import os
import time

import numpy as np
from skfem import MeshLine1

from ancf_fem import Material, RectangularSection
from ancf_fem.elements import cable_coordinates
from ancf_fem.kernels import cable as kernels
from ancf_fem.model.bodies.cable import Cable

from bench_assembly import cold_and_cached, median_seconds  # benchmarks/ is the script's folder

SIZES = (2, 16, 64, 128)
STEEL = Material(E=2.07e11, nu=0.3, rho=7850.0)
LENGTH = 2.0


def cantilever(n_elements, dim):
    """The straight steel cable of docs/benchmarks.rst sec. 1 along x, planar or 3D."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    d = np.eye(dim)[0]
    e0 = cable_coordinates(mesh, lambda x: (np.outer(d, x), np.outer(d, np.ones_like(x))))
    return Cable(mesh, e0, RectangularSection(0.1, 0.1), STEEL)


def deformed_state(cable, n_elements):
    """The reference plus a random perturbation of 1 % of the element length."""
    rng = np.random.default_rng(0)
    return cable.e0 + 1e-2 * LENGTH / n_elements * rng.standard_normal(cable.n_dofs)


def run(n_elements, dim, repeats=(5, 201)):
    """One ``assembly_cable`` row; ``repeats`` = (stock, compiled) timed runs."""
    cable = cantilever(n_elements, dim)
    e = deformed_state(cable, n_elements)
    assembler = cable.assembler
    t_forms, (f_forms, K_forms) = median_seconds(lambda: cable.assemble_forms(e), repeats[0])
    t_fast, (f_fast, K_fast) = median_seconds(lambda: cable.internal_force_and_tangent(e),
                                              repeats[1])
    t_force, _ = median_seconds(lambda: cable.internal_force(e), repeats[1])
    arguments = assembler.force_arguments(e, np.zeros(cable.n_dofs), assembler.pattern.zeros())
    forces = kernels.FORCES[dim]
    t_kernel, _ = median_seconds(lambda: forces(True, *arguments), repeats[1])
    difference = max(np.abs(f_fast - f_forms).max() / np.abs(f_forms).max(),
                     abs(K_fast - K_forms).max() / abs(K_forms).max())
    return {"name": "assembly_cable", "n_elements": n_elements, "dim": dim,
            "n_dofs": int(cable.n_dofs), "t_forms_s": t_forms, "t_fast_s": t_fast,
            "speedup": t_forms / t_fast, "t_kernel_s": t_kernel, "t_force_s": t_force,
            "relative_difference": float(difference)}


def first_call(dim):
    """(build s, first force and tangent s) of a 16-element cable in this process."""
    start = time.perf_counter()
    cable = cantilever(16, dim)
    built = time.perf_counter()
    cable.internal_force_and_tangent(deformed_state(cable, 16))
    return built - start, time.perf_counter() - built


def start_up(dim):
    """One ``start_up_cable`` row: :func:`first_call` in a fresh process, cold and cached."""
    (build, compile_s), (_, cached) = cold_and_cached(
        f"import sys; sys.path.insert(0, {os.path.dirname(os.path.abspath(__file__))!r}); "
        f"import bench_cable_assembly as b; print(*b.first_call({dim}))")
    return {"name": "start_up_cable", "dim": dim, "build_s": build, "compile_s": compile_s,
            "cached_s": cached}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="fewer repetitions, no start-up rows")
    args = parser.parse_args()
    repeats = (3, 21) if args.quick else (7, 501)
    for dim in (2, 3):
        if not args.quick:
            print(json.dumps(start_up(dim)), flush=True)
        for n in SIZES:
            print(json.dumps(run(n, dim, repeats)), flush=True)


if __name__ == "__main__":
    main()
