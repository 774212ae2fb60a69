"""Does reusing the tangent (modified Newton) pay on the static cantilever?

    python benchmarks/bench_tangent_reuse.py [--quick]

The k = 3 cantilever of ``bench_cantilever.py`` (``ancf_fem.studies.scenes.cantilever``;
16 elements, the planar cable and the 3243) is solved from the straight state in 1, 2 or 4 equal
load steps by Newton's method on the free coordinates, refactorizing the
tangent only when the residual norm falls by less than ``rho`` per
iteration (``rho = 0`` is full Newton: a new factorization every
iteration). Every iterate is assembled with its force and tangent, as
:func:`ancf_fem.solvers.static.solve_static` does, so a reused tangent saves
only the factorization. One JSON line per (element, load steps, rho):
iterations, factorizations, median seconds over ``--repeats`` runs, and the
ratio to full Newton measured in the same run.

This is the measurement behind keeping full Newton in ``solve_static``: the
assembly of every iterate dominates, and the extra iterations of the linear
convergence cost more than the factorizations saved.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ancf_fem.studies.scenes.cantilever import LENGTH, build, tip_error

RHOS = (0.0, 0.1, 0.3, 0.5, 0.9)
#: Convergence test: |R_free| below this fraction of |f_ext|.
TOLERANCE = 1e-8


def solve(body, free, load, load_steps, rho, max_iterations=500):
    """(iterations, factorizations, e) of Newton with tangent reuse below the contraction ``rho``."""
    e, iterations, factorizations = body.e0.copy(), 0, 0
    scale = np.linalg.norm(load)
    for lam in np.linspace(0.0, 1.0, load_steps + 1)[1:]:
        lu, previous = None, None
        for _ in range(max_iterations):
            f_int, K = body.internal_force_and_tangent(e)
            residual = (f_int - lam * load)[free]
            norm = np.linalg.norm(residual)
            if lu is not None and norm <= TOLERANCE * scale:
                break
            if lu is None or norm > rho * previous:
                lu = splu(sp.csc_matrix(K[free][:, free]))
                factorizations += 1
            previous = norm
            e[free] -= lu.solve(residual)
            iterations += 1
        else:
            raise RuntimeError(f"no convergence at load {lam} with rho={rho}")
    return iterations, factorizations, e


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one load step, one run each")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    repeats = 1 if args.quick else args.repeats
    for element in ("ElementCableANCF2222", "ElementBeamANCF3243"):
        body, free, load = build(element, 16)
        for load_steps in (1,) if args.quick else (1, 2, 4):
            full = None
            for rho in RHOS:
                seconds = []
                for _ in range(repeats):
                    start = time.perf_counter()
                    iterations, factorizations, e = solve(body, free, load, load_steps, rho)
                    seconds.append(time.perf_counter() - start)
                median = statistics.median(seconds)
                full = median if rho == 0.0 else full
                print(json.dumps({
                    "element": element, "n_elements": 16, "load_steps": load_steps, "rho": rho,
                    "iterations": iterations, "factorizations": factorizations,
                    "seconds": median, "ratio_to_full_newton": median / full,
                    "error": tip_error(body.position(e, LENGTH)), "repeats": repeats}))


if __name__ == "__main__":
    main()
