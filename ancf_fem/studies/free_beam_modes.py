"""The first bending frequencies of a free beam: ANCF against a Lagrange solid against Euler-Bernoulli.

The linearized system about the reference state (:func:`~ancf_fem.solvers.modal_analysis`)
of a free steel beam, L = 1, square section h x h with L/h = 20: the 3243
:class:`~ancf_fem.Beam` (default model) and a Hex2 :class:`~ancf_fem.SolidBody`
mesh, both through the same forms, against the Euler-Bernoulli free-free
frequencies f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)), beta_1 L =
4.730041, beta_2 L = 7.853205. Each body has 6 rigid modes (0 Hz); the
bending modes come in pairs (bending about y and z of the square section).

Measured (``python -m ancf_fem.studies.free_beam_modes``, f / f_EB of the
first and second bending pair, nu = 0):

    3243   8 elements (108 DOFs):   0.99971, 2.7752
    3243  16 elements (204 DOFs):   0.99386, 2.7158
    3243  32 elements (396 DOFs):   0.99239, 2.7010
    Hex2  20 x 1 x 1 (1107 DOFs):   0.99252, 2.7022
    Hex2  40 x 2 x 2 (6075 DOFs):   0.99194, 2.6965

(Euler-Bernoulli: 1 and (7.853205 / 4.730041)^2 = 2.7565.) The 3243 converges
at O(h^2) (differences 5.8e-3, 1.5e-3), Hex2 faster; both to 0.9919 of
Euler-Bernoulli for the first pair: the shear and rotary inertia that
Euler-Bernoulli leaves out lower it by 0.8 % at L/h = 20 (Timoshenko), and
the second pair, with half the wavelength, by 2.2 %. At nu = 0.3 all ratios
drop by about 8e-4 (the section's lateral contraction). A dense eigh of the
396 coordinates of the 32-element 3243 takes 0.03 s with one BLAS thread
(with the default two threads on a busy 2-core machine, seconds).
"""

import json
import time

import numpy as np
from skfem import MeshHex, MeshLine1

from ..model.bodies.beam import Beam
from ..model.geometry import straight_beam
from ..model.material import Material
from ..model.sections.rectangle import RectangularSection
from ..model.bodies.solid import SolidBody
from ..model.system.system import System
from ..solvers.modal import modal_analysis
from .report_parts import median_and_spread

LENGTH, HEIGHT = 1.0, 0.05
#: beta_n L of the first two free-free bending modes.
BETA_L = (4.730041, 7.853205)
BEAM_MESHES, SOLID_MESHES = (8, 16, 32), ((20, 1), (40, 2))
QUICK_BEAM_MESHES, QUICK_SOLID_MESHES = (8, 32), ((20, 1),)
#: Coordinates up to which the dense eigensolver is used (Hex2 20 x 1 x 1: 1107, about 1 s).
DENSE_COORDINATES = 2000


def euler_bernoulli(material, mode):
    """Free-free Euler-Bernoulli frequency [Hz] of bending mode ``mode`` (1 or 2)."""
    EI, rho_A = material.E * HEIGHT**4 / 12, material.rho * HEIGHT**2
    return BETA_L[mode - 1] ** 2 / LENGTH**2 * np.sqrt(EI / rho_A) / (2 * np.pi)


def beam(n_elements, material):
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    return Beam(mesh, straight_beam(mesh), RectangularSection(HEIGHT, HEIGHT), material)


def solid(divisions, material):
    n_x, n_y = divisions
    section = np.linspace(-HEIGHT / 2, HEIGHT / 2, n_y + 1)
    return SolidBody(MeshHex.init_tensor(np.linspace(0.0, LENGTH, n_x + 1), section, section),
                     material)


def bending_frequencies(body):
    """(f of the first and second bending pair [Hz], n_dofs, seconds) of the free ``body``."""
    system = System()
    system.add(body)
    reduced = system.reduce()
    start = time.perf_counter()
    # Dense LAPACK up to DENSE_COORDINATES (robust for the 6 rigid modes), Lanczos beyond.
    method = "dense" if reduced.n_coordinates <= DENSE_COORDINATES else "sparse"
    result = modal_analysis(reduced, reduced.q0, 12, method=method)
    seconds = time.perf_counter() - start
    if result.n_rigid != 6:
        raise RuntimeError(f"expected the 6 rigid modes of a free body, got {result.n_rigid}")
    elastic = result.frequencies[result.n_rigid:]
    # The square section makes each bending frequency a pair (about y and z), and at L/h = 20
    # the first two pairs lie below the first torsion and axial modes. Shift-invert Lanczos
    # resolves a pair to about 1e-7 (measured on Hex2 20 x 1 x 1); distinct modes differ by
    # more than 1e-1.
    if not np.allclose(elastic[0:4:2], elastic[1:4:2], rtol=1e-4):
        raise RuntimeError(f"expected two pairs of bending frequencies, got {elastic[:4]}")
    return (elastic[0], elastic[2]), reduced.n_coordinates, seconds


def compare(quick=False, nu=0.0, repeats=1):
    """Rows (dicts): model, mesh, n_dofs, f1 and f2 [Hz], their ratios to Euler-Bernoulli, seconds
    (the median of ``repeats`` runs, with ``repeats`` and their ``spread_s``).

    ``error`` is f1 / f1_ref - 1 against the finest Hex2 mesh of the run (named in
    ``reference``), the continuum reference.
    """
    material = Material(E=2.1e11, nu=nu, rho=7850.0)
    reference = [euler_bernoulli(material, mode) for mode in (1, 2)]
    meshes = ((QUICK_BEAM_MESHES, QUICK_SOLID_MESHES) if quick else (BEAM_MESHES, SOLID_MESHES))
    rows = []
    for model, build, series in (("ElementBeamANCF3243", beam, meshes[0]),
                                 ("ElementVector(ElementHex2())", solid, meshes[1])):
        for mesh in series:
            runs = [bending_frequencies(build(mesh, material)) for _ in range(repeats)]
            (f1, f2), n_dofs, _ = runs[0]
            rows.append({"model": model, "mesh": mesh, "nu": nu, "n_dofs": int(n_dofs),
                         "f1_hz": float(f1), "f2_hz": float(f2),
                         "f1_over_euler_bernoulli": float(f1 / reference[0]),
                         "f2_over_euler_bernoulli": float(f2 / reference[0]),
                         **median_and_spread(seconds for _, _, seconds in runs)})
    finest = rows[-1]
    for row in rows:
        row["error"] = row["f1_hz"] / finest["f1_hz"] - 1
        row["reference"] = f"Hex2 {finest['mesh']}"
    return rows


if __name__ == "__main__":
    for nu in (0.0, 0.3):
        for row in compare(nu=nu):
            print(json.dumps(row))
