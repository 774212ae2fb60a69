"""Spin-up of a flexible beam (Simo and Vu-Quoc 1987 data, docs/benchmarks.rst sec. 5): the model.

A beam L = 10 m, E = 7e10 Pa, A = 4e-4 m^2, I = 2e-7 m^4, rho = 3000 kg/m^3
(EA = 2.8e7 N, EI = 1.4e4 N m^2, rho A = 1.2 kg/m), no gravity, is clamped
to a hub of radius 0 at the origin whose angle about z is prescribed
(:func:`hub_angle`):

    theta(t) = (omega_s / T_s) (t^2 / 2 + (T_s / (2 pi))^2 (cos(2 pi t / T_s) - 1)),  t <= T_s,
    theta(t) = omega_s (t - T_s / 2),                                                 t > T_s,

T_s = 15 s: the hub accelerates smoothly from rest to omega_s and then turns
at constant speed. The benchmark gives no Poisson ratio and no section shape;
here nu = 0 and a rectangle of height sqrt(12 I / A) = 0.0775 m in the plane
of rotation (x-y, section axis +y) and width A / height = 5.16e-3 m. The
default beam model (ECM, nodal transverse strains) lies along +x; the drive
:meth:`~ancf_fem.model.system.system.System.prescribed_rotation` clamps node 0 to the
hub and is eliminated (a rheonomic e = T q + g(t)), so the integrator sees no
multipliers (:func:`build`).

The integration settings, chosen by the convergence check of
``demos/spin_up.py`` at omega_s = 10 (the fastest rotation, omega_s h = 0.1):
generalized-alpha with rho_inf = :data:`RHO_INF` (it damps the axial modes
that the step does not resolve), :data:`N_ELEMENTS` elements and the step
:data:`STEP` over :data:`T_END`; the demo gives what they measure.
"""

import numpy as np
from skfem import MeshLine1

from ... import Beam, Material, RectangularSection, System, straight_beam

LENGTH = 10.0
AREA = 4e-4
SECOND_MOMENT = 2e-7
HEIGHT = np.sqrt(12 * SECOND_MOMENT / AREA)  # 0.0775 m, in the plane of rotation
SECTION = RectangularSection(height=HEIGHT, width=AREA / HEIGHT)
MATERIAL = Material(E=7e10, nu=0.0, rho=3000.0)  # nu is not part of the benchmark
SPIN_UP_TIME = 15.0
OMEGAS = (4.0, 6.0, 10.0)
#: First bending frequency of the clamped-free beam (rad/s): 1.8751^2 sqrt(EI / (rho A L^4)).
FIRST_BENDING_FREQUENCY = 1.8751041 ** 2 * np.sqrt(
    MATERIAL.E * SECOND_MOMENT / (MATERIAL.rho * AREA * LENGTH**4))
RHO_INF = 0.8
N_ELEMENTS = 8
STEP = 0.01
T_END = 30.0


def hub_angle(omega_s, spin_up_time=SPIN_UP_TIME):
    """The drive ``angle(t) -> (theta, theta', theta'')`` of the hub (module docstring)."""
    T = spin_up_time

    def angle(t):
        if t > T:
            return omega_s * (t - T / 2), omega_s, 0.0
        phase = 2 * np.pi * t / T
        return (omega_s / T * (t**2 / 2 + (T / (2 * np.pi)) ** 2 * (np.cos(phase) - 1)),
                omega_s / T * (t - T / (2 * np.pi) * np.sin(phase)),
                omega_s / T * (1 - np.cos(phase)))
    return angle


def build(omega_s, n_elements=N_ELEMENTS):
    """(beam, reduced system, drive) of the beam on the hub spun up to ``omega_s``."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)), SECTION, MATERIAL)
    system = System()
    system.add(beam)
    angle = hub_angle(omega_s)
    system.prescribed_rotation(beam, 0, angle, axis=(0.0, 0.0, 1.0), name="hub")
    return beam, system.reduce(), angle
