"""The compiled kernel of a strain quadratic in the nodal vectors (ancf_fem.kernels.assumed_strain)
against its definition, the numpy forms of forms/assumed_strain.py.

On random tables (P symmetrised (q, 6, 8, 8), A (t, q, 6, 6) with and without zero entries, dx > 0,
a law per point D (q, 6, 6): random SPD matrices or isotropic laws of random moduli) and random
reference and deformed nodal vectors of three elements that share DOFs (so the scatter-add is
exercised), without enhanced strains (m = 0) and with m = 4 random ones (G (t, q, 6, 4), H^-1 of
forms.condensation_inverse): the energy, the global force (the forms' element forces scattered
here), the element tangents and the discrete gradient with its energy identity U(x) - U(x_n) =
f . (x - x_n); and the condensed energy as the minimum over alpha of a direct evaluation.
"""

from pathlib import Path

import numpy as np
import pytest

from ancf_fem.forms import assumed_strain as forms
from ancf_fem.forms.materials import isotropic_voigt
from ancf_fem.kernels import assumed_strain as kernels

from conftest import run_without_jit

N_FUNCTIONS, N_POINTS, N_ENHANCED = 8, 5, 4
#: Element nodes: element 1 shares four nodes with element 0 and two with element 2, element 2
#: one with element 0 (16 nodes, 48 DOFs, numbered in a random order).
NODES = np.array([[0, 1, 2, 3, 4, 5, 6, 7],
                  [9, 4, 10, 5, 11, 6, 12, 7],
                  [13, 14, 0, 12, 15, 8, 11, 3]])
# The kernel sums the forms' products in another order: sums of O(100) terms of mixed signs, so
# 1e-12 of the largest entry is round-off (see each test for the measured differences).
TOLERANCE = 1e-12


def relative(a, b):
    """max |a - b| / max |b|."""
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max()


def problem(seed, law="spd", sparse_A=False, m=0):
    """(term, dofs (t, 24), e0, e, e_previous): random tables and states (module docstring), m
    enhanced strains."""
    rng = np.random.default_rng(seed)
    t = NODES.shape[0]
    P = rng.standard_normal((N_POINTS, 6, N_FUNCTIONS, N_FUNCTIONS))
    P = 0.5 * (P + np.swapaxes(P, 2, 3))
    A = rng.standard_normal((t, N_POINTS, 6, 6))
    if sparse_A:  # the zero pattern of a shell frame, plus random zeros
        A[..., :3, 3:5] = 0.0
        A[rng.random(A.shape) < 0.3] = 0.0
    dx = rng.uniform(0.5, 1.5, (t, N_POINTS))
    if law == "spd":
        M = rng.standard_normal((N_POINTS, 6, 6))
        D = M @ np.swapaxes(M, 1, 2) + 6.0 * np.eye(6)
    else:
        D = np.stack([isotropic_voigt(E, nu) for E, nu in zip(rng.uniform(1.0, 3.0, N_POINTS),
                                                              rng.uniform(0.0, 0.45, N_POINTS))])
    G = rng.standard_normal((t, N_POINTS, 6, m))
    term = forms.QuadraticStrainTerm(D, P, A, dx, G)
    n_dofs = 3 * (NODES.max() + 1)
    numbering = rng.permutation(n_dofs)
    dofs = np.ascontiguousarray(numbering[3 * NODES[..., None] + np.arange(3)].reshape(t, -1),
                                dtype=np.int64)
    e0 = rng.standard_normal(n_dofs)
    e = e0 + 0.3 * rng.standard_normal(n_dofs)
    e_previous = e0 + 0.3 * rng.standard_normal(n_dofs)
    return term, dofs, e0, e, e_previous


def vectors(e, dofs):
    """The nodal vectors (t, n, 3) of the global coordinates e."""
    return e[dofs].reshape(dofs.shape[0], -1, 3)


def scatter(dofs, element_forces, n_dofs):
    """The global force of element forces (t, n, 3)."""
    f = np.zeros(n_dofs)
    np.add.at(f, dofs, element_forces.reshape(dofs.shape))
    return f


def tables(term, x0):
    """The kernel's table arguments (P, A, dx, x0 (t, 3n), D, G, H_inv) of a term."""
    return tuple(np.ascontiguousarray(a) for a in (
        term.P, term.A, term.dx, x0.reshape(x0.shape[0], -1), term.D, term.G,
        forms.condensation_inverse(term)))


def run(mode, term, dofs, e0, e, e_previous=None, f=None, K_local=None):
    """(U, f, K_local) of the kernel in ``mode`` (f and K_local as given, else fresh)."""
    n_local = dofs.shape[1]
    f = np.zeros(e.shape) if f is None else f
    if K_local is None:
        shape = (0 if mode == kernels.FORCE else dofs.shape[0], n_local, n_local)
        K_local = np.empty(shape)
    e_previous = e if e_previous is None else e_previous
    U = kernels.quadratic_strain_forces(mode, e, e_previous, dofs, *tables(term, vectors(e0, dofs)),
                                        f, K_local)
    return U, f, K_local


CASES = [(law, sparse_A, m) for m in (0, N_ENHANCED) for law in ("spd", "isotropic")
         for sparse_A in (False, True)]
IDS = [f"{law}{'-sparse-A' if sparse_A else ''}-m{m}" for law, sparse_A, m in CASES]


@pytest.mark.parametrize("law, sparse_A, m", CASES, ids=IDS)
def test_energy_force_and_tangent_reproduce_the_forms(law, sparse_A, m):
    """Measured (eight cases, three seeds each) at most 1.7e-15 (energy: at m = 4 the condensation's r.alpha / 2 removes 12-34 % of it), 1.8e-15 (force)
    and 1.1e-15 (tangent, the condensation's C^T H^-1 C included) relative to the largest
    entry."""
    for seed in range(3):
        term, dofs, e0, e, _ = problem(seed, law, sparse_A, m)
        x0, x = vectors(e0, dofs), vectors(e, dofs)
        U_forms = forms.strain_energy(term, x, x0)
        f_forms = scatter(dofs, forms.element_forces(term, x, x0), e.size)
        K_forms = forms.element_tangents(term, x, x0)
        # K_local is overwritten (not added into), f is added into
        start = np.random.default_rng(seed).standard_normal(e.size)
        K_local = np.full(K_forms.shape, np.nan)
        U, f, K = run(kernels.FORCE_AND_TANGENT, term, dofs, e0, e, f=start.copy(),
                      K_local=K_local)
        assert K is K_local
        assert abs(U - U_forms) < TOLERANCE * U_forms
        assert relative(f - start, f_forms) < TOLERANCE
        assert relative(K, K_forms) < TOLERANCE
        # summed from the upper triangle and mirrored: exactly symmetric
        np.testing.assert_array_equal(K, np.swapaxes(K, 1, 2))
        U_alone = kernels.quadratic_strain_energy(e, dofs, *tables(term, x0))
        assert abs(U_alone - U_forms) < TOLERANCE * U_forms


@pytest.mark.parametrize("law, sparse_A, m", CASES[:2] + CASES[4:6], ids=IDS[:2] + IDS[4:6])
def test_force_mode_leaves_the_element_matrices_alone(law, sparse_A, m):
    """FORCE: the same force and energy as FORCE_AND_TANGENT (the same sums, bit for bit); an empty
    K_local, or a full one left untouched."""
    term, dofs, e0, e, _ = problem(4, law, sparse_A, m)
    U, f, K = run(kernels.FORCE, term, dofs, e0, e)
    assert K.shape == (0, dofs.shape[1], dofs.shape[1])
    U_tangent, f_tangent, _ = run(kernels.FORCE_AND_TANGENT, term, dofs, e0, e)
    assert U == U_tangent
    np.testing.assert_array_equal(f, f_tangent)
    untouched = np.full((dofs.shape[0], dofs.shape[1], dofs.shape[1]), np.nan)
    run(kernels.FORCE, term, dofs, e0, e, K_local=untouched)
    assert np.isnan(untouched).all()


@pytest.mark.parametrize("m", (0, N_ENHANCED))
def test_reference_state_is_stress_free(m):
    """At e0 the strain is computed from the displacement u = x - x0 = 0: no energy and no force,
    exactly (a difference of the current and reference metrics would leave round-off of the size
    of the squared positions); the tangent is the reference's."""
    term, dofs, e0, _, _ = problem(5, m=m)
    x0 = vectors(e0, dofs)
    U, f, K = run(kernels.FORCE_AND_TANGENT, term, dofs, e0, e0)
    assert U == 0.0
    np.testing.assert_array_equal(f, 0.0)
    assert relative(K, forms.element_tangents(term, x0, x0)) < TOLERANCE


@pytest.mark.parametrize("law, sparse_A, m", CASES, ids=IDS)
def test_discrete_gradient_reproduces_the_forms_and_its_energy_identity(law, sparse_A, m):
    """Measured (eight cases, three seeds each) at most 1.1e-15 (force) and 1.0e-15 (tangent)
    relative to the largest entry, and |U(x) - U(x_n) - f . (x - x_n)| at most 3.2e-16 of
    U(x) + U(x_n) (bounded by the round-off of U, as above)."""
    for seed in range(3):
        term, dofs, e0, e, e_previous = problem(seed, law, sparse_A, m)
        x0, x, x_previous = (vectors(v, dofs) for v in (e0, e, e_previous))
        f_forms, K_forms = forms.discrete_gradient(term, x_previous, x, x0)
        f_forms = scatter(dofs, f_forms, e.size)
        U, f, K = run(kernels.DISCRETE_GRADIENT, term, dofs, e0, e, e_previous,
                      K_local=np.full(K_forms.shape, np.nan))
        assert relative(f, f_forms) < TOLERANCE
        assert relative(K, K_forms) < TOLERANCE
        assert np.abs(K - np.swapaxes(K, 1, 2)).max() > 1e-3 * np.abs(K).max()  # not symmetric
        # the energy returned is U(x); the identity
        U_forms = forms.strain_energy(term, x, x0)
        assert abs(U - U_forms) < TOLERANCE * U_forms
        U_previous = kernels.quadratic_strain_energy(e_previous, dofs, *tables(term, x0))
        scale = U + U_previous
        assert abs(U - U_previous - f @ (e - e_previous)) < TOLERANCE * scale


@pytest.mark.parametrize("m", (0, N_ENHANCED))
def test_discrete_gradient_at_equal_states_is_the_force_and_half_the_tangent(m):
    """x_n = x: f(x, x) = f(x) and d f(x_n, x)/dx = K(x) / 2 (each half of the Hessian goes to one
    argument). Measured 0 (force) and 9.2e-17 (tangent) relative."""
    term, dofs, e0, e, _ = problem(6, "isotropic", True, m)
    _, f, K = run(kernels.FORCE_AND_TANGENT, term, dofs, e0, e)
    _, f_gradient, K_gradient = run(kernels.DISCRETE_GRADIENT, term, dofs, e0, e, e.copy())
    assert relative(f_gradient, f) < TOLERANCE
    assert relative(K_gradient, 0.5 * K) < TOLERANCE


@pytest.mark.parametrize("law", ("spd", "isotropic"))
def test_condensed_energy_is_the_minimum_over_the_enhanced_parameters(law):
    """Directly in numpy: U(alpha) = sum_t sum_q dx (E + G alpha_t).D (E + G alpha_t) / 2 at the
    forms' strains' alpha* = -H^-1 r (numpy's solve) equals the kernel's energy (measured 1.8e-16
    relative), and each perturbation d (0.1 %, 1 %, 10 % of max |alpha*|, raising U by 5e-7 to
    3e-2 of it) raises it by exactly sum_t d_t.H_t d_t / 2 (U quadratic in alpha, its gradient
    zero at alpha*; measured at most 1.7e-15 of U)."""
    term, dofs, e0, e, _ = problem(7, law, True, N_ENHANCED)
    x0, x = vectors(e0, dofs), vectors(e, dofs)
    U, _, _ = run(kernels.FORCE, term, dofs, e0, e)
    E = forms.strain(term, x, x0)

    def uncondensed(alpha):
        strain = E + np.einsum("tqwm,tm->tqw", term.G, alpha)
        return 0.5 * np.einsum("tq,tqv,qvw,tqw->", term.dx, strain, term.D, strain)

    H = np.einsum("tq,tqvm,qvw,tqwk->tmk", term.dx, term.G, term.D, term.G)
    r = np.einsum("tq,tqvm,qvw,tqw->tm", term.dx, term.G, term.D, E)
    alpha = -np.linalg.solve(H, r[..., None])[..., 0]
    assert abs(uncondensed(alpha) - U) < TOLERANCE * U
    assert U < 0.9 * uncondensed(np.zeros_like(alpha))  # the enhanced strains do relax it
    rng = np.random.default_rng(7)
    for size in (1e-3, 1e-2, 1e-1):
        d = size * np.abs(alpha).max() * rng.standard_normal(alpha.shape)
        rise = 0.5 * np.einsum("tm,tmk,tk->", d, H, d)
        assert rise > 1e3 * TOLERANCE * U  # above the round-off of U
        assert uncondensed(alpha + d) > U
        assert abs(uncondensed(alpha + d) - U - rise) < TOLERANCE * U


def test_kernel_runs_as_plain_python():
    """NUMBA_DISABLE_JIT=1 (coverage, debugging): the same numbers as the forms, with and without
    enhanced strains."""
    script = (
        "import sys\n"
        "sys.path.insert(0, {tests!r})\n"
        "from test_kernels_assumed_strain import *\n"
        "for m in (0, N_ENHANCED):\n"
        "    term, dofs, e0, e, e_previous = problem(0, 'isotropic', True, m)\n"
        "    x0, x, x_previous = (vectors(v, dofs) for v in (e0, e, e_previous))\n"
        "    U, f, K = run(kernels.FORCE_AND_TANGENT, term, dofs, e0, e)\n"
        "    assert abs(U - forms.strain_energy(term, x, x0)) < 1e-12 * U\n"
        "    assert relative(f, scatter(dofs, forms.element_forces(term, x, x0), e.size)) < 1e-12\n"
        "    assert relative(K, forms.element_tangents(term, x, x0)) < 1e-12\n"
        "    _, f, K = run(kernels.DISCRETE_GRADIENT, term, dofs, e0, e, e_previous)\n"
        "    f_forms, K_forms = forms.discrete_gradient(term, x_previous, x, x0)\n"
        "    assert relative(f, scatter(dofs, f_forms, e.size)) < 1e-12\n"
        "    assert relative(K, K_forms) < 1e-12\n"
        "print('ok')\n").format(tests=str(Path(__file__).parent))
    assert run_without_jit(script, timeout=300).strip() == "ok"
