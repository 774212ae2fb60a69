"""Bad input at the public boundary: each raises a clear error that names the argument.

A table of (entry point, bad call, exception type, fragment of its message), by entry point,
for the classes of issue 18 covered so far: indices that are not integers (numpy would
truncate floats and read booleans as 0 and 1), non-finite values that comparisons written as
``x > tol`` let pass, lengths a constraint cannot keep, and user functions of time of the
wrong shape.
"""

import numpy as np
import pytest
from skfem import ElementQuad1, ElementVector, MeshHex, MeshLine1

from ancf_fem import Beam, Material, RectangularSection, System, straight_beam
from ancf_fem.elements import cable_coordinates
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.loads.moments import nodal_moment, tangent_moment
from ancf_fem.model.system.nonlinear_constraints import NonlinearConstraint
from ancf_fem.model.output.series import SeriesWriter
from ancf_fem.model.output.results import material_point
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.model.bodies.solid import SolidBody
from ancf_fem.solvers import integrate
from ancf_fem.solvers.static import solve_static


def beam_system():
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    system = System(gravity=(0.0, -9.81, 0.0))
    body = system.add(Beam(mesh, straight_beam(mesh), RectangularSection(0.02, 0.02),
                           Material(1e7, 0.3, 1e3)))
    return system, body


def ball_system():
    system = System(gravity=(0.0, -9.81, 0.0))
    ball = system.add(RigidBody(1.0, 0.01 * np.eye(3), position=(1.0, 0.0, 0.0)))
    return system, ball


def nan_initial_state():
    system, body = beam_system()
    system.clamp(body, 0)
    e = system.e0.copy()
    e[-1] = np.nan
    system.reduce().initial_state(e)


def static_float_free():
    system, body = beam_system()
    problem = system.reduce().static_problem()
    solve_static(problem.assemble, problem.start, np.arange(6) + 0.0, problem.f_ext)


def nan_motion():
    system, body = beam_system()
    system.prescribe(body, [0], lambda t: (np.array([np.nan]), np.zeros(1), np.zeros(1)))
    system.reduce()


def fix_with(dofs):
    system, body = beam_system()
    system.fix(body, dofs)


def prescribe_with(dofs):
    """A motion of one coordinate for ``dofs``; evaluated by reduce()."""
    system, body = beam_system()
    system.prescribe(body, dofs, lambda t: (np.zeros(1), np.zeros(1), np.zeros(1)))
    system.reduce()


def distance_with(length, name=None):
    system, ball = ball_system()
    system.distance((ball, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), length=length, name=name)


def cable_on(points, elements):
    """A planar cable along x on the line mesh of ``points`` (arc lengths) and ``elements``."""
    mesh = MeshLine1(np.array([points], dtype=float), np.array(elements))
    e0 = cable_coordinates(mesh, lambda x: (np.vstack([x, 0 * x]), np.vstack([1 + 0 * x, 0 * x])))
    Cable(mesh, e0, RectangularSection(0.02, 0.02), Material(1e7, 0.3, 1e3))


def solid_on(change):
    """A SolidBody on a 2 x 1 x 1 brick mesh whose element array ``change`` modifies."""
    mesh = MeshHex.init_tensor(np.linspace(0, 2, 3), np.linspace(0, 1, 2), np.linspace(0, 1, 2))
    SolidBody(MeshHex(mesh.p, change(mesh.t.copy())), Material(1e7, 0.3, 1e3))


def swap_two_nodes(t):
    t[[0, 1], 1] = t[[1, 0], 1]
    return t


def joint(call):
    """``call(system, beam, ball, cable)`` on a system of a beam, a rigid ball and a cable."""
    def run():
        system, body = beam_system()
        ball = system.add(RigidBody(1.0, 0.01 * np.eye(3), position=(2.0, 0.0, 0.0)))
        mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
        cable = system.add(Cable(mesh, cable_coordinates(mesh, lambda x: (
            np.vstack([x, 0 * x]), np.vstack([1 + 0 * x, 0 * x]))),
            RectangularSection(0.02, 0.02), Material(1e7, 0.3, 1e3)))
        call(system, body, ball, cable)
    return run


def restart_from(text):
    """integrate restarted from a file that is not a checkpoint."""
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        path = f"{folder}/run.npz"
        with open(path, "w") as file:
            file.write(text)
        system, ball = ball_system()
        reduced = system.reduce()
        integrate(reduced, None, None, 0.01, 1e-3, restart=path, progress=False)


def moment_on(body):
    nodal_moment(body, 0, (0.0, 0.0, 1.0))


def clamped_beam():
    system, body = beam_system()
    system.clamp(body, 0)
    return system, system.reduce()


def static_with(**options):
    """solve_static of the clamped beam with ``options``."""
    problem = clamped_beam()[1].static_problem()
    solve_static(problem.assemble, options.pop("e_start", problem.start), problem.free,
                 problem.f_ext, **options)


def integrate_with(**options):
    _, reduced = clamped_beam()
    integrate(reduced, *reduced.initial_state(), 0.01, 1e-3, progress=False, **options)


BAD_CALLS = [
    ("spherical", joint(lambda s, b, r, c: s.spherical((b, 0), (0, 0, 0), name=3)), TypeError,
     "name: expected a non-empty str, got int 3"),
    ("distance", lambda: distance_with(1.0, name=""), TypeError,
     "name: expected a non-empty str, got str ''"),
    ("material_point", lambda: material_point(beam_system()[1], beam_system()[1].e0), TypeError,
     r"where: expected the point \(s, and optionally"),
    ("set_temperature_change", lambda: beam_system()[1].set_temperature_change(lambda X: "hot"),
     TypeError, r"change\(X\): expected an array of numbers, got str"),
    ("revolute", joint(lambda s, b, r, c: s.revolute((b, 0), (0, 0, 0), (0, 0, 1),
                                                     eliminate="no")), TypeError,
     "eliminate: expected True or False, got str 'no'"),
    ("fix", joint(lambda s, b, r, c: s.fix(b, [0], eliminate=0)), TypeError,
     "eliminate: expected True or False, got int 0"),
    ("integrate", lambda: integrate_with(adaptive="yes"), TypeError,
     "adaptive: expected True or False"),
    ("solve_static", lambda: static_with(verbose=1), TypeError, "verbose: expected True or False"),
    ("solve_static", lambda: static_with(min_step=0.5, max_step=0.1), ValueError,
     r"max_step: expected a finite number in \[initial_step = 1, 1\], got 0.1"),
    ("solve_static", lambda: static_with(e_start=np.zeros(3)), ValueError,
     r"e_start, f_ext: expected vectors of one size N .*, got 3 and 24"),
    ("SeriesWriter", lambda: SeriesWriter(clamped_beam()[1], "unused", resume="no"), TypeError,
     "resume: expected True or False"),

    ("straight_beam", lambda: straight_beam(MeshHex()), TypeError,
     "mesh: expected a skfem.MeshLine1"),
    ("cable_coordinates", lambda: cable_coordinates(MeshLine1(), lambda x: x), ValueError,
     r"centreline: expected a function returning \(r, r_x\)"),
    ("SeriesWriter", lambda: SeriesWriter(clamped_beam()[0], "unused"), TypeError,
     r"reduced: expected a ReducedSystem \(system.reduce\(\)\), got System"),
    ("reduce", lambda: clamped_beam()[0].reduce(t0=np.nan), ValueError,
     "t0: expected a finite number"),
    ("coordinates", lambda: clamped_beam()[1].coordinates(np.zeros(3), 0.0), ValueError,
     "q: expected a vector of the 24 independent coordinates, got shape"),
    ("nodal_moment", lambda: moment_on(RigidBody(1.0, 0.01 * np.eye(3))), TypeError,
     r"beam: expected a fully parameterized body \(a Beam, PlanarBeam, Plate or Brick\), got "
     r"a RigidBody: "
     r"a rigid body takes body.moment\(M\)"),
    ("nodal_moment", joint(lambda s, b, r, c: moment_on(c)), TypeError,
     r"got a Cable: a cable's node takes cable.moment\(node, M\)"),
    ("tangent_moment", lambda: tangent_moment([2.0, 3.0], 8, 1.0), TypeError,
     "gradient_dofs: expected integer indices"),
    ("integrate", lambda: restart_from("not a checkpoint"), ValueError,
     "restart: expected a checkpoint file written by integrate"),
    ("SolidBody", lambda: SolidBody(MeshHex.init_tensor(*[np.linspace(0, 1, 2)] * 3),
                                    Material(1e7, 0.3, 1e3), element=ElementVector(ElementQuad1())),
     TypeError, r"element: expected a vector element of the mesh's cell \(RefHex\)"),
    ("revolute", joint(lambda s, b, r, c: s.revolute((b, 0), (0, 0, 0), (0, 0, 0))), ValueError,
     r"axis: expected a nonzero direction, got \[0.0, 0.0, 0.0\]"),
    ("revolute", joint(lambda s, b, r, c: s.revolute((b, 0), (0, 0, 0), (np.nan, 0, 1))),
     ValueError, "axis: expected finite entries"),
    ("revolute", joint(lambda s, b, r, c: s.revolute((c, 0), (0, 0, 0), (0, 0, 1))), TypeError,
     "a: expected a body with material directions .* got a Cable"),
    ("prescribed_rotation", joint(lambda s, b, r, c: s.prescribed_rotation(
        b, 0, lambda t: (t, 1.0, 0.0), axis=(0, 0, 0))), ValueError,
     "axis: expected a nonzero direction"),
    ("prescribed_rotation", joint(lambda s, b, r, c: s.prescribed_rotation(
        c, 0, lambda t: (t, 1.0, 0.0))), TypeError,
     "body: expected a rigid body or a 3D beam .* got a Cable of 2-vectors"),
    ("clamp", joint(lambda s, b, r, c: s.clamp(r, 0)), TypeError,
     "body: expected a beam, cable or solid for clamp, got a RigidBody: fix a rigid"),
    ("spherical", joint(lambda s, b, r, c: s.spherical((0.0, 0.0, 0.0), (b, 0))), TypeError,
     r"a: expected a body point \(body, point\), got tuple"),
    ("spherical", joint(lambda s, b, r, c: s.spherical((b, 0), (RigidBody(1.0, np.eye(3)), 0))),
     ValueError, "body: expected a body added to this system"),
    ("add", joint(lambda s, b, r, c: s.add(RigidBody)), TypeError,
     "body: expected a body \\(an instance\\), got the class RigidBody"),
    ("Cable", lambda: cable_on([0.0, 0.5, 0.5, 1.0], [[0, 1, 2], [1, 2, 3]]), ValueError,
     "element 1 has length 0.0"),
    ("Cable", lambda: cable_on([0.0, 0.5, 0.4, 1.0], [[0, 2], [1, 3]]), ValueError,
     "elements 0 and 1 overlap"),
    ("Cable", lambda: Cable(MeshHex(), np.zeros(8), RectangularSection(0.02, 0.02),
                            Material(1e7, 0.3, 1e3)), TypeError, "mesh: expected a skfem.MeshLine1"),
    ("SolidBody", lambda: solid_on(lambda t: np.hstack([t, t[:, :1]])), ValueError,
     r"elements \[0, 2\] on the same nodes"),
    ("SolidBody", lambda: solid_on(swap_two_nodes), ValueError,
     "det DF of one strict sign in every element"),
    ("fix", lambda: fix_with([0.0, 1.0]), TypeError, "dofs: expected integer indices"),
    ("fix", lambda: fix_with([True, False]), TypeError, "dofs: expected integer indices"),
    ("fix", lambda: fix_with([0, 0]), ValueError, "dofs: expected unique indices"),
    ("fix", lambda: fix_with([99]), ValueError, r"dofs: expected indices in \[0, 36\)"),
    ("prescribe", lambda: prescribe_with(np.array([1.5])), TypeError,
     "dofs: expected integer indices"),
    ("prescribe", lambda: prescribe_with([0, 1]), ValueError,
     r"motion: expected a function of t returning a finite array of shape \(2,\)"),
    ("solve_static", static_float_free, TypeError, "free: expected integer indices"),
    ("initial_state", nan_initial_state, ValueError, "e: expected a finite vector"),
    ("prescribe", nan_motion, ValueError, r"motion: .* got shape \(1,\) with non-finite entries"),
    ("distance", lambda: distance_with(0.0), ValueError, "join them with spherical"),
    ("distance", lambda: distance_with(np.nan), ValueError, "length: expected a finite distance"),
    ("add_load", lambda: beam_system()[0].add_load(np.full(36, np.inf)), ValueError,
     r"load: expected a finite vector of shape \(36,\), got shape \(36,\) with non-finite"),
]


@pytest.mark.parametrize("entry, call, error, fragment", BAD_CALLS,
                         ids=[f"{entry}: {fragment[:30]}" for entry, _, _, fragment in BAD_CALLS])
def test_bad_input_raises_a_clear_error(entry, call, error, fragment):
    with pytest.raises(error, match=fragment):
        call()


def inverted(e):
    """The 3D coordinates e (3-vectors, x first) mirrored through x = 0: det F < 0 everywhere."""
    e = np.array(e, dtype=float)
    e.reshape(-1, 3)[:, 0] *= -1
    return e


def test_results_refuse_the_states_and_points_the_forces_refuse():
    """material_point at an inverted state raises as the forces do (it reported stress 0)."""
    from ancf_fem.errors import InadmissibleStateError
    from ancf_fem.model.output.results import material_point
    system, beam = beam_system()
    with pytest.raises(InadmissibleStateError):
        beam.internal_force(inverted(beam.e0))
    with pytest.raises(InadmissibleStateError, match=r"det F = .* <= 0 at s = 0.5"):
        material_point(beam, inverted(beam.e0), 0.5)
    mesh = MeshHex.init_tensor(np.linspace(0, 2, 3), np.linspace(0, 1, 2), np.linspace(0, 1, 2))
    solid = SolidBody(mesh, Material(1e7, 0.3, 1e3))
    with pytest.raises(InadmissibleStateError, match=r"det F = .* <= 0 at X = \[1.0, 0.5"):
        material_point(solid, inverted(solid.e0), (1.0, 0.5, 0.5))
    with pytest.raises(ValueError, match="X: expected a reference position inside the body"):
        material_point(solid, solid.e0, (5.0, 0.5, 0.5))


class Sphere(NonlinearConstraint):
    """|r|^2 = 1 of a ball's reference point, as a user writes it; ``scalar_residual`` returns a
    number instead of an array of shape (1,)."""

    def __init__(self, scalar_residual=False):
        super().__init__(np.arange(12), 1, name="sphere")
        self.scalar_residual = scalar_residual

    def residual(self, x, t):
        value = x[:3] @ x[:3] - 1.0
        return value if self.scalar_residual else np.array([value])

    def jacobian(self, x, t):
        J = np.zeros((1, x.size))
        J[0, :3] = 2 * x[:3]
        return J

    def hessian(self, x, multipliers, t):
        H = np.zeros((x.size, x.size))
        H[:3, :3] = 2 * multipliers[0] * np.eye(3)
        return H

    def gamma(self, x, xdot, t):
        return np.array([-2 * xdot[:3] @ xdot[:3]])


def test_a_users_constraint_of_the_wrong_shape_is_named():
    system, ball = ball_system()
    system.add_constraint(Sphere(scalar_residual=True))
    with pytest.raises(ValueError, match=r"constraint 'sphere': expected residual to return a "
                                         r"finite array of shape \(1,\), got shape \(\)"):
        system.reduce()
    system, ball = ball_system()
    constraint = Sphere()
    constraint.indices = constraint.indices + 0.0
    with pytest.raises(TypeError, match="constraint.indices: expected integer indices"):
        system.add_constraint(constraint)
    system, ball = ball_system()
    system.add_constraint(Sphere())
    reduced = system.reduce()  # the well-formed one runs
    assert integrate(reduced, *reduced.initial_state(), 4e-3, 2e-3, progress=False).success
