"""The compiled static Newton against the Python loop: the same steps, iterations, errors.

Both loops evaluate the same compiled kernels in the same sequence; what
differs is the linear solve (band Cholesky or LU in compiled code, LAPACK's
dense LU or SuperLU in Python), so the states agree to round-off amplified
by a few Newton iterations (1e-12 relative), the counts and load levels
exactly, the errors word for word.
"""

import numpy as np
import pytest
from skfem import MeshHex

from ancf_fem import Material
from ancf_fem.errors import InadmissibleStateError
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.bodies.solid import SolidBody
from ancf_fem.solvers import compiled_static
from ancf_fem.solvers.static import (ConvergenceError, UnconstrainedModesError,
                                     UnstableEquilibriumError, solve_static)
from ancf_fem.studies.scenes.cantilever import TIP_FORCE, build


def both_loops(assemble, e0, free, f_ext, **options):
    """(compiled result, Python result) of the same solve, checked to agree."""
    compiled = solve_static(assemble, e0, free, f_ext, loop="compiled", **options)
    python = solve_static(assemble, e0, free, f_ext, loop="python", **options)
    assert (compiled.loop, python.loop) == ("compiled", "python")
    assert compiled.load_levels == python.load_levels
    assert compiled.iterations == python.iterations
    assert compiled.total_iterations == python.total_iterations
    assert compiled.rejected_steps == python.rejected_steps
    assert np.linalg.norm(compiled.e - python.e) <= 1e-12 * np.linalg.norm(python.e)
    counts = [(r.stability.negative, r.stability.zero, r.stability.positive)
              for r in (compiled, python)]
    assert counts[0] == counts[1]
    assert set(compiled.seconds) == {"total"}
    if options.get("keep_history"):
        assert len(compiled.history) == len(python.history) == len(python.load_levels)
        for a, b in zip(compiled.history, python.history):
            assert np.linalg.norm(a - b) <= 1e-12 * np.linalg.norm(b)
    return compiled, python


def both_raise(error, assemble, e0, free, f_ext, **options):
    """The errors of both loops, checked to be of type ``error`` with the same message."""
    raised = []
    for loop in ("compiled", "python"):
        with pytest.raises(error) as info:
            solve_static(assemble, e0, free, f_ext, loop=loop, **options)
        raised.append(info.value)
    assert str(raised[0]) == str(raised[1])
    return raised


@pytest.mark.parametrize("element, n_elements", [("ElementCableANCF2222", 4),
                                                 ("ElementCableANCF2222", 9),
                                                 ("ElementBeamANCF3243", 2)])
def test_cantilever_scene(element, n_elements):
    body, free, load = build(element, n_elements)
    compiled, python = both_loops(body.internal_force_and_tangent, body.e0, free, load)
    assert compiled.stability.method == "band" and compiled.stability.stable


def test_rejected_steps_and_history():
    """Ten times the scene's load with 5 iterations a step: rejected steps, halved, regrown."""
    body, free, load = build("ElementCableANCF2222", 4)
    compiled, _ = both_loops(body.internal_force_and_tangent, body.e0, free, 10 * load,
                             max_iterations=5, keep_history=True)
    assert compiled.rejected_steps > 0 and len(compiled.load_levels) > 2


def test_more_load_steps_than_one_chunk_holds():
    body, free, load = build("ElementCableANCF2222", 2)
    compiled, _ = both_loops(body.internal_force_and_tangent, body.e0, free, load,
                             initial_step=0.01, max_step=0.01)
    assert len(compiled.load_levels) > compiled_static.CAPACITY


def block(law="neo-hookean"):
    """A unit Hex2 cube clamped on its face z = 0: body, free coordinates, unit load -z on z = 1."""
    mesh = MeshHex.init_tensor(*[np.linspace(0.0, 1.0, 2)] * 3)
    body = SolidBody(mesh, Material(E=1e3, nu=0.3, rho=1.0), law=law)
    z = body.e0[2::3]
    bottom = np.flatnonzero(np.isclose(z, 0.0))
    free = np.setdiff1d(np.arange(body.n_dofs), np.concatenate([3 * bottom + c for c in range(3)]))
    load = np.zeros(body.n_dofs)
    top = 3 * np.flatnonzero(np.isclose(z, 1.0)) + 2
    load[top] = -1.0 / top.size
    return body, free, load


def test_inadmissible_trials_are_cut_back_alike():
    """Neo-Hookean compression whose first Newton trials invert the cube (det F <= 0)."""
    body, free, load = block()
    compiled, _ = both_loops(body.internal_force_and_tangent, body.e0, free, 600 * load)
    refused = []

    def counting(e):  # a plain function: the Python loop, counting the refused trials
        try:
            return body.internal_force_and_tangent(e)
        except InadmissibleStateError:
            refused.append(e)
            raise
    counted = solve_static(counting, body.e0, free, 600 * load)
    assert refused and counted.total_iterations == compiled.total_iterations


def test_no_admissible_state_beyond_a_limit_load_is_reported_alike():
    """St. Venant-Kirchhoff compression beyond its limit load: the inadmissible-state message."""
    body, free, load = block("svk")
    error = both_raise(ConvergenceError, body.internal_force_and_tangent, body.e0, free,
                       300 * load)[0]
    assert "det F" in str(error) and error.reason == "inadmissible state"


def test_stalled_load_stepping_is_reported_alike():
    body, free, load = build("ElementCableANCF2222", 4)
    errors = both_raise(ConvergenceError, body.internal_force_and_tangent, body.e0, free,
                        10 * load, max_iterations=2, min_step=0.1)
    assert [(e.load_level, e.total_iterations, e.rejected_steps) for e in errors[:1]] == [
        (errors[1].load_level, errors[1].total_iterations, errors[1].rejected_steps)]


def test_inadmissible_start_is_refused_alike():
    body, free, load = block()
    e = body.e0.copy()
    e[2::3] *= -1.0  # mirrored: det F < 0 everywhere
    error = both_raise(ValueError, body.internal_force_and_tangent, e, free, load)[0]
    assert str(error).startswith("e_start: expected absolute coordinates of an admissible state")
    assert "det F" in str(error)


def test_free_floating_cable_is_refused_alike():
    body, _, load = build("ElementCableANCF2222", 3)
    free = np.arange(body.n_dofs)
    plain = both_raise(UnconstrainedModesError, body.internal_force_and_tangent, body.e0, free,
                       load)[0]
    described = both_raise(UnconstrainedModesError, body.internal_force_and_tangent, body.e0,
                           free, load, describe_modes=lambda modes: f"{modes.shape[1]} modes")[0]
    # a free planar cable has 3 rigid-body modes (two translations, one rotation)
    assert "leave 3 (largest at coordinates" in str(plain)
    assert "leave 3 (3 modes)" in str(described)


def test_unstable_straight_column_is_counted_by_inertia():
    """A straight cantilever under twice its buckling load, along its axis: one negative mode."""
    body, free, _ = build("ElementCableANCF2222", 4)
    load = body.point_force(1.0, (-2 * np.pi**2 / 4 * TIP_FORCE / 3, 0.0))  # P_cr = pi^2 EI / 4 L^2
    compiled, _ = both_loops(body.internal_force_and_tangent, body.e0, free, load)
    assert compiled.stability.negative == 1 and compiled.stability.method == "dense"
    for loop in ("compiled", "python"):
        with pytest.raises(UnstableEquilibriumError):
            solve_static(body.internal_force_and_tangent, body.e0, free, load, loop=loop,
                         require_stable=True)


def test_loop_is_validated_and_falls_back_where_it_cannot_compile():
    body, free, load = build("ElementCableANCF2222", 2)
    assemble, e0 = body.internal_force_and_tangent, body.e0
    with pytest.raises(ValueError, match=r"loop: expected one of \('auto', 'compiled', 'python'\)"):
        solve_static(assemble, e0, free, load, loop="fast")
    assert solve_static(assemble, e0, free, load, loop="compiled").loop == "compiled"
    assert solve_static(assemble, e0, free, load).loop == "python"  # "auto": Python for now
    state_load = lambda e: (np.zeros(e.size), 0 * assemble(e)[1])  # noqa: E731
    others = {"a function": (lambda e: assemble(e), {}),
              "verbose": (assemble, {"verbose": True}),
              "a state load": (assemble, {"state_load": state_load}),
              "the stock forms": (body.assemble_forms, {})}
    for name, (function, options) in others.items():
        with pytest.raises(ValueError, match="loop: expected 'auto' or 'python' for this solve"):
            solve_static(function, e0, free, load, loop="compiled", **options)
        assert solve_static(function, e0, free, load, **options).loop == "python", name


def test_a_subclass_that_changes_the_force_runs_in_python():
    class Stiffer(Cable):
        def internal_force_and_tangent(self, e):
            f, K = super().internal_force_and_tangent(e)
            return 2 * f, 2 * K

    body, free, load = build("ElementCableANCF2222", 2)
    stiffer = Stiffer(body.mesh, body.e0, body.section, body.material)
    with pytest.raises(ValueError, match="not the internal_force_and_tangent"):
        solve_static(stiffer.internal_force_and_tangent, stiffer.e0, free, load, loop="compiled")
    assert solve_static(stiffer.internal_force_and_tangent, stiffer.e0, free, load).loop == "python"
