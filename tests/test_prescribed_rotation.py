"""System.prescribed_rotation drives a whole rigid body (a crank) like a clamped beam node."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ancf_fem import RigidBody, System


def test_prescribed_rotation_drives_a_rigid_body():
    A0 = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    body = RigidBody(2.0, np.diag([0.4, 0.5, 0.6]), centre_of_mass=(0.1, 0.0, 0.0),
                     position=(0.3, 0.1, -0.2), orientation=A0)
    system = System()
    system.add(body)
    axis, centre = np.array([1.0, 2.0, 2.0]) / 3, np.array([0.1, -0.2, 0.3])

    def angle(t):
        return 0.5 * t**2 + t, t + 1.0, 1.0
    system.prescribed_rotation(body, None, angle, axis=axis, centre=centre, name="crank drive")
    reduced = system.reduce()
    # All 12 coordinates are prescribed, so the six orthonormality rows hold identically.
    assert (reduced.n_coordinates, reduced.n_constraints) == (0, 0)
    assert [why for *_, why in reduced.report["dropped_rows"]] == ["trivial"] * 6
    # The report counts them as dropped, not as multipliers: the kinds add up to the rows kept.
    assert reduced.report["kinds"]["orthonormality"] == {"eliminated": 0, "multipliers": 0,
                                                         "dropped": 6}
    assert reduced.report["multiplier_rows"] == sum(
        kind["multipliers"] for kind in reduced.report["kinds"].values())
    g = reduced.elimination.particular
    t, h = 0.7, 1e-5
    value, rate, acceleration = g(t)
    R = Rotation.from_rotvec(angle(t)[0] * axis).as_matrix()
    np.testing.assert_allclose(body.position(value), centre + R @ (body.e0[:3] - centre),
                               atol=1e-15)
    np.testing.assert_allclose(body.orientation(value), R @ A0, atol=1e-15)
    # Central differences of g: error h^2 g'''/6 ~ 1e-10 for O(1) derivatives.
    np.testing.assert_allclose(rate, (g(t + h)[0] - g(t - h)[0]) / (2 * h), atol=1e-9)
    np.testing.assert_allclose(acceleration, (g(t + h)[1] - g(t - h)[1]) / (2 * h), atol=1e-9)


def test_prescribed_rotation_of_a_rigid_body_takes_no_node():
    system = System()
    body = system.add(RigidBody(1.0, np.diag([0.4, 0.5, 0.6])))
    with pytest.raises(ValueError, match=r"^node: expected None for a rigid body .* got 0"):
        system.prescribed_rotation(body, 0, lambda t: (t, 1.0, 0.0))
