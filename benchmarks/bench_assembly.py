"""Fast structured assembly vs scikit-fem's stock BilinearForm.assemble, from 10 to 10^5 elements.

Prints one JSON object per mesh size: the time to build the beam, the median
wall time of the fast path (internal force and tangent together) and its
time per element (flat from 100 elements on: the tangent is assembled in
chunks of :data:`~ancf_fem.model.assembly.CHUNK` elements), the peak RSS of
the process once it has built the beam and assembled it
(``peak_rss_assembly_mb``; each size runs in a fresh process, so the value is
that size's) and at the end of the row (``peak_rss_mb``, with the sparse
factorizations below), the median of the stock assembly of the
tangent form (``forms.tangent`` on the 5 x 3 x 3 vector basis, built for it)
with the ratio and the relative difference of the two tangents; also the
time of one ``splu`` of the clamped free tangent (the rest of a Newton
iteration) and of its inertia (:func:`ancf_fem.stability.inertia`, what
``solve_static`` adds once before and once after the iterations), as a ratio
to one Newton iteration. A deformed state (a straight beam plus a random
perturbation of 1 % of the element length) is used. The fast path builds no
vector basis, so memory grows by about 15 kB per element (the vector basis
alone would take 100 kB).

    python benchmarks/bench_assembly.py [--quick]

``--quick`` runs 10, 100 and 1000 elements in this process (half a minute, most
of it the stock assembly at 1000 elements); the full mode 10 to 10^5 (about
three minutes, most of it at 10^5, where the medians are of 3 repeats instead
of 7). The stock timing is skipped (null) above 1000 elements. Run as a
script it pins BLAS to one thread (as ``bench_cantilever.py``: set before
numpy loads OpenBLAS; a caller's setting wins; the rows record it).
"""

import os
import sys

if "numpy" not in sys.modules:
    for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import multiprocessing  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402
from scipy.sparse.linalg import splu  # noqa: E402
from skfem import MeshLine1, asm  # noqa: E402

from ancf_fem import Beam, Material, RectangularSection, forms, straight_beam  # noqa: E402
from ancf_fem.model.constraints import clamp, free_coordinates  # noqa: E402
from ancf_fem.stability import inertia  # noqa: E402
from ancf_fem.studies.provenance import blas_threads  # noqa: E402

QUICK_SIZES = (10, 100, 1000)
FULL_SIZES = (10, 100, 1000, 10_000, 100_000)
#: The largest mesh timed with the stock form assembly (its vector basis takes 100 kB per element).
STOCK_LIMIT = 1000


def median_seconds(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def peak_rss_mb():
    """Peak resident set size of this process so far, MB (ru_maxrss is in kB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run(n_elements, stock):
    """One row: build, fast assembly, splu, inertia (and the stock tangent if ``stock``)."""
    repeats = 7 if n_elements < 100_000 else 3
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    start = time.perf_counter()
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.01, 0.01),
                Material(E=2.1e11, nu=0.3, rho=7850.0), elasticity="svk", transverse="gauss")
    t_build = time.perf_counter() - start
    # A perturbation small against the element length keeps the state admissible (det F > 0).
    e = beam.e0 + (1e-2 / n_elements) * np.random.default_rng(0).standard_normal(beam.n_dofs)
    t_fast, (_, K_fast) = median_seconds(lambda: beam.internal_force_and_tangent(e), repeats)
    rss_assembly = peak_rss_mb()
    free = free_coordinates(beam, clamp(beam, 0))
    K_ff = K_fast[free][:, free].tocsc()
    t_splu, _ = median_seconds(lambda: splu(K_ff), repeats)
    t_inertia, counts = median_seconds(lambda: inertia(K_ff), repeats)
    law, quadrature = beam.rules[0]
    row = {"name": "assembly_3243_svk", "n_elements": n_elements, "n_dofs": int(beam.n_dofs),
           "quadrature_points": int(quadrature[0].shape[1]), "repeats": repeats,
           "t_build_s": t_build, "t_fast_s": t_fast,
           "t_fast_per_element_us": 1e6 * t_fast / n_elements,
           "peak_rss_assembly_mb": rss_assembly, "t_stock_s": None,
           "speedup": None, "relative_difference": None, "t_splu_s": t_splu,
           "t_inertia_s": t_inertia, "inertia_method": counts.method,
           "inertia_per_newton_iteration": t_inertia / (t_fast + t_splu),
           "peak_rss_mb": peak_rss_mb(),
           "blas_threads": blas_threads()}
    if stock:
        (_, basis, frame), = beam.terms
        position = basis.interpolate(e)
        t_stock, K_stock = median_seconds(
            lambda: asm(forms.tangent(law), basis, position=position, frame=frame), 3)
        row.update(t_stock_s=t_stock, speedup=t_stock / t_fast,
                   relative_difference=float(abs(K_fast - K_stock).max() / abs(K_stock).max()))
    return row


def run_in_fresh_process(n_elements, stock):
    """:func:`run` in a new process, so that its peak RSS is that of this mesh alone."""
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        return pool.submit(run, n_elements, stock).result()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"sizes {QUICK_SIZES} only, in this process")
    args = parser.parse_args()
    measure = run if args.quick else run_in_fresh_process
    for n in QUICK_SIZES if args.quick else FULL_SIZES:
        print(json.dumps(measure(n, stock=n <= STOCK_LIMIT)), flush=True)


if __name__ == "__main__":
    main()
