"""Compiled pointwise stress-strain laws: S and dS/dE in Voigt form, and the energy density.

The numpy definitions are :mod:`ancf_fem.forms.materials`; each function here
is tested against them (tests/test_kernels_laws.py). A law is an integer
``kind`` and a parameter vector ``params``:

- :data:`LINEAR`: S = D E, ``params`` the Voigt matrix D (n x n, n = 6 in 3D,
  3 in the plane) flattened row by row (St. Venant-Kirchhoff, the ECM parts,
  the nodal transverse block, the torsion correction);
- :data:`NEO_HOOKEAN`: the compressible Neo-Hookean law in 3D, ``params`` =
  (lambda, mu);
- :data:`NEO_HOOKEAN_PLANE_STRESS`: the same with S33 = 0 (C33 = c solved by
  Newton per point), ``params`` = (lambda, mu).

Strains enter as tensors E (d, d); stresses and moduli leave in the Voigt
order of :mod:`ancf_fem.forms.strain` with engineering shear strains, so that
dS_v = sum_w D_vw dE_w with dE_w = 2 dE_pr for a shear pair w = (p, r).
"""

import math

import numpy as np
from numba import njit

from .dense import determinant, invert

LINEAR = 0
NEO_HOOKEAN = 1
NEO_HOOKEAN_PLANE_STRESS = 2
#: Machine epsilon of float64 (the plane-stress Newton stops at a few of it).
EPS = float(np.finfo(np.float64).eps)


@njit(cache=True)
def voigt_pair(dim, v):
    """The index pair (p, r) of Voigt row v: (11, 22, 33, 23, 13, 12) in 3D, (11, 22, 12) in 2D."""
    if dim == 2:
        if v == 2:
            return 0, 1
        return v, v
    if v < 3:
        return v, v
    if v == 3:
        return 1, 2
    if v == 4:
        return 0, 2
    return 0, 1


@njit(cache=True)
def _out_of_plane_stretch(lam, mu, det):
    """C33 = c of plane stress: mu (c - 1) + lambda (ln det C_2 + ln c) / 2 = 0 (Newton, g' >= mu)."""
    c = 1.0
    for _ in range(50):
        step = (mu * (c - 1) + 0.5 * lam * (math.log(det) + math.log(c))) / (mu + 0.5 * lam / c)
        c = max(c - step, 0.5 * c)
        if abs(step) <= 4 * EPS * c:
            break
    return c


@njit(cache=True)
def _neo_hookean_state(kind, params, E, C_inv):
    """(det C_2 or det C, ln J, tr C, c) of the 3D C of E; C^-1 of the in-plane C into C_inv.

    Returns det <= 0 (and nothing else meaningful) for an inverted or collapsed material.
    """
    dim = E.shape[0]
    C = 2 * E + np.eye(dim)
    det = determinant(C)
    if det > 0:
        invert(C, C_inv)
    trace = 0.0
    for k in range(dim):
        trace += C[k, k]
    if not det > 0:
        return det, 0.0, trace, 1.0
    if kind == NEO_HOOKEAN:
        return det, 0.5 * math.log(det), trace, 1.0
    c = _out_of_plane_stretch(params[0], params[1], det)
    return det, 0.5 * (math.log(det) + math.log(c)), trace + c, c


@njit(cache=True)
def stress_and_moduli(kind, params, E, S, D, moduli, strain):
    """S (n,) and, if ``moduli``, D = dS/dE (n, n) of the mechanical strain E (d, d).

    ``strain`` (n,) receives the engineering Voigt strains of E (linear law;
    scratch otherwise). Returns False for a strain outside the law's domain
    (det(I + 2 E) <= 0).
    """
    dim = E.shape[0]
    n = S.shape[0]
    if kind == LINEAR:  # S = D strain with the engineering Voigt strains
        for w in range(n):
            p, r = voigt_pair(dim, w)
            strain[w] = E[p, r] * (1.0 if p == r else 2.0)
        for v in range(n):
            total = 0.0
            for w in range(n):
                total += params[v * n + w] * strain[w]
            S[v] = total
        if moduli:
            for v in range(n):
                for w in range(n):
                    D[v, w] = params[v * n + w]
        return True
    lam, mu = params[0], params[1]
    C_inv = np.empty((dim, dim))
    det, ln_J, _, c = _neo_hookean_state(kind, params, E, C_inv)
    if not det > 0:
        return False
    for v in range(n):
        p, r = voigt_pair(dim, v)
        S[v] = mu * ((1.0 if p == r else 0.0) - C_inv[p, r]) + lam * ln_J * C_inv[p, r]
    if moduli:
        a = lam if kind == NEO_HOOKEAN else lam - lam * lam / (2 * c * mu + lam)
        for v in range(n):
            p, q = voigt_pair(dim, v)
            for w in range(n):
                r, s = voigt_pair(dim, w)
                D[v, w] = (a * C_inv[p, q] * C_inv[r, s] + (mu - lam * ln_J)
                           * (C_inv[p, r] * C_inv[q, s] + C_inv[p, s] * C_inv[q, r]))
    return True


@njit(cache=True)
def energy_density(kind, params, E):
    """W(E): E : D : E / 2 for a linear law, mu/2 (tr C - 3) - mu ln J + lambda/2 (ln J)^2 otherwise.

    NaN for a strain outside the law's domain.
    """
    dim = E.shape[0]
    if kind == LINEAR:  # S . strain / 2 with the engineering strains stress_and_moduli forms
        n = 3 if dim == 2 else 6
        S, strain = np.empty(n), np.empty(n)
        stress_and_moduli(kind, params, E, S, np.empty((0, 0)), False, strain)
        return 0.5 * np.dot(S, strain)
    lam, mu = params[0], params[1]
    det, ln_J, trace, _ = _neo_hookean_state(kind, params, E, np.empty((dim, dim)))
    if not det > 0:
        return np.nan
    return 0.5 * mu * (trace - 3) - mu * ln_J + 0.5 * lam * ln_J * ln_J
