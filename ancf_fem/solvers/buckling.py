"""Linear buckling about the start of the fundamental path: critical load factors and modes.

A model under the dead load lam f_ext (the static problem of
:func:`~ancf_fem.solvers.static.solve_static`: a body with its free
coordinates, or a system's independent coordinates) follows, for small lam,
the fundamental path x(lam) = x0 + lam dx with K0 dx = f_ext (K0 the tangent
at the start x0 on the free coordinates, x0 stress free). Along it the
tangent is K(lam) = K0 + lam K1 + O(lam^2), K1 = dK/dlam the load derivative
(the initial-stress stiffness of the prestress of dx, and the change of the
material stiffness with the state); the path loses stability where K(lam)
becomes singular, which to first order is the generalized eigenproblem

    K0 phi = -lam K1 phi,

solved as K1 phi = -(1 / lam) K0 phi with K0 symmetric positive definite
(the start is stable): the critical load factors are the positive lam, the
lowest first (Bathe, Finite Element Procedures, 2nd ed. 2014, sec. 6.8.2).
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

from ..validation import positive, positive_int

#: h max |h dx| = STEP_FRACTION max(|x0|, 1): the central difference's step along the path.
STEP_FRACTION = 1e-3


@dataclass(frozen=True)
class BucklingResult:
    """``load_factors`` (n_modes,) the critical lam (lowest first), ``modes`` (n, n_modes) in
    the problem's coordinates (zero on the fixed ones, unit maximum), ``path`` (n,) the
    derivative dx / dlam of the fundamental path, ``seconds``."""

    load_factors: np.ndarray
    modes: np.ndarray
    path: np.ndarray
    seconds: float


def linear_buckling(model, n_modes=1, e_start=None, free=None, f_ext=None, t=None,
                    step_fraction=STEP_FRACTION):
    """The ``n_modes`` lowest critical load factors of ``model`` under ``f_ext`` (module docstring).

    ``model`` and the keywords as for :func:`~ancf_fem.solvers.static.solve_static`
    (a body with ``free`` and ``f_ext``; a system with its loads at ``t``).
    Raises ValueError when the start is not stable (K0 not positive
    definite on the free coordinates) or when fewer than ``n_modes``
    positive load factors exist (the load does not destabilize the model).
    """
    start = time.perf_counter()
    problem = model.static_problem(e_start, free, f_ext, None, t)
    n_modes = positive_int("n_modes", n_modes)
    step_fraction = positive("step_fraction", step_fraction)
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

    K0 = tangent(x0)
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
    return BucklingResult(1.0 / nu[chosen], modes, dx, time.perf_counter() - start)
