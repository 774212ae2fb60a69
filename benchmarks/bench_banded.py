"""The compiled banded factorizations against scipy's banded LAPACK calls and its sparse LU.

    python benchmarks/bench_banded.py [--quick]

For each (n, kd) a random symmetric, strictly diagonally dominant (so
positive definite) matrix of half-bandwidth kd; every method factors it and
solves one right-hand side, per call:

* ``ours_cholesky``: copy the band into the work array, then
  :func:`~ancf_fem.kernels.banded.cholesky_banded_factor` and
  :func:`~ancf_fem.kernels.banded.cholesky_banded_solve` (the copy stands for
  the refill from the CSR values a Newton iteration does);
* ``ours_lu``: the same with :func:`~ancf_fem.kernels.banded.lu_banded_factor`
  and :func:`~ancf_fem.kernels.banded.lu_banded_solve` (kl = ku = kd; the matrix
  needs no pivoting, so no fill-in);
* ``ours_cholesky_compiled``, ``ours_lu_compiled``: the same loop inside one
  njit function, as the compiled time loop calls them (no Python dispatch);
* ``scipy_cholesky``: ``scipy.linalg.cholesky_banded(lower=True)`` and
  ``cho_solve_banded``; ``scipy_solve_banded``: ``scipy.linalg.solve_banded``
  (LAPACK dgbsv); both with ``check_finite=False``, copying the band as by default;
* ``scipy_splu``: ``scipy.sparse.linalg.splu`` of the CSC matrix (COLAMD) and
  its ``solve``;
* ``lapack_pbtrf``, ``lapack_gbtrf``: LAPACK's dpbtrf + dpbtrs and dgbtrf + dgbtrs
  (``scipy.linalg.lapack``) in place on the work array, as ours: the transpose of
  our band is LAPACK's Fortran-ordered array (the compute alone, without
  scipy's checks and copies).

One JSON line per (n, kd): microseconds per call, the median of ``repeats``
interleaved rounds of ``calls`` calls each, the ratios ``<method>_over_ours_...``
(> 1: ours faster) measured in the same run, the largest difference of the
solutions from scipy's Cholesky relative to its largest entry, and the 1-minute
load average (a busy machine slows everything). BLAS limited to one thread
(``ancf_fem.threads.set_blas_threads(1)`` covers the library's solver calls
only, so the run also holds a threadpoolctl limit for the direct scipy calls).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp
from numba import njit
from scipy.linalg.lapack import dgbtrf, dgbtrs, dpbtrf, dpbtrs
from scipy.sparse.linalg import splu
from threadpoolctl import threadpool_limits

from ancf_fem.kernels.banded import (cholesky_banded_factor, cholesky_banded_solve,
                                     lu_banded_factor, lu_banded_solve)
from ancf_fem.threads import set_blas_threads

#: (n, kd, calls per round, rounds): about 0.1 s per method and round, fewer rounds when big.
CASES = ((66, 7, 2000, 15), (200, 23, 300, 15), (2000, 23, 30, 11), (17640, 150, 1, 5))
QUICK = ((66, 7, 200, 5), (200, 23, 30, 5))


def spd_band(n, kd, rng):
    """Our symmetric band (n, kd + 1) of a random diagonally dominant SPD matrix."""
    ab = np.zeros((n, kd + 1))
    for d in range(1, kd + 1):
        ab[:n - d, d] = rng.uniform(-1.0, 1.0, max(n - d, 0))
    row_sums = np.zeros(n)
    for d in range(1, kd + 1):  # |A[j + d, j]| counts in row j + d and in row j
        row_sums[d:] += np.abs(ab[:n - d, d])
        row_sums[:n - d] += np.abs(ab[:n - d, d])
    ab[:, 0] = row_sums + rng.uniform(0.5, 1.0, n)
    return ab


def general_from_symmetric(ab, kd):
    """Our LU band (n, 3 kd + 1) of the same matrix (kl = ku = kd)."""
    n, kv = ab.shape[0], 2 * kd
    general = np.zeros((n, 3 * kd + 1))
    general[:, kv] = ab[:, 0]
    for d in range(1, kd + 1):
        general[:n - d, kv + d] = ab[:n - d, d]  # A[j + d, j], below the diagonal of column j
        general[d:, kv - d] = ab[:n - d, d]  # A[j - d, j] = A[j, j - d], above it
    return general


def csc_from_symmetric(ab, kd):
    n = ab.shape[0]
    diagonals = [ab[:, 0]] + [ab[:n - d, d] for d in range(1, kd + 1)] * 2
    offsets = [0] + list(range(-1, -kd - 1, -1)) + list(range(1, kd + 1))
    return sp.diags(diagonals, offsets, shape=(n, n), format="csc")


@njit(cache=False)
def _copy(source, target):
    """target[:] = source for C-ordered arrays of one shape (numba's slice assignment of a 2-D array
    took longer than the Cholesky at n = 200, kd = 23)."""
    source, target = source.reshape(-1), target.reshape(-1)
    for k in range(source.shape[0]):
        target[k] = source[k]


@njit(cache=False)
def _cholesky_loop(ab, work, b, x, calls):
    for _ in range(calls):
        _copy(ab, work)
        _copy(b, x)
        cholesky_banded_factor(work)
        cholesky_banded_solve(work, x)


@njit(cache=False)
def _lu_loop(ab, work, kd, pivots, b, x, calls):
    for _ in range(calls):
        _copy(ab, work)
        _copy(b, x)
        lu_banded_factor(work, kd, kd, pivots)
        lu_banded_solve(work, kd, kd, pivots, x)


def methods(n, kd, rng):
    """{name: (one factor + solve per call of the function, its solution)}."""
    ab = spd_band(n, kd, rng)
    general = general_from_symmetric(ab, kd)
    scipy_ab, scipy_general = ab.T.copy(), general[:, kd:].T.copy()  # solve_banded: no fill room
    K = csc_from_symmetric(ab, kd)
    b = rng.standard_normal(n)
    work, work_general = np.empty_like(ab), np.empty_like(general)
    pivots, x = np.empty(n, dtype=np.int64), np.empty(n)
    solutions = {}

    def ours_cholesky():
        np.copyto(work, ab)
        np.copyto(x, b)
        if cholesky_banded_factor(work) != 0:
            raise RuntimeError("not positive definite")
        cholesky_banded_solve(work, x)
        return x

    def ours_lu():
        np.copyto(work_general, general)
        np.copyto(x, b)
        if lu_banded_factor(work_general, kd, kd, pivots) != 0:
            raise RuntimeError("singular")
        lu_banded_solve(work_general, kd, kd, pivots, x)
        return x

    def ours_cholesky_compiled():
        _cholesky_loop(ab, work, b, x, 1)
        return x

    def ours_lu_compiled():
        _lu_loop(general, work_general, kd, pivots, b, x, 1)
        return x

    def scipy_cholesky():
        factor = sl.cholesky_banded(scipy_ab, lower=True, check_finite=False)
        return sl.cho_solve_banded((factor, True), b, check_finite=False)

    def scipy_solve_banded():
        return sl.solve_banded((kd, kd), scipy_general, b, check_finite=False)

    def scipy_splu():
        return splu(K).solve(b)

    def lapack_pbtrf():
        np.copyto(work, ab)
        factor, info = dpbtrf(work.T, lower=1, overwrite_ab=1)
        return dpbtrs(factor, b, lower=1)[0]

    def lapack_gbtrf():
        np.copyto(work_general, general)
        factor, lapack_pivots, info = dgbtrf(work_general.T, kd, kd, overwrite_ab=1)
        return dgbtrs(factor, kd, kd, b, lapack_pivots)[0]

    found = {"ours_cholesky": ours_cholesky, "ours_lu": ours_lu,
             "ours_cholesky_compiled": ours_cholesky_compiled,
             "ours_lu_compiled": ours_lu_compiled, "scipy_cholesky": scipy_cholesky,
             "scipy_solve_banded": scipy_solve_banded, "scipy_splu": scipy_splu,
             "lapack_pbtrf": lapack_pbtrf, "lapack_gbtrf": lapack_gbtrf}
    for name, method in found.items():
        solutions[name] = method().copy()
    loops = {"ours_cholesky_compiled": lambda calls: _cholesky_loop(ab, work, b, x, calls),
             "ours_lu_compiled": lambda calls: _lu_loop(general, work_general, kd, pivots, b, x,
                                                        calls)}
    return found, loops, solutions, K.nnz


def time_per_call(method, loop, calls):
    start = time.perf_counter()
    if loop is not None:
        loop(calls)
    else:
        for _ in range(calls):
            method()
    return (time.perf_counter() - start) / calls * 1e6


def run(n, kd, calls, rounds, seed=0):
    found, loops, solutions, nnz = methods(n, kd, np.random.default_rng(seed))
    splu_rounds = min(rounds, 3) if n > 10000 else rounds  # splu of the widest band: seconds
    times = {name: [] for name in found}
    for round_ in range(rounds):  # interleaved: every round times every method once
        for name, method in found.items():
            if name != "scipy_splu" or round_ < splu_rounds:
                times[name].append(time_per_call(method, loops.get(name), calls))
    row = {"n": n, "kd": kd, "nnz": nnz, "calls": calls, "rounds": rounds,
           "splu_rounds": splu_rounds}
    row.update({f"{name}_us": statistics.median(values) for name, values in times.items()})
    for name in ("scipy_cholesky", "scipy_solve_banded", "scipy_splu", "lapack_pbtrf",
                 "lapack_gbtrf"):
        row[f"{name}_over_ours_cholesky"] = row[f"{name}_us"] / row["ours_cholesky_us"]
        row[f"{name}_over_ours_lu"] = row[f"{name}_us"] / row["ours_lu_us"]
    reference = solutions["scipy_cholesky"]
    row["max_solution_difference"] = max(
        float(np.max(np.abs(x - reference)) / np.max(np.abs(reference)))
        for x in solutions.values())
    row["load_average_1min"] = os.getloadavg()[0]
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the two small cases, few calls")
    args = parser.parse_args()
    set_blas_threads(1)
    with threadpool_limits(limits=1, user_api="blas"):
        for n, kd, calls, rounds in QUICK if args.quick else CASES:
            print(json.dumps(run(n, kd, calls, rounds)), flush=True)


if __name__ == "__main__":
    main()
