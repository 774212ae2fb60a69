"""The compiled load stepping and Newton iterations of the static solver.

The same load steps, Newton iterations, convergence tests, backtracking and
step control as the Python loop of :func:`ancf_fem.solvers.static.solve_static`
(its docstring is the specification), for one body whose internal force is a
compiled kernel, on its free coordinates q (the others held fixed; the model
of :func:`ancf_fem.model.assembly.compiled_model.compiled_body`):

    R(q, lam) = f_int(q) - lam f_ext_free,    K = d f_int / d q,

f_ext_free constant (dead loads, no state load). Python
(:mod:`ancf_fem.solvers.compiled_static`) calls :func:`start_state` once,
:func:`load_steps` until it returns :data:`DONE` or :data:`FAILED`, and
:func:`positive_beyond_threshold` for the stability of the result.

The bodies' typed lists travel as three arguments ``planar``, ``spatial``,
``continua`` and the rest of the ``problem`` tuple
(:meth:`~ancf_fem.model.assembly.compiled_model.CompiledModel.problem`) as
``arrays = problem[3:]``: numba types a tuple that holds typed lists about
100 times slower than the lists alone (150-260 against 2-4 us a call,
measured), which would cost more than the whole solve of a small model.

Arrays (n free coordinates, nnz the entries of the tangent's pattern):

* ``solver``: the tuple of :mod:`ancf_fem.kernels.iteration_matrix` (symmetric);
* ``pattern``: (rows, transpose, diagonal) int64: the row of every entry, the
  entry of its transpose (nnz,), and the entry of each diagonal element, -1 if
  none (n,), for :func:`positive_beyond_threshold`;
* ``settings`` (11,): min_step, max_step, residual tolerance (absolute:
  residual_tol F), increment_tol, force scale F, divergence_factor,
  max_iterations, desired_iterations, max_growth, keep_history (0/1), and
  :data:`ancf_fem.solvers.static.MAX_BACKTRACKS`;
* ``clock`` (4,): load factor lam, step, and after a failure the residual norm
  and the size of the failed step;
* ``control`` (6,) int64: accepted steps of this chunk (in ``levels`` and
  ``counts``), total iterations, rejected steps, after a rejection (0/1),
  failure reason (:data:`REASONS`), whether ``bad_step`` holds an
  inadmissible trial met since the last accepted step (0/1);
* ``levels`` (capacity,), ``counts`` (capacity,) int64: the accepted load
  levels and their iterations, from 0 in every chunk;
* ``state``: (q, R, K, q_it, R_it, K_it, trial, de, r, scratch, bad_attempt,
  bad_step, f_ext_free, S): the converged state (q, f_int free, tangent
  values), the iterate, the trial, the increment, the residual, a scratch
  n-vector, the last inadmissible trial of the attempt and of the load step
  (which the driver hands to the Python assembly for its message), the load,
  and an nnz scratch;
* ``work``: the scratch tuple of
  :meth:`~ancf_fem.model.assembly.compiled_model.CompiledModel.work`.
"""

import numpy as np
from numba import njit

from .banded import cholesky_banded_factor, scatter_band
from .iteration_matrix import factorize, solve
from .time_loop import reduced_forces

#: Return codes of :func:`load_steps` (:data:`NONFINITE_TRIAL` also one of :func:`newton_attempt`).
DONE, STOP, FAILED, NONFINITE_TRIAL = 0, 1, 2, 7
#: Failure reasons of a Newton attempt (``control[4]``), as the Python loop words them, and the
#: reasons whose attempt carries the message of its last inadmissible trial.
REASONS = {1: "singular stiffness matrix", 2: "non-finite increment", 3: "inadmissible state",
           4: "non-finite residual", 5: "diverging residual", 6: "iteration limit reached"}
SINGULAR, NONFINITE_INCREMENT, INADMISSIBLE, NONFINITE_RESIDUAL, DIVERGING, ITERATION_LIMIT = (
    1, 2, 3, 4, 5, 6)
#: Codes of :func:`start_state`.
START_POSITIVE, START_UNCERTIFIED, START_INADMISSIBLE, START_NONFINITE = 0, 1, 2, 3
EPS = np.finfo(np.float64).eps
TINY = np.finfo(np.float64).tiny


@njit(cache=True, error_model="numpy")
def free_forces(planar, spatial, continua, arrays, tangent, q, R, K, work):
    """f_int at q into R (and the tangent values into K); False for an inadmissible state."""
    return reduced_forces((planar, spatial, continua) + arrays[:12], tangent, q, R, K,
                          (work[0], work[1], work[2], work[3], work[11]))


@njit(cache=True, error_model="numpy")
def norm2(x):
    """||x||_2 (inf when a sum of squares overflows, NaN propagates)."""
    s = 0.0
    for value in x:
        s += value * value
    return np.sqrt(s)


@njit(cache=True, error_model="numpy")
def all_finite(x):
    """Whether every entry of x is finite."""
    for value in x:
        if not np.isfinite(value):
            return False
    return True


@njit(cache=True, error_model="numpy")
def residual(R, f_ext_free, lam, r):
    """r = R - lam f_ext_free; returns ||r||_2."""
    for i in range(r.size):
        r[i] = R[i] - lam * f_ext_free[i]
    return norm2(r)


@njit(cache=True, error_model="numpy")
def round_off_floor(indptr, indices, K, q):
    """eps || |K| |q| ||_2 (K: values of the CSR pattern): the residual change from rounding q."""
    s = 0.0
    for i in range(indptr.size - 1):
        row = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            row += abs(K[k]) * abs(q[indices[k]])
        s += row * row
    return EPS * np.sqrt(s)


@njit(cache=True, error_model="numpy")
def positive_beyond_threshold(solver, pattern, K, zero_tol, S, scratch):
    """Whether every eigenvalue of S = D sym(K) D exceeds zero_tol ||S||_inf (a band Cholesky).

    The test that :func:`ancf_fem.stability.inertia` makes first (its
    ``_exceeds``): D = diag(|K_ii|)^-1/2 (1 where K_ii = 0), sym(K) = (K +
    K^T) / 2, and a Cholesky factor of S - t I with t = zero_tol ||S||_inf
    (the largest absolute row sum) proves the counts (0 negative, 0 zero, n
    positive). False means "not proved" (the caller counts by
    :func:`~ancf_fem.stability.inertia`), also where a diagonal entry is
    missing from the pattern. S (nnz,) and scratch (n,) are overwritten, and
    the solver's Cholesky band (its last factor is gone).
    """
    rows, transpose, diagonal = pattern
    n = diagonal.size
    for i in range(n):
        if diagonal[i] < 0:
            return False
        d = abs(K[diagonal[i]])
        scratch[i] = 1.0 / np.sqrt(d if d > 0 else 1.0)
    for k in range(S.size):
        t = transpose[k]
        S[k] = scratch[rows[k]] * (0.5 * (K[k] + K[t])) * scratch[rows[t]]
    scratch[:] = 0.0  # now the absolute row sums
    for k in range(S.size):
        scratch[rows[k]] += abs(S[k])
    largest = 0.0
    for i in range(n):
        if scratch[i] > largest:
            largest = scratch[i]
    threshold = zero_tol * largest
    for i in range(n):
        S[diagonal[i]] -= threshold
    band = solver[5]
    flat = band.reshape(-1)
    flat[:] = 0.0
    scatter_band(S, solver[1], flat)
    solver[8][0] = 0
    return cholesky_banded_factor(band) == 0


@njit(cache=True, error_model="numpy")
def start_state(planar, spatial, continua, arrays, solver, pattern, zero_tol, state, work):
    """f_int and K at the start q (``state``'s q, R, K); a code of the start.

    :data:`START_INADMISSIBLE` (``work``'s info says where),
    :data:`START_NONFINITE` (some entry of the full f_int, ``work[1]``, is not
    finite), else :data:`START_POSITIVE` when
    :func:`positive_beyond_threshold` proves the supports (no zero and no
    negative eigenvalue of K_ff) and :data:`START_UNCERTIFIED` when not.
    """
    q, R, K, scratch, S = state[0], state[1], state[2], state[9], state[13]
    if not free_forces(planar, spatial, continua, arrays, True, q, R, K, work):
        return START_INADMISSIBLE
    if not all_finite(work[1]):
        return START_NONFINITE
    if positive_beyond_threshold(solver, pattern, K, zero_tol, S, scratch):
        return START_POSITIVE
    return START_UNCERTIFIED


@njit(cache=True, error_model="numpy")
def newton_attempt(planar, spatial, continua, arrays, solver, settings, lam, state, work,
                   outcome):
    """Newton from the converged state to the load factor ``lam``: 0 (converged) or a reason.

    ``outcome`` (3,): the completed iterations, the last residual norm (inf
    after an inadmissible failure) and whether the attempt's message is that
    of its last inadmissible trial (``bad_attempt``). On convergence the
    iterate (q_it, R_it, K_it) holds the state. :data:`NONFINITE_TRIAL`: a
    trial state with non-finite coordinates (left in ``trial``).
    """
    q, R, K, q_it, R_it, K_it, trial, de, r, _, bad_attempt, _, f_ext_free, _ = state
    residual_abs_tol, increment_tol, force_scale = settings[2], settings[3], settings[4]
    divergence_factor, max_iterations, backtracks = settings[5], int(settings[6]), int(settings[10])
    indptr, indices = arrays[12], arrays[13]  # the tangent's pattern
    r_norm = residual(R, f_ext_free, lam, r)
    r_limit = divergence_factor * max(r_norm, force_scale)
    met_inadmissible = False
    outcome[2] = 0.0
    for it in range(1, max_iterations + 1):
        outcome[0], outcome[1] = it - 1, r_norm
        base, matrix = (q, K) if it == 1 else (q_it, K_it)
        if not factorize(solver, matrix):
            return SINGULAR
        for i in range(r.size):
            de[i] = -r[i]
        solve(solver, de)
        if not all_finite(de):
            return NONFINITE_INCREMENT
        length, admissible = 1.0, False
        for _ in range(backtracks + 1):
            for i in range(de.size):
                trial[i] = base[i] + length * de[i]
            if not all_finite(trial):
                return NONFINITE_TRIAL
            if free_forces(planar, spatial, continua, arrays, True, trial, R_it, K_it, work):
                admissible = True
                break
            bad_attempt[:] = trial
            met_inadmissible = True
            length /= 2
        outcome[0] = it
        if met_inadmissible:
            outcome[2] = 1.0
        if not admissible:
            outcome[1] = np.inf
            return INADMISSIBLE
        q_it[:] = trial
        r_norm = residual(R_it, f_ext_free, lam, r)
        de_norm = length * norm2(de)
        outcome[1] = r_norm
        if not np.isfinite(r_norm):
            return NONFINITE_RESIDUAL
        e_scale = max(norm2(q_it), TINY)
        if (length == 1 and de_norm <= increment_tol * e_scale
                and (r_norm <= residual_abs_tol
                     or r_norm <= round_off_floor(indptr, indices, K_it, q_it))):
            return 0
        if r_norm > r_limit:
            return DIVERGING
    return ITERATION_LIMIT


@njit(cache=True, error_model="numpy")
def load_steps(planar, spatial, continua, arrays, solver, settings, clock, control, levels,
               counts, state, work):
    """Load steps from ``clock``'s (lam, step) on: :data:`DONE`, :data:`STOP`, :data:`FAILED`.

    :data:`STOP` when ``levels`` is full or, with keep_history, after every
    accepted step (q holds its state); :data:`FAILED` when a failed step's
    half is below min_step (``clock[2:4]``, ``control[4]`` say how);
    :data:`NONFINITE_TRIAL` as in :func:`newton_attempt`.
    """
    min_step, max_step = settings[0], settings[1]
    desired, max_growth, keep_history = settings[7], settings[8], settings[9] > 0
    q, R, K, q_it, R_it, K_it = state[0], state[1], state[2], state[3], state[4], state[5]
    bad_attempt, bad_step = state[10], state[11]
    outcome = np.zeros(3)
    lam, step = clock[0], clock[1]
    after_rejection = control[3] == 1
    control[0] = 0
    code = DONE
    while lam < 1.0:
        if control[0] == levels.size:
            code = STOP
            break
        rest = 1.0 - lam
        if rest <= min(1.5 * step, max_step):
            step = rest
        target = 1.0 if step == rest else lam + step
        reason = newton_attempt(planar, spatial, continua, arrays, solver, settings, target,
                                state, work, outcome)
        if reason == NONFINITE_TRIAL:
            code = NONFINITE_TRIAL
            break
        iterations = int(outcome[0])
        control[1] += iterations
        if reason == 0:
            lam = target
            q[:] = q_it
            R[:] = R_it
            K[:] = K_it
            levels[control[0]], counts[control[0]] = lam, iterations
            control[0] += 1
            control[5] = 0
            if not after_rejection:
                growth = min(max(desired / iterations, 1.0), max_growth)
                step = min(step * growth, max_step)
            after_rejection = False
            if keep_history:
                code = STOP
                break
            continue
        control[2] += 1
        if outcome[2] > 0 and reason != SINGULAR and reason != NONFINITE_INCREMENT:
            bad_step[:] = bad_attempt
            control[5] = 1
        if step / 2 < min_step:
            clock[2], clock[3], control[4] = outcome[1], step, reason
            code = FAILED
            break
        step /= 2
        after_rejection = True
    clock[0], clock[1] = lam, step
    control[3] = 1 if after_rejection else 0
    return code
