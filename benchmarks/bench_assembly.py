"""Compiled continuum kernels against scikit-fem's stock form assembly, 10 to 10^5 3243 elements.

Prints one JSON object per line:

- ``assembly_3243_svk`` and ``assembly_3243`` (one per mesh size, each in a fresh
  process so that its peak RSS is its own): plain St. Venant-Kirchhoff on the
  5 x 3 x 3 rule (today's key, 45 points) and the default model (ECM and nodal
  transverse strains, 68 points); the time to build the beam, the median of
  the compiled force and tangent (``t_fast_s``, per element), of the force
  alone, the first call after the build (``compile_s``: the kernels compile,
  or load from numba's cache, when the beam is built, which checks its rule
  on element 0), the peak RSS after the assembly and at the end of the row,
  the stock assembly of the tangent form on the vector basis up to
  :data:`STOCK_LIMIT` elements (with the ratio and the relative difference of
  the two tangents), one ``splu`` of the clamped free tangent and its inertia
  (:func:`ancf_fem.stability.inertia`) as the rest of a Newton iteration;
- ``assembly_hex2``: a 40 x 1 x 1 Hex2 solid (SVK, 27 points), per element;
- ``system_chain``: the 12 links of ``demos/chain.py`` (two 3243 elements each) in one
  system: its force and tangent with the links in one batch (one kernel call per term for
  all) against evaluating each link on its own and joining the tangents with
  ``scipy.sparse.block_diag`` (as the system did before batching);
- ``torsion_cost``: the default model's force and tangent (1000 elements, with the
  Saint-Venant torsion correction) against ``torsion="element"``, interleaved repeats,
  with the ratio;
- ``memory_3243`` (full mode, 10^5 elements, fresh process): build, gravity, one
  force and tangent, the Kelvin-Voigt damping force and then its two Jacobians,
  all held together, with the peak RSS after each step and what is held;
- ``kernels_start_up``: :func:`ancf_fem.warmup.warm_up` in a fresh process
  with an empty numba cache (cold compile of every kernel) and again in a
  second process (cached start-up), each with its import time.

A deformed state (a straight beam plus a random perturbation of 1 % of the
element length) is used; medians of 7 repeats (3 at 10^5).

    python benchmarks/bench_assembly.py [--quick]

``--quick`` runs 10, 100 and 1000 elements in this process (about a minute,
most of it the stock assembly at 1000 elements) without the memory and
start-up rows; the full mode 10 to 10^5 (several minutes). Run as a script it
pins BLAS to one thread (set before numpy loads OpenBLAS; a caller's setting
wins; the rows record it).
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
import subprocess  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
from scipy.sparse.linalg import splu  # noqa: E402
from skfem import ElementHex2, ElementVector, MeshHex, MeshLine1  # noqa: E402

from ancf_fem import Beam, Material, RectangularSection, SolidBody, straight_beam  # noqa: E402
from ancf_fem.model.assembly.reference import assemble_elastic_forms  # noqa: E402
from ancf_fem.model.system.supports import clamp, free_coordinates  # noqa: E402
from ancf_fem.model.loads.damping import KelvinVoigt  # noqa: E402
from ancf_fem.stability import inertia  # noqa: E402
from ancf_fem.studies.provenance import blas_threads  # noqa: E402

QUICK_SIZES = (10, 100, 1000)
FULL_SIZES = (10, 100, 1000, 10_000, 100_000)
#: The largest mesh timed with the stock form assembly (its vector basis takes 100 kB per element).
STOCK_LIMIT = 1000
#: The beam models of the rows: today's key (plain SVK) and the library's default.
MODELS = {"assembly_3243_svk": {"elasticity": "svk", "transverse": "gauss"},
          "assembly_3243": {}}
STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)


def median_seconds(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def interleaved_medians(functions, repeats):
    """[(median seconds, last result)] of each function, called in turn ``repeats`` times.

    Interleaving gives each the same share of the machine's load changes, so
    the ratios of the medians are measured in one run.
    """
    times, results = [[] for _ in functions], [None] * len(functions)
    for _ in range(repeats):
        for k, function in enumerate(functions):
            start = time.perf_counter()
            results[k] = function()
            times[k].append(time.perf_counter() - start)
    return [(statistics.median(t), result) for t, result in zip(times, results)]


def peak_rss_mb():
    """Peak resident set size of this process so far, MB (ru_maxrss is in kB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def beam_and_state(n_elements, **model):
    """A straight 3243 beam of length 1 (10 mm square) and a deformed admissible state."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.01, 0.01), STEEL, **model)
    # A perturbation small against the element length keeps the state admissible (det F > 0).
    e = beam.e0 + (1e-2 / n_elements) * np.random.default_rng(0).standard_normal(beam.n_dofs)
    return beam, e


def run(name, n_elements, stock):
    """One row: build, compiled force and tangent, splu, inertia (and the stock tangent)."""
    repeats = 7 if n_elements < 100_000 else 3
    start = time.perf_counter()
    beam, e = beam_and_state(n_elements, **MODELS[name])
    t_build = time.perf_counter() - start
    start = time.perf_counter()
    beam.internal_force_and_tangent(e)
    compile_s = time.perf_counter() - start
    t_fast, (_, K_fast) = median_seconds(lambda: beam.internal_force_and_tangent(e), repeats)
    t_force, _ = median_seconds(lambda: beam.internal_force(e), repeats)
    rss_assembly = peak_rss_mb()
    free = free_coordinates(beam, clamp(beam, 0))
    K_ff = K_fast[free][:, free].tocsc()
    t_splu, _ = median_seconds(lambda: splu(K_ff), repeats)
    t_inertia, counts = median_seconds(lambda: inertia(K_ff), repeats)
    row = {"name": name, "n_elements": n_elements, "n_dofs": int(beam.n_dofs),
           "quadrature_points": sum(len(t.weights) for t in beam.assembler.terms),
           "repeats": repeats, "t_build_s": t_build, "compile_s": compile_s, "t_fast_s": t_fast,
           "t_fast_per_element_us": 1e6 * t_fast / n_elements,
           "t_force_per_element_us": 1e6 * t_force / n_elements,
           "peak_rss_assembly_mb": rss_assembly, "t_stock_s": None,
           "speedup": None, "relative_difference": None, "t_splu_s": t_splu,
           "t_inertia_s": t_inertia, "inertia_method": counts.method,
           "inertia_per_newton_iteration": t_inertia / (t_fast + t_splu),
           "peak_rss_mb": peak_rss_mb(), "blas_threads": blas_threads()}
    if stock:
        terms = beam.form_terms()
        t_stock, (_, K_stock) = median_seconds(lambda: assemble_elastic_forms(terms, e), 3)
        row.update(t_stock_s=t_stock, speedup=t_stock / t_fast,
                   relative_difference=float(abs(K_fast - K_stock).max() / abs(K_stock).max()))
    return row


def run_hex2(n_elements=40):
    """Hex2 solid n x 1 x 1 (2 m x 0.1 m x 0.1 m, SVK, 27 points): compiled force and tangent."""
    mesh = MeshHex.init_tensor(np.linspace(0, 2, n_elements + 1), np.linspace(0, 0.1, 2),
                               np.linspace(0, 0.1, 2))
    body = SolidBody(mesh, STEEL, element=ElementVector(ElementHex2()))
    e = body.e0 + 1e-4 * np.random.default_rng(0).standard_normal(body.n_dofs)
    start = time.perf_counter()
    body.internal_force_and_tangent(e)
    compile_s = time.perf_counter() - start
    t_fast, (_, K) = median_seconds(lambda: body.internal_force_and_tangent(e), 7)
    t_stock, (_, K_stock) = median_seconds(lambda: body.assemble_forms(e), 1)
    return {"name": "assembly_hex2", "n_elements": n_elements, "n_dofs": int(body.n_dofs),
            "quadrature_points": len(body.assembler.terms[0].weights), "compile_s": compile_s,
            "t_fast_s": t_fast, "t_fast_per_element_us": 1e6 * t_fast / n_elements,
            "t_stock_s": t_stock, "speedup": t_stock / t_fast,
            "relative_difference": float(abs(K - K_stock).max() / abs(K_stock).max()),
            "blas_threads": blas_threads()}


def run_chain(n_links=12):
    """Force and tangent of the chain's system: batched against body by body."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "demos"))
    import chain
    links, reduced = chain.build(n_links)
    system = reduced.system
    e = system.e0 + 1e-5 * np.random.default_rng(0).standard_normal(system.n_coordinates)

    def body_by_body():
        parts = [body.internal_force_and_tangent(e[system.block(body)]) for body in system.bodies]
        return np.concatenate([f for f, _ in parts]), sp.block_diag([K for _, K in parts],
                                                                   format="csr")
    (t_batched, (_, K_batched)), (t_bodies, (_, K_bodies)) = interleaved_medians(
        (lambda: system.internal_force_and_tangent(e), body_by_body), 21)
    return {"name": "system_chain", "n_links": n_links, "n_elements": 2 * n_links,
            "n_dofs": int(system.n_coordinates), "t_batched_s": t_batched,
            "t_body_by_body_s": t_bodies, "ratio": t_bodies / t_batched,
            "equal": bool(abs(K_batched - K_bodies).max() == 0), "blas_threads": blas_threads()}


def run_torsion(n_elements=1000):
    """The default model's force and tangent against the element's own torsion (``torsion="element"``)."""
    (beam, e), (element, _) = (beam_and_state(n_elements, torsion=torsion)
                               for torsion in ("auto", "element"))
    (t_default, _), (t_element, _) = interleaved_medians(
        (lambda: beam.internal_force_and_tangent(e), lambda: element.internal_force_and_tangent(e)),
        15)
    points = [sum(len(t.weights) for t in body.assembler.terms) for body in (beam, element)]
    return {"name": "torsion_cost", "n_elements": n_elements, "torsion": beam.torsion,
            "quadrature_points": points[0], "quadrature_points_element": points[1],
            "t_fast_per_element_us": 1e6 * t_default / n_elements,
            "t_fast_per_element_us_element": 1e6 * t_element / n_elements,
            "ratio_to_element": t_default / t_element, "blas_threads": blas_threads()}


def run_memory(n_elements=100_000):
    """Build, gravity, damping forces and one force and tangent of the default beam, held together."""
    start = time.perf_counter()
    beam, e = beam_and_state(n_elements)
    t_build = time.perf_counter() - start
    rss_build = peak_rss_mb()
    start = time.perf_counter()
    g = beam.gravity((0.0, -9.81, 0.0))
    t_gravity = time.perf_counter() - start
    rss_gravity = peak_rss_mb()
    start = time.perf_counter()
    f, K = beam.internal_force_and_tangent(e)
    t_tangent = time.perf_counter() - start
    rss_tangent = peak_rss_mb()
    damper = KelvinVoigt(beam, 1e-3)
    damper.force(e, e - beam.e0)
    rss_damping_force = peak_rss_mb()
    start = time.perf_counter()
    f_d, K_d, C = damper.forces(e, e - beam.e0)
    t_damping = time.perf_counter() - start
    pattern = beam.assembler.pattern
    held = {"csr_values_one_matrix_mb": K.data.nbytes / 2**20,
            "csr_indices_mb": (pattern.indices.nbytes + pattern.indptr.nbytes) / 2**20,
            "index_maps_mb": (pattern.dofs.nbytes + pattern.offsets.nbytes) / 2**20,
            "vectors_mb": (g.nbytes + f.nbytes + f_d.nbytes + e.nbytes) / 2**20}
    return {"name": "memory_3243", "n_elements": n_elements, "n_dofs": int(beam.n_dofs),
            "nnz": int(K.nnz), "t_build_s": t_build, "t_gravity_s": t_gravity,
            "t_force_and_tangent_s": t_tangent, "t_damping_s": t_damping,
            "peak_rss_build_mb": rss_build, "peak_rss_gravity_mb": rss_gravity,
            "peak_rss_tangent_mb": rss_tangent, "peak_rss_damping_force_mb": rss_damping_force,
            "peak_rss_mb": peak_rss_mb(),
            "matrices_held": 3, "held": held, "blas_threads": blas_threads()}


def in_fresh_process(function, *args):
    """``function(*args)`` in a new process, so that its peak RSS is that of this row alone."""
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        return pool.submit(function, *args).result()


def cold_and_cached(script):
    """The numbers ``script`` prints, run in a new process on an empty numba cache, then again.

    The first run compiles the kernels it calls, the second loads them from
    the cache the first filled.
    """
    with tempfile.TemporaryDirectory() as cache:
        environment = {**os.environ, "NUMBA_CACHE_DIR": cache}
        return [tuple(float(x) for x in subprocess.run(
            [sys.executable, "-c", script], env=environment, check=True, capture_output=True,
            text=True).stdout.split()) for _ in range(2)]


def start_up():
    """Cold compile (empty cache) and cached start-up of every kernel, each in a new process."""
    cold, cached = cold_and_cached("import time; t = time.perf_counter(); import ancf_fem.warmup "
                                   "as w; i = time.perf_counter() - t; print(i, w.warm_up())")
    return {"name": "kernels_start_up", "import_s": cached[0], "cold_compile_s": cold[1],
            "cached_warm_up_s": cached[1], "cold_import_s": cold[0],
            "blas_threads": blas_threads()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"sizes {QUICK_SIZES} only, in this process, no memory/start-up rows")
    args = parser.parse_args()
    measure = (lambda *a: a[0](*a[1:])) if args.quick else in_fresh_process
    if not args.quick:
        print(json.dumps(start_up()), flush=True)
    for n in QUICK_SIZES if args.quick else FULL_SIZES:
        for name in MODELS:
            print(json.dumps(measure(run, name, n, n <= STOCK_LIMIT)), flush=True)
    print(json.dumps(measure(run_hex2)), flush=True)
    print(json.dumps(measure(run_chain)), flush=True)
    print(json.dumps(measure(run_torsion)), flush=True)
    if not args.quick:
        print(json.dumps(in_fresh_process(run_memory)), flush=True)


if __name__ == "__main__":
    main()
