"""The 3243 beam against Lagrange solids through the same forms (ancf_fem.studies.cantilever_solids).

Slender bar (L/h = 20, nu = 0, k = P L^2 / (E I) = 3e-4, deflection 1e-4 L):
Timoshenko theory and 3D elasticity agree to O((h/L)^2) times a small factor
(the shear term itself is 1.5e-3 of the deflection; at nu = 0 the clamped face
has no transverse-strain boundary layer), measured: Hex2 40 x 2 x 2 is
-1.9e-5, 60 x 3 x 3 -3.2e-6 from Timoshenko (Hex2 converges like n^-4, so
its limit is within ~1e-6). The 3243 with ECM converges like n^-2 to
Timoshenko with Cowper's kappa (16 elements -9.9e-4, 32 -2.5e-4; Richardson
limit -3e-6); plain St. Venant-Kirchhoff has the shear stiffness G A
(kappa = 1), whose limit is lower by (1 - 5/6) 1.5e-3 = 2.5e-4 (16 elements
-1.2e-3). Geometric nonlinearity enters as (delta / L)^2 ~ 1e-8. The
tolerance 0.5 % is therefore 4x the largest of these errors at the meshes
used here.

Stubby bar (L/h = 4, nu = 0.3, small load): the difference is reported, with
only its sign and its growth from L/h = 20 asserted; see
:func:`test_stubby_bar_difference_is_reported`.
"""

import numpy as np
import pytest

from ancf_fem.studies.cantilever_solids import (Cantilever, beam_model, solid_model, solve)

SLENDER = Cantilever(20.0, 0.0, 3e-4)
STUBBY = Cantilever(4.0, 0.3, 3e-4)


@pytest.fixture(scope="module")
def slender():
    """Solutions of the slender case: 3243 ECM-nodal and SVK on 16 elements, Hex2 40 x 2 x 2."""
    return {name: solve(SLENDER, model) for name, model in (
        ("ecm-nodal", beam_model(SLENDER, 16, "ecm-nodal")),
        ("svk", beam_model(SLENDER, 16, "svk")),
        ("hex2", solid_model(SLENDER, "hex2", (40, 2, 2))))}


def test_beam_traction_is_the_centre_point_force():
    """int_A S(L, x2, x3)^T t dA = S(L, 0, 0)^T (t A): the section field is linear, int x2 dA = 0."""
    model = beam_model(SLENDER, 4)
    beam, A = model.body, SLENDER.section.area
    load = model.load(SLENDER)
    resultant = SLENDER.traction * A
    np.testing.assert_allclose(resultant, [0.0, -SLENDER.force, 0.0], rtol=1e-15)
    centre = beam.point_force(SLENDER.length, resultant)
    assert np.abs(load - centre).max() <= 1e-14 * SLENDER.force
    end = beam.basis.get_dofs(nodes=np.array([beam.n_nodes - 1])).all()
    np.testing.assert_array_equal(np.flatnonzero(load), end[[1]])  # r_y of the end node only


def test_beam_face_average_is_the_centreline_displacement():
    """(1 / A) int_A (r(L, x2, x3) - X) dA = r(L) - X(L) for any state (linear section field)."""
    model = beam_model(SLENDER, 4)
    beam = model.body
    e = beam.e0 + 0.01 * np.random.default_rng(5).standard_normal(beam.n_dofs)
    expected = beam.position(e, SLENDER.length) - beam.position(beam.e0, SLENDER.length)
    np.testing.assert_allclose(model.end_displacement(e), expected, atol=1e-15)


@pytest.mark.parametrize("element", ["hex1", "hexs2", "hex2"])
def test_solid_traction_resultant_and_face_average(element):
    """sum of f_ext over each direction = t A (the shape functions sum to one); a translation averages to itself."""
    model = solid_model(STUBBY, element, (4, 2, 2))
    solid = model.body
    load = model.load(STUBBY)
    components = solid.basis.split_indices()  # the x, y, z coordinates of every node
    for i in range(3):
        assert abs(load[components[i]].sum() - STUBBY.traction[i] * STUBBY.section.area) <= \
            1e-13 * STUBBY.force
        shift = np.zeros(solid.n_dofs)
        shift[components[i]] = 1e-3
        np.testing.assert_allclose(model.end_displacement(solid.e0 + shift), 1e-3 * np.eye(3)[i],
                                   atol=1e-15)


def test_slender_bar_ancf_solid_and_timoshenko_agree(slender):
    """L/h = 20, nu = 0, small load: 3243 (ECM-nodal, SVK) and Hex2 within 0.5 % of each other and of Timoshenko."""
    timoshenko = SLENDER.timoshenko_deflection()
    deflections = {name: result.deflection for name, result in slender.items()}
    for name, delta in deflections.items():
        assert abs(delta / timoshenko - 1) < 5e-3, (name, delta / timoshenko - 1)
    values = np.array(list(deflections.values()))
    assert values.max() / values.min() - 1 < 5e-3, deflections
    for result in slender.values():
        assert result.newton_iterations <= 4  # a linear problem to (delta / L)^2 ~ 1e-8
        assert abs(result.end_displacement[2]) < 1e-9 * result.deflection  # no out-of-plane bending


def test_stubby_bar_difference_has_the_sign_and_order_of_theory():
    """nu = 0.3, small load: the solid is stiffer than the 3243, and more so in the stubby bar.

    The 3243 with ECM represents plane sections that may stretch and shear
    linearly and converges to Timoshenko with Cowper's kappa (32 elements:
    -2.5e-4 at L/h = 20). The solid's clamped face holds the transverse
    strains at zero where the bent bar contracts and expands by -nu eps11:
    within ~h of the face the material is stiffer (towards plane strain), a
    root effect whose share of the tip deflection scales like h / L
    (measured with Hex2 against Timoshenko: -3.3e-3 extrapolated at
    L/h = 20, -1.65e-2 at L/h = 4 on 24 x 6 x 6, -1.5e-2 extrapolated: 5x
    for 5x the h/L).
    The warping the clamp suppresses and the uniform (not parabolic) end
    traction add O((h / L)^2). So theory gives the sign (3243 above the
    solid) and the order (stubby difference ~5x the slender one), which is
    what is asserted; the values are those above.
    """
    differences = {}
    for case, beam_mesh, solid_mesh in ((STUBBY, 32, (16, 4, 4)),
                                        (Cantilever(20.0, 0.3, 3e-4), 32, (40, 2, 2))):
        beam = solve(case, beam_model(case, beam_mesh, "ecm-nodal"))
        solid = solve(case, solid_model(case, "hex2", solid_mesh))
        differences[case.slenderness] = beam.deflection / solid.deflection - 1
    assert 0 < differences[20.0] < differences[4.0]
