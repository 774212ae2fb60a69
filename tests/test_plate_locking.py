"""The plate's thickness strain at the nodes (``Plate(thickness_strain=...)``): curvature-thickness
locking relieved, no spurious modes, and the option's checks.

The bilinear director r_x3 of the 3443 is shorter than 1 between nodes whose normals differ, a
spurious thickness strain that locks a curved plate in bending; the default of the split law
integrates E E33^2 at the corners, where r_x3 is the nodal vector
(:meth:`~ancf_fem.model.bodies.plate_brick.Plate._elastic_terms`).
"""

import numpy as np
import pytest
from skfem import MeshQuad

from ancf_fem.model.bodies.plate_brick import Plate
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.material import Material
from ancf_fem.model.surfaces import cylinder
from ancf_fem.studies.plate_locking import MATERIAL, quarter_ring


def test_the_nodal_thickness_strain_relieves_curvature_thickness_locking():
    """The quarter ring (R / h = 100, ancf_fem.studies.plate_locking) against the thin ring's
    pi F R^3 / (4 EI). Measured deflection ratios: on the Gauss points 0.039 and 0.447 at 4 and 8 elements
    (locked); on the nodes 0.667, 1.0038, then 1.0031 and 1.0008 at 16 and 32 (order 1.93 towards
    the beam, the corner rule's O(l^2)). Bounds: those values with margins of a few per cent of
    each, far from the locked ones."""
    gauss = [quarter_ring(n, thickness_strain="gauss")["ratio"] for n in (4, 8)]
    nodes = [quarter_ring(n, thickness_strain="nodes")["ratio"] for n in (4, 8, 16, 32)]
    assert gauss[0] < 0.05 and gauss[1] < 0.5
    assert nodes[0] > 0.6 and abs(nodes[1] - 1) < 5e-3
    errors = np.abs(np.array(nodes[2:]) - 1)
    assert errors[1] < 1e-3 and 1.7 < np.log2(errors[0] / errors[1]) < 2.2


@pytest.mark.parametrize("curved", [False, True], ids=["flat", "cylinder"])
@pytest.mark.parametrize("thickness_strain", ["nodes", "gauss"])
def test_a_free_plate_has_six_rigid_modes_and_no_negative_stiffness(curved, thickness_strain):
    """The corner rule does not open zero-energy modes: the free 2 x 2 plate's tangent at e0 has
    exactly six zero eigenvalues (below 1e-10 of the largest: the round-off of the assembly is
    1e-16 of it, the smallest elastic one 2e-5) and none negative beyond round-off."""
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 0.4, 3), np.linspace(0.0, 0.4, 3))
    e0 = cylinder(mesh, 0.5) if curved else flat_coordinates(mesh)
    plate = Plate(mesh, e0, 0.05, Material(E=1.0e7, nu=0.3, rho=1.0),
                  thickness_strain=thickness_strain)
    eigenvalues = np.linalg.eigvalsh(plate.internal_force_and_tangent(plate.e0)[1].toarray())
    scale = eigenvalues.max()
    assert np.sum(np.abs(eigenvalues) < 1e-10 * scale) == 6
    assert eigenvalues.min() > -1e-12 * scale
    assert np.sort(eigenvalues)[6] > 1e-6 * scale


def test_thickness_strain_option():
    mesh = MeshQuad()
    e0 = flat_coordinates(mesh)
    assert Plate(mesh, e0, 0.01, MATERIAL).thickness_strain == "nodes"
    assert Plate(mesh, e0, 0.01, MATERIAL, elasticity="svk").thickness_strain == "gauss"
    assert len(Plate(mesh, e0, 0.01, MATERIAL, thickness_strain="gauss").rules) == 2
    assert len(Plate(mesh, e0, 0.01, MATERIAL).rules) == 3
    with pytest.raises(ValueError, match=r"thickness_strain: expected one of \('auto', "
                                         r"'nodes', 'gauss'\), got 'corner'"):
        Plate(mesh, e0, 0.01, MATERIAL, thickness_strain="corner")
    with pytest.raises(ValueError, match=r"thickness_strain: 'nodes' integrates the split of "
                                         r"elasticity='ecm'.*got elasticity='svk'"):
        Plate(mesh, e0, 0.01, MATERIAL, elasticity="svk", thickness_strain="nodes")
