"""The static problem of a body or of a system, as :func:`~ancf_fem.solvers.static.solve_static` takes it.

``solve_static(model, ...)`` calls ``model.static_problem(...)`` and solves
f_int(x) = lam (f_ext + Q(x)) on the problem's coordinates x: for a body its
own coordinates e with the ``free`` ones given by the user (its supports),
for a system the independent coordinates q of its reduced system, e = T q +
g(t) (the supports and joints are its linear constraints, the loads its
gravity and loads at ``t``). The result maps back to the absolute coordinates
e of the model and has the same checks (supports, admissibility, stability)
either way.
"""

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp

from ...validation import float_array, index_array
from ..output.body_result import BodyResult


@dataclass(frozen=True)
class StaticProblem:
    """What the static solver needs of a model, and the way back to the model.

    ``assemble(x) -> (f_int, K)``, ``start`` x0, ``free`` (indices of x),
    ``f_ext`` (the dead load at lam = 1), ``state_load(x) -> (Q, dQ/dx)`` or
    None, ``describe_modes`` (zero-stiffness modes in words) or None,
    ``coordinates(x) -> e`` and ``body_result(body, e) -> BodyResult``.
    """

    assemble: Callable
    start: np.ndarray
    free: np.ndarray
    f_ext: np.ndarray
    state_load: Callable | None
    describe_modes: Callable | None
    coordinates: Callable
    body_result: Callable


def _vector_of(name, value, n):
    value = float_array(name, value)
    if value.shape != (n,) or not np.all(np.isfinite(value)):
        raise ValueError(f"{name}: expected a finite vector of shape ({n},), got shape "
                         f"{value.shape}" + ("" if value.shape != (n,) else
                                             " with non-finite entries"))
    return value


def body_problem(body, e_start=None, free=None, f_ext=None, state_load=None, t=None):
    """The :class:`StaticProblem` of one body: its coordinates, ``free`` its supports.

    ``free`` is required (e.g. ``free_coordinates(beam, clamp(beam, 0))``: a
    body alone has no supports of its own); ``f_ext`` defaults to no load
    (a temperature change may still load it), ``state_load`` is a function of
    the body's coordinates. A body has no time: ``t`` must be None.
    """
    if free is None:
        raise TypeError("free: expected the free coordinates of the body (e.g. "
                        "free_coordinates(beam, clamp(beam, 0))), got None")
    if t is not None:
        raise TypeError(f"t: expected None for a body (its loads do not depend on time; a "
                        f"System takes t), got {t!r}")
    n = body.n_dofs
    start = body.e0.copy() if e_start is None else _vector_of("e_start", e_start, n)
    load = np.zeros(n) if f_ext is None else _vector_of("f_ext", f_ext, n)

    def result(of, e):
        if of is not body:
            raise ValueError(f"body: expected the body that was solved, got another "
                             f"{type(of).__name__}")
        return BodyResult(body, e)
    return StaticProblem(body.internal_force_and_tangent, start, index_array("free", free, n),
                         load, state_load, getattr(body, "describe_modes", None),
                         lambda x: x, result)


def system_problem(reduced, e_start=None, free=None, f_ext=None, state_load=None, t=None):
    """The :class:`StaticProblem` of a reduced system on its independent coordinates q.

    The supports are the system's constraints and the loads its gravity and
    loads at ``t`` (default t0): ``free`` and ``f_ext`` must be None.
    ``e_start`` (absolute coordinates, default e0) must satisfy the
    constraints. ``state_load``: a pair (body, load) or a list of them, each
    ``load(e_body) -> (Q, dQ/de_body)`` such as ``beam.moment(node, M)``;
    it acts as T^T Q(T q + g) with the Jacobian T^T (dQ/de) T. Constraints
    kept with multipliers (rigid-body orthonormality, distances,
    ``eliminate=False``) have no place in this solver: ValueError.
    """
    for name, value, hint in (("free", free, "its supports are its constraints"),
                              ("f_ext", f_ext, "add loads with system.add_load")):
        if value is not None:
            raise TypeError(f"{name}: expected None for a system ({hint}), got "
                            f"{type(value).__name__}")
    reduced._check_current()
    if reduced.n_constraints:
        kept = sorted({constraint.name for constraint, _ in reduced.kept_rows})
        raise ValueError(f"system: the static solver needs every constraint eliminated, got "
                         f"{reduced.n_constraints} rows kept with multipliers ({', '.join(kept)}"
                         f"; rigid bodies always keep their orthonormality so)")
    system = reduced.system
    t = reduced.t0 if t is None else float(t)
    g = reduced.elimination.particular(t)[0]
    start = reduced.initial_state(e_start, None, t)[0]
    T, Tt = reduced.T, reduced.T.T.tocsr()

    def assemble(q):
        f_int, K = system.internal_force_and_tangent(T @ q + g)
        return Tt @ f_int, reduced._tangent(K)

    def result(body, e):
        return BodyResult(body, e[system.block(body)], gravity=system.gravity)
    return StaticProblem(assemble, start, np.arange(reduced.n_coordinates),
                         Tt @ system.external_force(t), _system_state_load(system, T, g, state_load),
                         None, lambda q: T @ q + g, result)


def _system_state_load(system, T, g, state_load):
    """T^T Q(T q + g), T^T (dQ/de) T of the (body, load) pairs, or None."""
    if state_load is None:
        return None
    pairs = [state_load] if isinstance(state_load, tuple) else list(state_load)
    for pair in pairs:
        if not (isinstance(pair, tuple) and len(pair) == 2 and callable(pair[1])):
            raise TypeError(f"state_load: expected a pair (body, load) or a list of them for a "
                            f"system, got {type(pair).__name__}")
        system.block(pair[0])
    Tt, n = T.T.tocsr(), system.n_coordinates

    def load(q):
        e = T @ q + g
        Q, K = np.zeros(n), sp.csr_matrix((n, n))
        for body, body_load in pairs:
            block = system.block(body)
            Q_body, K_body = body_load(e[block])
            Q[block] += Q_body
            K = K + system._embedded(body, K_body)
        return Tt @ Q, (Tt @ K @ T).tocsr()
    return load
