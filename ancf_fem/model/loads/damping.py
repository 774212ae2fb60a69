"""Kelvin-Voigt damping of a body: S_d = alpha D dE/dt on each elastic term (:mod:`ancf_fem.forms.damping`).

Each elastic term of a continuum body (a linear law S = D E on its own rule)
gets the damping stress S_d = alpha D dE/dt with dE/dt = sym(F^T dF/dt) (the
viscous part of S = D (E + alpha dE/dt) of the Project Chrono ANCF
elements); a planar cable damps the rates of its axial strain and
curvature. A rigid velocity field gives dE/dt = 0, so no rigid motion is
damped, at any deformed state. The force and its position and velocity
Jacobians come from the compiled kernels through the body's assembler
(:meth:`~ancf_fem.model.assembly.continuum.ContinuumAssembler.damping_forces`,
:meth:`~ancf_fem.model.assembly.cable.CableAssembler.damping_forces`), with
the fixed CSR pattern of the body's elastic tangent; the stock assembly of
the forms (:func:`assemble_damping_forms`) is their reference.
"""

import numpy as np
from skfem import asm

from ... import forms
from ...forms.damping import damping_coefficient
from ...forms.strain import voigt_pairs
from ...validation import float_array
from ..bodies.cable import Cable
from ..assembly.continuum import ContinuumAssembler


class KelvinVoigt:
    """Kelvin-Voigt damping S_d = alpha D dE/dt of each elastic term of ``body`` (module docstring).

    Parameters
    ----------
    body
        A continuum body whose elastic terms all have linear laws: :class:`~ancf_fem.model.bodies.beam.Beam`
        (3243, 3333), :class:`~ancf_fem.model.bodies.planar_beam.PlanarBeam` (2232, 2 x 2 F) or
        :class:`~ancf_fem.model.bodies.solid.SolidBody`. Each of its (law, rule) terms, e.g. the full
        and centre parts of the locking-relieved split and the nodal transverse term, is damped
        with its own D on its own rule. Or a planar :class:`~ancf_fem.model.bodies.cable.Cable`.
    alpha
        Damping coefficient (retardation time) in seconds, finite and >= 0. At the
        stress-free reference C = alpha K(e0), stiffness-proportional (Rayleigh) damping: a
        small-amplitude mode of circular frequency omega has the damping ratio alpha omega / 2.

    Add it to a system with :meth:`~ancf_fem.model.system.system.System.add_damping`; the reduced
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
            return
        assembler = getattr(body, "assembler", None)
        if not isinstance(assembler, ContinuumAssembler):
            raise TypeError(f"body: expected a continuum body with elastic terms (Beam, "
                            f"PlanarBeam, SolidBody) or a planar Cable, got "
                            f"{type(body).__name__}")
        n_voigt = len(voigt_pairs(assembler.dim))
        for k, term in enumerate(assembler.terms):
            if not term.law.linear:
                raise ValueError(f"body: Kelvin-Voigt damping alpha D dE/dt needs the constant "
                                 f"{n_voigt} x {n_voigt} Voigt matrix D of a linear law on every "
                                 f"elastic term, got a {type(term.law).__name__} law on term {k}")
        self._assembler = assembler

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

    def force(self, e, edot):
        """Damping force f_d(e, e') (the residual term: M e'' + f_int + f_d = f_ext)."""
        return self._assembler.damping_force(self._coordinates(e, "e"),
                                             self._coordinates(edot, "edot"), self.alpha)

    def forces(self, e, edot):
        """(f_d, K_d = d f_d / d e, C = d f_d / d e'), CSR with the body's fixed pattern."""
        return self._assembler.damping_forces(self._coordinates(e, "e"),
                                              self._coordinates(edot, "edot"), self.alpha)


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
