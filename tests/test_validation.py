"""Bad input gets a clear error that names the argument."""

import numpy as np
import pytest
from skfem import MeshLine1

from ancf_fem import Beam, Material, RectangularSection, circular_arc, curved_beam, straight_beam
from ancf_fem.model.system.supports import clamp, clamp_position

from conftest import SECTION, STEEL, straight


@pytest.mark.parametrize("height, width", [(0.0, 1.0), (1.0, -1.0), (np.nan, 1.0)])
def test_non_positive_section(height, width):
    with pytest.raises(ValueError, match="height|width"):
        RectangularSection(height, width)


@pytest.mark.parametrize("kwargs, name", [
    ({"E": 0.0, "nu": 0.3, "rho": 1.0}, "E"),
    ({"E": 1.0, "nu": 0.3, "rho": 0.0}, "rho"),
    ({"E": 1.0, "nu": 0.3, "rho": -5.0}, "rho"),
    ({"E": 1.0, "nu": 0.5, "rho": 1.0}, "nu"),
    ({"E": 1.0, "nu": -1.0, "rho": 1.0}, "nu"),
])
def test_bad_material(kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}: expected"):
        Material(**kwargs)


@pytest.mark.parametrize("radius, angle", [(0.0, 1.0), (-1.0, 1.0), (1.0, 0.0)])
def test_non_positive_length(radius, angle):
    with pytest.raises(ValueError, match="radius|angle"):
        circular_arc(radius, angle, 4)


def test_zero_length_element():
    mesh = MeshLine1.init_tensor(np.array([0.0, 0.5, 0.5, 1.0]))
    with pytest.raises(ValueError, match="mesh: .*element 1 has length 0.0"):
        Beam(mesh, straight_beam(mesh), SECTION, STEEL)


def test_reversed_element():
    mesh = MeshLine1(np.array([[0.0, 1.0]]), np.array([[1], [0]]))
    with pytest.raises(ValueError, match="mesh: .*positive length"):
        Beam(mesh, straight_beam(mesh), SECTION, STEEL)


def test_singular_reference_jacobian():
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, 3))
    e0 = straight_beam(mesh).reshape(-1, 4, 3)
    e0[:, 2] = e0[:, 1]  # r_x2 parallel to r_x1
    with pytest.raises(ValueError, match="e0: the reference Jacobian"):
        Beam(mesh, e0.ravel(), SECTION, STEEL)


def test_inverted_reference_jacobian():
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, 3))
    e0 = straight_beam(mesh).reshape(-1, 4, 3)
    e0[:, 3] *= -1  # left-handed section axes
    with pytest.raises(ValueError, match="e0: .*inverted"):
        Beam(mesh, e0.ravel(), SECTION, STEEL)


def test_e0_of_wrong_size():
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, 3))
    with pytest.raises(ValueError, match=r"e0: expected a vector of shape \(36,\)"):
        Beam(mesh, np.zeros(35), SECTION, STEEL)


def test_section_axis_parallel_to_tangent():
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, 3))
    with pytest.raises(ValueError, match="section_axis"):
        curved_beam(mesh, np.zeros((3, 3)), [1.0, 0, 0], [2.0, 0, 0])


@pytest.mark.parametrize("helper", [clamp, clamp_position])
@pytest.mark.parametrize("node", [4, -5])
def test_clamp_on_missing_node(helper, node):
    with pytest.raises(ValueError, match=r"node: expected an integer node index in \[-4, 3\]"):
        helper(straight(3), node)


@pytest.mark.parametrize("helper", [clamp, clamp_position])
@pytest.mark.parametrize("node", [1.5, "0", None])
def test_clamp_node_of_wrong_type(helper, node):
    match = r"node, at: expected exactly one" if node is None else r"node: expected an integer, got"
    with pytest.raises(TypeError, match=match):
        helper(straight(3), node)


def test_clamp_dofs():
    beam = straight(3)
    np.testing.assert_array_equal(clamp(beam, -1), np.arange(36, 48))
    np.testing.assert_array_equal(clamp_position(beam, 1), np.arange(12, 15))


def test_bad_beam_options():
    mesh = MeshLine1.init_tensor(np.linspace(0, 1, 3))
    e0 = straight_beam(mesh)
    with pytest.raises(ValueError, match="elasticity: expected one of"):
        Beam(mesh, e0, SECTION, STEEL, elasticity="neo-hooke")
    with pytest.raises(ValueError, match="shear_factors: only used with elasticity='ecm'"):
        Beam(mesh, e0, SECTION, STEEL, elasticity="svk", transverse="gauss",
             shear_factors=(0.8, 0.8))
    with pytest.raises(ValueError, match=r"shear_factors\[1\]: expected a finite number in \(0, inf\)"):
        Beam(mesh, e0, SECTION, STEEL, elasticity="ecm", shear_factors=(0.8, 0.0))
    with pytest.raises(TypeError, match="mesh: expected a skfem.MeshLine1"):
        Beam(None, e0, SECTION, STEEL)
    with pytest.raises(ValueError, match="transverse: expected one of"):
        Beam(mesh, e0, SECTION, STEEL, transverse="lobatto")
    with pytest.raises(ValueError, match="transverse: 'nodal' needs .* got elasticity='svk' with nu = 0.3"):
        Beam(mesh, e0, SECTION, STEEL, elasticity="svk", transverse="nodal")
    with pytest.raises(ValueError, match="n_axial: expected an integer >= 1"):
        Beam(mesh, e0, SECTION, STEEL, n_axial=0)


def test_point_outside_the_beam():
    with pytest.raises(ValueError, match=r"s: expected an axial coordinate in \[0.0, 1.0\]"):
        straight(3).point_force(1.5, (0, 0, 1))


def test_coordinates_of_wrong_size():
    with pytest.raises(ValueError, match=r"e: expected a vector of shape \(48,\)"):
        straight(3).internal_force(np.zeros(47))


def test_split_of_a_coupled_law_is_refused():
    from ancf_fem.forms import st_venant_kirchhoff
    from ancf_fem.forms.materials import TRANSVERSE
    with pytest.raises(ValueError, match="split: D couples the strain rows"):
        st_venant_kirchhoff(1.0, 0.3, local=True).split(TRANSVERSE)
    with pytest.raises(ValueError, match="split: .*expected a law with local=True"):
        st_venant_kirchhoff(1.0, 0.0).split(TRANSVERSE)
