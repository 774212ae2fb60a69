"""Kelvin-Voigt damping of a continuum body: the fast path of :mod:`ancf_fem.forms.damping`.

Each elastic term of the body (a linear law S = D E on its own rule) gets the
damping stress S_d = alpha D dE/dt with dE/dt = sym(F^T dF/dt) (the viscous
part of S = D (E + alpha dE/dt) of the Project Chrono ANCF elements). With
the scalar gradients g_i of the term's rule (in the local frame for local
laws), F = sum_i x_i (x) g_i and dF/dt = sum_i x'_i (x) g_i, and the Voigt
rate is dE/dt = B(F) x' with

    B(F)[v, (i, a)] = sum_pr P[v, p, r] F_ap g_ir,

P the constant selector of the Voigt pair v = (p, r) (1 at (p, r) and (r, p)),
so that sym(A)_v = sum_pr P[v, p, r] A_pr with engineering shear strains and
S[p, r] = sum_v P[v, p, r] S_v. Per element, summed over the points with the
weights dx:

    f_d = sum B(F)^T S_d,                       S_d = alpha D B(F) x',
    C   = d f_d / d x' = sum alpha B(F)^T D B(F)                         (symmetric),
    K_d = d f_d / d x  = sum alpha B(F)^T D B(dF/dt) + (g S_d g^T) (x) I_d,

the last two terms from the F inside dE/dt (sym(dF^T dF/dt) = B(dF/dt) dx)
and from F in F S_d. A rigid velocity field (dF/dt = W F, W skew) gives
dE/dt = 0, so f_d = 0 and no rigid motion is damped, at any deformed state.
The kernel reproduces the stock assembly of the forms
(:func:`assemble_damping_forms`) to round-off and returns matrices with the
fixed CSR pattern of the body's elastic tangent.
"""

import numpy as np
from skfem import asm

from .. import forms
from ..forms.damping import damping_coefficient
from ..forms.strain import voigt_pairs
from ..mapping import nodal_vectors
from ..validation import float_array
from .cable import Cable


def _selector(dim):
    """P (n_voigt, dim, dim): 1 at (p, r) and (r, p) of each Voigt pair v = (p, r)."""
    pairs = voigt_pairs(dim)
    P = np.zeros((len(pairs), dim, dim))
    for v, (p, r) in enumerate(pairs):
        P[v, p, r] = P[v, r, p] = 1.0
    return P


class KelvinVoigt:
    """Kelvin-Voigt damping S_d = alpha D dE/dt of each elastic term of ``body`` (module docstring).

    Parameters
    ----------
    body
        A body with a structured assembler of linear laws: :class:`~ancf_fem.model.beam.Beam`
        (3243, 3333), :class:`~ancf_fem.model.planar_beam.PlanarBeam` (2232, 2 x 2 F) or
        :class:`~ancf_fem.model.solid.SolidBody`. Each of its (law, rule) terms, e.g. the full
        and centre parts of the locking-relieved split and the nodal transverse term, is damped
        with its own D on its own rule.
    alpha
        Damping coefficient (retardation time) in seconds, finite and >= 0. At the
        stress-free reference C = alpha K(e0), stiffness-proportional (Rayleigh) damping: a
        small-amplitude mode of circular frequency omega has the damping ratio alpha omega / 2.

    Add it to a system with :meth:`~ancf_fem.model.system.System.add_damping`; the reduced
    system then returns its force, position Jacobian and velocity Jacobian in ``forces``.
    """

    def __init__(self, body, alpha):
        self.alpha = damping_coefficient(alpha)
        self.body = body
        if isinstance(body, Cable):
            if body.dim != 2:
                raise ValueError(
                    "body: Kelvin-Voigt damping of a 3D cable is not defined here: the rate of "
                    "its curvature vector does not vanish when a curved cable rotates rigidly "
                    "(and a cable has no section frame to measure it in), so it would damp "
                    "rigid motion; planar cables, beams and solids are supported")
            self._assembler = body.assembler
            self._cable = True
            return
        self._cable = False
        assembler = getattr(body, "assembler", None)
        terms = getattr(assembler, "terms", None)
        if terms is None or not all(hasattr(term, name) for term in terms
                                    for name in ("G", "dx", "D")):
            raise TypeError(f"body: expected a continuum body with a structured assembler of "
                            f"elastic terms (Beam, PlanarBeam, SolidBody), got "
                            f"{type(body).__name__}")
        self.dim = assembler.dim
        n_voigt = len(voigt_pairs(self.dim))
        for k, term in enumerate(terms):
            D = getattr(term, "D", None)
            if not (isinstance(D, np.ndarray) and D.shape == (n_voigt, n_voigt)):
                raise ValueError(f"body: Kelvin-Voigt damping alpha D dE/dt needs the constant "
                                 f"{n_voigt} x {n_voigt} Voigt matrix D of a linear law on every "
                                 f"elastic term, got {D!r} on term {k}")
        self._assembler, self._terms = assembler, terms
        self._P = _selector(self.dim)

    def _coordinates(self, e, name):
        """The finite body coordinates ``e`` (n_dofs,) as floats."""
        e = float_array(name, e)
        n_dofs = self._assembler.n_dofs
        if e.shape != (n_dofs,) or not np.all(np.isfinite(e)):
            raise ValueError(f"{name}: expected a finite vector of shape ({n_dofs},), got shape "
                             f"{e.shape}" + ("" if e.shape != (n_dofs,) else " with "
                                             f"{np.count_nonzero(~np.isfinite(e))} non-finite "
                                             "entries"))
        return e

    def _nodal(self, e, name):
        """Nodal vectors (t, n_scalar, d) of the finite body coordinates ``e``."""
        return nodal_vectors(self._coordinates(e, name), self._assembler.element_dofs,
                             self._assembler.n_scalar)

    def element_arrays(self, e, edot, tangents=True):
        """Element damping forces (t, n) and, if ``tangents``, K_d and C (t, n, n) (or None).

        Sums over the points are batched matrix products over the elements
        (the arrays (t, q, v, n) flattened to (t, q v, n)).
        """
        if self._cable:
            return self._assembler.damping_element_arrays(
                self._coordinates(e, "e"), self._coordinates(edot, "edot"), self.alpha, tangents)
        x, xdot = self._nodal(e, "e"), self._nodal(edot, "edot")
        n_elements, n_scalar = x.shape[:2]
        n = n_scalar * self.dim
        f = np.zeros((n_elements, n))
        K = np.zeros((n_elements, n, n)) if tangents else None
        C = np.zeros((n_elements, n, n)) if tangents else None
        blocks = None if K is None else K.reshape(n_elements, n_scalar, self.dim, n_scalar,
                                                  self.dim)
        for term in self._terms:
            G, dx = term.G, term.dx  # (t, q, d, n_scalar), (t, q, 1, 1)
            F = np.swapaxes(x, 1, 2)[:, None] @ np.swapaxes(G, 2, 3)  # (t, q, a, r)
            B = self._assembler.strain_matrix(G, F)
            E_dot = (B @ xdot.reshape(n_elements, 1, n, 1))[..., 0]  # (t, q, v)
            S = (self.alpha * dx[..., 0]) * (E_dot @ term.D.T)  # alpha D dE/dt, times dx
            B_flat = B.reshape(n_elements, -1, n)
            f += (S.reshape(n_elements, 1, -1) @ B_flat)[:, 0]
            if not tangents:
                continue
            DB = ((self.alpha * dx) * (term.D @ B)).reshape(n_elements, -1, n)
            C += np.swapaxes(B_flat, 1, 2) @ DB
            F_dot = np.swapaxes(xdot, 1, 2)[:, None] @ np.swapaxes(G, 2, 3)
            B_dot = self._assembler.strain_matrix(G, F_dot)
            K += np.swapaxes(DB, 1, 2) @ B_dot.reshape(n_elements, -1, n)
            stress = S @ self._P.reshape(len(self._P), -1)  # (t, q, d d): sum_v S_v P[v]
            SG = stress.reshape(G.shape[:2] + (self.dim, self.dim)) @ G
            geometric = np.swapaxes(G.reshape(n_elements, -1, n_scalar), 1, 2) @ SG.reshape(
                n_elements, -1, n_scalar)
            for a in range(self.dim):
                blocks[:, :, a, :, a] += geometric
        return f, K, C

    def force(self, e, edot):
        """Damping force f_d(e, e') (the residual term: M e'' + f_int + f_d = f_ext)."""
        return self._assembler.scatter.vector(self.element_arrays(e, edot, tangents=False)[0])

    def forces(self, e, edot):
        """(f_d, K_d = d f_d / d e, C = d f_d / d e'), CSR with the body's fixed pattern."""
        f, K, C = self.element_arrays(e, edot)
        scatter = self._assembler.scatter
        return scatter.vector(f), scatter.matrix(K), scatter.matrix(C)


def assemble_damping_forms(terms, alpha, e, edot):
    """(f_d, K_d, C) of ``terms`` [(law, basis, frame)] by scikit-fem's stock assembly of the forms.

    The reference path of :class:`KelvinVoigt` (``body.terms`` of a beam,
    ``[(solid.law, solid.basis, None)]`` of a solid).
    """
    f, K, C = 0.0, 0.0, 0.0
    for law, basis, frame in terms:
        keywords = {"position": basis.interpolate(e), "velocity": basis.interpolate(edot),
                    **({} if frame is None else {"frame": frame})}
        f = f + asm(forms.damping_force(law, alpha), basis, **keywords)
        K = K + asm(forms.damping_tangent(law, alpha), basis, **keywords)
        C = C + asm(forms.damping_matrix(law, alpha), basis, **keywords)
    return f, K, C
