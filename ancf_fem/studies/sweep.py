"""Independent cases of a sweep: in turn in this process, or in parallel on dask.distributed.

:func:`run_cases` runs a list of :class:`Case` s and returns their results in case order,
whatever order they finish in. With ``workers > 1`` or a ``scheduler`` address it submits
them to a dask.distributed cluster (the optional extra ``sweeps``): a local cluster of
``workers`` processes with one thread each and one BLAS thread, so that a case runs alone in
its process and its timings are its own, or the cluster at ``scheduler``. Without dask, or
with ``workers=1``, the cases run in turn here.

A case that raises does not stop the sweep: its result is a :class:`Failure` with the
exception's type, message and traceback. With ``stream``, one JSON line per case is appended
to that file as soon as the case ends (its index, name, seconds and failure, if any), so that
a sweep stopped part way leaves the record of what ended.
"""

from __future__ import annotations

import importlib.util
import json
import os
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from ..validation import instance, positive_int

__all__ = ["Case", "Failure", "dask_available", "run_cases"]

#: The BLAS thread variables a local cluster's workers start with (one thread each).
WORKER_ENVIRONMENT = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@dataclass(frozen=True)
class Case:
    """One independent computation: ``function(*arguments)``, named ``name``."""

    name: str
    function: Callable
    arguments: tuple = ()


@dataclass(frozen=True)
class Failure:
    """The result of a case that raised: its name, ``"Type: message"`` and the traceback."""

    name: str
    error: str
    traceback: str


def dask_available() -> bool:
    """True if dask.distributed can be imported (the ``sweeps`` extra)."""
    return importlib.util.find_spec("distributed") is not None


def run_cases(cases, *, workers: int = 1, scheduler: str | None = None,
              stream: Path | None = None) -> list[Any]:
    """The results of ``cases`` in their order (a :class:`Failure` for a case that raised).

    ``workers``: processes of a local dask cluster (1: in turn in this process);
    ``scheduler``: the address of a running dask scheduler instead (``workers`` is then
    ignored); ``stream``: a file to append one JSON line to as each case ends.
    """
    cases = list(cases)
    for k, case in enumerate(cases):
        instance(f"cases[{k}]", case, Case, "an ancf_fem.studies.sweep.Case")
    workers = positive_int("workers", workers)
    if scheduler is not None:
        instance("scheduler", scheduler, str, "the address of a dask scheduler")
    if (workers > 1 or scheduler is not None) and not dask_available():
        raise ImportError("workers, scheduler: a parallel sweep needs dask.distributed "
                          "(pip install -e .[sweeps]); pass workers=1 to run in turn")
    record = _Stream(stream)
    if workers == 1 and scheduler is None:
        results = []
        for index, case in enumerate(cases):
            results.append(_timed(case))
            record.write(index, case, results[-1])
        return [result for result, _ in results]
    return _on_dask(cases, workers, scheduler, record)


def _timed(case):
    """(result or Failure, seconds) of one case."""
    start = time.perf_counter()
    try:
        result = case.function(*case.arguments)
    except Exception as error:  # a failed case is recorded; the sweep goes on
        result = Failure(case.name, f"{type(error).__name__}: {error}", traceback.format_exc())
    return result, time.perf_counter() - start


def _on_dask(cases, workers, scheduler, record):
    from distributed import Client, LocalCluster, as_completed
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               env=WORKER_ENVIRONMENT, dashboard_address=None)
        client = Client(cluster)
    else:
        cluster, client = None, Client(scheduler)
    try:
        futures = {client.submit(_timed, case, key=f"case-{index}-{os.getpid()}-{time.time_ns()}",
                                 pure=False): index for index, case in enumerate(cases)}
        results = [None] * len(cases)
        for future in as_completed(futures):
            index = futures[future]
            results[index] = future.result()
            record.write(index, cases[index], results[index])
        return [result for result, _ in results]
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


class _Stream:
    """Appends one JSON line per ended case to ``path`` (nothing if None)."""

    def __init__(self, path):
        self.path = None if path is None else Path(path)

    def write(self, index, case, outcome):
        if self.path is None:
            return
        result, seconds = outcome
        line = {"index": index, "case": case.name, "seconds": seconds,
                "failed": result.error if isinstance(result, Failure) else None}
        with open(self.path, "a") as file:
            file.write(json.dumps(line) + "\n")
