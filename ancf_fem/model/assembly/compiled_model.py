"""A reduced system as arrays for the compiled time loop, or the reason it cannot be one.

The compiled step loop (:mod:`ancf_fem.kernels.time_loop`) sees a
:class:`~ancf_fem.model.system.reduced_system.ReducedSystem` as

    R(q) = T^T (f_int(T q + g) - f_ext),    K = T^T (d f_int / d e) T,    M = T^T M_e T,

with every body's internal force a compiled kernel. :func:`compiled_model`
builds these arrays once (:class:`CompiledModel`) where the system allows
it, and otherwise says why, so that the integrators run their Python loop on
the same kernels instead:

* every body is a cable, a continuum body (beam, planar beam, Lagrange
  solid) of a kernel batch, or a rigid body (no internal force);
* every constraint kept with multipliers is a built-in one: quadratic
  (rigid-body orthonormality, distances) or linear with ``eliminate=False``
  (:mod:`ancf_fem.kernels.constraints`); a user's constraint runs in Python;
* damping components are Kelvin-Voigt ones (:class:`~ancf_fem.model.loads.damping.KelvinVoigt`,
  compiled kernels); R(q, q') then has the damping force in it, and the
  iteration matrix the velocity Jacobian D.

Prescribed motions (eliminated constraints with a right-hand side b(t):
``prescribe``, ``prescribed_rotation``) and loads given as functions of time
make the model rheonomic (:attr:`CompiledModel.rheonomic`): the driver
evaluates g(t), g''(t) and the loads in Python once per step attempt, at
its time, and hands them over (:meth:`CompiledModel.at`). The thermal
strains and the list of loads are those of the system when the model is
built (:func:`fingerprint` tells when to build it again).

The iteration matrix [[c_M M + c_K (K + H), C_q^T], [C_q, 0]] of the n
coordinates and m multipliers lives in one pattern, the union of the patterns
of M, T^T K T, the constraints' Hessian term H and C_q of
:class:`~ancf_fem.model.system.constraint_blocks.ConstraintBlocks`
(:attr:`CompiledModel.indptr`, ``indices``): the reduced tangent's values
come from the system's by a constant sparse map
(:class:`~ancf_fem.model.system.congruence.Congruence`), written straight into that
pattern, and the constraints' values are added at their positions.
"""

import numpy as np
import scipy.sparse as sp

from ...forms.strain import voigt_pairs
from ...kernels.system_forces import (CONTINUUM, DAMPED_CABLE, PLANAR_CABLE, SPATIAL_CABLE,
                                     typed_list)
from .cable import CableAssembler
from ..system.constraint_blocks import CompiledConstraints, ConstraintBlocks
from .continuum import ContinuumAssembler
from ..loads.damping import KelvinVoigt
from ..system.congruence import Congruence
from ..system.nonlinear_constraints import LinearRows, QuadraticConstraint
from ..bodies.rigid_body import RigidBody

__all__ = ["CompiledModel", "compiled_body", "compiled_model", "fingerprint"]


def _csr(A):
    """(indptr, indices, data) of A as int64 index and float value arrays."""
    A = sp.csr_matrix(A)
    A.sum_duplicates()
    return (A.indptr.astype(np.int64), A.indices.astype(np.int64),
            np.ascontiguousarray(A.data, dtype=float))


def _union(a, b):
    """The sorted union of two sorted key arrays (M's pattern is within K's for these bodies:
    then ``a`` itself; numpy's hashing ``union1d`` took 0.7 s on 3.5e6 keys)."""
    where = np.minimum(np.searchsorted(a, b), max(a.size - 1, 0))
    if a.size and np.array_equal(a[where], b):
        return a
    keys = np.sort(np.concatenate([a, b]), kind="stable")
    return keys[np.concatenate([[True], keys[1:] != keys[:-1]])]


def _keys(indptr, indices, n):
    """row * n + column of every stored entry of a CSR pattern."""
    rows = np.repeat(np.arange(indptr.size - 1, dtype=np.int64), np.diff(indptr))
    return rows * n + indices


def _typed_list(entries, example):
    """A numba typed list of the argument tuples ``entries``, of the type of ``example``.

    A list (not a tuple) so that the number of bodies is not part of the
    compiled loop's signature: one compilation serves every system.
    """
    return typed_list(tuple(entries) or (example,), bool(entries))


def _empty_cable(dtype):
    """A cable without elements: the type of the cables' argument tuples."""
    return (np.zeros((0, 8), dtype=dtype), np.zeros((0, 4, 4), dtype=dtype),
            np.zeros((0, 1, 1, 4)), np.zeros((0, 1)), np.zeros((0, 1)), np.zeros((0, 1)), 0.0,
            False, np.zeros((0, 1, 2, 4)), np.zeros((0, 1)), np.zeros((0, 1)), 0.0, 0.0)


def _empty_term(dtype):
    """An elastic term without elements: the type of the terms' argument tuples."""
    return (np.zeros((0, 8), dtype=dtype), np.zeros((0, 4, 4), dtype=dtype),
            np.zeros((1, 2, 4)), np.ones(1), np.zeros((4, 3)), np.zeros((0, 3)),
            np.zeros((0, 4, 2)), False, np.zeros((0, 0)), 0, np.zeros(9))


def _damped_cable(cable, alpha):
    """A damped cable's tuple (:func:`ancf_fem.kernels.system_forces.system_damping`) of its force
    tuple: without the reference strain, thermal strain and reference curvature."""
    return (*cable[:4], *cable[6:10], *cable[11:13], alpha)


def _damped_term(term, voigt, alpha):
    """A damped elastic term's tuple of its term tuple, with its law's Voigt matrix."""
    return (*term[:8], voigt, alpha)


def fingerprint(system):
    """What a compiled model takes from the system's mutable state: the versions of the bodies'
    thermal strains, the loads, gravity and the damping components (the model is built again
    when one changes)."""
    thermal = []
    for body in system.bodies:
        assembler = getattr(body, "assembler", None)
        thermal.append(id(assembler.thermal_strain) if isinstance(assembler, CableAssembler)
                       else getattr(assembler, "version", None))
    return (tuple(thermal), tuple(id(load) for load in system.loads), tuple(system.gravity),
            tuple(id(component) for component in system.damping))


def compiled_model(reduced):
    """(:class:`CompiledModel`, "") of ``reduced``, or (None, the reason it is not compiled)."""
    system = reduced.system
    for constraint, _ in reduced.kept_rows:
        if not isinstance(constraint, LinearRows) and type(constraint) is not QuadraticConstraint:
            return None, (f"the constraint {constraint.name!r} ({type(constraint).__name__}) "
                          "has no compiled form")
    for component in system.damping:
        if type(component) is not KelvinVoigt:
            return None, f"the damping component {type(component).__name__} has no compiled kernel"
    assembly = system._assembly()
    for k in assembly.others:
        body = system.bodies[k]
        if not isinstance(body, RigidBody) and not isinstance(
                getattr(body, "assembler", None), CableAssembler):
            return None, f"body {k} ({type(body).__name__}) has no compiled kernel"
    _, K = system.internal_force_and_tangent(system.e0)  # the system's fixed pattern
    K = sp.csr_matrix(K)
    families = _Families(K.indptr.dtype)
    for k in assembly.others:
        body = system.bodies[k]
        if not isinstance(body, RigidBody):  # a rigid body has no internal force
            families.add_cable(body.assembler, system.block(body).start, f"body {k}")
    for _, assembler, _ in assembly.batches:
        families.add_continuum(assembler)
    for component in system.damping:
        families.add_damping(component, system.block(component.body).start)
    constraints = CompiledConstraints(reduced.kept_rows, reduced.constraint_blocks, reduced.t0)
    model = CompiledModel(families, K, reduced.T, reduced.elimination.particular(reduced.t0)[0],
                          system.external_force(reduced.t0), reduced.mass_matrix(), constraints,
                          reduced.elimination.particular(reduced.t0)[1])
    if (any(callable(load) for load in system.loads) or not reduced.elimination.steady
            or constraints.rheonomic):
        model.rheonomic = _Rheonomic(reduced.elimination.particular, system.external_force,
                                     system.mass_matrix(), constraints)
    if any(not isinstance(system.bodies[k], RigidBody) for k in assembly.others):
        model.no_discrete_gradient = "the cables have no discrete gradient"
    elif not all(assembler.linear for _, assembler, _ in assembly.batches):
        model.no_discrete_gradient = "a law is not linear in E (no exact discrete gradient)"
    elif model.rheonomic is not None:
        model.no_discrete_gradient = ("prescribed motions and time-dependent loads of the "
                                      "energy-conserving scheme run in Python")
    return model, ""


class _Rheonomic:
    """g(t), f_ext(t) - M g''(t) and the constraints' c(t) of prescribed motions, time-dependent
    loads and kept linear rows with a right-hand side b(t), at a time."""

    def __init__(self, particular, external_force, M, constraints):
        self.particular, self.external_force, self.M = particular, external_force, M
        self.constraints = constraints

    def __call__(self, t, g, g_rate, f_ext):
        """Write g(t) into ``g``, g'(t) into ``g_rate``, f_ext(t) - M g''(t) into ``f_ext`` (the
        residual T^T (f_int - f_ext + M g'') of :meth:`ReducedSystem.forces` at t) and c(t)."""
        value, rate, acceleration = self.particular(t)
        g[:] = value
        g_rate[:] = rate
        f_ext[:] = self.external_force(t) - self.M @ acceleration
        self.constraints.at(t)


def compiled_body(body, e, free):
    """(:class:`CompiledModel`, "") of one body's internal force on its ``free`` coordinates,
    the others held at ``e``; or (None, the reason it is not compiled).

    For the static solver: R(q) = f_int(e)[free] with e[free] = q, no loads
    (the solver scales its own) and no mass.
    """
    assembler = getattr(body, "assembler", None)
    if not isinstance(assembler, (CableAssembler, ContinuumAssembler)):
        return None, f"a {type(body).__name__} has no compiled kernel"
    _, K = body.internal_force_and_tangent(e)
    K = sp.csr_matrix(K)
    families = _Families(K.indptr.dtype)
    if isinstance(assembler, CableAssembler):
        families.add_cable(assembler, 0, "the body")
    else:
        families.add_continuum(assembler)
    n_full, free = K.shape[0], np.asarray(free, dtype=np.int64)
    T = sp.csr_matrix((np.ones(free.size), (free, np.arange(free.size))),
                      shape=(n_full, free.size))
    g = np.array(e, dtype=float)
    g[free] = 0.0
    return CompiledModel(families, K, T, g, np.zeros(n_full),
                         sp.csr_matrix((free.size, free.size)),
                         CompiledConstraints([], ConstraintBlocks([], T, []), 0.0)), ""


class _Families:
    """The argument tuples of the bodies, by family (:mod:`ancf_fem.kernels.system_forces`)."""

    def __init__(self, index_type):
        self.index_type = index_type
        self.planar, self.spatial, self.continua = [], [], []
        self.damped_cables, self.damped_terms = [], []
        #: (family code, number) -> (a body's name, or the batch's assembler) for messages
        self.labels = {}

    def _cable(self, assembler, offset):
        """The argument tuple of a cable whose coordinates start at ``offset``."""
        args = assembler.force_arguments(np.zeros(0), np.zeros(0), np.zeros(0))
        return (np.ascontiguousarray(args[1] + offset, dtype=self.index_type),
                args[3].astype(self.index_type), *args[4:15])

    def add_cable(self, assembler, offset, name):
        code, family = ((PLANAR_CABLE, self.planar) if assembler.dim == 2
                        else (SPATIAL_CABLE, self.spatial))
        self.labels[(code, len(family))] = (name, None)
        family.append(self._cable(assembler, offset))

    def add_damping(self, component, offset):
        """A Kelvin-Voigt component on the body whose coordinates start at ``offset``."""
        assembler, alpha, index = component._assembler, component.alpha, self.index_type
        if isinstance(assembler, CableAssembler):
            self.labels[(DAMPED_CABLE, len(self.damped_cables))] = (
                f"the damped {type(component.body).__name__}", None)
            self.damped_cables.append(_damped_cable(self._cable(assembler, offset), alpha))
            return
        n_voigt = len(voigt_pairs(assembler.dim))
        for term in assembler.terms:  # a linear law's params are its Voigt matrix, row by row
            dofs, offsets, *rest = assembler.term_arguments(term)
            entry = (np.ascontiguousarray(dofs + offset, dtype=index), offsets.astype(index),
                     *rest)
            self.damped_terms.append(_damped_term(entry, np.ascontiguousarray(
                entry[10]).reshape(n_voigt, n_voigt), alpha))

    def add_continuum(self, assembler):
        for term in assembler.terms:
            dofs, offsets, *rest = assembler.term_arguments(term)
            self.labels[(CONTINUUM, len(self.continua))] = (None, assembler)
            self.continua.append((dofs.astype(self.index_type),
                                  offsets.astype(self.index_type), *rest))

    def typed(self):
        """The three typed lists of the bodies and the two of the damped bodies."""
        index = self.index_type
        cable, term = _empty_cable(index), _empty_term(index)
        return (_typed_list(self.planar, cable), _typed_list(self.spatial, cable),
                _typed_list(self.continua, term),
                _typed_list(self.damped_cables, _damped_cable(cable, 0.0)),
                _typed_list(self.damped_terms, _damped_term(term, np.zeros((0, 0)), 0.0)))


class CompiledModel:
    """The arrays of :mod:`ancf_fem.kernels.time_loop`: R(q) = T^T (f_int(T q + g) - f_ext), M
    and the constraints kept with multipliers.

    Built from the bodies' ``families``, the system tangent ``K`` (its fixed
    pattern), ``T``, ``g``, ``f_ext``, the reduced mass matrix ``M`` and the
    ``constraints`` (:class:`~ancf_fem.model.system.constraint_blocks.CompiledConstraints`). Attributes: ``n`` independent
    coordinates, ``m`` multipliers; ``indptr``, ``indices`` the iteration
    pattern (n + m, n + m), the union of those of M, T^T K T, the Hessian
    term and C_q with C_q^T; ``mass`` M's values in it; ``labels``
    (family, number) -> a description of the body for messages.
    """

    def __init__(self, families, K, T, g, f_ext, M, constraints, g_rate=None):
        T = sp.csr_matrix(T)
        self.n_full, self.n = n_full, n = T.shape
        self.m = m = constraints.m
        size = n + m
        lists, self.labels = families.typed(), families.labels
        #: the typed lists of the bodies' families, and of the damped bodies
        self.families, self.damped = lists[:3], lists[3:]
        #: whether the model has damping (R depends on q', the tangent is not symmetric)
        self.damping = bool(families.damped_cables or families.damped_terms)
        self.system_indptr = K.indptr
        self.n_values = K.nnz
        P, K_indptr, K_indices = Congruence(T).linear_map(K)
        M = sp.csr_matrix(M)
        M.sum_duplicates()
        M.sort_indices()
        K_keys = _keys(K_indptr.astype(np.int64), K_indices.astype(np.int64), size)
        M_keys = _keys(M.indptr.astype(np.int64), M.indices.astype(np.int64), size)
        blocks = constraints.blocks
        rows = np.repeat(np.arange(m, dtype=np.int64), np.diff(blocks.jacobian_pattern[0]))
        columns = blocks.jacobian_pattern[1]
        below, right = (n + rows) * size + columns, columns * size + n + rows  # C_q, C_q^T
        hessian = np.concatenate([(c[:, None] * size + c[None, :]).ravel()
                                  for c, nonlinear in zip(blocks.columns, blocks.nonlinear)
                                  if nonlinear] or [np.zeros(0, dtype=np.int64)])
        keys = _union(K_keys, M_keys)
        if m:
            keys = np.unique(np.concatenate([keys, hessian, below, right]))
        self.indices = keys % size
        self.indptr = np.searchsorted(keys // size, np.arange(size + 1)).astype(np.int64)
        self.mass = np.zeros(keys.size)
        self.mass[np.searchsorted(keys, M_keys)] = M.data
        P = P.tocoo()
        self._P = _csr(sp.csr_matrix((P.data, (np.searchsorted(keys, K_keys)[P.row], P.col)),
                                     shape=(keys.size, K.nnz)))
        self._T, self._Tt = _csr(T), _csr(T.T)
        self._g = np.array(g, dtype=float)
        self._g_rate = np.zeros(n_full) if g_rate is None else np.array(g_rate, dtype=float)
        self._f_ext = np.array(f_ext, dtype=float)
        # the constraints, with the rows and columns of the C_q values and their positions
        # (and those of the Hessian term) in the iteration pattern
        self.constraints = constraints
        self._constraint_arrays = (constraints.arrays, rows, columns,
                                   np.searchsorted(keys, below), np.searchsorted(keys, right),
                                   np.searchsorted(keys, hessian))
        #: None, or what writes g, the loads and the constraints' c at the time of a step
        #: (prescribed motions, loads as functions of time, linear rows with b(t)): the
        #: compiled loop then takes one step per call
        self.rheonomic = None
        #: why the energy-conserving scheme cannot run compiled ("" where it can)
        self.no_discrete_gradient = ""

    def at(self, t):
        """Take g and the loads at the time ``t`` (a rheonomic model; nothing otherwise)."""
        if self.rheonomic is not None:
            self.rheonomic(t, self._g, self._g_rate, self._f_ext)

    def problem(self):
        """The ``problem`` tuple of :mod:`ancf_fem.kernels.time_loop`, by position: 0-2 the
        bodies' typed lists; 3 the system tangent's indptr; 4-6 T (CSR), 7 g; 8-10 T^T, 11
        f_ext; 12-14 the map P of the system tangent's values to T^T K T in the iteration
        pattern; 15-17 that pattern (indptr, indices) and M's values in it; 18 the constraints
        (:mod:`ancf_fem.kernels.constraints`), 19-20 the rows and columns of the C_q values,
        21-22 their positions in the pattern (C_q, C_q^T), 23 those of the Hessian term; 24 g'.
        The compiled loop appends the damped bodies' typed lists (:attr:`damped`) as 25-26."""
        return (*self.families, self.system_indptr, *self._T, self._g, *self._Tt, self._f_ext,
                *self._P, self.indptr, self.indices, self.mass, *self._constraint_arrays,
                self._g_rate)

    @property
    def symmetric(self):
        """Whether the generalized-alpha iteration matrix is symmetric and definite by
        construction: no multipliers (a saddle matrix) and no damping (K_d is not symmetric)."""
        return not self.m and not self.damping

    def work(self, energy_conserving=False):
        """Scratch arrays of :mod:`ancf_fem.kernels.time_loop`: e, f, data, info, X and X_last
        (4, n), R, K (pattern), r (n), x (n + m), S (pattern), e_n of the step's start (N;
        empty but for the energy-conserving scheme), lambda and lambda_last (m), C (2, m)
        and the C_q values (2, values) at the iterate and where the multipliers act (the
        iterate; the energy-conserving scheme: the midpoint), the Hessian term's values,
        the midpoint's coordinates (N), and for damping e' and f_d (N), the damping
        Jacobians in the system's pattern (2 x its values) and D (pattern)."""
        n, m, nnz, N = self.n, self.m, self.indices.size, self.n_full
        values = self.constraints.n_values
        damped = self.damping
        return (np.zeros(N), np.zeros(N), np.zeros(self.n_values), np.zeros(5),
                np.zeros((4, n)), np.zeros((4, n)), np.zeros(n), np.zeros(nnz), np.zeros(n),
                np.zeros(n + m), np.zeros(nnz), np.zeros(N if energy_conserving else 0),
                np.zeros(m), np.zeros(m), np.zeros((2, m)), np.zeros((2, values)),
                np.zeros(self.constraints.n_hessian), np.zeros(N if m or damped else 0),
                *(np.zeros(N if damped else 0) for _ in range(2)), *(np.zeros(self.n_values if damped else 0) for _ in range(2)),
                np.zeros(nnz if damped else 0))

    def describe(self, info):
        """Words for the inadmissible point of a kernel's ``info`` (:mod:`ancf_fem.kernels.system_forces`)."""
        value, element, point, family, number = info
        body, assembler = self.labels[(int(family), int(number))]
        if assembler is not None:
            return (f"det F = {value:.3g} <= 0 in {assembler._element_name(int(element))} at "
                    f"quadrature point {int(point)} (the material is inverted or collapsed)")
        return (f"|r'|^2 = {value:.3g} in element {int(element)} of {body} at quadrature point "
                f"{int(point)} (the cable is collapsed to a point there)")
