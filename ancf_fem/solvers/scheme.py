"""Parameters of the generalized-alpha family and its scaled Newton matrix.

Chung and Hulbert (1993) from the spectral radius rho_inf; HHT-alpha and
Newmark are special cases. The scaling of the iteration matrix follows
Bottasso, Bauchau and Cardona (2007), see :mod:`ancf_fem.solvers.generalized_alpha`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..validation import number_in, positive, real


@dataclass(frozen=True)
class Scheme:
    """Parameters of the generalized-alpha family (see the module docstring).

    A direct construction checks only that the step is well defined
    (``alpha_m, alpha_f < 1``, ``beta, gamma > 0``); the classmethods give the
    second-order, unconditionally stable members.
    """

    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float

    name = "generalized-alpha"
    #: problem methods beyond the DynamicProblem protocol that the scheme needs
    requires = ()

    def __post_init__(self):
        for name in ("alpha_m", "alpha_f"):
            value = real(name, getattr(self, name))
            if not (np.isfinite(value) and value < 1):
                raise ValueError(f"{name}: expected a finite number < 1, got {value!r}")
            object.__setattr__(self, name, value)
        object.__setattr__(self, "beta", positive("beta", self.beta))
        object.__setattr__(self, "gamma", positive("gamma", self.gamma))

    @classmethod
    def generalized_alpha(cls, rho_inf: float = 0.8) -> Scheme:
        """Chung-Hulbert parameters for the spectral radius ``rho_inf`` in [0, 1] at h omega -> inf.

        a_m = (2 rho - 1)/(rho + 1), a_f = rho/(rho + 1), gamma = 1/2 - a_m + a_f,
        beta = (gamma + 1/2)^2 / 4. ``rho_inf = 1`` is the trapezoidal rule
        (no numerical damping), ``rho_inf = 0`` annihilates the highest
        frequencies in one step.

        With constraints keep ``rho_inf < 1``: the multiplier errors of the
        index-3 scheme are damped by a double root of modulus rho_inf per step;
        at ``rho_inf = 1`` the root is -1 and the error grows linearly with the
        step count (a weak instability of the trapezoidal rule on index-3
        systems), which in a nonlinear problem can destroy the motion.
        """
        rho = number_in("rho_inf", rho_inf, 0.0, 1.0, closed_low=True)
        alpha_m, alpha_f = (2 * rho - 1) / (rho + 1), rho / (rho + 1)
        gamma = 0.5 - alpha_m + alpha_f
        return cls(alpha_m, alpha_f, (gamma + 0.5) ** 2 / 4, gamma)

    @classmethod
    def hht(cls, alpha: float) -> Scheme:
        """HHT-alpha: a_m = 0, a_f = alpha in [0, 1/3], gamma = 1/2 + alpha, beta = (1 + alpha)^2/4.

        Spectral radius (1 - alpha)/(1 + alpha) at h omega -> inf. In this form
        the equations hold at t_{n+1} (Arnold and Bruls); for linear systems it
        is the classical HHT method, which weights the forces at t_n and t_{n+1}.
        """
        alpha = number_in("alpha", alpha, 0.0, 1.0 / 3.0, closed_low=True)
        return cls(0.0, alpha, (1 + alpha) ** 2 / 4, 0.5 + alpha)

    @classmethod
    def newmark(cls, beta: float = 0.25, gamma: float = 0.5) -> Scheme:
        """Newmark (a_m = a_f = 0), unconditionally stable: gamma >= 1/2 and beta >= gamma / 2.

        The default is the average acceleration (trapezoidal) rule, equal to
        ``generalized_alpha(1.0)`` (see its caveat for constraints); gamma > 1/2
        damps but is only first-order accurate.
        """
        gamma = number_in("gamma", gamma, 0.5, np.inf, closed_low=True)
        beta = number_in("beta", beta, gamma / 2, np.inf, closed_low=True)
        return cls(0.0, 0.0, beta, gamma)


def iteration_matrix(scheme: Scheme, h: float, M, K, D, C_q, H=None,
                     saddle: SaddleMatrix | None = None) -> sp.csc_matrix:
    """Scaled Newton matrix of a step: [[M' + gamma h D + beta h^2 (K + H), C_q^T], [C_q, 0]].

    ``M' = M (1 - a_m)/(1 - a_f)``; ``H = d(C_q^T lambda)/dq`` (None: zero,
    or already in ``K``); ``D`` may be None (zero). It is the matrix
    [[M b' + D g' + K + H, C_q^T], [C_q, 0]] of the unknowns (q, lambda) with
    the dynamic rows multiplied by beta h^2 and the unknowns (q, beta h^2 lambda),
    so that its condition number stays bounded as h -> 0 (Bottasso et al. 2007).
    Without constraints it is the upper-left block. ``saddle`` keeps the
    pattern between calls (default: a new :class:`SaddleMatrix`).
    """
    stiffness = scheme.beta * h * h
    terms = [((1 - scheme.alpha_m) / (1 - scheme.alpha_f), M), (stiffness, K)]
    terms += [(stiffness, H)] if H is not None else []
    terms += [(scheme.gamma * h, D)] if D is not None else []
    return (saddle or SaddleMatrix())(terms, C_q)


def saddle_matrix(S, C_q, C_force=None) -> sp.csc_matrix:
    """[[S, C_force^T], [C_q, 0]] (S alone without constraints), see :class:`SaddleMatrix`."""
    return SaddleMatrix()([(1.0, S)], C_q, C_force)


class SaddleMatrix:
    """[[sum_k c_k S_k, C_force^T], [C_q, 0]] as a CSC matrix of a fixed pattern.

    ``C_force`` (the Jacobian whose transpose carries the multiplier forces)
    defaults to ``C_q``, which gives the symmetric saddle point matrix;
    without constraints (``C_q`` with no rows) the matrix is the sum alone.
    The pattern is the union of the blocks' stored entries (explicit zeros
    included); it is computed once, with the position of every stored value
    of every block in it, and again whenever a block arrives with another
    pattern. A call then only sums the scaled values into their positions.
    """

    def __init__(self):
        self._patterns = None  # (shape, indptr, indices) of every block, for the positions

    def __call__(self, terms, C_q, C_force=None) -> sp.csc_matrix:
        blocks = [sp.csr_matrix(S) for _, S in terms]
        coefficients = [float(c) for c, _ in terms]
        n, m = blocks[0].shape[0], C_q.shape[0]
        if m:  # C_force^T in the upper right, C_q in the lower left
            blocks += [sp.csr_matrix(C_q if C_force is None else C_force), sp.csr_matrix(C_q)]
            coefficients += [1.0, 1.0]
        if not self._same_patterns(blocks):
            self._build(blocks, n, m)
        data = np.bincount(self._positions, minlength=self._indices.size, weights=np.concatenate(
            [c * B.data for c, B in zip(coefficients, blocks)]))
        return sp.csc_matrix((data, self._indices, self._indptr), shape=(n + m, n + m))

    def _same_patterns(self, blocks) -> bool:
        return self._patterns is not None and len(blocks) == len(self._patterns) and all(
            B.shape == shape and np.array_equal(B.indptr, indptr)
            and np.array_equal(B.indices, indices)
            for B, (shape, indptr, indices) in zip(blocks, self._patterns))

    def _build(self, blocks, n, m):
        """The output pattern and the position in it of each stored value of ``blocks``."""
        size = n + m
        rows, cols = [], []
        for k, B in enumerate(blocks):
            i = np.repeat(np.arange(B.shape[0]), np.diff(B.indptr))
            j = B.indices
            if m and k == len(blocks) - 2:  # C_force (m, n) transposed into rows 0..n, cols n..
                i, j = j, n + i
            elif m and k == len(blocks) - 1:  # C_q into rows n..
                i = n + i
            rows.append(i)
            cols.append(j)
        keys = np.concatenate(cols).astype(np.int64) * size + np.concatenate(rows)  # column-major
        keys, self._positions = np.unique(keys, return_inverse=True)
        self._indices = (keys % size).astype(np.int32)
        self._indptr = np.searchsorted(keys // size, np.arange(size + 1)).astype(np.int32)
        self._patterns = [(B.shape, B.indptr.copy(), B.indices.copy()) for B in blocks]
