"""The equations of a System in its independent coordinates: e = T q + g(t).

    T^T M T q'' + T^T (f_int(e) + f_d(e, e') - f_ext(e, t) + M g'') + C_q^T lambda = 0,
    C(e(q, t), t) = 0

with C_q = C_e T, e' = T q' + g'(t) and the damping force f_d of the
system's damping components (:meth:`~ancf_fem.model.system.system.System.add_damping`),
whose velocity Jacobian gives D = T^T (d f_d / d e') T. This is the
:class:`~ancf_fem.solvers.problem.DynamicProblem` that the integrators see,
and it gives the static solver its callbacks. Constraint rows that the
elimination makes trivial (0 = 0: orthonormality of a column fixed by a
joint, the constraints of a fully prescribed body) or duplicated are dropped
at t0 and reported; contradictory ones raise.
"""

import hashlib

import numpy as np
import scipy.sparse as sp
from scipy.linalg import qr

from ...validation import number_in
from ..assembly.compiled_model import compiled_model, fingerprint
from .congruence import Congruence
from .constraint_blocks import ConstraintBlocks
from .linear_constraints import RANK_TOL, LinearConstraint, eliminate
from .nonlinear_constraints import LinearRows, QuadraticConstraint
from ..output.body_result import BodyResult
from .static_problem import system_problem

#: Residual below which a constraint row counts as satisfied (relative to the coordinates).
CONSISTENCY_TOL = 1e-10


class ReducedSystem:
    """A :class:`~ancf_fem.model.system.system.System` after eliminating its linear constraints at ``t0``.

    The linear constraints with ``eliminate=True`` (supports, joints,
    prescribed motions) are solved for once, e = T q + g(t), by a QR
    factorization that names redundant and contradictory rows; the rest
    (nonlinear constraints, linear ones with ``eliminate=False``) are kept
    as rows C(e, t) = 0 with one Lagrange multiplier each. A kept row that
    the elimination makes identically satisfied or a copy of another (a
    rigid body's orthonormality under a prescribed rotation) is dropped: it
    would make the multipliers undetermined.

    Attributes: ``T`` (N, n) and ``elimination`` (the map), ``n_coordinates``
    (n independent coordinates), ``n_constraints`` (rows kept with
    multipliers), ``kept_rows`` and ``constraint_blocks`` (those rows, and
    their Jacobian and Hessian term in fixed patterns), and ``report``:

    - ``coordinates``: N, the absolute coordinates of the bodies;
    - ``independent_coordinates``: n, those left after the elimination;
    - ``multiplier_rows``: the rows kept with multipliers (``n_constraints``);
    - ``kinds``: per constraint kind the rows ``eliminated``, kept with
      ``multipliers`` and ``dropped`` (so the ``multipliers`` of all kinds add
      up to ``multiplier_rows``);
    - ``dropped_rows``: which rows were dropped, and why.
    """

    def __init__(self, system, t0=0.0):
        if not system.bodies:
            raise ValueError("system: expected at least one body, got none")
        self.system, self.t0 = system, number_in("t0", t0, -np.inf)
        self._structure = system.structure()
        e0 = system.e0
        self.elimination = eliminate([c for c in system.linear if c.eliminate],
                                     system.n_coordinates, self.t0)
        check_satisfied(system.linear, e0, self.t0)
        self.T = self.elimination.T
        self._constant_jacobians = {}
        self._Tt = self.T.T.tocsr()
        self._M = system.mass_matrix()
        self._mass = (self._Tt @ self._M @ self.T).tocsr()
        # T^T A T of the tangent, damping and energy-conserving tangent
        self._tangent, self._damping, self._discrete = (Congruence(self.T) for _ in range(3))
        self._compiled = None  # (CompiledModel or None, reason), built on demand
        self.n_coordinates = self.T.shape[1]
        self.q0 = e0[self.elimination.independent]
        kept = [LinearRows(c) for c in system.linear if not c.eliminate] + system.nonlinear
        check_satisfied(kept, e0, self.t0)
        dropped = self._prune(kept)
        self.n_constraints = sum(int(mask.sum()) for _, mask in self._rows)
        #: (constraint, mask of its kept rows) of the constraints with kept rows, in the order
        #: of the multipliers, and their reduction in fixed patterns
        self.kept_rows = [(c, mask) for c, mask in self._rows if mask.any()]
        self.constraint_blocks = ConstraintBlocks(
            self.kept_rows, self.T, [not isinstance(c, LinearRows) for c, _ in self.kept_rows])
        self._no_constraints = (np.zeros(0), sp.csr_matrix((0, self.n_coordinates)))
        self.report = self._report(dropped)

    def _check_current(self):
        """Raise RuntimeError if the system has gained or lost a body or constraint since this
        reduced system was built (its T, g and kept rows would be those of another model)."""
        if self.system.structure() != self._structure:
            raise RuntimeError("system: a body or constraint was added to or removed from the "
                               "system after reduce(); this reduced system describes the model "
                               "before it: call system.reduce() again")

    # Coordinates -------------------------------------------------------------------------

    def coordinates(self, q, t):
        """e = T q + g(t)."""
        return self.T @ self._independent("q", q) + self.elimination.particular(t)[0]

    def velocities(self, v, t):
        """e' = T q' + g'(t)."""
        return self.T @ self._independent("v", v) + self.elimination.particular(t)[1]

    def _independent(self, name, value):
        """``value`` as a vector of the n independent coordinates, or ValueError naming it."""
        value = np.asarray(value, dtype=float)
        if value.shape != (self.n_coordinates,):
            raise ValueError(f"{name}: expected a vector of the {self.n_coordinates} independent "
                             f"coordinates, got shape {value.shape}")
        return value

    def initial_state(self, e=None, edot=None, t=None):
        """(q0, v0) of the coordinates ``e`` (default e0) and velocities ``edot`` (default 0).

        Both must satisfy every constraint at ``t`` (default t0): A e = b(t)
        and A e' = b'(t), C(e) = 0 and C_e e' + C_t = 0 for those kept with
        multipliers; otherwise ValueError names the constraint.
        """
        self._check_current()
        t = self.t0 if t is None else float(t)
        e = self.system.e0 if e is None else np.asarray(e, dtype=float)
        edot = np.zeros_like(e) if edot is None else np.asarray(edot, dtype=float)
        for name, value in (("e", e), ("edot", edot)):
            if value.shape != (self.system.n_coordinates,) or not np.all(np.isfinite(value)):
                raise ValueError(f"{name}: expected a finite vector of shape "
                                 f"({self.system.n_coordinates},), got shape {value.shape}" + (
                                     "" if value.shape != (self.system.n_coordinates,) else
                                     " with non-finite entries"))
        kept = [constraint for constraint, _ in self._rows]
        check_satisfied(self.elimination.constraints + kept, e, t)
        check_satisfied(self.elimination.constraints + kept, edot, t, level=1, name="edot",
                         positions=e)
        return e[self.elimination.independent].copy(), edot[self.elimination.independent].copy()

    # The DynamicProblem protocol ----------------------------------------------------------

    def mass_matrix(self):
        return self._mass

    def fingerprint(self):
        """A description of the model for checkpoints: a hash of e0, T, g(t0) and the names,
        kinds and kept rows of the constraints (``integrate``'s ``problem_fingerprint``)."""
        digest = hashlib.sha256()
        for part in (self.system.e0, self.T.indptr, self.T.indices, self.T.data,
                     self.elimination.particular(self.t0)[0]):
            digest.update(np.ascontiguousarray(part).tobytes())
        for constraint in self.system.linear + self.system.nonlinear:
            digest.update(f"{constraint.name}|{constraint.kind}|".encode())
        for _, mask in self._rows:
            digest.update(mask.tobytes())
        return digest.hexdigest()

    def forces(self, q, v, t):
        """(R, K, D) at (q, v, t): R = T^T (f_int + f_d - f_ext + M g''), K = dR/dq, D = dR/dv.

        D is None without damping components; with them f_d(e, e') enters R,
        its position Jacobian K and D = T^T (d f_d / d e') T. The reduced
        matrices keep a fixed pattern (:class:`Congruence`).
        """
        self._check_current()
        g, g1, g2 = self.elimination.particular(t)
        e = self.T @ q + g
        f_int, K = self.system.internal_force_and_tangent(e)
        residual = f_int - self.system.external_force(t) + self._M @ g2
        D = None
        damping = self.system.damping_forces(e, self.T @ v + g1)
        if damping is not None:
            f_d, K_d, C_d = damping
            residual, K = residual + f_d, K + K_d
            D = self._damping(C_d)
        return self._Tt @ residual, self._tangent(K), D

    def residual(self, q, v, t):
        """R of :meth:`forces` without the tangents (for the explicit integrators)."""
        self._check_current()
        e = self.coordinates(q, t)
        residual = (self.system.internal_force(e) - self.system.external_force(t)
                    + self._M @ self.elimination.particular(t)[2])
        if self.system.damping:
            residual = residual + self.system.damping_force(e, self.velocities(v, t))
        return self._Tt @ residual

    def dissipation(self, q, v, t):
        """Power e' . f_d(e, e') >= 0 that the damping takes out of the motion (0 without damping).

        The energies of :meth:`energies` decrease at this rate (with constant
        loads and no prescribed motion): integrate it over time for the
        dissipated energy.
        """
        return self.system.dissipation(self.coordinates(q, t), self.velocities(v, t))

    def discrete_gradient_forces(self, q_previous, q, t_previous, t):
        """(R, K) of a step of the energy-conserving integrator from (q_n, t_n) to (q, t).

        R = T^T (f(e_n, e) + f_d(e_m, e'_m) - (f_ext(t_n) + f_ext(t))/2
        + M (g'(t) - g'(t_n))/h) with h = t - t_n, the discrete gradient f of
        the internal forces, the damping force at the midpoint e_m = (e_n + e)/2
        with the mean velocity e'_m = (e - e_n)/h (the scheme's (v_n + v)/2),
        the trapezoidal average of the loads and the mean acceleration of the
        prescribed motions over the step; K = T^T (d f / d e + K_d/2 + C/h) T,
        not symmetric. With constant loads and no prescribed motion,
        R . (q - q_n) is exactly the change of strain plus potential energy
        (gravity) plus the energy h e'_m . f_d(e_m, e'_m) >= 0 dissipated in
        the step.
        """
        self._check_current()
        h = t - t_previous
        e_previous, e = self.coordinates(q_previous, t_previous), self.coordinates(q, t)
        f, K = self.system.discrete_gradient_force_and_tangent(e_previous, e)
        damping = self.system.damping_forces(0.5 * (e_previous + e), (e - e_previous) / h)
        if damping is not None:
            f_d, K_d, C_d = damping
            f, K = f + f_d, K + 0.5 * K_d + C_d / h
        loads = 0.5 * (self.system.external_force(t_previous) + self.system.external_force(t))
        prescribed = (self.elimination.particular(t)[1]
                      - self.elimination.particular(t_previous)[1]) / h
        return self._Tt @ (f - loads + self._M @ prescribed), self._discrete(K)

    def _jacobian_rows(self, constraint, mask, x, t):
        """The kept rows of the constraint's Jacobian as sparse rows of the full coordinates.

        Linear rows have a constant Jacobian: built once and kept.
        """
        linear = isinstance(constraint, LinearRows)
        key = (id(constraint), mask.tobytes())  # the kept rows change once, in _prune
        if linear and key in self._constant_jacobians:
            return self._constant_jacobians[key]
        J = sp.csr_matrix(_value(constraint, "jacobian", (constraint.n_equations, x.size), x,
                                 t)[mask])
        rows = sp.csr_matrix((J.data, constraint.indices[J.indices], J.indptr),
                             shape=(J.shape[0], self.system.n_coordinates))
        if linear:
            self._constant_jacobians[key] = rows
        return rows

    def _evaluate(self, e, t):
        """(C, C_e) of the kept rows at the full coordinates ``e``."""
        values, blocks = [], []
        for constraint, mask in self._rows:
            x = e[constraint.indices]
            values.append(_value(constraint, "residual", (constraint.n_equations,), x, t)[mask])
            blocks.append(self._jacobian_rows(constraint, mask, x, t))
        if not blocks:
            return np.zeros(0), sp.csr_matrix((0, e.size))
        return np.concatenate(values), sp.vstack(blocks).tocsr()

    def constraints(self, q, t):
        """(C, C_q) of the kept rows at (q, t); C_q in a fixed pattern (:class:`ConstraintBlocks`)."""
        self._check_current()
        if not self.n_constraints:
            return self._no_constraints
        e = self.coordinates(q, t)
        values, jacobians = [], []
        for constraint, mask in self.kept_rows:
            x = e[constraint.indices]
            values.append(_value(constraint, "residual", (constraint.n_equations,), x, t)[mask])
            jacobians.append(_value(constraint, "jacobian", (constraint.n_equations, x.size), x,
                                    t)[mask])
        return np.concatenate(values), self.constraint_blocks.jacobian(jacobians)

    def constraint_hessian(self, q, multipliers, t):
        """d(C_q^T lambda)/dq at (q, t) in a fixed pattern (:class:`ConstraintBlocks`)."""
        if not self.n_constraints:
            return sp.csr_matrix((self.n_coordinates, self.n_coordinates))
        e = self.coordinates(q, t)
        blocks, start = [], 0
        for constraint, mask in self.kept_rows:
            count, start = mask.sum(), start + mask.sum()
            if isinstance(constraint, LinearRows):  # a linear constraint: zero
                continue
            lam = np.zeros(constraint.n_equations)
            lam[mask] = multipliers[start - count:start]
            x = e[constraint.indices]
            blocks.append(_value(constraint, "hessian", (x.size, x.size), x, lam, t))
        return self.constraint_blocks.hessian(blocks)

    def constraint_rates(self, q, v, t):
        if not self.n_constraints:
            return self._no_constraints[0], self._no_constraints[0]
        e, edot = self.coordinates(q, t), self.velocities(v, t)
        _, C_e = self._evaluate(e, t)
        _, g1, g2 = self.elimination.particular(t)
        rates, gammas = [], []
        for constraint, mask in self._rows:
            x, xdot = e[constraint.indices], edot[constraint.indices]
            rates.append(_value(constraint, "rate", (constraint.n_equations,), x, t)[mask])
            gammas.append(_value(constraint, "gamma", (constraint.n_equations,), x, xdot, t)[mask])
        if not rates:
            return np.zeros(0), np.zeros(0)
        return C_e @ g1 + np.concatenate(rates), np.concatenate(gammas) - C_e @ g2

    def energies(self, q, v, t):
        """Kinetic e'^T M e' / 2, gravitational -Q_g . e (zero at e = 0) and strain energy."""
        e, edot = self.coordinates(q, t), self.velocities(v, t)
        return {"kinetic": 0.5 * edot @ (self._M @ edot),
                "gravitational": -self.system.gravity_force() @ e,
                "strain": self.system.strain_energy(e)}

    def compiled_model(self):
        """(arrays for the compiled step loop, "") or (None, why there are none).

        See :mod:`ancf_fem.model.assembly.compiled_model`; kept between calls while
        the bodies' thermal strains and the system's loads stay those it was
        built with, built again otherwise.
        """
        self._check_current()
        if self._compiled is None or self._compiled[0] != fingerprint(self.system):
            self._compiled = (fingerprint(self.system), compiled_model(self))
        return self._compiled[1]

    def body_result(self, body, result):
        """The :class:`~ancf_fem.model.output.body_result.BodyResult` of ``body`` over the
        stored states of a :class:`~ancf_fem.solvers.dynamics_result.DynamicsResult` of this
        system: e = T q + g(t) and e' = T v + g'(t) at each stored time, the body's block."""
        block = self.system.block(body)
        particular = [self.elimination.particular(t)[:2] for t in result.t]
        e = (self.T @ result.q.T).T + np.array([g for g, _ in particular])
        edot = (self.T @ result.v.T).T + np.array([g1 for _, g1 in particular])
        return BodyResult(body, e[:, block], edot[:, block], result.t, self.system.gravity)

    # Static analysis and reactions -------------------------------------------------------

    def static_problem(self, e_start=None, free=None, f_ext=None, state_load=None, t=None):
        """The :class:`~ancf_fem.model.system.static_problem.StaticProblem` that
        ``solve_static(reduced)`` solves: :func:`~ancf_fem.model.system.static_problem.system_problem`."""
        return system_problem(self, e_start, free, f_ext, state_load, t)

    def multiplier_rows(self, name):
        """(positions, rows) of the constraint ``name`` kept with multipliers.

        ``positions`` index the multipliers vector (``result.multipliers[:, positions]``),
        ``rows`` the constraint's own equations that they belong to (rows that
        the elimination made trivial or duplicated carry none).
        """
        start = 0
        for constraint, mask in self._rows:
            if constraint.name == name:
                return np.arange(start, start + mask.sum()), np.flatnonzero(mask)
            start += mask.sum()
        kept = [constraint.name for constraint, _ in self._rows]
        raise ValueError(f"name: expected a constraint kept with multipliers, one of {kept}, "
                         f"got {name!r}")

    def reactions(self, q, a, multipliers, t, v=None):
        """Multipliers of every constraint at a state: {name: lambda}.

        Kept constraints report their multipliers; eliminated ones are
        computed from the equations of the eliminated coordinates,
        A^T lambda = -(M e'' + f_int + f_d - f_ext + C_e^T lambda_kept). With the
        sign of M e'' + ... + C_e^T lambda = 0, the generalized reaction of a
        constraint is -C_e^T lambda (Shabana (2023), eq. 11). The damping force f_d needs
        the velocities ``v`` (required when the system has damping components).
        """
        e = self.coordinates(q, t)
        eddot = self.T @ a + self.elimination.particular(t)[2]
        f_int, _ = self.system.internal_force_and_tangent(e)
        if self.system.damping:
            if v is None:
                raise ValueError("v: expected the velocities of the state, whose damping force "
                                 "enters the reactions of a system with damping, got None")
            f_int = f_int + self.system.damping_force(e, self.velocities(v, t))
        _, C_e = self._evaluate(e, t)
        residual = -(self._M @ eddot + f_int - self.system.external_force(t) + C_e.T @ multipliers)
        out = self.elimination.reactions(residual)
        start = 0
        for constraint, mask in self._rows:
            out[constraint.name] = multipliers[start:start + mask.sum()]
            start += mask.sum()
        return out

    # Preprocessing -------------------------------------------------------------------------

    def _prune(self, kept):
        """Keep the rows of ``kept`` that are neither trivial nor duplicated at t0.

        A row is trivial when it holds identically in q: its reduced gradient
        C_q vanishes at t0 and so does its reduced Hessian (a linear row, or a
        quadratic one whose coordinates the elimination fixes, such as the
        orthonormality of a clamped column). A row with C_q = 0 at t0 that is
        not identically satisfied (a distance of zero length, a user
        constraint) would leave its multiplier undetermined: ValueError.
        Sets ``self._rows`` (constraint, row mask) and returns the dropped rows
        as (name, row, why). The rows were checked to hold at t0 before.
        """
        e0 = self.system.e0
        self._rows = rows = [(c, np.ones(c.n_equations, dtype=bool)) for c in kept]
        dropped = []
        for constraint, mask in rows:
            J = _value(constraint, "jacobian", (constraint.n_equations, constraint.indices.size),
                       e0[constraint.indices], self.t0)
            reduced = sp.csr_matrix((J.ravel(), (np.repeat(np.arange(J.shape[0]), J.shape[1]),
                                                 np.tile(constraint.indices, J.shape[0]))),
                                    shape=(J.shape[0], e0.size)) @ self.T
            norms = np.sqrt(np.asarray(reduced.multiply(reduced).sum(axis=1))).ravel()
            trivial = norms <= RANK_TOL * max(np.abs(J).max(), 1.0)
            undetermined = np.flatnonzero(trivial & ~self._identically_satisfied(constraint))
            if undetermined.size:
                raise ValueError(
                    f"constraints: expected each row kept with a multiplier to have a nonzero "
                    f"gradient at t0 or to hold identically, got row {undetermined[0]} of "
                    f"{constraint.name!r} "
                    f"({constraint.kind}) with a zero gradient that varies with the coordinates: "
                    "its multiplier would be undetermined (a distance of zero length: join the "
                    "points with spherical(a, b) instead)")
            mask[trivial] = False
            dropped += [(constraint.name, int(k), "trivial") for k in np.flatnonzero(trivial)]
        _, C_q = self._evaluate(e0, self.t0)
        C_q = (C_q @ self.T).toarray()
        if C_q.shape[0]:
            _, R, pivots = qr(C_q.T, mode="economic", pivoting=True)
            diagonal = np.abs(np.diag(R))
            rank = int(np.count_nonzero(diagonal > RANK_TOL * diagonal.max()))
            duplicated = set(pivots[rank:].tolist())
            position = 0
            for constraint, mask in rows:
                for k in np.flatnonzero(mask):
                    if position in duplicated:
                        mask[k] = False
                        dropped.append((constraint.name, int(k), "duplicated"))
                    position += 1
        return dropped

    def _identically_satisfied(self, constraint):
        """Per row of ``constraint``: whether its reduced Hessian T^T H_k T vanishes (always for
        linear rows; never known for a user's nonlinear constraint)."""
        if isinstance(constraint, LinearRows):
            return np.ones(constraint.n_equations, dtype=bool)
        if not isinstance(constraint, QuadraticConstraint):
            return np.zeros(constraint.n_equations, dtype=bool)
        T = self.T[constraint.indices].toarray()
        return np.array([np.abs(T.T @ H @ T).max(initial=0.0)
                         <= RANK_TOL * max(np.abs(H).max(), 1.0) for H in constraint.H])

    def _report(self, dropped):
        """Coordinate counts before and after elimination, and the rows per constraint kind."""
        kinds = {}

        def entry(kind):
            return kinds.setdefault(kind, {"eliminated": 0, "multipliers": 0, "dropped": 0})
        for c in self.system.linear:
            if c.eliminate:
                entry(c.kind)["eliminated"] += c.n_equations
        for constraint, mask in self._rows:
            entry(constraint.kind)["multipliers"] += int(mask.sum())
            entry(constraint.kind)["dropped"] += int(mask.size - mask.sum())
        return {"coordinates": int(self.system.n_coordinates),
                "independent_coordinates": int(self.n_coordinates),
                "multiplier_rows": self.n_constraints,
                "kinds": kinds,
                "dropped_rows": dropped}


def _value(constraint, method, shape, *args):
    """``constraint.method(*args)`` as a finite float array of ``shape``, or ValueError naming the
    constraint and the method (a user's constraint of the wrong shape would be broadcast)."""
    value = np.asarray(getattr(constraint, method)(*args), dtype=float)
    if value.shape != shape or not np.all(np.isfinite(value)):
        raise ValueError(f"constraint {constraint.name!r}: expected {method} to return a finite "
                         f"array of shape {shape}, got shape {value.shape}" + (
                             "" if value.shape != shape else " with non-finite entries"))
    return value


def check_satisfied(constraints, e, t, level=0, name="e", positions=None):
    """Raise ValueError naming the first constraint that the state ``e`` violates.

    ``level`` 0 checks A e = b(t) (or C = 0), 1 checks the velocities ``e``:
    A e' = b'(t), or C_x x' + C_t = 0 at the ``positions`` (needed for
    nonlinear constraints; without them these are skipped).
    """
    scale = max(np.abs(e).max(initial=0.0), 1.0)
    for constraint in constraints:
        if isinstance(constraint, LinearConstraint):
            value = constraint.A @ e - constraint.rhs(t)[level]
        elif level == 0:
            value = _value(constraint, "residual", (constraint.n_equations,),
                           e[constraint.indices], t)
        elif positions is not None:
            x, n = positions[constraint.indices], constraint.n_equations
            value = (sp.csr_matrix(constraint.jacobian(x, t)) @ e[constraint.indices]
                     + _value(constraint, "rate", (n,), x, t))
        else:
            continue
        if not np.abs(value).max(initial=0.0) <= CONSISTENCY_TOL * scale:  # NaN-safe
            what = "positions" if level == 0 else "velocities"
            raise ValueError(f"{name}: expected initial {what} that satisfy the constraint "
                             f"{constraint.name!r}, got a residual of "
                             f"{np.abs(value).max():.3g}")
