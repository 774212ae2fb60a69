"""The implicit integrators converge at their theoretical order (2) on system models.

Positions against the explicit reference (DOP853 at a tight tolerance) where
every constraint is eliminated; positions and multipliers against a fine run
of the same scheme where constraints are kept with multipliers.
"""

import numpy as np
import pytest

from ancf_fem import RigidBody, System
from ancf_fem.solvers import EnergyConserving, Scheme, integrate, integrate_explicit
from ancf_fem.studies.scenes import pendulum

SCHEMES = {"generalized-alpha 0.8": Scheme.generalized_alpha(0.8),
           "energy-conserving": EnergyConserving()}


def observed_orders(errors):
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


@pytest.fixture(scope="module")
def flexible_pendulum():
    """The pendulum scene on 4 elements (pin eliminated) and its DOP853 state at t = 0.2 s."""
    _, reduced = pendulum.build(4)
    q0, v0 = reduced.initial_state()
    reference = integrate_explicit(reduced, q0, v0, 0.2, rtol=1e-12, progress=False,
                                   store_every=10**6)
    assert reference.success
    return reduced, q0, v0, reference.q[-1]


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_positions_converge_to_the_explicit_reference(name, flexible_pendulum):
    reduced, q0, v0, q_reference = flexible_pendulum
    errors = [np.abs(integrate(reduced, q0, v0, 0.2, h, scheme=SCHEMES[name], progress=False,
                               store_every=10**6).q[-1] - q_reference).max()
              for h in (4e-3, 2e-3, 1e-3)]
    # Measured 1.9e-3, 4.7e-4, 1.1e-4 (orders 2.06, 2.04) for both schemes; the reference
    # (DOP853 at rtol 1e-12, 686 steps) differs from one at 1e-10 by 3.8e-8, far below them.
    assert np.all(np.abs(observed_orders(errors) - 2) < 0.15), errors


def rigid_pendulum():
    """A box pinned at a corner of its axis, spinning about that axis, released horizontally.

    The pin (3 rows) and the orthonormality of the body (6 rows) are kept
    with multipliers: a 3D motion of an index-3 system.
    """
    body = RigidBody(2.0, np.diag([0.01, 0.2, 0.2]), centre_of_mass=(0.5, 0.0, 0.0))
    system = System(gravity=(0.0, -9.81, 0.0))
    system.add(body)
    system.spherical((body, (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), name="pin", eliminate=False)
    reduced = system.reduce()
    omega = np.array([5.0, 0.0, 1.0])
    edot = np.r_[np.zeros(3), np.cross(omega, np.eye(3)).ravel()]  # a_i' = omega x a_i
    return reduced, *reduced.initial_state(edot=edot)


def multipliers_at_step_times(result, scheme):
    """(times, multipliers): the stored ones, or for the energy-conserving scheme, whose
    multipliers belong to the middles of the steps and carry an undamped (-1)^n
    oscillation (tests/test_energy_conserving.py), the means of consecutive ones at t_n."""
    if isinstance(scheme, EnergyConserving):
        lam = result.multipliers[1:]
        return result.t[1:-1], 0.5 * (lam[1:] + lam[:-1])
    return result.t, result.multipliers


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_positions_and_multipliers_converge_to_a_fine_run(name):
    scheme, t_end = SCHEMES[name], 1.0
    reduced, q0, v0 = rigid_pendulum()
    reference = integrate(reduced, q0, v0, t_end, 1.25e-3, scheme=scheme, progress=False)
    times_ref, lam_ref = multipliers_at_step_times(reference, scheme)
    errors = []
    for h in (0.02, 0.01, 0.005):
        result = integrate(reduced, q0, v0, t_end, h, scheme=scheme, progress=False)
        times, lam = multipliers_at_step_times(result, scheme)
        late = times >= 0.8 * t_end  # after generalized-alpha's start-up transient (rho^n)
        interpolated = np.column_stack([np.interp(times[late], times_ref, lam_ref[:, k])
                                        for k in range(lam.shape[1])])
        errors.append((np.abs(result.q[-1] - reference.q[-1]).max(),
                       np.abs(lam[late] - interpolated).max()))
    orders = observed_orders(errors)
    # Measured: generalized-alpha 2.02, 2.07 (positions) and 2.15, 2.07 (multipliers);
    # energy-conserving 2.02, 2.07 and 1.97, 2.04. The reference's own error (h_ref = h/4
    # for the finest step) biases the last order by about +0.07.
    assert np.all(np.abs(orders - 2) < 0.2), orders
