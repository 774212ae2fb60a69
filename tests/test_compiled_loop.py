"""The compiled step loop against the Python loop: the same steps, iterations and factorizations.

With the same factorization in both (the compiled band factorization, which
``integrate`` chooses for these narrow-band models in either loop) the two
loops evaluate the same kernels in the same sequence; what differs is only
the order of some floating-point sums (the residual M q'' + R and the
reduced tangent are summed in the iteration pattern's order in compiled
code, by scipy.sparse in Python). So the states agree to round-off
amplified by the Newton iterations of a short run: 1e-12 relative to the
largest coordinate, the counts exactly; the velocities and accelerations,
which carry the differences of q times gamma / (beta h) and 1 / (beta h^2), to
1e-12 of max|q| times these rates.
"""

import numpy as np
import pytest
from skfem import ElementHex1, ElementVector, MeshHex, MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.bodies.solid import SolidBody
from ancf_fem.solvers import EnergyConserving, Scheme, integrate
from ancf_fem.solvers.dynamics_result import Checkpoint
from dynamics_problems import Pendulum

SECTION = RectangularSection(height=0.02, width=0.01)
SQUARE = RectangularSection(height=0.02, width=0.02)  # a 3D cable has one bending stiffness
MATERIAL = Material(E=1e7, nu=0.0, rho=2000.0)
SCHEMES = {"generalized-alpha": Scheme.generalized_alpha(0.8), "HHT": Scheme.hht(0.1),
           "Newmark": Scheme.newmark()}
COUNTS = ("n_steps", "rejected_steps", "newton_iterations", "force_evaluations",
          "tangent_evaluations", "factorizations")


def cable_pendulum(n_elements=4, dim=2):
    """A cable pinned at node 0 (eliminated), released horizontally; 3D: along x, gravity -y."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))

    def line(x):
        zero = np.zeros_like(x)
        return (np.vstack([x, zero, zero][:dim]), np.vstack([np.ones_like(x), zero, zero][:dim]))
    body = Cable(mesh, cable_coordinates(mesh, line), SECTION if dim == 2 else SQUARE, MATERIAL)
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(body)
    system.spherical((body, 0), np.zeros(dim), name="pin")
    return system.reduce()


def beam_pendulum(n_elements=2):
    """A 3243 beam pinned at node 0, released horizontally."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    system = System(gravity=(0.0, -9.81, 0.0))
    body = system.add(Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)), SECTION,
                           MATERIAL))
    system.spherical((body, 0), np.zeros(3), name="pin")
    return system.reduce()


def both_loops(reduced, **options):
    """(compiled result, Python result) of the same run."""
    q0, v0 = reduced.initial_state()
    results = [integrate(reduced, q0, v0, progress=False, loop=loop, **options)
               for loop in ("compiled", "python")]
    assert [r.loop for r in results] == ["compiled", "python"]
    return results


def assert_same_run(compiled, python):
    for name in COUNTS:
        assert getattr(compiled, name) == getattr(python, name), name
    assert compiled.success and python.success
    np.testing.assert_array_equal(compiled.t, python.t)
    q = np.abs(python.q).max()
    np.testing.assert_allclose(compiled.q, python.q, rtol=0, atol=1e-12 * q, err_msg="q")
    # v and a change by gamma / (beta h) and 1 / (beta h^2) times the increments of q, so they
    # carry the round-off of q times these rates (gamma / beta <= 2.1, beta >= 1/4 in these
    # schemes; the energy-conserving scheme's are 2 / h and 2 / h^2)
    h = np.diff(python.t).min()
    for name, rate in (("v", 2.1 / h), ("a", 1 / (0.25 * h * h))):
        scale = np.abs(getattr(python, name)).max() + q * rate
        np.testing.assert_allclose(getattr(compiled, name), getattr(python, name), rtol=0,
                                   atol=1e-12 * scale, err_msg=name)


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("newton", ["full", "modified"])
def test_planar_cable_pendulum_same_in_both_loops(scheme, newton):
    compiled, python = both_loops(cable_pendulum(), t_end=0.06, h=2e-3, scheme=SCHEMES[scheme],
                                  newton=newton)
    assert compiled.n_steps == 30
    assert_same_run(compiled, python)


@pytest.mark.parametrize("model", ["3D cable", "3243 beam"])
def test_spatial_bodies_same_in_both_loops(model):
    reduced = cable_pendulum(dim=3) if model == "3D cable" else beam_pendulum()
    compiled, python = both_loops(reduced, t_end=0.02, h=2e-3, newton="modified")
    assert_same_run(compiled, python)


def test_store_every_and_callback_between_chunks():
    seen = []
    reduced = cable_pendulum()
    q0, v0 = reduced.initial_state()
    result = integrate(reduced, q0, v0, 0.05, 2e-3, store_every=4, progress=False,
                       callback=lambda t, q, v: seen.append(t))
    assert result.loop == "compiled"
    steps = round(0.05 / 2e-3)
    assert len(result.t) == 1 + steps // 4 + (steps % 4 > 0)
    np.testing.assert_array_equal(seen, result.t)
    python = integrate(reduced, q0, v0, 0.05, 2e-3, store_every=4, progress=False, loop="python")
    np.testing.assert_allclose(result.q, python.q, rtol=0, atol=1e-12 * np.abs(python.q).max())


def test_adaptive_halving_in_both_loops():
    """max_iterations=2 fails the first steps of 4e-3; halving (and growing) is the same in both."""
    compiled, python = both_loops(cable_pendulum(), t_end=0.04, h=8e-3, adaptive=True,
                                  max_iterations=3)
    assert compiled.rejected_steps > 0
    assert_same_run(compiled, python)


def test_a_failed_step_reports_as_the_python_loop():
    compiled, python = [integrate(cable_pendulum(), *cable_pendulum().initial_state(), 0.04,
                                  8e-3, max_iterations=1, progress=False, loop=loop)
                        for loop in ("compiled", "python")]
    assert not compiled.success and not python.success
    assert compiled.message == python.message
    assert "no convergence in max_iterations=1 iterations" in compiled.message


def crushed_solid():
    """Two Hex1 bricks clamped at x = 0 under 1e5 m/s^2: steps of 1e-2 s invert them."""
    mesh = MeshHex.init_tensor(np.linspace(0, 1, 3), np.linspace(0, 0.2, 2), np.linspace(0, 0.2, 2))
    body = SolidBody(mesh, Material(E=1e5, nu=0.3, rho=1e3), element=ElementVector(ElementHex1()))
    system = System(gravity=(0.0, -1e5, 0.0))
    system.add(body)
    nodes = np.flatnonzero(np.isclose(body.e0.reshape(-1, 3)[:, 0], 0.0))
    system.fix(body, (3 * nodes[:, None] + np.arange(3)).ravel())
    return system.reduce()


@pytest.mark.parametrize("adaptive", [False, True])
def test_an_inverted_solid_fails_or_backtracks_as_in_the_python_loop(adaptive):
    compiled, python = (integrate(crushed_solid(), *crushed_solid().initial_state(), 0.03, 1e-2,
                                  adaptive=adaptive, progress=False, loop=loop)
                        for loop in ("compiled", "python"))
    assert (compiled.loop, python.loop) == ("compiled", "python")
    assert compiled.success == python.success
    assert compiled.message == python.message
    for name in COUNTS:
        assert getattr(compiled, name) == getattr(python, name), name
    if not adaptive:
        assert "inadmissible state: e: not an admissible state: det F" in compiled.message
    else:
        assert compiled.rejected_steps > 0
        np.testing.assert_allclose(compiled.q, python.q, rtol=0,
                                   atol=1e-12 * np.abs(python.q).max())


H = 2.0**-9  # dyadic: the checkpoint time 16 H is reached exactly, as in the uninterrupted run


def assert_restart_continues(reduced, folder, loops):
    """A modified-Newton run to 32 H stopped at 16 H (its callback raises; the checkpoint keeps
    the state, in ``loops[0]``) and restarted (in ``loops[1]``) continues the uninterrupted run:
    the same iterations, one more factorization (the restore), the same end state (bit for bit
    in one loop, else to round-off: the residuals are summed in another order, see the module
    docstring). Stopped rather than run to 16 H, so that both parts have the scales of the
    whole run (they depend on t_end)."""
    q0, v0 = reduced.initial_state()
    whole = integrate(reduced, q0, v0, 32 * H, H, newton="modified", progress=False)
    path = folder / "run.npz"

    def stop(t, q, v):
        if t >= 16 * H:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt) as caught:
        integrate(reduced, q0, v0, 32 * H, H, newton="modified", checkpoint=path, callback=stop,
                  progress=False, loop=loops[0])
    first = caught.value.partial_result
    assert first.t[-1] == 16 * H
    rest = integrate(reduced, None, None, 32 * H, H, newton="modified", restart=path,
                     progress=False, loop=loops[1])
    assert (first.loop, rest.loop) == loops
    assert first.newton_iterations + rest.newton_iterations == whole.newton_iterations
    assert first.factorizations + rest.factorizations == whole.factorizations + 1
    if loops[0] == loops[1]:
        np.testing.assert_array_equal(rest.q[-1], whole.q[-1])
    else:
        np.testing.assert_allclose(rest.q[-1], whole.q[-1], rtol=0,
                                   atol=1e-12 * np.abs(whole.q).max())


@pytest.mark.parametrize("loops", [("compiled", "compiled"), ("python", "compiled"),
                                   ("compiled", "python")])
def test_a_restart_continues_the_modified_newton_run_exactly(tmp_path, loops):
    """The checkpoint keeps the factorized matrix and the last tangent (the round-off floor's)."""
    assert_restart_continues(cable_pendulum(), tmp_path, loops)


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_energy_conserving_steps_same_in_both_loops(newton):
    """The discrete gradient of a 3243 beam: a tangent at every iterate, band LU (unsymmetric)."""
    compiled, python = both_loops(beam_pendulum(), t_end=0.02, h=2e-3,
                                  scheme=EnergyConserving(), newton=newton)
    assert compiled.n_steps == 10
    assert compiled.tangent_evaluations == compiled.force_evaluations
    assert_same_run(compiled, python)


def test_where_the_compiled_loop_does_not_run():
    reduced = beam_pendulum()
    q0, v0 = reduced.initial_state()
    spun = spun_beam()
    energy = integrate(spun, *spun.initial_state(), 4e-3, 2e-3, scheme=EnergyConserving(),
                       progress=False)
    assert energy.loop == "python"
    with pytest.raises(ValueError, match="energy-conserving scheme run in Python"):
        integrate(spun, *spun.initial_state(), 4e-3, 2e-3, scheme=EnergyConserving(),
                  loop="compiled", progress=False)
    with pytest.raises(ValueError, match="linear_solver='sparse'"):
        integrate(reduced, q0, v0, 4e-3, 2e-3, linear_solver="sparse", loop="compiled",
                  progress=False)
    pendulum = Pendulum()
    with pytest.raises(ValueError, match="no compiled model"):
        integrate(pendulum, *pendulum.state(0.5, 0.0), 0.01, 1e-3, loop="compiled",
                  progress=False)
    with pytest.raises(ValueError, match="loop: expected one of"):
        integrate(reduced, q0, v0, 4e-3, 2e-3, loop="numba", progress=False)
    with pytest.raises(ValueError, match="linear_solver: expected one of"):
        integrate(reduced, q0, v0, 4e-3, 2e-3, linear_solver="dense", progress=False)


def test_a_time_dependent_load_is_taken_at_each_attempt():
    reduced = cable_pendulum()
    n = reduced.system.n_coordinates
    force = np.zeros(n)
    force[-3] = 5.0  # on the tip's y (the last node's r_y: [r, r_x] per node)
    reduced.system.add_load(lambda t: np.sin(40 * t) * force)
    assert reduced.compiled_model()[0].rheonomic is not None
    compiled, python = both_loops(reduced, t_end=0.03, h=2e-3, newton="modified")
    assert_same_run(compiled, python)
    still = integrate(cable_pendulum(), *cable_pendulum().initial_state(), 0.03, 2e-3,
                      newton="modified", progress=False)
    assert np.abs(compiled.q[-1] - still.q[-1]).max() > 1e-6  # the load moved it


def spun_beam():
    """A 3243 beam spun about z at its node 0 (a rheonomic elimination, g(t) and g''(t))."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    system = System(gravity=(0.0, -9.81, 0.0))
    body = system.add(Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)), SECTION,
                           MATERIAL))
    system.prescribed_rotation(body, 0, lambda t: (3.0 * t**2, 6.0 * t, 6.0))
    return system.reduce()


@pytest.mark.parametrize("adaptive", [False, True])
def test_a_prescribed_rotation_is_taken_at_each_attempt(adaptive):
    reduced = spun_beam()
    options = {"adaptive": True, "h": 2e-2, "max_iterations": 3} if adaptive else {"h": 2e-3}
    compiled, python = both_loops(reduced, t_end=0.08 if adaptive else 0.04, **options)
    if adaptive:
        assert compiled.rejected_steps > 0
    assert_same_run(compiled, python)


def test_a_load_added_after_a_run_is_taken():
    reduced = cable_pendulum()
    q0, v0 = reduced.initial_state()
    before = integrate(reduced, q0, v0, 4e-3, 2e-3, progress=False)
    force = np.zeros(reduced.system.n_coordinates)
    force[-3] = 5.0  # on the tip's y
    reduced.system.add_load(force)  # a constant load: the model is built again, still steady
    compiled, python = both_loops(reduced, t_end=4e-3, h=2e-3)
    assert reduced.compiled_model()[0].rheonomic is None
    assert_same_run(compiled, python)
    assert np.abs(compiled.q[-1] - before.q[-1]).max() > 1e-8  # the load moved it


def test_a_temperature_change_after_a_run_is_taken():
    reduced = cable_pendulum()
    q0, v0 = reduced.initial_state()
    cold = integrate(reduced, q0, v0, 4e-3, 2e-3, progress=False)
    reduced.system.bodies[0].assembler.set_thermal_strain(0.01)
    compiled, python = both_loops(reduced, t_end=4e-3, h=2e-3)
    assert_same_run(compiled, python)
    assert np.abs(compiled.q[-1] - cold.q[-1]).max() > 1e-6  # the heated cable moved otherwise


@pytest.mark.parametrize("loop", ["compiled", "python"])
@pytest.mark.parametrize("stop", [RuntimeError, KeyboardInterrupt])
def test_a_run_stopped_by_an_exception_keeps_its_checkpoint(tmp_path, loop, stop):
    """A callback's exception (or Ctrl-C) propagates, after the checkpoint of the last accepted
    state is written and with the run so far attached; the restart finishes the run."""
    reduced = cable_pendulum()
    q0, v0 = reduced.initial_state()
    path = tmp_path / "run.npz"

    def callback(t, q, v):
        if t > 10 * H - 1e-12:
            raise stop("stopped by the callback")
    with pytest.raises(stop) as caught:
        integrate(reduced, q0, v0, 32 * H, H, callback=callback, checkpoint=path,
                  progress=False, loop=loop)
    partial = caught.value.partial_result
    assert not partial.success and f"stopped at t = {10 * H:.6g}" in partial.message
    assert partial.t[-1] == 10 * H  # stored before its callback raised
    assert Checkpoint.load(path).t == 10 * H  # the last accepted state
    rest = integrate(reduced, None, None, 32 * H, H, restart=path, progress=False, loop=loop)
    whole = integrate(reduced, q0, v0, 32 * H, H, progress=False, loop=loop)
    np.testing.assert_allclose(rest.q[-1], whole.q[-1], rtol=0,
                               atol=1e-12 * np.abs(whole.q).max())


def test_an_unusable_checkpoint_path_is_refused_before_the_first_step(tmp_path):
    reduced = cable_pendulum()
    with pytest.raises(ValueError, match=r"checkpoint: expected a file path .* \(a folder\)"):
        integrate(reduced, *reduced.initial_state(), 4 * H, H, checkpoint=tmp_path,
                  progress=False)
