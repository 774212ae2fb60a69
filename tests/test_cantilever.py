"""Static cantilever cases: linear theory, Poisson locking, large deflection."""

import sys
from pathlib import Path

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, straight_beam
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.elastica import elastica_tip_load
from ancf_fem.solvers.static import solve_static

sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))
import cantilever  # noqa: E402

LENGTH, SECTION = 1.0, RectangularSection(0.02, 0.02)  # L/h = 50


def small_load_tip_ratio(nu, n_elements=16, **model):
    """Tip deflection under P = 1e-4 EI/L^2 over the Euler-Bernoulli value P L^3/(3 EI).

    ``model`` holds the Beam keywords that name the model (none: the library's default).
    """
    material = Material(E=1e9, nu=nu, rho=1.0)
    EI = material.E * SECTION.second_moments[1]
    P = 1e-4 * EI / LENGTH**2
    mesh = MeshLine1.init_tensor(np.linspace(0, LENGTH, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), SECTION, material, **model)
    result = solve_static(beam.internal_force_and_tangent, beam.e0,
                          free_coordinates(beam, clamp(beam, 0)),
                          beam.point_force(LENGTH, (0.0, -P, 0.0)))
    return -beam.position(result.e, LENGTH)[1] / (P * LENGTH**3 / (3 * EI))


def test_small_load_tip_deflection_matches_beam_theory():
    # Shear adds (E/(k G))(h/L)^2/4 = 2e-4 / k; geometric nonlinearity at k = 1e-4 ~ 1e-8.
    assert small_load_tip_ratio(0.0, elasticity="svk", transverse="gauss") == pytest.approx(1.0, rel=5e-3)
    assert small_load_tip_ratio(0.0, elasticity="svk", transverse="nodal") == pytest.approx(1.0, rel=5e-3)
    assert small_load_tip_ratio(0.0) == pytest.approx(1.0, rel=5e-3)


def test_plain_svk_locks_by_the_continuum_factor_and_ecm_removes_it():
    nu = 0.3
    locked = (1 + nu) * (1 - 2 * nu) / (1 - nu)  # 0.743 (docs/benchmarks.rst sec. 4)
    textbook = small_load_tip_ratio(nu, elasticity="svk", transverse="gauss")
    assert textbook == pytest.approx(locked, rel=1e-2)
    assert small_load_tip_ratio(nu, elasticity="ecm", transverse="gauss") == pytest.approx(1.0, rel=5e-3)
    assert small_load_tip_ratio(nu) == pytest.approx(1.0, rel=5e-3)  # the default: ECM, nodal


def tip_error(n_elements, transverse, k=3.0):
    exact = elastica_tip_load(k)
    tip = cantilever.solve_cantilever(k, n_elements, transverse)[2]
    return np.linalg.norm(tip - [1 - exact.tip_shortening, -exact.tip_deflection, 0.0])


def test_large_deflection_tip_against_elastica():
    """k = 3, L/h = 100, nu = 0, 16 elements: within 1e-3 L of the elastica.

    Measured 6.7e-4 L with nodal transverse strains (the default ECM model,
    shear factor 5/6); with Gauss-integrated transverse strains it is locked
    there, 7.9e-3 L.
    """
    nodal, gauss = tip_error(16, "nodal"), tip_error(16, "gauss")
    assert nodal < 1e-3 * cantilever.LENGTH
    assert gauss > 5 * nodal


def test_large_deflection_convergence_order():
    """Observed order against a 256-element solution of the same model.

    The section gradients are linear along the element, so the curvature is
    constant per element and the tip converges at O(h^2); measured 2.01
    (16 -> 32) and 2.09 (32 -> 64), the last slightly raised by the
    reference's own error (~1/16 of the 64-element one).
    """
    tips = {n: cantilever.solve_cantilever(3.0, n, "nodal")[2] for n in (16, 32, 64, 256)}
    errors = np.array([np.linalg.norm(tips[n] - tips[256]) for n in (16, 32, 64)])
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(orders - 2) < 0.25), orders
