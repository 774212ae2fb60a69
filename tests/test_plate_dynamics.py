"""Dynamics and joints of the plate 3443 and the brick 3843 (issue 21, deliverable 8), and the
integrators on the shell 3423 (issue 22, item 4).

Three claims, each against a number that a wrong implementation would miss by orders of
magnitude:

1. Every integrator runs the three elements and meets its order: a cantilever of two elements set
   moving along its first mode, against an explicit DOP853 reference. The tip error falls by
   2^p when the step halves, p = 2 for generalized-alpha, HHT, the trapezoidal Newmark rule
   and the energy-conserving scheme, p = 1 for Newmark with gamma > 1/2; the energy error
   converges at the same order, except that the energy-conserving scheme keeps the energy to
   the Newton tolerance (bound below) and DOP853 to its own tolerance.
2. A free plate that flaps and spins keeps its energy and angular momentum to the Newton
   tolerance over 250 energy-conserving steps, while generalized-alpha (rho_inf = 0.8) loses
   a few thousandths of the energy over the same steps.
3. Joints (Shabana (2023), sec. 5.10, 6.7 and eq. 1): a plate welded to a beam
   (``rigid_connection``, through the gradient transformation J_a J0_a^-1 = J_b J0_b^-1) and
   carrying a rigid body on a ball joint (``spherical``) keeps its joint equations along a run,
   eliminated or with multipliers, and the multipliers are the reactions of Newton's law;
   an L-shaped plate-beam junction carries a moment as the linear theory says, to round-off.

The energy-conserving step changes the total energy H by (q - q_n) . r - lambda . (C(q) -
C(q_n)), r the residual of the step equations (:mod:`ancf_fem.solvers.energy_conserving`),
with max|r| <= tol F and max|C| <= tol G after each accepted step (the force and constraint
scales of :func:`~ancf_fem.solvers.implicit.integrate`); so over a run

    |H_N - H_0| <= sum_n |q_n+1 - q_n|_1 tol F + sum_n |lambda_n|_1 2 tol G.

Its angular momentum L = sum_ab Ms_ab e_a x e'_b (M = Ms (x) I3, e_a the nodal 3-vectors)
changes per step by h sum_a e_m,a x r_a exactly (Simo and Tarnow 1992: the internal force
F_m S_a with S_a symmetric has no moment about the origin), so |dL| <= h |e_m|_1 tol F.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve
from skfem import MeshHex, MeshLine1, MeshQuad

from ancf_fem import (Beam, Brick, Material, Plate, RectangularSection, RigidBody, Shell, System,
                      flat_coordinates, nodal_coordinates, rigid_motion_velocities,
                      shell_coordinates, straight_beam)
from ancf_fem.solvers import EnergyConserving, Scheme, integrate, integrate_explicit, modal_analysis

SOFT = Material(E=1e7, nu=0.3, rho=1000.0)
#: The Newton tolerance of the runs (integrate's default).
TOL = 1e-10
EPS = np.finfo(float).eps


def total_energy(result):
    """Kinetic plus gravitational plus strain energy at the stored states."""
    return sum(result.energies[name] for name in ("kinetic", "gravitational", "strain"))


def energy_bound(result):
    """The module docstring's bound on |H_N - H_0| of an energy-conserving run (every step
    stored)."""
    travel = np.abs(np.diff(result.q, axis=0)).sum()
    work = np.abs(result.multipliers[1:]).sum() * 2 * TOL * result.scales["constraint"]
    return travel * TOL * result.scales["force"] + work


# 1. Every integrator on a small cantilever -----------------------------------------------

def cantilever(kind):
    """(reduced system, body, tip point, span, step) of a two-element cantilever clamped at x1 = 0.

    The plate and the shell 1 x 0.4 x 0.1 (omega_1 = 11.8 and 10.5 rad/s) and the brick
    1 x 0.3 x 0.2 (23.7 rad/s); the span is a fifth (plate, shell) and a quarter (brick) of the
    first period. The brick uses 4
    Gauss points per direction (degree 7: exact for the linearized stiffness, degree 4 per
    direction; its tip displacement differs from that of the default 7 points by 4e-7
    relative, measured, at a third of the cost).
    """
    if kind in ("plate", "shell"):
        mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, 0.4, 2))
        body = (Plate(mesh, flat_coordinates(mesh), 0.1, SOFT) if kind == "plate" else
                Shell(mesh, shell_coordinates(flat_coordinates(mesh)), 0.1, SOFT))
        tip, span, h = (1.0, 0.4), 0.1, 0.01
    else:
        mesh = MeshHex.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, 0.3, 2),
                                   np.linspace(0.0, 0.2, 2))
        body, tip = Brick(mesh, flat_coordinates(mesh), SOFT, n_points=4), (1.0, 0.3, 0.2)
        span, h = 0.06, 0.006
    system = System()
    system.add(body)
    for node in np.flatnonzero(body.mesh.p[0] == 0.0):
        system.clamp(body, int(node))
    return system.reduce(), body, tip, span, h


def first_mode_velocity(reduced, body, tip, speed):
    """v0 = c phi_1 with the tip moving at ``speed`` along z: the linear motion excites no other
    mode, so the stiff ones (thickness, shear: omega_max / omega_1 = 369 and 321) stay quiet
    and the steps are in the asymptotic range. At 0.3 m/s the tip deflects by 2.4 % (plate)
    and 1.3 % (brick) of the length, which keeps the nonlinear coupling small: at ten times
    that the orders wander between 1.2 and 2.4 at these steps (measured), the coupling
    exciting modes that the coarse step does not resolve."""
    phi = modal_analysis(reduced, reduced.q0, 1).mode_shapes[:, 0]
    tip_speed = body.position(reduced.velocities(phi, 0.0), tip)[2]  # linear in e: a velocity
    return speed / tip_speed * phi


#: (scheme, order of accuracy, dissipative).
SCHEMES = {
    "generalized-alpha 0.8": (Scheme.generalized_alpha(0.8), 2, True),
    "HHT 0.1": (Scheme.hht(0.1), 2, True),
    "Newmark trapezoidal": (Scheme.newmark(), 2, False),
    "Newmark gamma 0.6": (Scheme.newmark(beta=0.3025, gamma=0.6), 1, True),
    "energy-conserving": (EnergyConserving(), 2, False),
}


@pytest.mark.parametrize("kind", ["plate", "brick", "shell"])
def test_every_integrator_meets_its_order_and_its_energy_behaviour(kind):
    """Tip errors against DOP853 at rtol 1e-8 (its energy error 3e-11 (plate) and 2e-12
    (brick) relative, its tip error far below the implicit ones of 1e-6 m and more) and the
    energy errors, at h and h/2. Measured orders of the tip error: plate 1.88-1.97 (second
    order), 1.05 (gamma 0.6); brick 1.96-2.00, 1.02; shell 1.90-1.97, 1.06; of the energy
    error 1.89-2.01 and 0.99 (shell 1.93-2.01, 0.99). The tolerance 0.15 on the order covers
    the measured spread and is far from the other order. The energy-conserving runs change H
    by 1.5e-14 to 4e-14 relative (bound 1e-7; the shell's discrete gradient is exact too, its
    strain being quadratic: 2.6e-14)."""
    reduced, body, tip, span, h = cantilever(kind)
    q0 = reduced.q0
    v0 = first_mode_velocity(reduced, body, tip, 0.3)
    rtol = 1e-8
    reference = integrate_explicit(reduced, q0, v0, span, rtol=rtol, progress=False)
    energy = total_energy(reference)
    # DOP853 keeps the energy to its local tolerance (measured 3e-11 and 2e-12 relative).
    assert reference.success and np.abs(energy - energy[0]).max() < rtol * energy[0]
    exact_tip = reference.body(body).position(tip)[-1]
    for name, (scheme, order, dissipative) in SCHEMES.items():
        errors, energy_errors = [], []
        for step in (h, h / 2):
            result = integrate(reduced, q0, v0, span, step, scheme=scheme, progress=False,
                               tol=TOL)
            assert result.success, (name, result.message)
            errors.append(np.linalg.norm(result.body(body).position(tip)[-1] - exact_tip))
            energy = total_energy(result)
            energy_errors.append(np.abs(energy - energy[0]).max())
            if isinstance(scheme, EnergyConserving):
                assert energy_errors[-1] <= energy_bound(result), name
            elif dissipative:
                assert energy[-1] < energy[0], name
        assert abs(np.log2(errors[0] / errors[1]) - order) < 0.15, (name, errors)
        if not isinstance(scheme, EnergyConserving):
            assert abs(np.log2(energy_errors[0] / energy_errors[1]) - order) < 0.15, (
                name, energy_errors)


# 2. The flapping plate ----------------------------------------------------------------

def flapping_plate():
    """A free plate 1 x 0.4 x 0.05 (two elements), flapping and spinning.

    Flapping: the bending velocity v = V (s^2 - 1/3) e_z, s = 2 x1 / L - 1 (zero net momentum),
    with the normal turning as the slope, r_x3' = -(dv_z / dx1) e_x (no shear rate), V = 2 m/s;
    spinning: 3 rad/s about the long axis through the centre. Returns the reduced system, the
    plate and (q0, v0).
    """
    length, speed = 1.0, 2.0
    mesh = MeshQuad.init_tensor(np.linspace(0.0, length, 3), np.linspace(0.0, 0.4, 2))
    plate = Plate(mesh, flat_coordinates(mesh), 0.05, SOFT)

    def velocity(x):
        s = 2 * x[0] / length - 1
        return np.vstack([0 * s, 0 * s, speed * (s**2 - 1 / 3)])

    def velocity_gradient(x):
        slope = speed * 4 * (2 * x[0] / length - 1) / length
        J = np.zeros((3, 3, x.shape[1]))
        J[2, 0], J[0, 2] = slope, -slope
        return J

    flap = nodal_coordinates(plate.mesh, velocity, velocity_gradient)
    spin = rigid_motion_velocities(plate, angular_velocity=(3.0, 0.0, 0.0),
                                   about=(length / 2, 0.2, 0.0))
    system = System()
    system.add(plate)
    reduced = system.reduce()
    return reduced, plate, reduced.initial_state(edot=flap + spin)


def angular_momentum(plate, e, edot):
    """L = sum_ab Ms_ab e_a x e'_b about the origin, Ms the scalar mass matrix (M = Ms (x) I3)."""
    Ms = plate.mass_matrix()[::3, ::3]
    return np.cross(e.reshape(-1, 3), (Ms @ edot.reshape(-1, 3))).sum(axis=0)


def test_a_flapping_plate_keeps_its_energy_to_the_newton_tolerance():
    """250 steps of 4 ms (six flapping periods at omega_1 = 40 rad/s, 169 degrees of spin).
    The strain energy is a polynomial in e (St. Venant-Kirchhoff: E quadratic in e, U
    quadratic in E) for which the averaged stress is an exact discrete gradient, so only the
    Newton residual changes H: measured drift 1.7e-14 relative against the bound 1.2e-8,
    angular momentum 8e-15 against 1.5e-8 (|L| = 0.81). Generalized-alpha at rho_inf = 0.8
    loses 2.8e-3 of the energy (measured), 2.4e5 times the bound (and 3.5e-4 of the angular
    momentum)."""
    reduced, plate, (q0, v0) = flapping_plate()
    h, steps = 0.004, 250
    result = integrate(reduced, q0, v0, steps * h, h, scheme=EnergyConserving(), tol=TOL,
                       progress=False)
    assert result.success and result.n_steps == steps
    energy = total_energy(result)
    bound = energy_bound(result)
    assert np.abs(energy - energy[0]).max() <= bound < 1e-7 * energy[0]
    # It flaps: most of the energy passes through the strain energy and back.
    assert result.energies["strain"].max() > 0.5 * energy[0]
    momentum = np.array([angular_momentum(plate, q, v) for q, v in zip(result.q, result.v)])
    middles = 0.5 * (result.q[1:] + result.q[:-1])
    momentum_bound = (h * np.abs(middles).sum(axis=1)).sum() * TOL * result.scales["force"]
    assert np.abs(momentum - momentum[0]).max() <= momentum_bound
    damped = integrate(reduced, q0, v0, steps * h, h, scheme=Scheme.generalized_alpha(0.8),
                       tol=TOL, progress=False)
    loss = total_energy(damped)
    assert loss[0] - loss[-1] > 1e3 * bound


# 3. Joints ----------------------------------------------------------------------------

def welded_plate(eliminate):
    """A cantilever beam along x (0.5 m, two 3243 elements, clamped at x = 0) welded at its tip
    to the corner of a hanging plate 0.4 x 0.4 x 0.02 (one element, in the x-z plane: r = (0.5 +
    x1, 0, -x2), J0 = [e_x, -e_z, e_y], so J0 differs from the beam's [e_x, e_y, e_z] and the
    weld needs the gradient transformation); the plate's far corner carries a ball (0.5 kg) on a
    ball joint at 0.1 m above its centre, swinging out of the plane at 3 rad/s; gravity -z.
    ``eliminate`` is the joints' flag (the clamp is eliminated). Returns the system, the bodies
    and the plate's two joined nodes (weld, ball joint)."""
    beam_mesh = MeshLine1.init_tensor(np.linspace(0.0, 0.5, 3))
    beam = Beam(beam_mesh, straight_beam(beam_mesh), RectangularSection(0.05, 0.05), SOFT)
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 0.4, 2), np.linspace(0.0, 0.4, 2))
    J0 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # columns r_x1, r_x2, r_x3
    e0 = nodal_coordinates(mesh, lambda x: np.vstack([0.5 + x[0], 0 * x[0], -x[1]]),
                           lambda x: np.repeat(J0[:, :, None], x.shape[1], axis=2))
    plate = Plate(mesh, e0, 0.02, SOFT)
    ball = RigidBody(0.5, 2e-4 * np.eye(3), position=(0.9, 0.0, -0.5))
    system = System(gravity=(0.0, 0.0, -9.81))
    for body in (beam, plate, ball):
        system.add(body)
    system.clamp(beam, 0)
    x1, x2 = plate.mesh.p
    weld = int(np.flatnonzero((x1 == 0) & (x2 == 0))[0])
    far = int(np.flatnonzero((x1 == 0.4) & (x2 == 0.4))[0])
    system.rigid_connection((beam, -1), (plate, weld), name="weld", eliminate=eliminate)
    system.spherical((plate, far), (ball, (0.0, 0.0, 0.1)), name="ball joint",
                     eliminate=eliminate)
    return system, (beam, plate, ball), (weld, far)


def joint_gaps(system, bodies, nodes, e):
    """The joint equations from the bodies' own coordinates e (N,): max |r_beam - r_plate| and
    max |J J0^-1 (beam) - J J0^-1 (plate)| at the weld, max |r_plate - r_ball| at the ball joint."""
    beam, plate, ball = bodies
    weld, far = nodes
    parts = [e[system.block(body)] for body in bodies]

    def node(body, part, k):
        r, J = part[12 * k:12 * k + 3], part[12 * k + 3:12 * k + 12].reshape(3, 3).T
        return r, J @ np.linalg.inv(body.e0[12 * k + 3:12 * k + 12].reshape(3, 3).T)

    (r_b, F_b), (r_p, F_p) = node(beam, parts[0], beam.n_nodes - 1), node(plate, parts[1], weld)
    ball_gap = parts[1][12 * far:12 * far + 3] - ball.position(parts[2], (0.0, 0.0, 0.1))
    return np.abs(r_b - r_p).max(), np.abs(F_b - F_p).max(), np.abs(ball_gap).max()


def welded_run(eliminate, scheme):
    """60 steps of 5 ms of :func:`welded_plate` by ``scheme``: (system, bodies, nodes, reduced,
    result)."""
    system, bodies, nodes = welded_plate(eliminate)
    reduced = system.reduce()
    swing = rigid_motion_velocities(bodies[2], angular_velocity=(3.0, 0.0, 0.0),
                                    about=(0.9, 0.0, -0.4))  # about the ball joint
    q0, v0 = reduced.initial_state(edot=np.r_[np.zeros(system.n_coordinates - 12), swing])
    result = integrate(reduced, q0, v0, 0.3, 0.005, scheme=scheme, tol=TOL, progress=False)
    assert result.success
    return system, bodies, nodes, reduced, result


def test_joints_of_a_plate_hold_along_a_run_eliminated_or_with_multipliers():
    """Generalized-alpha (rho_inf = 0.8). Eliminated, the joint equations hold to round-off at
    every stored state (measured exactly); with multipliers to the Newton tolerance,
    max|C| <= tol G (measured 1e-16 m). Both runs solve the same step equations, so they agree
    to what the increment test leaves, at most tol L per step (measured 1.4e-14 m over 60
    steps). The ball's only forces are gravity and the joint's reaction, so the ball-joint
    multiplier is Newton's m (r'' - g), to the residual test tol F, at every state of both runs
    (the eliminated one's from ``reduced.reactions``: measured errors 1.2e-11 N and 2e-15 N of
    3.6 N). The energy-conserving run with multipliers keeps the energy to the bound (measured
    1e-14 J of a kinetic energy swinging by 7.6 J): the joints do no work."""
    runs = {}
    for eliminate in (True, False):
        system, bodies, nodes, reduced, result = welded_run(eliminate,
                                                            Scheme.generalized_alpha(0.8))
        ball = bodies[2]
        e = np.array([reduced.coordinates(q, t) for q, t in zip(result.q, result.t)])
        gaps = np.array([joint_gaps(system, bodies, nodes, x) for x in e])
        if eliminate:
            assert gaps.max() <= 8 * EPS * np.abs(e).max()
        else:
            assert gaps.max() <= result.constraint_residual.max() <= (
                TOL * result.scales["constraint"])
        for k in range(result.t.size):
            reaction = reduced.reactions(result.q[k], result.a[k], result.multipliers[k],
                                         result.t[k])["ball joint"]
            r_ddot = (reduced.T @ result.a[k])[system.block(ball)][:3]
            newton = ball.mass * (r_ddot - system.gravity)
            assert np.abs(reaction - newton).max() <= TOL * result.scales["force"], k
        # The structure moves in 3D: the ball swings out of the x-z plane (4.2 cm, measured).
        assert np.abs(e[:, system.block(ball)][:, 1]).max() > 0.02
        runs[eliminate] = e
    steps = result.t.size - 1
    assert np.abs(runs[True] - runs[False]).max() <= steps * TOL * result.scales["length"]
    *_, conserving = welded_run(False, EnergyConserving())
    energy = total_energy(conserving)
    assert np.abs(energy - energy[0]).max() <= energy_bound(conserving)
    assert np.ptp(conserving.energies["kinetic"]) > 1.0


def l_junction():
    """An L-shaped plate-beam junction: a plate strip 1 x 0.4 x 0.05 (two elements along x1,
    nu = 0) clamped at x1 = 0, its free edge welded (both nodes) to a rigid block at the edge's
    centre, and a vertical 3243 beam (0.5 m along +z, J0 = [e_z, e_x, e_y]) welded to the
    block. Returns the system, the plate, the block and the beam."""
    material = Material(E=1e7, nu=0.0, rho=1000.0)
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 1.0, 3), np.linspace(0.0, 0.4, 2))
    plate = Plate(mesh, flat_coordinates(mesh), 0.05, material)
    block = RigidBody(1.0, 0.01 * np.eye(3), position=(1.0, 0.2, 0.0))
    beam_mesh = MeshLine1.init_tensor(np.linspace(0.0, 0.5, 3))
    beam = Beam(beam_mesh, straight_beam(beam_mesh, origin=(1.0, 0.2, 0.0),
                                         direction=(0.0, 0.0, 1.0), section_axis=(1.0, 0.0, 0.0)),
                RectangularSection(0.05, 0.05), material)
    system = System()
    for body in (plate, block, beam):
        system.add(body)
    x1, x2 = plate.mesh.p
    for node in np.flatnonzero(x1 == 0.0):
        system.clamp(plate, int(node))
    for node in np.flatnonzero(x1 == 1.0):
        system.rigid_connection((plate, int(node)), (block, (0.0, x2[node] - 0.2, 0.0)))
    system.rigid_connection((beam, 0), (block, (0.0, 0.0, 0.0)))
    return system, plate, block, beam


def test_an_l_shaped_plate_beam_junction_carries_the_moment_of_linear_theory():
    """A force F e_x at the beam's top and -F e_x at the block: the junction carries the pure
    moment M = F b e_y (b = 0.5 m), the strip bends uniformly, w(x) = -M x^2 / (2 EI), and the
    block turns by phi = M L / (EI) about y, EI = E w h^3 / 12. With nu = 0 this bending field
    of linear elasticity (u_x = -kappa x1 x3, u_z = -kappa x1^2 / 2) lies in the element's
    space, fits the clamp and the rigid edge, and the thickness rule integrates it exactly:
    the linear response is exact up to round-off (measured 2e-12 to 5e-11 relative; the
    saddle matrix's condition number is 1.2e10). Solved as the linear problem
    [[K, C_q^T], [C_q, 0]] (dq, lambda) = (f, 0) at the reference state, since the static
    solver refuses the block's orthonormality, kept with multipliers. At nu = 0.3 the block
    turns by 0.80 phi, stiffer than plate theory (D = E h^3 / (12 (1 - nu^2)): 0.91 phi) and
    beam theory (phi) alike: the Poisson thickness locking of the unrelieved law (measured).
    The check cannot pass by accident."""
    system, plate, block, beam = l_junction()
    F, b = 1e-3, 0.5
    system.add_load(beam.point_force(b, (F, 0.0, 0.0)), body=beam)
    system.add_load(block.point_force((0.0, 0.0, 0.0), (-F, 0.0, 0.0)), body=block)
    reduced = system.reduce()
    assert reduced.report["kinds"]["rigid connection"]["eliminated"] == 36
    q0 = reduced.q0
    R, K, _ = reduced.forces(q0, np.zeros_like(q0), 0.0)
    C, C_q = reduced.constraints(q0, 0.0)
    saddle = sp.bmat([[K, C_q.T], [C_q, None]], format="csc")
    dq = spsolve(saddle, np.concatenate([-R, -C]))[:reduced.n_coordinates]
    e = reduced.coordinates(q0 + dq, 0.0)
    length, width, thickness = 1.0, 0.4, 0.05
    EI = plate.material.E * width * thickness**3 / 12
    M = F * b
    A = block.orientation(e[system.block(block)])
    phi = M * length / EI
    np.testing.assert_allclose([A[0, 2], -A[2, 0]], phi, rtol=1e-9)
    e_plate = e[system.block(plate)]
    for x1 in (0.25, 0.5, 1.0):
        for x2 in (0.0, 0.2):
            deflection = plate.position(e_plate, (x1, x2))[2]
            assert deflection == pytest.approx(-M * x1**2 / (2 * EI), rel=1e-9)
