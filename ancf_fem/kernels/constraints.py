"""Quadratic and linear constraints kept with multipliers, in the independent coordinates (compiled).

Every built-in constraint kept with multipliers (rigid-body orthonormality,
distances: :class:`~ancf_fem.model.system.nonlinear_constraints.QuadraticConstraint`;
linear rows with ``eliminate=False``:
:class:`~ancf_fem.model.system.nonlinear_constraints.LinearRows`) has rows

    C_k(x) = x^T H_k x / 2 + b_k . x + c_k,    x = e[I],

so C_x = H_k x + b_k and d(C_x^T lambda)/dx = sum_k lambda_k H_k (zero for
linear rows). With e = T q + g and the dense block T_c = T[I, columns] of
:class:`~ancf_fem.model.system.constraint_blocks.ConstraintBlocks` the reduced
Jacobian rows are C_x T_c and the Hessian term T_c^T (sum_k lambda_k H_k) T_c,
in the fixed patterns of that class (the Python loop's reference).

The ``constraints`` tuple: ``table`` (blocks, 10) int64 with, per
constraint, p = |I|, n_c = |columns|, the starts of its I in ``indices``
and of T_c (p x n_c, row-major) in ``T_blocks``, its first row in C and
its number of rows, the start of its H_k (rows x p x p; -1: linear) in
``H``, of its b_k (rows x p) in ``b``, of its C_q values (rows x n_c) and
of its Hessian term (n_c x n_c) in the flat outputs; then ``indices``,
``T_blocks``, ``H``, ``b``, ``c`` (m) and a scratch vector of at least
max(p^2 + p n_c) entries.
"""

from numba import njit

P, N_C, I0, T0, ROW0, ROWS, H0, B0, J0, HESSIAN0 = range(10)


@njit(cache=True, error_model="numpy")
def constraint_rows(constraints, e, C, J):
    """C (m) and the values of C_q (``ConstraintBlocks.jacobian``'s order) at the coordinates e."""
    table, indices, T_blocks, H, b, c, scratch = constraints
    for block in range(table.shape[0]):
        p, n_c, i0, t0 = table[block, P], table[block, N_C], table[block, I0], table[block, T0]
        h0, b0, j0 = table[block, H0], table[block, B0], table[block, J0]
        for row in range(table[block, ROWS]):
            value = c[table[block, ROW0] + row]
            for j in range(p):  # the gradient H_k x + b_k into scratch, C_k = x . (H_k x / 2 + b_k) + c_k
                linear = b[b0 + row * p + j]
                quadratic = 0.0
                if h0 >= 0:
                    start = h0 + (row * p + j) * p
                    for i in range(p):
                        quadratic += H[start + i] * e[indices[i0 + i]]
                scratch[j] = quadratic + linear
                value += e[indices[i0 + j]] * (0.5 * quadratic + linear)
            C[table[block, ROW0] + row] = value
            for col in range(n_c):
                s = 0.0
                for j in range(p):
                    s += scratch[j] * T_blocks[t0 + j * n_c + col]
                J[j0 + row * n_c + col] = s


@njit(cache=True, error_model="numpy")
def constraint_hessian(constraints, lam, out):
    """The Hessian term T_c^T (sum_k lambda_k H_k) T_c of every quadratic block into ``out``
    (n_c x n_c per block, row-major; linear blocks have none)."""
    table, _, T_blocks, H, _, _, scratch = constraints
    for block in range(table.shape[0]):
        h0 = table[block, H0]
        if h0 < 0:
            continue
        p, n_c, t0, row0 = table[block, P], table[block, N_C], table[block, T0], table[block, ROW0]
        for k in range(p * p):  # W = sum_k lambda_k H_k
            s = 0.0
            for row in range(table[block, ROWS]):
                s += lam[row0 + row] * H[h0 + row * p * p + k]
            scratch[k] = s
        for i in range(p):  # Y = W T_c after W
            for col in range(n_c):
                s = 0.0
                for j in range(p):
                    s += scratch[i * p + j] * T_blocks[t0 + j * n_c + col]
                scratch[p * p + i * n_c + col] = s
        start = table[block, HESSIAN0]
        for a in range(n_c):  # T_c^T Y
            for col in range(n_c):
                s = 0.0
                for i in range(p):
                    s += T_blocks[t0 + i * n_c + a] * scratch[p * p + i * n_c + col]
                out[start + a * n_c + col] = s
