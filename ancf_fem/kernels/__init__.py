"""Compiled (numba) kernels: pointwise laws, element force, tangent, energy and damping, patterns.

Arrays in, arrays out: nothing here knows scikit-fem or the model objects.
The weak forms of :mod:`ancf_fem.forms` define the physics; every kernel is
tested against their stock assembly (tests/test_kernels_*.py).

numba's cache is keyed on an entry point's own source file, so a change in
a function of another file that a cached caller inlined would leave stale
machine code (DESIGN.md, "Compiled core"). The cache therefore lives in a
folder named after a hash of every source file of this package:
``$NUMBA_CACHE_DIR/ancf_fem-<hash>`` if the variable is set, else
``~/.cache/ancf_fem/numba-<hash>``. ``NUMBA_DISABLE_JIT=1`` runs every
kernel as plain Python (slow; for debugging on small cases).
"""

import hashlib
import os
from pathlib import Path

import numba


def source_hash(folder=Path(__file__).parent):
    """Hash of the Python sources of ``folder`` (names and contents; default this package), 12 hex digits."""
    digest = hashlib.sha256()
    for path in sorted(Path(folder).glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:12]


def _cache_dir():
    base = os.environ.get("NUMBA_CACHE_DIR")
    if base:
        return str(Path(base) / f"ancf_fem-{source_hash()}")
    return str(Path.home() / ".cache" / "ancf_fem" / f"numba-{source_hash()}")


#: Where the compiled kernels are cached (set before any kernel module is imported).
CACHE_DIR = _cache_dir()
numba.config.CACHE_DIR = CACHE_DIR
