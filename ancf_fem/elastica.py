"""Reference solutions for a cantilever under a dead transverse tip load.

The rod is clamped at s = 0 along +x and loaded at its tip by a force P in
the -y direction that stays vertical (dead load). Lengths are normalized by
the rod length L, s in [0, 1] is the normalized reference arc length, theta
the downward (clockwise) rotation of the cross-section and k = P L^2/(E I).

Equilibrium of the part [s, 1] gives a constant internal force (0, -P) and
the bending moment EI theta'(s)/L = P (x_tip - x(s)) L, hence (' = d/ds)

    theta'' = -k (1 + eps) cos(theta),   theta(0) = 0,  theta'(1) = 0,
    x' = (1 + eps) cos(theta),           y' = -(1 + eps) sin(theta),

with the axial strain eps = |r'| - 1 (stretch of the centre line minus one)
and the axial force N = EA eps equal to the tangential component
P sin(theta) of the internal force:

    eps = (k / a) sin(theta),   a = EA L^2 / (E I)   (the axial stiffness).

The inextensible Euler elastica is the limit a -> inf, eps = 0. Shear is
neglected (shear-rigid rod) and the bending moment is EI dtheta/ds with s the
reference arc length.
"""

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

_RTOL = 1e-12
_ATOL = 1e-12


@dataclass(frozen=True, eq=False)
class ElasticaSolution:
    """Solution of the tip-loaded cantilever, lengths normalized by L.

    k: load parameter P L^2/(E I).
    axial_stiffness: EA L^2/(E I) of the extensible rod, None if inextensible.
    tip_shortening: u/L = 1 - x(1), horizontal tip displacement towards the
        clamp (positive = shortening; negative if axial stretch dominates).
    tip_deflection: v/L = -y(1), vertical tip displacement (positive down).
    tip_rotation: theta(1) in rad (positive = rotated downward).
    s, x, y, theta: the shape at n_points equally spaced reference arc
        lengths s in [0, 1]; (x, y) = r/L is the deformed centre line (y < 0
        below the undeformed axis), theta the section rotation. Read-only
        arrays.
    """

    k: float
    axial_stiffness: float | None
    tip_shortening: float
    tip_deflection: float
    tip_rotation: float
    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray


def _positive_finite(name, value):
    ok = (isinstance(value, numbers.Real) and not isinstance(value, bool)
          and math.isfinite(value) and value > 0)
    if not ok:
        raise ValueError(f"{name}: expected a finite positive number, "
                         f"got {value!r}")
    return float(value)


def _rhs(k, strain_per_sin):
    """Right-hand side of d/ds (theta, theta', x, y)."""

    def rhs(s, q):
        theta, dtheta = q[0], q[1]
        stretch = 1.0 + strain_per_sin * math.sin(theta)  # 1 + eps
        return [dtheta,
                -k * stretch * math.cos(theta),
                stretch * math.cos(theta),
                -stretch * math.sin(theta)]

    return rhs


def _integrate(rhs, root_curvature, events=None, dense_output=False):
    sol = solve_ivp(rhs, (0.0, 1.0), [0.0, root_curvature, 0.0, 0.0],
                    method="DOP853", rtol=_RTOL, atol=_ATOL, events=events,
                    dense_output=dense_output)
    if sol.status == -1:
        raise RuntimeError("elastica: ODE integration failed "
                           f"({sol.message})")
    return sol


def _turning_point(s, q):
    return q[1]  # theta'(s); the first zero ends the physical branch


_turning_point.terminal = True
_turning_point.direction = -1


def elastica_tip_load(k, axial_stiffness=None, n_points=201):
    """Cantilever under a dead transverse tip load (see the module docstring).

    k: P L^2/(E I), finite and positive.
    axial_stiffness: a = EA L^2/(E I) (finite, positive) for the extensible
        rod with axial strain eps = |r'| - 1 and N = EA eps; None (default)
        for the inextensible elastica.
    n_points: number (int >= 2) of shape samples, equally spaced in s.

    Shooting on the root curvature c = theta'(0) = k x(1). On the physical
    branch theta increases monotonically up to the tip, where theta' first
    vanishes. Integrating up to s_end = min(1, first zero of theta'), the
    residual R(c) = theta'(s_end) + s_end - 1 is continuous, negative while
    theta' vanishes before the tip and positive when it is still positive
    there, and zero only on the physical branch; unlike theta'(1) alone it
    has no roots on looped (higher-mode) shapes, which exist for k >~ 14.
    It is bracketed by c = 0 (R = -1) and c = k (1 + k/(2a)), where
    theta'(s) >= c - k s max((1 + eps) cos(theta)) > 0 for s < 1, and solved
    with brentq. The ODE is integrated with DOP853 at rtol = atol = 1e-12;
    tip values agree with the elliptic-integral solution to about 1e-13 for
    k <= 50 and 1e-10 at k = 200. The root is accepted only if
    |theta'(1)| <= 1e-9 max(1, sqrt(k_eff)), k_eff = k (1 + k/a); beyond
    k_eff ~ 200 the exponential sensitivity of theta'(1) to theta'(0)
    makes that fail (RuntimeError).

    Returns an ElasticaSolution; raises ValueError on bad input and
    RuntimeError if the integration or the root search fails.
    """
    k = _positive_finite("k", k)
    if axial_stiffness is not None:
        axial_stiffness = _positive_finite("axial_stiffness", axial_stiffness)
    if (not isinstance(n_points, numbers.Integral)
            or isinstance(n_points, bool) or n_points < 2):
        raise ValueError(f"n_points: expected an int >= 2, got {n_points!r}")
    n_points = int(n_points)

    strain_per_sin = 0.0 if axial_stiffness is None else k / axial_stiffness
    rhs = _rhs(k, strain_per_sin)

    def residual(c):
        sol = _integrate(rhs, c, events=_turning_point)
        return sol.y[1, -1] + sol.t[-1] - 1.0

    c_high = k * (1.0 + 0.5 * strain_per_sin)
    c, info = brentq(residual, 0.0, c_high, xtol=1e-15, full_output=True,
                     disp=False)
    if not info.converged:
        raise RuntimeError("elastica: root search for theta'(0) did not "
                           f"converge ({info.flag}), k = {k!r}")

    sol = _integrate(rhs, c, dense_output=True)
    # Near the separatrix (theta_tip -> pi/2) psi = pi/2 - theta obeys
    # psi'' ~ k_eff psi with k_eff = k (1 + k/a): theta'(1) grows like
    # exp(sqrt(k_eff)) |dc|, so the double-precision root leaves a residual,
    # and the tip rotation error is about |theta'(1)| / max(1, sqrt(k_eff)).
    k_eff = k * (1.0 + strain_per_sin)
    tip_curvature = float(sol.y[1, -1])
    if abs(tip_curvature) > 1e-9 * max(1.0, math.sqrt(k_eff)):
        raise RuntimeError("elastica: shooting did not converge for k = "
                           f"{k!r}, axial_stiffness = {axial_stiffness!r}: "
                           f"theta'(1) = {tip_curvature!r} (forward shooting "
                           f"is ill-conditioned for k (1 + k/a) >~ 200)")

    s = np.linspace(0.0, 1.0, n_points)
    theta, _, x, y = sol.sol(s)
    for arr in (s, x, y, theta):
        arr.flags.writeable = False
    return ElasticaSolution(k=k, axial_stiffness=axial_stiffness,
                            tip_shortening=float(1.0 - x[-1]),
                            tip_deflection=float(-y[-1]),
                            tip_rotation=float(theta[-1]),
                            s=s, x=x, y=y, theta=theta)
