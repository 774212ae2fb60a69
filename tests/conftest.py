"""Shared fixtures: small straight and curved beams."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, circular_arc, straight_beam
from ancf_fem.elements import ElementBeamANCF3243, ElementBeamANCF3333

DATA = Path(__file__).parent / "data"
SECTION = RectangularSection(height=0.05, width=0.03)
STEEL = Material(E=2.1e11, nu=0.3, rho=7850.0)
STEEL_NU0 = Material(E=2.1e11, nu=0.0, rho=7850.0)


def straight(n_elements=3, material=STEEL, element=None, **kwargs):
    """A straight beam of length 1 along a skew direction (the library's default model)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, 1.0, n_elements + 1))
    e0 = straight_beam(mesh, origin=(0.1, -0.2, 0.3), direction=(1.0, 2.0, -0.5),
                       section_axis=(0.0, 0.0, 1.0), element=element)
    return Beam(mesh, e0, SECTION, material, element=element, **kwargs)


def curved(n_elements=3, material=STEEL, element=None, **kwargs):
    """A quarter circle of radius 1 (the library's default model)."""
    mesh, e0 = circular_arc(1.0, np.pi / 2, n_elements, element=element)
    return Beam(mesh, e0, SECTION, material, element=element, **kwargs)


#: The fully parameterized 3D beam elements: keyword ``element`` of straight() / curved().
ELEMENTS = {"3243": ElementBeamANCF3243(), "3333": ElementBeamANCF3333()}


#: Every elastic model of the 3243 beam, each named in full: keyword arguments of
#: straight() / curved(). "ecm-nodal" with the section's shear factors is the default.
MODELS = {
    "svk": {"elasticity": "svk", "transverse": "gauss"},
    "ecm": {"elasticity": "ecm", "shear_factors": (0.8, 0.9), "transverse": "gauss"},
    "svk-nodal": {"elasticity": "svk", "material": STEEL_NU0, "transverse": "nodal"},
    "ecm-nodal": {"elasticity": "ecm", "shear_factors": (0.8, 0.9), "transverse": "nodal"},
}


@pytest.fixture(scope="session", params=["straight", "curved"])
def beam(request):
    return {"straight": straight, "curved": curved}[request.param]()


def rotation(quaternion):
    """Rotation matrix of a (non-normalized, non-zero) quaternion."""
    w, x, y, z = np.asarray(quaternion) / np.linalg.norm(quaternion)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rigidly_moved(beam, R, c):
    """Coordinates of the reference beam after the rigid motion x -> R x + c.

    Positions move with R and c, gradients rotate with R.
    """
    nodal = beam.e0.reshape(-1, len(beam.nodal_vectors), 3) @ R.T
    nodal[:, 0] += c
    return nodal.ravel()


def deformed(beam, amplitude=None, seed=0):
    """A large, smooth, non-rigid state: a rigid motion plus random nodal perturbations.

    Default amplitude 0.05, and a quarter of it for a 3333 beam: its axial
    gradient is a difference of three positions over half an element, so the same
    perturbation strains it about 4 times more.
    """
    if amplitude is None:
        is_3333 = isinstance(getattr(beam, "scalar_element", None), ElementBeamANCF3333)
        amplitude = 0.0125 if is_3333 else 0.05
    rng = np.random.default_rng(seed)
    e = rigidly_moved(beam, rotation(rng.standard_normal(4)), rng.standard_normal(3))
    return e + amplitude * rng.standard_normal(beam.n_dofs)


def central_differences(function, x, h=1e-6):
    """Jacobian (or gradient) of ``function`` at ``x`` by central differences, column by column.

    The error is h^2 |third derivative| / 6 (truncation) plus eps |f| / h (round-off).
    """
    columns = []
    for j in range(x.size):
        step = np.zeros(x.size)
        step[j] = h
        columns.append((function(x + step) - function(x - step)) / (2 * h))
    return np.array(columns).T


def run_without_jit(script, timeout):
    """Run the Python ``script`` in a subprocess with NUMBA_DISABLE_JIT=1 (the kernels as plain
    Python over numpy arrays); fail with its stderr unless it exits with 0. Returns its stdout."""
    environment = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    result = subprocess.run([sys.executable, "-c", script], env=environment, capture_output=True,
                            text=True, timeout=timeout)
    assert result.returncode == 0, result.stderr
    return result.stdout


#: The hard simple support of a square plate in ANCF coordinates, ((axis, side): ((nodal vector,
#: components), ...)): on x1 = const the y, z of r and r_x2 and the y of r_x3, on x2 = const the
#: x, z of r and r_x1 and the x of r_x3 (the normal slope free); each body holds the vectors it has.
SIMPLE_SUPPORT = {**{(0, side): (("r", "yz"), ("r_x2", "yz"), ("r_x3", "y")) for side in ("low", "high")},
                  **{(1, side): (("r", "xz"), ("r_x1", "xz"), ("r_x3", "x")) for side in ("low", "high")}}


def simply_supported_frequency(body):
    """The lowest angular frequency of ``body`` (a plate or shell on a square) simply supported."""
    from ancf_fem import System
    from ancf_fem.solvers.modal import modal_analysis
    from ancf_fem.studies.cylinder_shells import support_dofs
    system = System()
    system.add(body)
    system.fix(body, support_dofs(body, SIMPLE_SUPPORT))
    reduced = system.reduce()
    return modal_analysis(reduced, reduced.q0, 1).angular_frequencies[0]


def assert_rigidly_strain_free(body, force_bound, energy_bound):
    """A plate or shell moved rigidly (every nodal vector rotated, the positions also translated)
    has force <= force_bound E h and energy <= energy_bound E h; the tangent at e0 has exactly
    six zero eigenvalues (below 1e-10 of the largest) and none negative (below -1e-12 of it)."""
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    K = np.cross(np.eye(3), axis)
    R = np.eye(3) + np.sin(0.7) * K + (1 - np.cos(0.7)) * K @ K
    vectors = body.e0.reshape(-1, len(body.nodal_vectors), 3) @ R.T
    vectors[:, 0] += (0.3, -1.2, 2.0)
    e = vectors.ravel()
    scale = body.material.E * body.thickness
    assert np.abs(body.internal_force(e)).max() <= force_bound * scale
    assert abs(body.strain_energy(e)) <= energy_bound * scale
    eigenvalues = np.linalg.eigvalsh(body.internal_force_and_tangent(body.e0)[1].toarray())
    assert np.sum(np.abs(eigenvalues) < 1e-10 * eigenvalues.max()) == 6
    assert eigenvalues.min() > -1e-12 * eigenvalues.max()
