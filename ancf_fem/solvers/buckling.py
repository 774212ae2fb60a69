"""Linear buckling about a state of the fundamental path: critical load factors and modes.

A model under the dead load lam f_ext (the static problem of
:func:`~ancf_fem.solvers.static.solve_static`: a body with its free
coordinates, or a system's independent coordinates) in equilibrium at the
state x0 and the load factor lam0 (the stress-free start and 0 by default, or
a static solution) follows the path x(lam0 + d) = x0 + d dx + O(d^2) with
K0 dx = f_ext (K0 the tangent at x0 on the free coordinates). Along it the
tangent is K0 + d K1 + O(d^2), K1 = dK/dlam the load derivative (the
initial-stress stiffness of the added prestress, and the change of the
material stiffness with the state); the path loses stability where it
becomes singular, which to first order is the generalized eigenproblem

    K0 phi = -d K1 phi,

solved as K1 phi = -(1 / d) K0 phi with K0 symmetric positive definite
(the state is stable): the critical load factors are lam0 + d for the
positive d, the lowest first (Bathe, Finite Element Procedures, 2nd ed.
2014, sec. 6.8.2). About states closer to the critical load the first-order
estimate approaches the nonlinear path's (tests/test_buckling.py).
K1 is the central difference (K(x0 + h dx) - K(x0 - h dx)) / 2h: for the
St. Venant-Kirchhoff laws the tangent is quadratic in the coordinates, so
this is K1 exactly for any h (round-off aside); for other laws its error is
O(h^2). The step h makes h dx a thousandth of the coordinates' scale.
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh
from scipy.sparse.linalg import splu

from ..validation import positive, positive_int, real

#: h max |h dx| = STEP_FRACTION max(|x0|, 1): the central difference's step along the path.
STEP_FRACTION = 1e-3


@dataclass(frozen=True)
class BucklingResult:
    """``load_factors`` (n_modes,) the critical lam (lowest first), ``modes`` (n, n_modes) in
    the problem's coordinates (zero on the fixed ones, unit maximum), ``path`` (n,) the
    derivative dx / dlam of the path at the state, ``seconds``."""

    load_factors: np.ndarray
    modes: np.ndarray
    path: np.ndarray
    seconds: float


def linear_buckling(model, n_modes=1, e_start=None, free=None, f_ext=None, t=None,
                    load_factor=0.0, step_fraction=STEP_FRACTION, equilibrium_tol=1e-6):
    """The ``n_modes`` lowest critical load factors of ``model`` under ``f_ext`` (module docstring).

    ``model`` and the keywords as for :func:`~ancf_fem.solvers.static.solve_static`
    (a body with ``free`` and ``f_ext``; a system with its loads at ``t``);
    ``e_start`` the state to linearize about, in equilibrium at
    ``load_factor`` (f_int = load_factor f_ext on the free coordinates to
    ``equilibrium_tol`` of max |f_ext|; the stress-free start at 0 by
    default). Raises ValueError when the state is not an equilibrium or not
    stable (K0 not positive definite on the free coordinates), or when fewer
    than ``n_modes`` positive load factors exist (the load does not
    destabilize the model).
    """
    start = time.perf_counter()
    problem = model.static_problem(e_start, free, f_ext, None, t)
    n_modes = positive_int("n_modes", n_modes)
    step_fraction = positive("step_fraction", step_fraction)
    load_factor = real("load_factor", load_factor)
    equilibrium_tol = positive("equilibrium_tol", equilibrium_tol)
    x0, free = np.asarray(problem.start, dtype=float), np.asarray(problem.free)
    if n_modes >= free.size:
        raise ValueError(f"n_modes: expected an integer < {free.size} (the free coordinates), got "
                         f"{n_modes}")
    f = np.asarray(problem.f_ext, dtype=float)[free]
    if not np.any(f):
        raise ValueError("f_ext: expected a load on the free coordinates (the reference load of "
                         "the load factors), got none")

    def tangent(x):
        return sp.csr_matrix(problem.assemble(x)[1])[free][:, free]

    f_int, K0 = problem.assemble(x0)
    K0 = sp.csr_matrix(K0)[free][:, free]
    unbalanced = np.abs(np.asarray(f_int, dtype=float)[free] - load_factor * f).max()
    if not unbalanced <= equilibrium_tol * np.abs(f).max():  # NaN-safe
        raise ValueError(f"e_start: expected an equilibrium at load_factor {load_factor:g} "
                         f"(f_int = load_factor f_ext on the free coordinates), got max "
                         f"|f_int - load_factor f_ext| = {unbalanced:.3g}, "
                         f"{unbalanced / np.abs(f).max():.3g} of max |f_ext| > equilibrium_tol "
                         f"{equilibrium_tol:g}")
    try:
        dx_free = splu(sp.csc_matrix(K0)).solve(f)
    except RuntimeError as error:
        raise ValueError(f"model: expected a stable start (a nonsingular tangent on the free "
                         f"coordinates), got a singular one ({error})") from None
    dx = np.zeros_like(x0)
    dx[free] = dx_free
    h = step_fraction * max(np.abs(x0).max(), 1.0) / np.abs(dx_free).max()
    K1 = (tangent(x0 + h * dx) - tangent(x0 - h * dx)) / (2 * h)
    A, B = K0.toarray(), K1.toarray()
    A, B = 0.5 * (A + A.T), 0.5 * (B + B.T)
    try:  # -K1 phi = nu K0 phi, nu = 1 / lam: the largest nu are the lowest positive lam
        nu, phi = eigh(-B, A)
    except np.linalg.LinAlgError:
        raise ValueError("model: expected a stable start (the tangent on the free coordinates "
                         "positive definite), it is not") from None
    positive_nu = np.flatnonzero(nu > 0)[::-1]
    if positive_nu.size < n_modes:
        raise ValueError(f"n_modes: the load has {positive_nu.size} positive critical load "
                         f"factors on these coordinates, asked for {n_modes}")
    chosen = positive_nu[:n_modes]
    modes = np.zeros((x0.size, n_modes))
    modes[free] = phi[:, chosen] / np.abs(phi[:, chosen]).max(axis=0)
    return BucklingResult(load_factor + 1.0 / nu[chosen], modes, dx, time.perf_counter() - start)
