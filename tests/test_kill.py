"""A run killed with SIGKILL at any moment leaves its output usable.

A child process integrates a pinned cable pendulum with a :class:`SeriesWriter`
callback and a periodic checkpoint; the parent kills it (no cleanup runs) at
several moments while it writes. After each kill the ``.pvd`` index must be
complete XML that lists only VTU files that exist and load, the checkpoint
must load, and a restart from it with ``resume=True`` must run to the end
and leave one series: every listed time once, in order, every listed file
present. The kill moments are counted in written states, not in seconds, so
that they fall inside the run on a slow or loaded machine.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import meshio
import numpy as np
import pytest

from ancf_fem.model.output.series import SeriesWriter
from ancf_fem.solvers import integrate

TESTS = Path(__file__).parent
H, T_END, CHECKPOINT_EVERY = 2.0**-9, 2.0, 8

CHILD = textwrap.dedent("""
    import sys
    sys.path.insert(0, {tests!r})
    from test_io import pendulum_cable
    from ancf_fem.model.output.series import SeriesWriter
    from ancf_fem.solvers import integrate
    reduced = pendulum_cable()
    q0, v0 = reduced.initial_state()
    writer = SeriesWriter(reduced, {folder!r})
    integrate(reduced, q0, v0, {t_end!r}, {h!r}, callback=writer, checkpoint={checkpoint!r},
              checkpoint_every={every!r}, loop="python", progress=False)
""")


def listed(folder):
    """(time, file) entries of the index, parsed as XML (raises if the file is not complete)."""
    root = ElementTree.parse(folder / "state.pvd").getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def states_now(folder):
    """The number of states whose VTU the child has begun to write.

    Counted from the files, not the index: a reader concurrent with the
    index's single small write can see it half written (only what a
    finished or killed write leaves must be whole).
    """
    return len(list(folder.glob("state_*_body0.vtu")))


def run_and_kill(folder, checkpoint, after_states):
    """Start the child, SIGKILL it once it writes state ``after_states``; True if it was killed."""
    code = CHILD.format(tests=str(TESTS), folder=str(folder), checkpoint=str(checkpoint),
                        t_end=T_END, h=H, every=CHECKPOINT_EVERY)
    child = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE)
    deadline = time.monotonic() + 600  # a cold numba cache compiles the kernels first
    while states_now(folder) < after_states and child.poll() is None:
        if time.monotonic() > deadline:
            child.kill()
            pytest.fail("the child wrote no states within 600 s")
        time.sleep(0.002)
    if child.poll() is not None:
        raise AssertionError(f"the child ended before the kill: {child.stderr.read().decode()}")
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    child.stderr.close()
    return child.returncode == -signal.SIGKILL


def assert_usable(folder):
    """Every indexed file exists and loads with the point data of a state ([] before the first index)."""
    if not (folder / "state.pvd").exists():  # killed before the first state was indexed
        return []
    entries = listed(folder)
    times = [t for t, _ in entries]
    assert times == sorted(set(times))
    for _, file in entries:
        mesh = meshio.read(folder / file)
        assert np.isfinite(mesh.point_data["displacement"]).all()
    return entries


@pytest.mark.parametrize("after_states", [1, 40, 150])
def test_a_killed_run_leaves_a_valid_series_and_checkpoint_that_resume(tmp_path, after_states):
    folder, checkpoint = tmp_path / "series", tmp_path / "run.npz"
    assert run_and_kill(folder, checkpoint, after_states)
    killed = assert_usable(folder)
    assert len(killed) >= after_states - 1  # the state being written at the kill may be missing
    from test_io import pendulum_cable
    reduced = pendulum_cable()
    if not checkpoint.exists():  # killed before the first checkpoint: start over, resumed
        assert len(killed) <= CHECKPOINT_EVERY + 1
        q0, v0 = reduced.initial_state()
        start = {"q0": q0, "v0": v0}
    else:
        start = {"q0": None, "v0": None, "restart": checkpoint}
    t_stop = (killed[-1][0] if killed else 0.0) + 4 * CHECKPOINT_EVERY * H  # a short continuation
    writer = SeriesWriter(reduced, folder, resume=True)
    result = integrate(reduced, t_end=t_stop, h=H, callback=writer, progress=False, **start)
    assert result.success
    entries = assert_usable(folder)
    times = np.array([t for t, _ in entries])
    assert times[0] == 0.0 and times[-1] == pytest.approx(t_stop, abs=1e-12)
    np.testing.assert_allclose(np.diff(times), H, rtol=1e-9)
    files = [file for _, file in entries]
    assert len(set(files)) == len(files)
    assert {p.name for p in folder.glob("*.vtu")} >= set(files)
