"""Flexible slider-crank: a rigid driven crank, an ANCF connecting rod and a slider.

The data are those of the flexible slider-crank of Simeon (B. Simeon, Modelling
a flexible slider crank mechanism by a mixed system of DAEs and PDEs, Math.
Modelling of Systems 2 (1996) 1-18; the ``crank`` problem of the IVP test set
of Lioen, de Swart and Mazzia): crank length a = 0.15 m, rod length
b = 0.30 m, the rod a steel bar with a square 8 mm x 8 mm section, E = 2e11 Pa,
nu = 0.3, rho = 7870 kg/m^3 (rod mass 0.151104 kg, EI = 68.3 N m^2,
EA = 1.28e7 N), crank mass 0.36 kg with J = 0.002727 kg m^2 about the pivot,
slider mass 0.075552 kg (half the rod's), no gravity, crank speed
omega = 150 rad/s. Simeon's crank is driven at constant speed from t = 0; here
the speed is ramped up smoothly from rest with the spin-up drive of
``demos/spin_up.py`` (:func:`ancf_fem.studies.scenes.spin_up.hub_angle`: theta'' = omega / T_s
(1 - cos(2 pi t / T_s)) for t <= T_s, then omega), so that the rest state is
a consistent start and the ramp excites little free vibration; T_s = 0.05 s
(ten periods of the rod's first bending mode, 1277 rad/s pinned-pinned).

Model (all in the x-y plane, axes along z; every joint is linear in the
absolute coordinates and eliminated before the run, e = T q + g(t)):

* crank: a :class:`~ancf_fem.model.bodies.rigid_body.RigidBody` (reference node at the
  pivot, centre of mass at a / 2) driven as a whole by
  :meth:`~ancf_fem.model.system.system.System.prescribed_rotation` about z through
  the origin: all 12 coordinates prescribed (its inertia only enters the drive
  torque);
* crank pin: the spatial revolute joint of Shabana (2023), eq. 9 between the rod's node 0
  and the crank point (a, 0, 0): equal positions and r_x3 = a3 (6 rows);
* slider: a rigid body of the slider mass whose y, z and orientation are
  fixed (11 rows; only x is free, the guide along the x-axis);
* piston pin: Shabana (2023), eq. 9 again, between the rod's last node and the slider.

This set has no redundant rows, which the elimination would refuse: the 35
rows fix 12 crank coordinates, 11 slider coordinates, and r and r_x3 of the
rod's two end nodes in terms of them, distinct coordinates each. For a rigid
connecting rod two parallel revolute joints and a prismatic one are the
classic over-constrained spatial slider-crank; for the flexible rod the
repeated conditions act on different nodes, and what was redundant becomes
the rod's out-of-plane bending and twist stiffness: r_x3 = z at both ends
removes the rotation of the rod about its own axis (no free twist) and clamps
its section out of the plane, as real pins do. The rod (default model: ECM,
nodal transverse strains) stays in the plane to round-off.

Reported: the midpoint deflection w(t), the distance of the rod's middle node
from the chord between its end nodes (signed, positive to the left of the
chord from the crank pin to the slider), and the slider position x(t) against
the rigid mechanism x = a cos(theta) + sqrt(b^2 - a^2 sin^2(theta)). The first
bending frequency is 8.5 times omega, so the rod bends quasi-statically: a
rigid rod's acceleration is linear along it, and a pinned-pinned beam under
the linear transverse load -rho A n . (a_pin (1 - s/b) + a_slider s/b) deflects
at its middle by w_qs = -5 rho A b^4 / (384 EI) n . (a_pin + a_slider) / 2
(:func:`quasi_static_deflection`).

Integration: generalized-alpha, rho_inf = 0.8, h = 2e-4 s (25 steps per
period of the first bending mode; the axial modes, 1.8e4 rad/s with the
slider mass, are not resolved and are damped), 8 elements, over the ramp and
4 revolutions at full speed. Measured (full mode, 1088 steps, 3212 Newton
iterations, 14.6 s): at full speed the midpoint
deflection swings between -1.535e-3 and +1.532e-3 m (5.1e-3 b), 0.99 of the
quasi-static estimate 1.550e-3 m (peaks at theta = 48 and 312 deg), and
follows it over the whole revolution; the peak changes by +0.15 % with h / 2
(the history over the last revolution by at most 6.9e-6 m) and by +0.87 %
with 16 elements (2.0e-5 m). The response repeats from one revolution to the
next within 1.0e-2 of the peak (what the ramp left of the free vibration).
The slider follows the rigid mechanism within 1.67e-5 m: the rod's chord
changes by the axial strain N b / EA (N <= (m_slider + m_rod) omega^2 a
(1 + a / b) = 1.1e3 N, the largest acceleration along a rigid rod, at top dead
centre) and the bending shortening pi^2 w^2 / (4 b). The rod leaves the plane
by 4e-15 m.

Run ``python demos/slider_crank.py`` to print the tables and save
``slider_crank.png`` (midpoint deflection and crank angle over time).
"""

import time
from pathlib import Path

import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, RigidBody, System, straight_beam
from ancf_fem.solvers import Scheme, integrate
from ancf_fem.studies.scenes.spin_up import hub_angle

CRANK_LENGTH = 0.15
ROD_LENGTH = 0.30
SECTION = RectangularSection(height=0.008, width=0.008)
MATERIAL = Material(E=2e11, nu=0.3, rho=7870.0)
CRANK_MASS = 0.36
#: Crank inertia about the pivot (kg m^2); about its centre of mass at a / 2 it is J - m a^2 / 4,
#: and about its own axis that of an 8 mm square bar (it needs one to be a solid body).
CRANK_PIVOT_INERTIA = 0.002727
CRANK_INERTIA = np.diag([CRANK_MASS * 2 * 0.008**2 / 12,
                         *[CRANK_PIVOT_INERTIA - CRANK_MASS * CRANK_LENGTH**2 / 4] * 2])
SLIDER_MASS = 0.075552
#: A 20 mm cube; the slider's orientation is fixed, so its inertia does not enter.
SLIDER_INERTIA = SLIDER_MASS * 0.02**2 / 6 * np.eye(3)
OMEGA = 150.0
REVOLUTION = 2 * np.pi / OMEGA
RHO_INF = 0.8
AXIS = (0.0, 0.0, 1.0)
EI = MATERIAL.E * SECTION.second_moments[1]
RHO_A = MATERIAL.rho * SECTION.area
FULL = {"n_elements": 8, "h": 2e-4, "ramp_time": 0.05, "revolutions": 4}
#: Quick mode: 4 elements, h = 4e-4, a ramp of 0.02 s and 2 revolutions at full speed.
QUICK = {"n_elements": 4, "h": 4e-4, "ramp_time": 0.02, "revolutions": 2}


def build(n_elements, ramp_time, omega=OMEGA):
    """(rod, reduced system, drive) of the slider-crank with ``n_elements`` rod elements."""
    a, b = CRANK_LENGTH, ROD_LENGTH
    crank = RigidBody(CRANK_MASS, CRANK_INERTIA, centre_of_mass=(a / 2, 0.0, 0.0))
    mesh = MeshLine1.init_tensor(np.linspace(0.0, b, n_elements + 1))
    rod = Beam(mesh, straight_beam(mesh, origin=(a, 0.0, 0.0)), SECTION, MATERIAL)
    slider = RigidBody(SLIDER_MASS, SLIDER_INERTIA, position=(a + b, 0.0, 0.0))
    system = System()
    for body in (crank, rod, slider):
        system.add(body)
    angle = hub_angle(omega, ramp_time)
    system.prescribed_rotation(crank, None, angle, axis=AXIS, name="crank drive")
    system.revolute((rod, 0), (crank, (a, 0.0, 0.0)), AXIS, name="crank pin")
    system.fix(slider, np.arange(1, 12), name="slider guide")  # y, z and a1, a2, a3: x is free
    system.revolute((rod, -1), (slider, (0.0, 0.0, 0.0)), AXIS, name="piston pin")
    return rod, system.reduce(), angle


def rigid_slider_position(theta):
    """x = a cos(theta) + sqrt(b^2 - a^2 sin^2(theta)) of the rigid mechanism."""
    a, b = CRANK_LENGTH, ROD_LENGTH
    return a * np.cos(theta) + np.sqrt(b**2 - (a * np.sin(theta)) ** 2)


def quasi_static_deflection(theta, omega=OMEGA):
    """Midpoint deflection w_qs of a rod bent by the inertia of the rigid motion at constant omega.

    The pin accelerates by -omega^2 (a cos, a sin), the slider by omega^2 x''(theta)
    along x; with the chord direction d and its normal n = z x d, the mean
    transverse load -rho A n . (a_pin + a_slider) / 2 deflects the middle of a
    pinned-pinned beam by 5 q b^4 / (384 EI) (the linear part of the load adds
    nothing there).
    """
    a, b = CRANK_LENGTH, ROD_LENGTH
    s = np.sqrt(b**2 - (a * np.sin(theta)) ** 2)
    x_second = (-a * np.cos(theta) - a**2 * np.cos(2 * theta) / s
                - a**4 * (np.sin(theta) * np.cos(theta)) ** 2 / s**3)  # d^2 x / d theta^2
    pin = a * np.column_stack([np.cos(theta), np.sin(theta)])
    chord = np.column_stack([rigid_slider_position(theta), np.zeros_like(theta)]) - pin
    normal = np.column_stack([-chord[:, 1], chord[:, 0]]) / b
    mean_acceleration = omega**2 * (np.column_stack([x_second, np.zeros_like(theta)]) - pin) / 2
    return -5 * RHO_A * b**4 / (384 * EI) * np.sum(normal * mean_acceleration, axis=1)


def midpoint_deflection(rod, e_rod):
    """Signed distance of the middle node from the chord between the end nodes (to its left)."""
    ends = rod.point_rows(0) @ e_rod, rod.point_rows(-1) @ e_rod
    middle = rod.point_rows(rod.n_nodes // 2) @ e_rod
    chord = ends[1] - ends[0]
    return float(np.cross(chord, middle - ends[0])[2] / np.linalg.norm(chord))


def simulate(n_elements, h, ramp_time, revolutions, rho_inf=RHO_INF):
    """Run up from rest and turn ``revolutions`` times at full speed; returns a dict of the run.

    Keys: ``t``, ``theta`` (crank angle), ``deflection`` (midpoint, m),
    ``slider_x`` and ``rigid_slider_x``, ``quasi_static`` (w_qs at theta, meaningful
    after the ramp), ``full_speed`` (mask t >= ramp time), ``peak`` (max |w| at
    full speed), ``quasi_static_peak`` (max |w_qs| over a revolution),
    ``slider_error`` (max |x - x_rigid|), ``out_of_plane`` (max |z| of the rod's
    nodes), ``periodicity`` (max |w(t) - w(t - 2 pi / omega)| over the last
    revolution, relative to ``peak``), the coordinate counts,
    ``newton_iterations``, ``steps``, ``seconds``.
    """
    rod, reduced, angle = build(n_elements, ramp_time)
    t_end = ramp_time + revolutions * REVOLUTION
    start = time.perf_counter()
    result = integrate(reduced, *reduced.initial_state(), t_end, h,
                       scheme=Scheme.generalized_alpha(rho_inf), progress=False)
    seconds = time.perf_counter() - start
    if not result.success:
        raise RuntimeError(f"slider-crank, h = {h:g}: {result.message}")
    block = reduced.system.block(rod)
    e_rod = np.array([reduced.coordinates(q, t)[block] for t, q in zip(result.t, result.q)])
    deflection = np.array([midpoint_deflection(rod, e) for e in e_rod])
    theta = np.array([angle(t)[0] for t in result.t])
    full_speed = result.t >= ramp_time
    last = result.t >= t_end - REVOLUTION
    one_before = np.interp(result.t[last] - REVOLUTION, result.t, deflection)
    peak = float(np.abs(deflection[full_speed]).max())
    slider_x = e_rod[:, -12]  # x of the last node (12 coordinates per node)
    return {"n_elements": n_elements, "h": h, "ramp_time": ramp_time, "t": result.t,
            "theta": theta, "deflection": deflection, "slider_x": slider_x,
            "rigid_slider_x": rigid_slider_position(theta),
            "quasi_static": quasi_static_deflection(theta), "full_speed": full_speed,
            "peak": peak,
            "quasi_static_peak": float(np.abs(quasi_static_deflection(
                np.linspace(0.0, 2 * np.pi, 721))).max()),
            "slider_error": float(np.abs(slider_x - rigid_slider_position(theta)).max()),
            "out_of_plane": float(np.abs(e_rod[:, 2::12]).max()),
            "periodicity": float(np.abs(deflection[last] - one_before).max() / peak),
            "coordinates": reduced.report["coordinates"],
            "independent_coordinates": reduced.report["independent_coordinates"],
            "multiplier_rows": reduced.report["multiplier_rows"],
            "newton_iterations": result.newton_iterations, "steps": len(result.t) - 1,
            "seconds": seconds}


def main(quick=False, output_dir=None):
    """Simulate the slider-crank; returns a dict.

    Keys: ``run`` (the :func:`simulate` dict) and, in the full mode,
    ``checks``: the run repeated with h / 2 and with twice the elements, each
    with its ``peak`` and ``difference`` (largest change of the deflection
    history over the last revolution, interpolated at the run's times).
    ``quick``: 4 elements, h = 4e-4 s, a ramp of 0.02 s, 2 revolutions.
    With ``output_dir`` the plot is written there.
    """
    settings = QUICK if quick else FULL
    run = simulate(**settings)
    out = {"run": run, "omega": OMEGA, "rho_inf": RHO_INF, **settings}
    if not quick:
        last = run["t"] >= run["t"][-1] - REVOLUTION
        out["checks"] = []
        for changed in ({"h": settings["h"] / 2}, {"n_elements": 2 * settings["n_elements"]}):
            other = simulate(**{**settings, **changed})
            difference = (np.interp(run["t"][last], other["t"], other["deflection"])
                          - run["deflection"][last])
            out["checks"].append({"n_elements": other["n_elements"], "h": other["h"],
                                  "peak": other["peak"],
                                  "difference": float(np.abs(difference).max()),
                                  "seconds": other["seconds"]})
    if output_dir is not None:
        plot(run, Path(output_dir) / "slider_crank.png")
    return out


def plot(run, path):
    """Midpoint deflection (and its quasi-static estimate at full speed) and crank angle vs t."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (deflection, angle) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    t, full = run["t"], run["full_speed"]
    deflection.plot(t, 1e3 * run["deflection"], label="ANCF rod, midpoint")
    deflection.plot(t[full], 1e3 * run["quasi_static"][full], "k--", lw=0.8,
                    label="quasi-static estimate (rigid kinematics)")
    deflection.set(ylabel="midpoint deflection [mm]",
                   title=f"flexible slider-crank, omega = {OMEGA:g} rad/s, "
                         f"{run['n_elements']} elements, h = {run['h']:g} s")
    deflection.legend(loc="lower left")
    angle.plot(t, np.degrees(run["theta"]))
    angle.set(xlabel="t [s]", ylabel="crank angle [deg]")
    for axes in (deflection, angle):
        axes.axvline(run["ramp_time"], color="k", lw=0.8, ls=":")
    figure.tight_layout()
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(out):
    run = out["run"]
    print(f"{run['n_elements']} rod elements, {run['coordinates']} coordinates, "
          f"{run['independent_coordinates']} after eliminating the drive, pins and guide "
          f"({run['multiplier_rows']} multiplier rows); h = {out['h']:g} s, "
          f"rho_inf = {out['rho_inf']:g}, ramp {out['ramp_time']:g} s, "
          f"{out['revolutions']} revolutions at {out['omega']:g} rad/s")
    print(f"peak |w| at full speed {run['peak']:.4e} m = {run['peak'] / ROD_LENGTH:.3e} b "
          f"(quasi-static {run['quasi_static_peak']:.4e} m); repeats within "
          f"{run['periodicity']:.2e} of it; max |x - x_rigid| = {run['slider_error']:.3e} m; "
          f"out of plane {run['out_of_plane']:.1e} m; {run['newton_iterations']} Newton "
          f"iterations in {run['steps']} steps, {run['seconds']:.2f} s")
    last = np.flatnonzero(run["t"] >= run["t"][-1] - REVOLUTION)
    print("last revolution:")
    print(f"{'theta [deg]':>11} {'t [s]':>8} {'w [m]':>11} {'w_qs [m]':>11} {'x - x_rigid':>12}")
    for k in last[np.linspace(0, last.size - 1, 9).astype(int)]:
        print(f"{np.degrees(run['theta'][k]) % 360:11.1f} {run['t'][k]:8.4f} "
              f"{run['deflection'][k]:11.4e} {run['quasi_static'][k]:11.4e} "
              f"{run['slider_x'][k] - run['rigid_slider_x'][k]:12.3e}")
    if "checks" in out:
        print("convergence: peak |w| and largest change of w over the last revolution")
        print(f"{'elements':>8} {'h':>8} {'peak [m]':>11} {'change [m]':>11} {'seconds':>8}")
        for row in out["checks"]:
            print(f"{row['n_elements']:8d} {row['h']:8g} {row['peak']:11.4e} "
                  f"{row['difference']:11.3e} {row['seconds']:8.2f}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote slider_crank.png")
