"""What a result records about its run: versions, commit, machine and threads.

:func:`run_provenance` is the report's header (and its ``provenance.json``); the result rows
of the studies record :func:`package_version` and :func:`blas_threads` themselves.
"""

import importlib.metadata
import os
import platform
import subprocess
from pathlib import Path

__all__ = ["blas_threads", "describe", "package_version", "run_provenance"]

#: The distributions whose versions a run records (None where not installed).
DISTRIBUTIONS = ("ancf_fem", "numpy", "scipy", "scikit-fem", "numba", "exudyn")


def package_version(distribution="ancf_fem"):
    """The installed version of ``distribution``, None if it is not installed."""
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return None


def blas_threads() -> str:
    """``OPENBLAS_NUM_THREADS`` as the caller set it, ``"default"`` if unset."""
    return os.environ.get("OPENBLAS_NUM_THREADS", "default")


def _commit():
    """``git describe``-like: the commit of the source tree, with ``-dirty`` for local changes;
    None outside a git checkout (an installed wheel)."""
    source = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(source), "rev-parse", "--short=12", "HEAD"],
                              capture_output=True, text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(source), "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True, text=True,
                               timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "")


def _cpu_model():
    """The CPU's model name (Linux /proc/cpuinfo), else what ``platform`` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _numba_threads():
    try:
        import numba
    except ImportError:
        return None
    return int(numba.config.NUMBA_NUM_THREADS)


def run_provenance(workers=1):
    """The record of a run: commit, versions, Python, machine, CPU, BLAS and numba threads,
    and the number of worker processes (``workers``) that ran its cases."""
    return {"commit": _commit(),
            "versions": {name: package_version(name) for name in DISTRIBUTIONS},
            "python": platform.python_version(),
            "machine": f"{platform.system()} {platform.machine()}",
            "cpu": _cpu_model(),
            "cpus": os.cpu_count(),
            "blas_threads": blas_threads(),
            "numba_threads": _numba_threads(),
            "workers": workers}


def describe(record, workers_note=""):
    """The lines of a Markdown (or RST) list that say what :func:`run_provenance` recorded;
    ``workers_note`` is appended to the workers' count."""
    versions = ", ".join(f"{name} {version}" if version else f"{name} not installed"
                         for name, version in record["versions"].items())
    workers = f"{record['workers']}" + (f", {workers_note}" if workers_note else "")
    return [f"- commit: {record['commit'] or 'not a git checkout (an installed package)'}",
            f"- versions: {versions}",
            f"- machine: {record['machine']}, {record['cpu']}, {record['cpus']} CPUs, "
            f"Python {record['python']}",
            f"- threads: BLAS {record['blas_threads']} (OPENBLAS_NUM_THREADS), numba "
            f"{record['numba_threads']} (its kernels are serial); workers: {workers}"]
