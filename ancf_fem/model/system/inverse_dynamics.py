"""Inverse dynamics of motion and shape control (Shabana (2023), sec. 5.11, Shabana (2023), eqs. 10-11), and its round trip.

Prescribed nodal positions and gradients, r^k(t) = f_p(t) and
r_x^k(t) = f_g(t) (Shabana (2023), eq. 10), kept with Lagrange multipliers
(``System.prescribe(..., eliminate=False)``), are rheonomic constraints
A e = b(t) with the constant Jacobian C_se = A. In the equations

    M e'' + f_int - f_ext + C_e^T lambda = 0

their generalized constraint force, the actuation force that produces the
prescribed motion and shape, is Q_a = -C_se^T lambda_s = -A^T lambda_s (Shabana (2023), eq. 11).
:func:`actuation_forces` evaluates it at the stored states of an integration
(the inverse run); :class:`TabulatedLoad` hands the table to the same
system without the prescriptions as a load (the forward run).

The round trip is exact on the same step grid: generalized-alpha evaluates
the equations, and so the loads, at t_{n+1}, so a forward run with the same
scheme, steps and start state solves, at every step, the equations that the
inverse state already satisfies; the two runs differ only by their Newton
stopping errors (``integrate``'s ``tol``) and what the open-loop forward
dynamics makes of them. Between the tabulated times the load is linear, so
on any other step grid the forward run solves different discrete equations
and the round trip holds only to the time discretization error.
"""

import numpy as np

from ...validation import float_array, real


def actuation_forces(reduced, result, name):
    """Generalized actuation forces Q_a = -A^T lambda_s of a prescribed constraint (Shabana (2023), eq. 11).

    Parameters
    ----------
    reduced : ReducedSystem
        The system of the inverse run, with the constraint ``name`` kept with
        multipliers (``System.prescribe(..., eliminate=False)`` or another
        linear constraint with ``eliminate=False``).
    result : DynamicsResult
        Its integration, storing every step (``integrate(..., store_every=1)``).
    name : str
        Name of the constraint.

    Returns
    -------
    ndarray, shape (n_stored, N)
        Q_a(t) at the stored times ``result.t`` in the full coordinates e of
        the system (N = ``reduced.system.n_coordinates``); nonzero only in
        the columns of the constraint's A. Rows of the constraint that the
        elimination dropped (trivial or duplicated, ``reduced.report``) carry
        no multiplier: their share of the force is in the reaction of the
        constraint that made them so.

    Raises
    ------
    ValueError
        For a name that is not a linear constraint of the system (the message
        lists those kept with multipliers), for an eliminated constraint (its
        reaction is not in the multipliers: keep it with ``eliminate=False``),
        and for a result that is not of ``reduced`` or does not store every
        step: the forward run reproduces the inverse one only if its load at
        every step time t_{n+1} is the actuation force there.
    """
    system = reduced.system
    linear = {c.name: c for c in system.linear}
    kept = [c.name for c in system.linear if not c.eliminate]
    if name not in linear:
        other = " (a nonlinear constraint: only linear ones, with C_e = A, are supported)" if any(
            c.name == name for c in system.nonlinear) else ""
        raise ValueError(f"name: expected the name of a linear constraint kept with multipliers, "
                         f"one of {kept}, got {name!r}{other}")
    constraint = linear[name]
    if constraint.eliminate:
        raise ValueError(f"name: expected a constraint kept with multipliers, got {name!r}, which "
                         "was eliminated before the run (e = T q + g(t)), so the result holds no "
                         "multipliers of it; add it with eliminate=False (kept ones: "
                         f"{kept})")
    shapes = (np.shape(result.q)[1:], np.shape(result.multipliers)[1:])
    if shapes != ((reduced.n_coordinates,), (reduced.n_constraints,)):
        raise ValueError(f"result: expected a run of this system with {reduced.n_coordinates} "
                         f"coordinates and {reduced.n_constraints} multipliers, got shapes "
                         f"{shapes[0]} and {shapes[1]}")
    if len(result.t) != result.n_steps + 1:
        raise ValueError(f"result: expected every step stored (integrate with store_every=1), "
                         f"got {len(result.t)} states of {result.n_steps} steps: the forward run "
                         "reproduces the inverse one only if its load at every step time t_{n+1} "
                         "(where generalized-alpha evaluates the loads) is the actuation force "
                         "there, and between stored states it would be interpolated")
    positions, rows = reduced.multiplier_rows(name)
    A = constraint.A.tocsr()[rows]
    return -(A.T @ result.multipliers[:, positions].T).T  # Shabana (2023), eq. 11: Q_a = -C_se^T lambda_s


class TabulatedLoad:
    """A generalized force given at times t_k: f(t) for ``System.add_load``.

    At a tabulated time it returns exactly the tabulated value, in between
    it is linear in t, and outside [t_0, t_last] it raises ValueError.
    Tabulated at every step of an inverse run (:func:`actuation_forces`),
    a forward run on the same step grid sees exactly these values, since
    generalized-alpha evaluates the loads at the step times t_{n+1}; on
    another grid the forward run solves other discrete equations (with the
    load interpolated between the tabulated times) and the round trip holds
    only to the time discretization error. The exactness rests on the loads
    being evaluated at t_{n+1} alone; a scheme that averages them over the
    step (the trapezoidal loads of the energy-conserving scheme) lacks it.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing, finite times, n >= 2.
    values : array_like, shape (n, N)
        The generalized force at each time (copied).
    """

    def __init__(self, times, values):
        times, values = float_array("times", times), float_array("values", values)
        if times.ndim != 1 or times.size < 2 or not np.all(np.isfinite(times)):
            raise ValueError(f"times: expected a 1D array of at least 2 finite times, got shape "
                             f"{times.shape}")
        if not np.all(np.diff(times) > 0):
            raise ValueError("times: expected strictly increasing times, got a step of "
                             f"{np.diff(times).min():.3g}")
        if values.ndim != 2 or values.shape[0] != times.size or not np.all(np.isfinite(values)):
            raise ValueError(f"values: expected a finite array of shape ({times.size}, N), got "
                             f"shape {values.shape}")
        self.times, self.values = times, values
        for array in (self.times, self.values):
            array.flags.writeable = False

    def __call__(self, t):
        t = real("t", t)
        first, last = float(self.times[0]), float(self.times[-1])
        if not first <= t <= last:
            raise ValueError(f"t: expected a time in the tabulated range [{first!r}, {last!r}], "
                             f"got {t!r}")
        k = int(np.searchsorted(self.times, t, side="right")) - 1  # times[k] <= t
        if self.times[k] == t:
            return self.values[k].copy()
        weight = (t - self.times[k]) / (self.times[k + 1] - self.times[k])
        return (1 - weight) * self.values[k] + weight * self.values[k + 1]
