"""The compiled step loop of the generalized-alpha family (generalized-alpha, HHT, Newmark) and of
the energy-conserving scheme.

The same steps, Newton iterations and convergence tests as the Python loop
(:func:`ancf_fem.solvers.integrate` with :mod:`ancf_fem.solvers.step`,
:mod:`ancf_fem.solvers.generalized_alpha` and
:mod:`ancf_fem.solvers.energy_conserving`; their docstrings are the
specification), for a reduced system whose parts are all compiled
(:mod:`ancf_fem.model.compiled_model`):

    M q'' + R(q) + C_q^T lambda = 0,    C(q) = 0,
    R(q) = T^T (f_int(T q + g) - f_ext),    K = T^T (d f_int / d e) T,

with the built-in constraints kept with multipliers
(:mod:`ancf_fem.kernels.constraints`) and, with Kelvin-Voigt damping, its
force f_d(T q + g, T q' + g') in R, its position Jacobian in K and
D = T^T (d f_d / d e') T in the iteration matrix; g, g', f_ext and the
constraints' c constant during a call (f_ext includes -M g'' of prescribed
motions). Python calls :func:`advance` once per chunk of steps: it returns
after an accepted step whose state must be stored or checkpointed, at t_end,
or when a step fails for good (after the adaptive halvings); the driver
(:mod:`ancf_fem.solvers.compiled_loop`) stores, writes and calls again. For a
model with prescribed motions or time-dependent loads it returns after every
step attempt, and the driver sets g and f_ext at the next one's time.

Arrays (n the independent coordinates):

* ``problem``: the tuple of :func:`ancf_fem.model.compiled_model.CompiledModel.problem`;
* ``solver``: the tuple of :mod:`ancf_fem.kernels.iteration_matrix`;
* ``scheme`` (4,): alpha_m, alpha_f, beta, gamma;
* ``settings`` (17,): t_end, h, min_step, tol, max_iterations, modified (0/1),
  adaptive (0/1), force scale F, length scale L, the constants of the
  Python loop: DIVERGENCE_FACTOR, CONTRACTION, KEPT_SOLVES
  (:mod:`ancf_fem.solvers.step`), MAX_BACKTRACKS, GROWTH_STEPS, and
  single (0/1): return after each step attempt (accepted, or failed and
  halved), so that Python can set g and the loads of a rheonomic model at
  the next attempt's time, and energy-conserving (0/1): the steps of
  :mod:`ancf_fem.solvers.energy_conserving` (the discrete gradient of the
  continuum kernel, a tangent at every iterate as there, ``scheme`` unused),
  and the constraint scale G of the test max|C| <= tol G;
* ``stops`` (2,) int64: store_every, checkpoint_every (0: none);
* ``state`` (4, n): q, v, a (algorithmic) and q'' of the current state, and
  ``multipliers`` (m,) its lambda, in place;
* ``clock`` (4,): t, the current step size, the size of the last failed
  step, the step size of the kept factorization (NaN: none);
* ``control`` (5,) int64: streak, step index, accepted steps, rejected
  steps, failure reason (:data:`REASONS`);
* ``counts`` (4,) int64: force evaluations, tangent evaluations, Newton
  iterations, factorizations (added to);
* ``factor`` (3,) int64: kept solves in the current attempt (negative:
  renewed in it), whether the current attempt solved with an earlier one,
  whether ``work``'s K holds a tangent of this run (the round-off floor of
  the residual test takes the last one, as ``GeneralizedAlphaStep.floor``);
* ``work``: the scratch arrays of :meth:`ancf_fem.model.compiled_model.CompiledModel.work`.
"""

import numpy as np
from numba import njit

from .constraints import constraint_hessian, constraint_rows
from .iteration_matrix import factorize, solve
from .system_forces import system_damping, system_forces

#: Return codes of :func:`advance`.
DONE, STOP, FAILED = 0, 1, 2
#: Failure reasons (``control[4]``), as the Python loop words them.
REASONS = {1: "inadmissible state", 2: "non-finite residual", 3: "diverging residual",
           4: "singular iteration matrix", 5: "non-finite Newton increment", 6: "no convergence"}
INADMISSIBLE, NONFINITE_RESIDUAL, DIVERGING, SINGULAR, NONFINITE_INCREMENT, NO_CONVERGENCE = (
    1, 2, 3, 4, 5, 6)
EPS = np.finfo(np.float64).eps


@njit(cache=True, error_model="numpy")
def csr_product(indptr, indices, data, x, y):
    """y = A x for the CSR matrix (indptr, indices, data)."""
    for i in range(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        y[i] = s


@njit(cache=True, error_model="numpy")
def max_norm(x):
    """max |x_i| (0 for an empty vector); NaN propagates as inf."""
    m = 0.0
    for value in x:
        a = abs(value)
        if not a <= m:
            m = a if a == a else np.inf
    return m


@njit(cache=True, error_model="numpy")
def reduced_forces(problem, tangent, q, R, K, work):
    """R(q) into ``R`` and, if ``tangent``, the values of T^T K T in the iteration pattern into ``K``.

    With the coordinates e_n of the step's start in ``work``'s e_previous
    (not empty: the energy-conserving scheme) R and K are those of the
    discrete gradient f(e_n, e). Returns False for an inadmissible state
    (``work``'s info holds where).
    """
    if not _system_forces(problem, tangent, q, work):
        return False
    _reduce(problem, tangent, R, K, work)
    return True


@njit(cache=True, error_model="numpy")
def _system_forces(problem, tangent, q, work):
    """e = T q + g into ``work``'s e, the bodies' internal force into its f (and tangent values
    into its data); False for an inadmissible state."""
    planar, spatial, continua, indptr = problem[0], problem[1], problem[2], problem[3]
    e, f, data, info = work[0], work[1], work[2], work[3]
    csr_product(problem[4], problem[5], problem[6], q, e)
    e += problem[7]
    f[:] = 0.0
    if tangent:
        data[:] = 0.0
    return system_forces(tangent, planar, spatial, continua, indptr, e, f, data, info, work[11])


@njit(cache=True, error_model="numpy")
def _reduce(problem, tangent, R, K, work):
    """R = T^T (f - f_ext) and, if ``tangent``, K = T^T K T (its values) of ``work``'s f and data."""
    f = work[1]
    f -= problem[11]
    csr_product(problem[8], problem[9], problem[10], f, R)
    if tangent:
        csr_product(problem[12], problem[13], problem[14], work[2], K)


@njit(cache=True, error_model="numpy")
def _forces(problem, tangent, X, h, R, K, work):
    """:func:`reduced_forces` at the iterate X of the step h, with the Kelvin-Voigt force of the
    damped bodies (:func:`_add_damping`) in R and K."""
    if not _system_forces(problem, tangent, X[0], work):
        return False
    if len(problem[25]) + len(problem[26]) and not _add_damping(problem, tangent, X[1], h, work):
        return False
    _reduce(problem, tangent, R, K, work)
    return True


@njit(cache=True, error_model="numpy")
def _add_damping(problem, tangent, v, h, work):
    """Add the Kelvin-Voigt force f_d into ``work``'s f and its position Jacobian into its data;
    the velocity Jacobian D = T^T (d f_d / d e') T into its D (iteration pattern).

    Generalized-alpha: f_d(e, e') with e' = T v + g'. The energy-conserving
    step (e_n in ``work``): f_d(e_m, (e - e_n) / h) at the midpoint, whose
    derivative in e is K_d / 2 + C / h (``ReducedSystem.discrete_gradient_forces``).
    """
    e, e_n, e_mid, edot = work[0], work[11], work[17], work[18]
    dK, dC = work[19], work[20]
    energy_conserving = e_n.size > 0
    if energy_conserving:
        for i in range(e.size):
            e_mid[i] = 0.5 * (e_n[i] + e[i])
            edot[i] = (e[i] - e_n[i]) / h
    else:
        csr_product(problem[4], problem[5], problem[6], v, edot)
        edot += problem[24]
    if tangent:
        dK[:] = 0.0
        dC[:] = 0.0
    if not system_damping(tangent, problem[25], problem[26], problem[3],
                          e_mid if energy_conserving else e, edot, work[1], dK, dC, work[3]):
        return False
    if tangent:
        data = work[2]
        if energy_conserving:
            for k in range(data.size):
                data[k] += 0.5 * dK[k] + dC[k] / h
        else:
            data += dK
            csr_product(problem[12], problem[13], problem[14], dC, work[21])
    return True


@njit(cache=True, error_model="numpy")
def _evaluate(problem, tangent, energy_conserving, h, X, lam, R, K, r, counts, work):
    """r = M q'' + R + C_q^T lambda and C (``work``'s C[0]) at the iterate (X, lambda), counted as
    the Python loop counts it.

    ``work``'s C_q values hold those at the iterate (row 0) and at the
    coordinates where the multipliers act (row 1): the iterate, or the
    midpoint of the energy-conserving step.
    """
    counts[0] += 1
    if tangent:
        counts[1] += 1
    if not _forces(problem, tangent, X, h, R, K, work):
        return False
    indptr, indices, M = problem[15], problem[16], problem[17]
    n, qdd = r.size, X[3]
    for i in range(n):  # M q'' (the pattern's rows and columns of q)
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if j < n:
                s += M[k] * qdd[j]
        r[i] = s
    r += R
    if lam.size:
        constraints, C, J = problem[18], work[14], work[15]
        constraint_rows(constraints, work[0], C[0], J[0])
        if energy_conserving:  # C_q(q_m)^T lambda
            e_mid = work[17]
            for i in range(e_mid.size):
                e_mid[i] = 0.5 * (work[11][i] + work[0][i])
            constraint_rows(constraints, e_mid, C[1], J[1])
        else:
            J[1, :] = J[0]
        rows, columns = problem[19], problem[20]
        for k in range(rows.size):
            r[columns[k]] += J[1, k] * lam[rows[k]]
    return True


@njit(cache=True, error_model="numpy")
def _floor(problem, X, K, lam, work):
    """eps max(|K| |q| + |M| |q''| + |C_q^T| |lambda|): the round-off floor of r
    (``GeneralizedAlphaStep.floor``)."""
    indptr, indices, M = problem[15], problem[16], problem[17]
    q, qdd = X[0], X[3]
    n = q.size
    multiplier_forces = work[6]  # R, not needed again at this iterate
    multiplier_forces[:] = 0.0
    rows, columns, J = problem[19], problem[20], work[15][1]
    for k in range(rows.size):
        multiplier_forces[columns[k]] += abs(J[k]) * abs(lam[rows[k]])
    largest = 0.0
    for i in range(n):
        s = multiplier_forces[i]
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if j < n:
                s += abs(K[k]) * abs(q[j]) + abs(M[k]) * abs(qdd[j])
        largest = max(largest, s)
    return EPS * largest


@njit(cache=True, error_model="numpy")
def _stale(modified, kept_solves, clock, factor, h):
    """Whether the next solve factorizes whatever the contraction (``Factorization.stale``)."""
    return (not modified or not clock[3] == h or factor[0] >= kept_solves)


@njit(cache=True, error_model="numpy")
def _advance_unknowns(X, lam, X_last, lam_last, rates, scale, x):
    """(X, lambda) = (X_last, lambda_last) after the scaled increment x = (dq, scale dlambda)."""
    n = X.shape[1]
    for k in range(4):
        for i in range(n):
            X[k, i] = X_last[k, i] + rates[k] * x[i]
    for i in range(lam.size):
        lam[i] = lam_last[i] + x[n + i] / scale


@njit(cache=True, error_model="numpy")
def attempt(problem, solver, scheme, settings, state, multipliers, clock, counts, factor, h,
            t_new, full, work):
    """One Newton attempt of the step h from ``state`` to ``t_new``: 0 or a failure reason.

    The converged (q, v, a, q'') are left in ``work``'s X, lambda in its lambda.
    """
    am, af, beta, gamma = scheme[0], scheme[1], scheme[2], scheme[3]
    tol, max_iterations, modified = settings[3], int(settings[4]), settings[5] > 0
    force_scale, length, constraint_scale = settings[7], settings[8], settings[16]
    divergence, contraction, kept_solves, backtrack_limit = (settings[9], settings[10],
                                                             settings[11], settings[12])
    energy_conserving = settings[15] > 0
    X, X_last, R, K, r, x, S = work[4], work[5], work[6], work[7], work[8], work[9], work[10]
    lam, lam_last, C, J = work[12], work[13], work[14], work[15]
    q, v, a, qdd = state[0], state[1], state[2], state[3]
    n, m = q.size, lam.size
    if energy_conserving:  # EnergyConservingStep: X = (q, v, acc, acc), rows times h^2/2
        scale = h * h / 2
        rates = (1.0, 2 / h, 1 / scale, 1 / scale)
        mass_factor, hessian_factor = 1.0, scale / 2  # d(C_q(q_m)^T lambda)/dq = H / 2
        csr_product(problem[4], problem[5], problem[6], q, work[11])  # e_n = T q_n + g
        work[11][:] += problem[7]
        for i in range(n):  # the predictor: the last step's acceleration
            X[0, i] = q[i] + h * v[i] + scale * qdd[i]
            X[1, i] = v[i] + h * qdd[i]
            X[2, i] = qdd[i]
            X[3, i] = qdd[i]
    else:  # GeneralizedAlphaStep
        scale = beta * h * h
        rates = (1.0, gamma / (beta * h), 1 / scale, (1 - am) / (scale * (1 - af)))
        mass_factor, hessian_factor = (1 - am) / (1 - af), scale
        for i in range(n):  # the predictor: q''_{n+1} = q''_n
            a_new = (qdd[i] - am * a[i]) / (1 - am)
            X[0, i] = q[i] + h * v[i] + h * h * ((0.5 - beta) * a[i] + beta * a_new)
            X[1, i] = v[i] + h * ((1 - gamma) * a[i] + gamma * a_new)
            X[2, i] = a_new
            X[3, i] = qdd[i]
    lam[:] = multipliers  # lambda_{n+1} = lambda_n
    dq_norm, start, previous = np.inf, -1.0, -1.0
    have_last, backtracks = False, 0
    factor[0], factor[1] = 0, 0
    for iteration in range(max_iterations + 1):
        # the tangents only where a matrix will be factorized, and not at an iterate that the
        # increment test already accepts (the residual test then rarely fails)
        tangent = energy_conserving or (full or _stale(modified, kept_solves, clock, factor, h)
                                        ) and not (dq_norm <= tol * max(max_norm(X[0]), length))
        if not _evaluate(problem, tangent, energy_conserving, h, X, lam, R, K, r, counts, work):
            if not have_last or backtracks == backtrack_limit:
                return INADMISSIBLE
            backtracks += 1
            x *= 0.5  # halve the last increment (det F is continuous: the last iterate was fine)
            _advance_unknowns(X, lam, X_last, lam_last, rates, scale, x)
            dq_norm = np.inf
            continue
        at_X = tangent  # whether K holds the tangent at X
        if tangent:
            factor[2] = 1
        r_norm, C_norm = max_norm(r), max_norm(C[0])
        size = max(r_norm / force_scale, C_norm / constraint_scale)
        if not np.isfinite(size):
            return NONFINITE_RESIDUAL
        constraints_hold = C_norm <= tol * constraint_scale
        residual_converged = constraints_hold and r_norm <= tol * force_scale
        if constraints_hold and not residual_converged:
            if not at_X and factor[2] == 0:  # no tangent in this run yet (a restart)
                counts[0] += 1
                counts[1] += 1
                _forces(problem, True, X, h, R, K, work)
                at_X = True
            factor[2] = 1
            residual_converged = r_norm <= _floor(problem, X, K, lam, work)  # the last tangent
        if residual_converged and dq_norm <= tol * max(max_norm(X[0]), length):
            return 0
        if iteration == max_iterations:
            break
        if start < 0:
            start = size
        if size > divergence * max(start, 1.0):
            return DIVERGING
        refresh = full or (previous >= 0 and not residual_converged
                           and size > contraction * previous)
        if refresh or _stale(modified, kept_solves, clock, factor, h):
            clock[3] = np.nan
            if not at_X:
                counts[0] += 1
                counts[1] += 1
                _forces(problem, True, X, h, R, K, work)
            M = problem[17]
            for k in range(S.size):
                S[k] = mass_factor * M[k] + scale * K[k]
            if m:  # the Hessian term at lambda
                hessian = work[16]
                constraint_hessian(problem[18], lam, hessian)
                positions = problem[23]
                for k in range(positions.size):
                    S[positions[k]] += hessian_factor * hessian[k]
            if not energy_conserving and len(problem[25]) + len(problem[26]):
                D = work[21]
                for k in range(S.size):
                    S[k] += gamma * h * D[k]
            if m:  # [[..., C_q^T], [C_q, 0]]
                below, right = problem[21], problem[22]
                for k in range(below.size):
                    S[below[k]] += J[0, k]
                    S[right[k]] += J[1, k]
            counts[3] += 1
            if not factorize(solver, S):
                return SINGULAR
            clock[3] = h
            factor[0] = -(1 << 40)  # renewed in this attempt: no limit
        else:
            factor[1] = 1
            factor[0] += 1
        for i in range(n):
            x[i] = -scale * r[i]
        for i in range(m):
            x[n + i] = -C[0, i]
        solve(solver, x)
        counts[2] += 1
        if not np.isfinite(max_norm(x)):
            return NONFINITE_INCREMENT
        previous = size
        dq_norm = max_norm(x[:n])
        have_last = True
        X_last[:, :] = X
        lam_last[:] = lam
        _advance_unknowns(X, lam, X_last, lam_last, rates, scale, x)
    return NO_CONVERGENCE


@njit(cache=True, error_model="numpy")
def advance(planar, spatial, continua, damped_cables, damped_terms, arrays, solver, scheme,
            settings, stops, state, multipliers, clock, control, counts, factor, work):
    """Steps from ``state`` until a stop (module docstring): :data:`DONE`, :data:`STOP` or :data:`FAILED`.

    The ``problem`` tuple comes in parts, its typed lists (the three families
    of bodies and the two of damped bodies) and the arrays: numba unboxes a
    tuple that holds typed lists 50-100 times slower (150-260 us per call,
    measured) than the lists alone.
    """
    problem = (planar, spatial, continua) + arrays + (damped_cables, damped_terms)
    t_end, h, min_step, adaptive = settings[0], settings[1], settings[2], settings[6] > 0
    single = settings[14] > 0
    X = work[4]
    while clock[0] < t_end:
        t, step = clock[0], clock[1]
        rest = t_end - t
        if rest <= step * (1 + 1e-8):
            d, t_new = rest, t_end
        else:
            d, t_new = step, t + step
        reason = attempt(problem, solver, scheme, settings, state, multipliers, clock, counts,
                         factor, d, t_new, False, work)
        if reason != 0 and factor[1] == 1:  # a failed modified attempt is repeated by full Newton
            reason = attempt(problem, solver, scheme, settings, state, multipliers, clock, counts,
                             factor, d, t_new, True, work)
        if reason != 0:
            clock[3] = np.nan  # discard the factorization
            control[3] += 1
            if adaptive and d / 2 >= min_step:
                clock[1], control[0] = d / 2, 0
                if single:
                    return STOP
                continue
            clock[2], control[4] = d, reason
            return FAILED
        state[:, :] = X
        multipliers[:] = work[12]
        clock[0] = t_new
        control[1] += 1
        control[2] += 1
        if clock[1] < h:
            control[0] += 1
            if control[0] >= settings[13]:
                clock[1], control[0] = min(2 * clock[1], h), 0
        index = control[1]
        if (single or index % stops[0] == 0 or clock[0] == t_end
                or (stops[1] > 0 and index % stops[1] == 0)):
            return STOP if clock[0] < t_end else DONE
    return DONE
