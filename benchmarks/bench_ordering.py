"""Does keeping the fill-reducing ordering between Newton iterations pay?

    python benchmarks/bench_ordering.py [--quick]

scipy's ``splu`` recomputes its column ordering (COLAMD by default) at every
factorization and cannot reuse a symbolic factorization. The alternative is to
compute the ordering once, permute the columns of every later matrix by a fixed
index map (one gather of the stored values) and factor with the natural
ordering: :class:`ancf_fem.solvers.sparse_lu.OrderedLU`, which
``solve_static`` uses. COLAMD depends on the pattern only, so the kept
ordering is the one ``splu`` would compute. One JSON line per matrix: the median
seconds of ``splu`` with COLAMD, of ``OrderedLU.factor`` (the gather plus ``splu`` with the
natural ordering of the column-permuted matrix), and of ``splu`` with the natural ordering
of the matrix as numbered, with the ratios to COLAMD and the fill (nnz of L + U)
of each, measured in the same run. The matrices are the clamped free tangents
of a 3243 cantilever (nodes numbered along the beam, so the natural ordering
is already banded) and of Hex2 solid cantilevers (scikit-fem's numbering:
vertices, then edges, faces and interiors), at a deformed state.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
from scipy.sparse.linalg import splu
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.solvers.sparse_lu import OrderedLU
from ancf_fem.studies.cantilever_solids import Cantilever, solid_model

REPEATS = 5


def median_seconds(function, repeats=REPEATS):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def beam_tangent(n_elements):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.01, 0.01),
                Material(E=2.1e11, nu=0.3, rho=7850.0))
    # A perturbation small against the element length keeps the state admissible (det F > 0).
    e = beam.e0 + (1e-2 / n_elements) * np.random.default_rng(0).standard_normal(beam.n_dofs)
    free = free_coordinates(beam, clamp(beam, 0))
    return f"3243 x {n_elements}", beam.internal_force_and_tangent(e)[1][free][:, free].tocsc()


def solid_tangent(divisions):
    model = solid_model(Cantilever(20.0, 0.3, 3e-4), "hex2", divisions)
    body = model.body
    e = body.e0 + 1e-4 * np.random.default_rng(0).standard_normal(body.n_dofs)
    K = body.internal_force_and_tangent(e)[1]
    return ("hex2 " + "x".join(map(str, divisions)), K[model.free][:, model.free].tocsc())


def run(name, K):
    K.sort_indices()
    t_colamd, lu = median_seconds(lambda: splu(K))
    ordered = OrderedLU()
    ordered.factor(K)  # computes and keeps the ordering
    t_kept, lu_kept = median_seconds(lambda: ordered.factor(K))
    t_natural, lu_natural = median_seconds(lambda: splu(K, permc_spec="NATURAL"))
    rhs = np.random.default_rng(1).standard_normal(K.shape[0])
    x = lu.solve(rhs)
    return {"matrix": name, "n": K.shape[0], "nnz": K.nnz,
            "t_colamd_s": t_colamd, "t_kept_ordering_s": t_kept, "t_natural_s": t_natural,
            "kept_over_colamd": t_kept / t_colamd, "natural_over_colamd": t_natural / t_colamd,
            "fill_colamd": lu.L.nnz + lu.U.nnz, "fill_natural": lu_natural.L.nnz + lu_natural.U.nnz,
            "kept_solution_difference": float(np.max(np.abs(lu_kept.solve(rhs) - x))
                                              / np.max(np.abs(x))),
            "repeats": REPEATS}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the smallest matrices only")
    args = parser.parse_args()
    beams = (64,) if args.quick else (64, 256, 1024, 4096)
    # The natural ordering of a Hex2 matrix as numbered fills 20-250 times more (40 x 2 x 2:
    # 20 s per factorization); larger solids would take minutes.
    solids = ((20, 1, 1),) if args.quick else ((20, 1, 1), (40, 2, 2))
    for name, K in [beam_tangent(n) for n in beams] + [solid_tangent(d) for d in solids]:
        print(json.dumps(run(name, K)), flush=True)


if __name__ == "__main__":
    main()
