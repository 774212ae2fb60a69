"""Compile every kernel once: ``python -m ancf_fem.warmup`` (or :func:`warm_up`).

numba compiles a kernel on its first call and caches the machine code on
disk (:data:`ancf_fem.kernels.CACHE_DIR`), so the first process after an
install or a change of :mod:`ancf_fem.kernels` pays the compilation, and
every later one only loads the cache. :func:`warm_up` makes that first call
on tiny bodies of every family (3D and planar beams, a solid, planar and 3D
cables, a thin plate, a shell), through every kernel: force, tangent, energy, discrete gradient,
damping, the patterns, and the compiled time loop. Every kernel has one signature whatever the element,
law or dimension, so one call each compiles all. Run it once after
installing, or before timing anything.
"""

import json
import time

import numpy as np
from skfem import ElementHex1, ElementVector, MeshHex, MeshLine1, MeshQuad

from .elements import cable_coordinates
from .model.bodies.beam import Beam
from .model.bodies.cable import Cable
from .model.loads.damping import KelvinVoigt
from .model.bodies.shell import Shell, shell_coordinates
from .model.bodies.thin_plate import ThinPlate, thin_plate_coordinates
from .model.geometry import flat_coordinates, straight_beam, straight_planar_beam
from .model.material import Material
from .model.bodies.planar_beam import PlanarBeam
from .model.sections.rectangle import RectangularSection
from .model.bodies.solid import SolidBody
from .model.system.system import System
from .solvers import integrate


def _bodies():
    """Two-element bodies of every family, heated (the thermal path of every kernel)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    section, material = RectangularSection(0.05, 0.03), Material(
        E=1e9, nu=0.3, rho=1e3, thermal_expansion=1e-5)
    square = RectangularSection(0.04, 0.04)  # a 3D cable bends alike in every plane: I2 = I3
    cables = [Cable(mesh, cable_coordinates(mesh, lambda x, dim=dim: (
        np.eye(dim)[:, :1] * x, np.eye(dim)[:, :1] * np.ones_like(x))), square, material)
        for dim in (2, 3)]
    solid = SolidBody(MeshHex.init_tensor(*[np.linspace(0.0, 1.0, 2)] * 3), material,
                      element=ElementVector(ElementHex1()))
    return [Beam(mesh, straight_beam(mesh), section, material),
            PlanarBeam(mesh, straight_planar_beam(mesh), section, material),
            Beam(mesh, straight_beam(mesh), section, Material(
                E=1e9, nu=0.0, rho=1e3, thermal_expansion=1e-5), elasticity="neo-hookean",
                transverse="gauss"), solid, *cables]


def warm_up():
    """Call every kernel once; returns the seconds it took (the compile time on a cold cache)."""
    start = time.perf_counter()
    for body in _bodies():
        body.set_temperature_change(10.0)
        e = body.e0 * 1.001
        body.internal_force(e)
        body.internal_force_and_tangent(e)
        body.strain_energy(e)
        if isinstance(body, Cable):  # no discrete gradient; damping of planar cables only
            damped = body.dim == 2
        else:  # a discrete gradient and damping for laws linear in E only
            damped = body.assembler.linear
            if damped:
                body.discrete_gradient_force_and_tangent(body.e0, e)
        if damped:
            damping = KelvinVoigt(body, 1e-3)
            damping.force(e, e - body.e0)
            damping.forces(e, e - body.e0)
    _surfaces()
    _compiled_loop()
    return time.perf_counter() - start


def _surfaces():
    """Force, tangent and energy of a one-element thin plate and shell (no temperature, no
    damping), and the shell's discrete gradient (the thin plate has none)."""
    mesh = MeshQuad()
    e0, material = flat_coordinates(mesh), Material(E=1e9, nu=0.3, rho=1e3)
    plate = ThinPlate(mesh, thin_plate_coordinates(e0), 0.01, material)
    shell = Shell(mesh, shell_coordinates(e0), 0.01, material)
    for body in (plate, shell):
        e = body.e0 * 1.001
        body.internal_force(e)
        body.internal_force_and_tangent(e)
        body.strain_energy(e)
    shell.discrete_gradient_force_and_tangent(shell.e0, shell.e0 * 1.001)


def _compiled_loop():
    """Two steps of the compiled time loop (one signature for every system) in both Newton modes."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, 3))
    system = System(gravity=(0.0, -9.81, 0.0))
    cable = system.add(Cable(mesh, cable_coordinates(mesh, lambda x: (
        np.vstack([x, 0 * x]), np.vstack([np.ones_like(x), 0 * x]))),
        RectangularSection(0.05, 0.03), Material(E=1e7, nu=0.0, rho=1e3)))
    system.spherical((cable, 0), np.zeros(2))
    reduced = system.reduce()
    for newton in ("full", "modified"):
        integrate(reduced, *reduced.initial_state(), 2e-3, 1e-3, newton=newton, loop="compiled",
                  progress=False)


if __name__ == "__main__":
    from .kernels import CACHE_DIR
    print(json.dumps({"name": "warm_up", "seconds": round(warm_up(), 3), "cache": CACHE_DIR}))
