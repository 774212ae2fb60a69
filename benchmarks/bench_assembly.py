"""Fast structured assembly vs scikit-fem's stock BilinearForm.assemble.

Prints one JSON object per mesh size: the median wall time of the stock
assembly of the tangent form (``forms.tangent`` on the 5 x 3 x 3 basis) and
of the fast path (internal force and tangent together), their ratio, and the
relative difference of the two tangents, and the fast path's time per element
(flat from 100 elements on: the tangent is assembled in chunks of
:data:`~ancf_fem.model.assembly.CHUNK` elements); also the time of one ``splu`` of the
clamped free tangent (the rest of a Newton iteration) and of its inertia
(:func:`ancf_fem.stability.inertia`, what ``solve_static`` adds once before
and once after the iterations), as a ratio to one Newton iteration. A deformed state
(a straight beam plus a random perturbation of 1 % of the element length) is used.

    python benchmarks/bench_assembly.py [--quick]

``--quick`` stops at 1000 elements; the stock timing is skipped (null) above
1000 elements.
"""

import argparse
import json
import statistics
import time

import numpy as np
from skfem import MeshLine1, asm

from scipy.sparse.linalg import splu

from ancf_fem import Beam, Material, RectangularSection, forms, straight_beam
from ancf_fem.model.constraints import clamp, free_coordinates
from ancf_fem.stability import inertia


def median_seconds(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def run(n_elements, stock):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.01, 0.01),
                Material(E=2.1e11, nu=0.3, rho=7850.0), elasticity="svk", transverse="gauss")
    # A perturbation small against the element length keeps the state admissible (det F > 0).
    e = beam.e0 + (1e-2 / n_elements) * np.random.default_rng(0).standard_normal(beam.n_dofs)
    law, basis, frame = beam.terms[0]
    t_fast, (_, K_fast) = median_seconds(lambda: beam.internal_force_and_tangent(e), 7)
    free = free_coordinates(beam, clamp(beam, 0))
    K_ff = K_fast[free][:, free].tocsc()
    t_splu, _ = median_seconds(lambda: splu(K_ff), 7)
    t_inertia, counts = median_seconds(lambda: inertia(K_ff), 7)
    row = {"name": "assembly_3243_svk", "n_elements": n_elements, "n_dofs": int(beam.n_dofs),
           "quadrature_points": int(basis.X.shape[1]), "t_stock_s": None, "t_fast_s": t_fast,
           "t_fast_per_element_us": 1e6 * t_fast / n_elements,
           "speedup": None, "relative_difference": None, "t_splu_s": t_splu,
           "t_inertia_s": t_inertia, "inertia_method": counts.method,
           "inertia_per_newton_iteration": t_inertia / (t_fast + t_splu)}
    if stock:
        position = basis.interpolate(e)
        t_stock, K_stock = median_seconds(
            lambda: asm(forms.tangent(law), basis, position=position, frame=frame), 3)
        row.update(t_stock_s=t_stock, speedup=t_stock / t_fast,
                   relative_difference=float(abs(K_fast - K_stock).max() / abs(K_stock).max()))
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="sizes up to 1000 elements only")
    args = parser.parse_args()
    sizes = (10, 100, 1000) if args.quick else (10, 100, 1000, 10000)
    for n in sizes:
        print(json.dumps(run(n, stock=n <= 1000)), flush=True)


if __name__ == "__main__":
    main()
