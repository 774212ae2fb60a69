"""numba's cache of the kernels: keyed on the sources of ancf_fem/kernels/, reused by a new process."""

import json
import os
import shutil
import subprocess
import sys

from ancf_fem import kernels

#: A process that builds a small beam, evaluates it, and prints where the cache is and what the
#: continuum kernel's dispatcher found in it.
SCRIPT = """
import json
import numpy as np
from skfem import MeshLine1
from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.kernels import CACHE_DIR, continuum
mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
beam = Beam(mesh, straight_beam(mesh), RectangularSection(0.05, 0.03), Material(1e9, 0.3, 1e3))
beam.internal_force_and_tangent(beam.e0)
stats = continuum.internal_forces.stats
print(json.dumps({"cache": CACHE_DIR, "hits": sum(stats.cache_hits.values()),
                  "misses": sum(stats.cache_misses.values())}))
"""


def run(cache):
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    environment.pop("NUMBA_DISABLE_JIT", None)
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=environment, capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_second_process_loads_the_compiled_kernels(tmp_path):
    """The first process compiles and saves (a miss), the second loads the machine code (a hit),
    both under $NUMBA_CACHE_DIR/ancf_fem-<hash of the kernels' sources>."""
    first, second = run(tmp_path), run(tmp_path)
    assert first["cache"] == second["cache"] == str(tmp_path / f"ancf_fem-{kernels.source_hash()}")
    assert first["misses"] >= 1 and first["hits"] == 0
    assert second["hits"] >= 1 and second["misses"] == 0


def test_a_change_of_any_kernel_source_changes_the_cache_folder(tmp_path):
    """A kernel inlined from another file is not seen by numba's own cache key (its caller's
    file): any change in the package moves the whole cache to a new folder."""
    copy = tmp_path / "kernels"
    shutil.copytree(os.path.dirname(kernels.__file__), copy)
    before = kernels.source_hash(copy)
    assert before == kernels.source_hash()
    laws = copy / "laws.py"
    laws.write_text(laws.read_text() + "\n# a change\n")
    assert kernels.source_hash(copy) != before


def test_warm_up_compiles_every_kernel():
    """After ``warm_up`` every compiled entry point has machine code for the library's arguments
    (the force-only, tangent and damping variants of both kernels, the patterns)."""
    from ancf_fem.kernels import cable, continuum, pattern
    from ancf_fem.warmup import warm_up

    assert warm_up() > 0
    entry_points = [continuum.internal_forces, continuum.strain_energy, continuum.damping_forces,
                    pattern._build, cable.planar_cable_forces, cable.spatial_cable_forces,
                    cable.planar_cable_damping, cable.reference_measures]
    assert [f.__name__ for f in entry_points if not f.signatures] == []


def test_the_warm_up_command_prints_one_json_line():
    """``python -m ancf_fem.warmup`` (the README's command) reports its seconds and the cache."""
    done = subprocess.run([sys.executable, "-m", "ancf_fem.warmup"], capture_output=True,
                          text=True, check=True)
    row = json.loads(done.stdout)
    assert row["name"] == "warm_up" and row["seconds"] > 0 and row["cache"] == kernels.CACHE_DIR
