"""The cables' compiled assembly (CableAssembler) as a body's assembler: tables, pattern, statics, benchmark.

The kernels themselves are tested against the forms in tests/test_kernels_cable.py.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

from ancf_fem.forms.cable import AXIAL_STRAINS, STRAIGHT_TOLERANCE
from ancf_fem.model.bodies.cable import Cable
from ancf_fem.model.assembly.cable import GREEN
from ancf_fem.solvers.static import solve_static

from test_cable_elements import straight_cable
from test_kernels_cable import MATERIAL, SQUARE, cable, deformed

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_cable_assembly  # noqa: E402


def test_nearly_straight_references_lie_either_side_of_the_tolerance():
    """The 3D moment treats |kappa_0| h <= STRAIGHT_TOLERANCE as straight (as the forms do)."""
    h = 0.25
    size_0 = {name: cable(3, name).assembler.reference_curvature
              for name in ("round-off curved", "slightly curved")}
    assert size_0["round-off curved"].shape == (4, 3)  # elements x bending points
    assert np.all(size_0["round-off curved"] == 0)
    assert np.all(size_0["slightly curved"] * h > STRAIGHT_TOLERANCE)


@pytest.mark.parametrize("dim", [2, 3])
def test_tangent_has_a_fixed_pattern_and_is_symmetric(dim):
    """Along x the reference tangent has exact zeros (no x-y coupling); the pattern keeps them."""
    body = Cable(*straight_cable(dim, 5), SQUARE, MATERIAL)
    K0 = body.internal_force_and_tangent(body.e0)[1]
    K1 = body.internal_force_and_tangent(deformed(body, 1))[1]
    assert np.count_nonzero(K0.data == 0) > 0
    np.testing.assert_array_equal(K0.indptr, K1.indptr)
    np.testing.assert_array_equal(K0.indices, K1.indices)
    dofs = body.dofs.element_dofs.T
    assert K0.nnz == len(np.unique(dofs[:, :, None] * body.n_dofs + dofs[:, None, :]))
    assert abs(K1 - K1.T).max() == 0


@pytest.mark.parametrize("dim", [2, 3])
def test_cantilever_is_unchanged(dim):
    """docs/benchmarks.rst sec. 1 (k = 3) at 16 elements: the compiled tip equals the forms' to 1e-12 L."""
    length = 2.0
    body = Cable(*straight_cable(dim, 16, length=length), SQUARE, MATERIAL)
    EI = MATERIAL.E * SQUARE.second_moments[1]
    load = body.point_force(length, np.r_[0.0, -3 * EI / length**2, np.zeros(dim - 2)])
    free = np.arange(2 * dim, body.n_dofs)
    tips = [body.position(solve_static(forces, body.e0, free, load).e, length)
            for forces in (body.internal_force_and_tangent, body.assemble_forms)]
    assert np.abs(tips[0] - tips[1]).max() < 1e-12 * length
    # tests/test_cable_elements.py: 4.0e-7 L from the extensible elastica at 16 elements.
    elastica = np.array([-0.508537304326, -1.207239854549])
    assert np.linalg.norm(tips[0][:2] - (length, 0.0) - elastica) < 1e-6


def test_discrete_gradient_is_refused_with_the_form_assembler_message():
    body = cable(2, "straight")
    messages = []
    for assembler in (body.assembler, body.form_assembler):
        with pytest.raises(ValueError, match="^scheme: the energy-conserving scheme needs") as error:
            assembler.discrete_gradient_force_and_tangent(body.e0, body.e0)
        messages.append(str(error.value))
    assert messages[0] == messages[1]


def test_heating_sets_the_thermal_strain_of_the_axial_points():
    """Cable.set_temperature_change gives the assembler theta = alpha_T dT at the axial points."""
    body = cable(2, "straight")
    body.set_temperature_change(np.arange(4.0))  # one value per element
    theta = MATERIAL.thermal_expansion * np.arange(4.0)[:, None] * np.ones(3)
    np.testing.assert_array_equal(body.assembler.thermal_strain, theta)


def test_every_axial_measure_has_a_kernel_flag():
    assert tuple(GREEN) == AXIAL_STRAINS


def test_benchmark_row():
    row = bench_cable_assembly.run(8, 3, repeats=(1, 3))
    assert set(row) == {"name", "n_elements", "dim", "n_dofs", "t_forms_s", "t_fast_s", "speedup",
                        "t_kernel_s", "t_force_s", "relative_difference"}
    assert (row["n_elements"], row["dim"], row["n_dofs"]) == (8, 3, 54)
    assert row["speedup"] == row["t_forms_s"] / row["t_fast_s"]
    assert row["relative_difference"] < 1e-12
