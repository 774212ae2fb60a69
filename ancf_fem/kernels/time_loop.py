"""The compiled step loop of the generalized-alpha family (generalized-alpha, HHT, Newmark) and of
the energy-conserving scheme.

The same steps, Newton iterations and convergence tests as the Python loop
(:func:`ancf_fem.solvers.integrate` with :mod:`ancf_fem.solvers.step`,
:mod:`ancf_fem.solvers.generalized_alpha` and
:mod:`ancf_fem.solvers.energy_conserving`; their docstrings are the
specification), for a reduced system whose parts are all compiled
(:mod:`ancf_fem.model.assembly.compiled_model`):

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

* ``problem``: the tuple of :func:`ancf_fem.model.assembly.compiled_model.CompiledModel.problem`;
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
* ``work``: the scratch arrays of :meth:`ancf_fem.model.assembly.compiled_model.CompiledModel.work`.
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
def _add_product(indptr, indices, data, x, y):
    """y += A x for the CSR matrix (indptr, indices, data)."""
    for i in range(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        y[i] += s


@njit(cache=True, error_model="numpy")
def reduced_forces(forces, tangent, q, R, K, scratch):
    """R(q) into ``R`` and, if ``tangent``, the values of T^T K T in the iteration pattern into ``K``.

    ``forces`` is ``problem[:15]`` (the bodies, T, g, T^T, f_ext, the map
    P); ``scratch`` (e, f, data, info, e_n) of ``work``. Without damping
    (:func:`add_damping` adds it). With the coordinates e_n of the step's
    start (not empty: the energy-conserving scheme) R and K are those of the
    discrete gradient f(e_n, e). Returns False for an inadmissible state
    (info holds where).

    The functions called at every Newton iteration take these small tuples
    and arrays, not the ``problem`` and ``work`` tuples: numba counts a
    reference to every array of a tuple that a function binds, and that cost
    4.4 us of a 16.7 us iteration (measured) with the whole tuples.
    """
    e, f, data, info, e_n = scratch
    csr_product(forces[4], forces[5], forces[6], q, e)
    e += forces[7]
    f[:] = 0.0
    if tangent:
        data[:] = 0.0
    if not system_forces(tangent, forces[0], forces[1], forces[2], forces[3], e, f, data, info,
                         e_n):
        return False
    f -= forces[11]
    csr_product(forces[8], forces[9], forces[10], f, R)
    if tangent:
        csr_product(forces[12], forces[13], forces[14], data, K)
    return True


@njit(cache=True, error_model="numpy")
def add_damping(damping, tangent, v, h, R, K, scratch):
    """Add T^T f_d of the Kelvin-Voigt force to R and, if ``tangent``, its position Jacobian to
    K, and write D = T^T (d f_d / d e') T into D (iteration pattern).

    ``damping``: the damped cables and terms, the system tangent's indptr,
    T, T^T, P (CSR each) and g'; ``scratch``: e, e_n, e_mid, e', f_d, the
    two Jacobians' system values, D, info. Generalized-alpha: f_d(e, e')
    with e' = T v + g'. The energy-conserving step (e_n not empty):
    f_d(e_m, (e - e_n) / h) at the midpoint, whose derivative in e is
    K_d / 2 + C / h (``ReducedSystem.discrete_gradient_forces``).
    """
    cables, terms, indptr = damping[0], damping[1], damping[2]
    e, e_n, e_mid, edot, f_d, dK, dC, D, info = scratch
    energy_conserving = e_n.size > 0
    if energy_conserving:
        for i in range(e.size):
            e_mid[i] = 0.5 * (e_n[i] + e[i])
            edot[i] = (e[i] - e_n[i]) / h
    else:
        csr_product(damping[3], damping[4], damping[5], v, edot)
        edot += damping[12]
    f_d[:] = 0.0
    if tangent:
        dK[:] = 0.0
        dC[:] = 0.0
    if not system_damping(tangent, cables, terms, indptr, e_mid if energy_conserving else e,
                          edot, f_d, dK, dC, info):
        return False
    _add_product(damping[6], damping[7], damping[8], f_d, R)
    if tangent:
        if energy_conserving:
            for k in range(dK.size):
                dK[k] = 0.5 * dK[k] + dC[k] / h
        else:
            csr_product(damping[9], damping[10], damping[11], dC, D)
        _add_product(damping[9], damping[10], damping[11], dK, K)
    return True


@njit(cache=True, error_model="numpy")
def _mass_product(indptr, indices, M, qdd, r):
    """r = M q'' on the rows and columns of q of the iteration pattern (the first r.size)."""
    n = r.size
    for i in range(n):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if j < n:
                s += M[k] * qdd[j]
        r[i] = s


@njit(cache=True, error_model="numpy")
def _multiplier_forces(constraints, rows, columns, e, e_n, e_mid, C, J, lam, r):
    """C and the C_q values at the coordinates e (row 0 of C, J); with e_n of the step's start
    (not empty: the energy-conserving scheme) also at the midpoint e_mid = (e_n + e) / 2 (row
    1; else row 1 = row 0); then r += C_q^T lambda with the row-1 values (where the
    multipliers act)."""
    constraint_rows(constraints, e, C[0], J[0])
    if e_n.size:
        for i in range(e.size):
            e_mid[i] = 0.5 * (e_n[i] + e[i])
        constraint_rows(constraints, e_mid, C[1], J[1])
    else:
        J[1, :] = J[0]
    for k in range(rows.size):
        r[columns[k]] += J[1, k] * lam[rows[k]]


@njit(cache=True, error_model="numpy")
def _floor(indptr, indices, M, K, X, rows, columns, J, lam, scratch):
    """eps max(|K| |q| + |M| |q''| + |C_q^T| |lambda|): the round-off floor of r
    (``GeneralizedAlphaStep.floor``), C_q^T from the values J where the multipliers act."""
    q, qdd = X[0], X[3]
    n = q.size
    scratch[:] = 0.0
    for k in range(rows.size):
        scratch[columns[k]] += abs(J[k]) * abs(lam[rows[k]])
    largest = 0.0
    for i in range(n):
        s = scratch[i]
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
    e, e_n, e_mid = work[0], work[11], work[17]
    indptr, indices, M = problem[15], problem[16], problem[17]
    constraints, rows, columns = problem[18], problem[19], problem[20]
    damped = len(problem[25]) + len(problem[26]) > 0
    forces, scratch = problem[:15], (e, work[1], work[2], work[3], e_n)
    damping = (problem[25], problem[26], problem[3], *problem[4:7], *problem[8:11],
               *problem[12:15], problem[24])
    damping_scratch = (e, e_n, e_mid, work[18], work[19], work[20], work[21], work[22], work[3])
    q, v, a, qdd = state[0], state[1], state[2], state[3]
    n, m = q.size, lam.size
    if energy_conserving:  # EnergyConservingStep: X = (q, v, acc, acc), rows times h^2/2
        scale = h * h / 2
        rates = (1.0, 2 / h, 1 / scale, 1 / scale)
        mass_factor, hessian_factor = 1.0, scale / 2  # d(C_q(q_m)^T lambda)/dq = H / 2
        csr_product(problem[4], problem[5], problem[6], q, e_n)  # e_n = T q_n + g
        e_n += problem[7]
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
        counts[0] += 1  # r = M q'' + R + C_q^T lambda and C at the iterate (X, lambda)
        if tangent:
            counts[1] += 1
        if not (reduced_forces(forces, tangent, X[0], R, K, scratch) and (
                not damped or add_damping(damping, tangent, X[1], h, R, K, damping_scratch))):
            if not have_last or backtracks == backtrack_limit:
                return INADMISSIBLE
            backtracks += 1
            x *= 0.5  # halve the last increment (det F is continuous: the last iterate was fine)
            _advance_unknowns(X, lam, X_last, lam_last, rates, scale, x)
            dq_norm = np.inf
            continue
        _mass_product(indptr, indices, M, X[3], r)
        r += R
        if m:
            _multiplier_forces(constraints, rows, columns, e, e_n, e_mid, C, J, lam, r)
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
                reduced_forces(forces, True, X[0], R, K, scratch)
                if damped:
                    add_damping(damping, True, X[1], h, R, K, damping_scratch)
                at_X = True
            factor[2] = 1
            # the last tangent's floor; R (not needed again at this iterate) as scratch
            residual_converged = r_norm <= _floor(indptr, indices, M, K, X, rows, columns, J[1],
                                                  lam, R)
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
                reduced_forces(forces, True, X[0], R, K, scratch)
                if damped:
                    add_damping(damping, True, X[1], h, R, K, damping_scratch)
            for k in range(S.size):
                S[k] = mass_factor * M[k] + scale * K[k]
            if m:  # the Hessian term at lambda
                hessian = work[16]
                constraint_hessian(constraints, lam, hessian)
                positions = problem[23]
                for k in range(positions.size):
                    S[positions[k]] += hessian_factor * hessian[k]
            if damped and not energy_conserving:
                D = work[22]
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
