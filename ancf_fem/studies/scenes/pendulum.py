"""Flexible pendulum of Berzeri and Shabana: the model, its integrators, runs and errors.

The data of docs/benchmarks.rst sec. 5: L = 1.2 m, A = 0.0018 m^2, I = 1.215e-8 m^4,
rho = 5540 kg/m^3, E = 0.7e6 N/m^2, g = 9.81 m/s^2. The benchmark gives no
Poisson ratio and no section shape; here nu = 0 and a rectangle of height
h = sqrt(12 I / A) = 0.009 m in the plane of motion (the section axis x2 = +y)
and width A / h = 0.2 m, so that A and I = width h^3 / 12 are the given ones.
The beam (default model: ECM, nodal transverse strains; 16 elements) lies
along +x from a pin at the origin, a spherical joint at node 0 eliminated
before the run, and is released at rest from the horizontal under gravity
along -y. With the pin as datum the total energy is E(0) = 0.

The same pendulum with the planar cable (``element="2222"``): a
:class:`~ancf_fem.model.bodies.cable.Cable` of ElementCableANCF2222 elements (the
same length, section and material, EA and EI = E I3 as given; engineering
axial strain, elastica curvature) in the x-y plane, pinned at node 0 by the
same eliminated spherical joint (16 elements: 68 coordinates, 66 after the
pin). Its axial term has 5 Gauss points (:data:`CABLE_AXIAL_RULE`, Exudyn's
default), not the cable's default 3 Lobatto points: measured here at 16
elements (L/h ~ 133, 35-50 % axial strain at the whip), the Lobatto rule
makes the upper axial branch 30-60 % too stiff (largest frequency 1935 rad/s
against 1431; continuum 750-956), and generalized-alpha's (rho_inf = 0.8) tip
error at t = 1 s stalls at 1.355e-2, 3.363e-3, 2.391e-3, 2.021e-3, 3.999e-4 L
for h = 2e-3 ... 1.25e-4 s where 5 Gauss points give 6.288e-3, 7.992e-4,
4.843e-4, 1.633e-4, 4.147e-5 L (Exudyn's to 4 digits); the spatial error at
t = 1 s against 128 elements is smaller too (6.80e-3, 1.74e-3, 6.14e-5 L at
16, 32, 64 elements against 1.22e-2, 4.14e-3, 3.88e-4 L). It runs every
integrator but the energy-conserving scheme: the cable's strain energy (|r'|
and its curvature are not polynomials of e) has no exact discrete gradient,
and the scheme refuses it with a ValueError (:func:`implicit_integrators`).

The implicit schemes (:data:`IMPLICIT`: generalized-alpha with rho_inf = 1,
the trapezoidal rule, and 0.8; the energy-conserving scheme) run with fixed
steps (:func:`simulate`), the explicit ones (:data:`EXPLICIT`: DOP853, VODE's
Adams) in Cholesky coordinates with a tolerance (:func:`simulate_explicit`).
The errors: the energy error max_t |E(t) - E(0)| / (m g L / 2)
(:func:`energy_error`) and the tip error |r_tip(t) - r_ref(t)| / L
(:func:`tip_errors`) against the same model integrated by DOP853 at rtol
``REFERENCE_RTOL`` (:func:`reference_tip`). ``demos/pendulum.py`` prints the
tables of every integrator and what they measured.
"""

import numpy as np
from scipy.interpolate import CubicHermiteSpline
from skfem import MeshLine1

from ... import Beam, Material, RectangularSection, System, straight_beam
from ...elements import cable_coordinates
from ...model.bodies.cable import Cable
from ...solvers import EnergyConserving, Scheme, integrate, integrate_explicit

LENGTH = 1.2
AREA = 0.0018
SECOND_MOMENT = 1.215e-8
HEIGHT = np.sqrt(12 * SECOND_MOMENT / AREA)  # 0.009 m, in the plane of motion
SECTION = RectangularSection(height=HEIGHT, width=AREA / HEIGHT)
MATERIAL = Material(E=0.7e6, nu=0.0, rho=5540.0)  # nu is not part of the benchmark
GRAVITY = 9.81
N_ELEMENTS = 16
T_END = 1.0
#: The models of the rod (``element``): the 3243 beam and the planar 2222 cable.
ELEMENTS = ("3243", "2222")
#: The cable's axial rule (``Cable(axial_rule=...)``): 5 Gauss points (see the module docstring).
CABLE_AXIAL_RULE = "gauss5"
#: The implicit integrators, run with the fixed steps STEPS (Newton tolerance 1e-10).
IMPLICIT = {"generalized-alpha rho_inf=1": Scheme.generalized_alpha(1.0),
            "generalized-alpha rho_inf=0.8": Scheme.generalized_alpha(0.8),
            "energy-conserving": EnergyConserving()}
#: The explicit integrators (Cholesky coordinates, error control), run with the tolerances RTOLS.
EXPLICIT = ("DOP853", "adams")
STEPS = (4e-3, 2e-3, 1e-3)
RTOLS = (1e-6, 1e-8)
#: The reference: DOP853 at this relative tolerance (the same model, time-exact to its tolerance).
REFERENCE_RTOL = 1e-12
FULL = {"n_elements": N_ELEMENTS, "t_end": T_END, "steps": STEPS, "rtols": RTOLS,
        "reference_rtol": REFERENCE_RTOL}
#: The cable's steps in the full run. With the cable's earlier 3 Lobatto axial points the
#: trapezoidal rule (rho_inf = 1, no numerical damping) did not resolve the whip at 4e-3 s (its
#: Newton iteration failed at t = 0.856 s); with 5 Gauss points it runs there (tip error 3.6e-3 L
#: at t_end, 2.0e-2 L at most), and the series is kept (``studies.peers`` starts from its 2e-3 s).
CABLE_STEPS = (2e-3, 1e-3, 5e-4)
#: Quick mode: 8 elements, 0.2 s, two steps, one tolerance and a looser reference.
QUICK = {"n_elements": 8, "t_end": 0.2, "steps": (4e-3, 2e-3), "rtols": (1e-6,),
         "reference_rtol": 1e-10}
#: Energy scale m g L / 2: the potential energy released when the pendulum hangs rigidly.
ENERGY_SCALE = MATERIAL.rho * AREA * LENGTH * GRAVITY * LENGTH / 2


def build(n_elements=N_ELEMENTS, element="3243"):
    """(body, reduced system) of the pendulum with ``n_elements`` elements of ``element``.

    ``"3243"``: a :class:`~ancf_fem.Beam` (default model) with its section axis
    x2 along +y; ``"2222"``: a planar :class:`~ancf_fem.model.bodies.cable.Cable`
    along +x in the x-y plane (default strains: engineering axial strain,
    elastica curvature; EA and EI = E I3 of the same section; the axial
    term on 5 Gauss points, :data:`CABLE_AXIAL_RULE`). Both are pinned at
    node 0 by an eliminated spherical joint.
    """
    if element not in ELEMENTS:
        raise ValueError(f"element: expected one of {ELEMENTS}, got {element!r}")
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    if element == "3243":
        body = Beam(mesh, straight_beam(mesh, section_axis=(0.0, 1.0, 0.0)), SECTION, MATERIAL)
    else:
        body = Cable(mesh, cable_coordinates(mesh, lambda x: (
            np.vstack([x, np.zeros_like(x)]), np.vstack([np.ones_like(x), np.zeros_like(x)]))),
            SECTION, MATERIAL, axial_rule=CABLE_AXIAL_RULE)
    system = System(gravity=(0.0, -GRAVITY, 0.0))
    system.add(body)
    system.spherical((body, 0), np.zeros(body.dim), name="pin")
    return body, system.reduce()


def implicit_integrators(element):
    """The integrators of IMPLICIT that apply to ``element``: all but the energy-conserving
    scheme for the cable, whose strain energy has no exact discrete gradient."""
    return {name: scheme for name, scheme in IMPLICIT.items()
            if element == "3243" or name != "energy-conserving"}


def tip_positions(beam, reduced, result):
    """Tip positions (n_stored, 3) of the stored states (the last node's position coordinates)."""
    rows = beam.point_rows(-1)
    return np.array([rows @ reduced.coordinates(q, t) for t, q in zip(result.t, result.q)])


def total_energy(result):
    """Kinetic + gravitational + strain energy of the stored states."""
    return sum(result.energies.values())


def energy_error(result):
    """max_t |E(t) - E(0)| / (m g L / 2)."""
    energy = total_energy(result)
    return float(np.abs(energy - energy[0]).max() / ENERGY_SCALE)


def simulate(beam, reduced, scheme, h, t_end=T_END):
    """Integrate from rest at the horizontal with an implicit ``scheme`` and the step ``h``.

    Returns the DynamicsResult (every step stored).
    """
    q0, v0 = reduced.initial_state()
    result = integrate(reduced, q0, v0, t_end, h, scheme=scheme, progress=False)
    if not result.success:
        raise RuntimeError(f"pendulum with h = {h:g}: {result.message}")
    return result


def simulate_explicit(reduced, method, rtol, t_end=T_END):
    """Integrate from rest at the horizontal by ``integrate_explicit`` (every step stored)."""
    q0, v0 = reduced.initial_state()
    result = integrate_explicit(reduced, q0, v0, t_end, method=method, rtol=rtol, progress=False)
    if not result.success:
        raise RuntimeError(f"pendulum with {method} at rtol = {rtol:g}: {result.message}")
    return result


def reference_tip(beam, reduced, reference):
    """The reference tip r(t) as the cubic Hermite spline of its stored positions and velocities.

    Its interpolation error between the reference's steps h_r is O(h_r^4) (a
    linear one, O(h_r^2) ~ g h_r^2 / 8, would be 1e-6 L at the DOP853 steps).
    """
    rows = beam.point_rows(-1)
    velocities = [rows @ reduced.velocities(v, t) for t, v in zip(reference.t, reference.v)]
    return CubicHermiteSpline(reference.t, tip_positions(beam, reduced, reference),
                              np.array(velocities))


def tip_errors(result, tips, reference_tip):
    """(tip error at t_end, max over the stored times) relative to L, against the reference tip."""
    errors = np.linalg.norm(tips - reference_tip(result.t), axis=1) / LENGTH
    return float(errors[-1]), float(errors.max())
