"""Linearized modal analysis about a static state: natural frequencies and mode shapes.

About a state q of a :class:`~ancf_fem.solvers.problem.DynamicProblem`
(joints eliminated, e = T q + g(t)), the small motions q + dq(t) of
M q'' + R(q, q', t) = 0 obey M dq'' + K dq = 0 with the constant mass
matrix M and the tangent K = dR/dq at (q, 0, t). Constraints kept with
multipliers (rigid bodies' orthonormality, distances, joints with
``eliminate=False``) restrict dq to their tangent space, where their
multipliers' forces add the Hessian term to K (:func:`_on_constraints`). Harmonic
motions dq = phi cos(omega t) solve the generalized symmetric eigenproblem

    K phi = lambda M phi,        lambda = omega^2,        phi^T M phi = 1.

K is the tangent of the nonlinear internal forces, so about a deformed or
prestressed equilibrium (from :func:`~ancf_fem.solvers.static.solve_static`)
it contains the geometric (initial stress) stiffness: tension raises the
bending frequencies, compression lowers them, and omega_1 -> 0 at a buckling
load. Damping (D = dR/dq') is left out: these are the undamped modes. The
analysis is meaningful about an equilibrium, R(q, 0, t) = 0; the result
reports ||R|| so that the caller can check it. The modes live in q;
:mod:`ancf_fem.model.output.mode_shapes` maps them to the bodies' absolute
coordinates (``mode_coordinates``) and writes them as VTU files
(``write_modes``).

Two methods give the modes (``method="auto"`` picks by size):

* ``"dense"`` (n <= :data:`DENSE_LIMIT`): LAPACK's ``eigh(K, M,
  subset_by_index=...)`` (Cholesky reduction of the pencil, then the
  symmetric tridiagonal eigensolver), robust for singular K (free bodies)
  and indefinite K (unstable states); O(n^3). Measured with one BLAS
  thread on 3243 cantilevers: 6 ms at n = 192, 13 ms at 384, 85 ms at 768,
  0.12 s at 960.
* ``"sparse"``: ARPACK's Lanczos in shift-invert mode,
  ``eigsh(K, k, M, sigma)``, on the operator (K - sigma M)^-1 M whose
  largest eigenvalues 1 / (lambda - sigma) belong to the lambda nearest the
  shift. With sigma < 0 below every eigenvalue, K - sigma M is positive
  definite even when K is singular, and the nearest ones are the lowest,
  rigid modes (lambda = 0) first. Lanczos separates the modes through
  1 / (lambda - sigma), which clusters when lambda << |sigma|, so the shift
  must not be large against the lowest elastic eigenvalue; the default is
  sigma = -:data:`SHIFT_FRACTION` lambda_ref (below). Measured on 3243 beams
  of 80 elements (960 and 972 coordinates, L/h = 100 and 1e3, clamped and
  free, 12 modes): shifts from -1e-8 to -1e-14 lambda_ref agree with the
  dense method to 1.2e-9 (L/h = 100) and 3e-8 (L/h = 1e3) in 0.02 to 0.05 s;
  -1e-6 lambda_ref lost a rigid mode of the free beam at L/h = 1e3, whose
  lowest bending eigenvalue is 1.9e-12 lambda_ref. Pass ``shift`` (in
  rad^2/s^2) for still more slender bodies.

The eigenvalues are the Rayleigh quotients lambda_i = phi_i^T K phi_i of the
M-normalized modes, not the eigenvalues that the solvers return. Those are
backward stable in the norm, |d lambda| of order eps lambda_max, and ANCF
bodies span many scales: the planar cable has axial modes at
lambda ~ E / (rho h_e^2) (h_e the element length), the 3243 beam section
modes at E / (rho h^2), so lambda_max / lambda_1 reaches 1e11 to 1e13 on
slender ones, and LAPACK's lowest eigenvalue of a clamped planar cable at
L/h = 1e3 with 64 elements was off by 6e-5 (relative), far above its
discretization error of 1e-9. The eigenvectors are accurate to
eps lambda_max / gap against the nearby modes (the high ones hardly mix in),
and the Rayleigh quotient squares that error; what is left is the
round-off of phi^T K phi itself, a cancellation in the bending terms that
grows about like eps (L / h_e)^4. Measured on that cable (omega, relative,
dense and sparse, one and two BLAS threads): 3e-12 at 16 elements, 1e-11 to
6e-11 at 32, 5e-10 at 64, where the discretization error is 5e-10 (the
round-off floor), for L/h = 100 and 1e3 alike.

Rigid modes (lambda = 0 exactly: unsupported motions, mechanisms) come out
as round-off. An eigenvalue counts as zero when |lambda| <= ``zero_tol``
lambda_ref with lambda_ref = max_i K_ii / M_ii, a Rayleigh quotient (so
lambda_ref <= lambda_max) of the order of the highest eigenvalue, and its
frequency is then reported as exactly 0. Measured: rigid modes at
|lambda| <= 2e-17 lambda_ref (free cables and 3243 beams, straight ones
off the origin and skew to the axes, a curved arc); the lowest elastic
eigenvalues at 1.9e-9 lambda_ref (free planar cable, L/h = 1e3, 32
elements), 2.3e-12 (free 3243 beam, L/h = 1e3) and 1.9e-13 (clamped 3243
beam, L/h = 1e3, 80 elements). The ratio falls like (h/L)^4 for the 3243,
so the default :data:`ZERO_TOL` = 1e-14 separates the two up to L/h of
about 2e3 for a clamped 3243 beam.

References: K.-J. Bathe, Finite Element Procedures (2nd ed., 2014), ch. 10-11
(the generalized eigenproblem, M-orthonormal modes, shifting for rigid
modes); R. B. Lehoucq, D. C. Sorensen and C. Yang, ARPACK Users' Guide
(SIAM 1998), sec. 3.2 (shift-invert spectral transformation).
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import LinAlgError, eigh, null_space
from scipy.sparse.linalg import eigsh

from ..threads import with_blas_thread_policy
from ..validation import number_in, positive_int, real

__all__ = ["DENSE_LIMIT", "SHIFT_FRACTION", "ZERO_TOL", "ModalResult", "modal_analysis"]

#: Up to this many coordinates ``method="auto"`` solves the eigenproblem densely.
DENSE_LIMIT = 500
#: Relative threshold |lambda| <= ZERO_TOL lambda_ref below which a mode counts as rigid.
ZERO_TOL = 1e-14
#: Default shift of the sparse method: sigma = -SHIFT_FRACTION lambda_ref.
SHIFT_FRACTION = 1e-12
#: Largest relative asymmetry ||K - K^T||_max / ||K||_max accepted as round-off.
SYMMETRY_TOL = 1e-8
METHODS = ("auto", "dense", "sparse")


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies and M-orthonormal mode shapes about the state ``q`` at time ``t``.

    Attributes (arrays read-only, modes in increasing order of lambda):

    eigenvalues : (k,)
        lambda = omega^2 [rad^2/s^2] as computed, round-off of rigid modes
        and negative values of unstable states included.
    angular_frequencies : (k,)
        omega [rad/s]: sqrt(lambda), exactly 0 for rigid modes, and
        -sqrt(-lambda) for an unstable mode (lambda < 0: the motion grows
        like exp(sqrt(-lambda) t)).
    frequencies : (k,)
        f = omega / (2 pi) [Hz], with the same signs.
    mode_shapes : (n, k)
        Columns phi_i in the independent coordinates q, phi^T M phi = I,
        each signed so that its entry of largest magnitude is positive.
    rigid : (k,) bool
        Modes counted as rigid (zero frequency).
    residuals : (k,)
        Backward errors ||K phi - lambda M phi||_2 / ((||K||_1 + |lambda| ||M||_1) ||phi||_2)
        (0 where K and lambda are both zero: a free rigid body); with kept constraints those
        of the eigenproblem on their tangent space.
    force_residual : float
        ||R(q, 0, t)||_2: zero (to the solver's tolerance) at an equilibrium.
    q, t, method, seconds
        The state, the time, ``"dense"`` or ``"sparse"`` and the cost of the
        eigensolution (assembly included).
    """

    eigenvalues: np.ndarray
    angular_frequencies: np.ndarray
    frequencies: np.ndarray
    mode_shapes: np.ndarray
    rigid: np.ndarray
    residuals: np.ndarray
    force_residual: float
    q: np.ndarray
    t: float
    method: str
    seconds: float

    @property
    def n_rigid(self):
        """Number of modes counted as rigid."""
        return int(np.count_nonzero(self.rigid))

    @property
    def n_unstable(self):
        """Number of modes with lambda < 0 beyond the zero threshold (an unstable state)."""
        return int(np.count_nonzero(self.angular_frequencies < 0))


@with_blas_thread_policy
def modal_analysis(problem, q, n_modes, t=0.0, *, shift=None, method="auto", zero_tol=ZERO_TOL):
    """The ``n_modes`` lowest modes of K phi = omega^2 M phi about the state ``q``.

    See the module docstring for the methods, the Rayleigh quotients and the
    rigid modes.

    Parameters
    ----------
    problem : DynamicProblem
        Constraints kept with multipliers (rigid-body orthonormality,
        distances, joints with ``eliminate=False``) restrict the modes to
        their tangent space at ``q`` (:func:`_on_constraints`): the dense
        method then runs on that space.
    q : array_like, shape (n_coordinates,)
        The state, e.g. ``problem.q0`` (the reference state) or the ``q`` of
        a :func:`~ancf_fem.solvers.static.solve_static` result of the
        reduced system.
    n_modes : int
        How many modes, 1 <= n_modes <= n_coordinates (the sparse method needs
        n_modes < n_coordinates).
    t : float
        Time of the state (loads, prescribed motions).
    shift : float < 0, optional
        Shift sigma [rad^2/s^2] of the sparse method; default
        -SHIFT_FRACTION lambda_ref. Not used by the dense method.
    method : {"auto", "dense", "sparse"}
    zero_tol : float in [0, 1]
        Relative zero threshold of the rigid modes, ``ZERO_TOL`` by default.

    Returns
    -------
    ModalResult
    """
    start = time.perf_counter()
    for name in ("n_coordinates", "n_constraints", "mass_matrix", "forces"):
        if not hasattr(problem, name):
            raise TypeError(f"problem: expected a DynamicProblem with {name}, got "
                            f"{type(problem).__name__}")
    n = int(problem.n_coordinates)
    q = _state(q, n)
    if problem.n_constraints and method == "sparse":
        raise ValueError("method: expected 'auto' or 'dense' for a problem with constraints kept "
                         "with multipliers (the modes on their tangent space are solved densely), "
                         "got 'sparse'")
    n_modes = positive_int("n_modes", n_modes)
    if method not in METHODS:
        raise ValueError(f"method: expected one of {METHODS}, got {method!r}")
    method = ("dense" if n <= DENSE_LIMIT else "sparse") if method == "auto" else method
    if n_modes > n or (method == "sparse" and n_modes >= n):
        bound = f"<= {n}" if method == "dense" else f"< {n} (the sparse method)"
        raise ValueError(f"n_modes: expected an integer {bound} for a problem with {n} "
                         f"coordinates, got {n_modes}")
    t = number_in("t", real("t", t), -np.inf)
    zero_tol = number_in("zero_tol", zero_tol, 0.0, 1.0, closed_low=True)
    if shift is not None:
        shift = real("shift", shift)
        if not (np.isfinite(shift) and shift < 0):
            raise ValueError(f"shift: expected a finite negative number (below every eigenvalue of "
                             f"a stable state), got {shift!r}")

    M = sp.csr_matrix(problem.mass_matrix(), dtype=float)
    R, K, _ = problem.forces(q, np.zeros(n), t)
    K = sp.csr_matrix(K, dtype=float)
    basis = None
    if problem.n_constraints:
        K, M, R, basis = _on_constraints(problem, q, t, R, K, M)
        method = "dense"
        if n_modes > basis.shape[1]:
            raise ValueError(f"n_modes: expected an integer <= {basis.shape[1]} (the dimension of "
                             f"the constraints' tangent space), got {n_modes}")
    K = _symmetric(K)
    scale = _reference_eigenvalue(K, M)
    if method == "dense":
        modes = _dense(K, M, n_modes)
    else:
        modes = _sparse(K, M, n_modes, -SHIFT_FRACTION * scale if shift is None else shift)
    modes = _normalized(modes, M)
    eigenvalues = np.einsum("ij,ij->j", modes, K @ modes)
    order = np.argsort(eigenvalues, kind="stable")
    eigenvalues, modes = eigenvalues[order], np.ascontiguousarray(modes[:, order])
    rigid = np.abs(eigenvalues) <= zero_tol * scale
    omega = np.where(rigid, 0.0, np.sign(eigenvalues) * np.sqrt(np.abs(eigenvalues)))
    residual = K @ modes - (M @ modes) * eigenvalues
    norms = (sp.linalg.norm(K, 1) + np.abs(eigenvalues) * sp.linalg.norm(M, 1)) \
        * np.linalg.norm(modes, axis=0)
    if basis is not None:  # the modes in q (M-orthonormal there too: N^T M N is the reduced M)
        modes = np.ascontiguousarray(_normalized(basis @ modes, problem.mass_matrix()))
    arrays = [eigenvalues, omega, omega / (2 * np.pi), modes, rigid,
              np.linalg.norm(residual, axis=0) / np.where(norms > 0, norms, 1.0), q]
    for array in arrays:
        array.flags.writeable = False
    return ModalResult(*arrays[:6], float(np.linalg.norm(R)), arrays[6], t, method,
                       time.perf_counter() - start)


def _state(q, n):
    """``q`` as a new finite float vector of shape (n,)."""
    try:
        q = np.array(q, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"q: expected an array of numbers, got {type(q).__name__}") from None
    if q.shape != (n,):
        raise ValueError(f"q: expected shape ({n},), got {q.shape}")
    if not np.all(np.isfinite(q)):
        raise ValueError(f"q: expected finite coordinates, got {np.count_nonzero(~np.isfinite(q))} "
                         "non-finite entries")
    return q


def _on_constraints(problem, q, t, R, K, M):
    """(K_N, M_N, R_N, N): the eigenproblem on the tangent space of the kept constraints.

    Small motions dq keep C_q dq = 0, so dq = N y with N an orthonormal
    basis of the null space of C_q (SVD). The multipliers are those that
    balance R best, C_q^T lambda = -R (least squares; exact at an
    equilibrium), and their forces stiffen the motion by the Hessian term
    H = d(C_q^T lambda)/dq: K_N = N^T (K + H) N, M_N = N^T M N. R_N = N^T R
    is what remains of the force off the equilibrium (its norm is the
    result's ``force_residual``).
    """
    _, C_q = problem.constraints(q, t)
    C_q = sp.csr_matrix(C_q).toarray()
    lam = np.linalg.lstsq(C_q.T, -np.asarray(R, dtype=float), rcond=None)[0]
    N = null_space(C_q)
    K = K + sp.csr_matrix(problem.constraint_hessian(q, lam, t), dtype=float)
    return (sp.csr_matrix(N.T @ (K @ N)), sp.csr_matrix(N.T @ (M @ N)), N.T @ R, N)


def _symmetric(K):
    """sym(K) = (K + K^T) / 2 after checking that K is symmetric to round-off.

    The tangent of a conservative system is symmetric; an asymmetry beyond
    SYMMETRY_TOL means a non-conservative (follower) force, whose vibration
    problem is not a symmetric eigenproblem.
    """
    largest = abs(K).max()
    asymmetry = abs(K - K.T).max()
    if asymmetry > SYMMETRY_TOL * largest:
        raise ValueError(f"problem: expected a symmetric tangent K (a conservative system), got "
                         f"max |K - K^T| / max |K| = {asymmetry / largest:.3g}")
    return ((K + K.T) * 0.5).tocsr()


def _reference_eigenvalue(K, M):
    """lambda_ref = max_i K_ii / M_ii over M_ii > 0: a Rayleigh quotient, <= lambda_max."""
    k, m = K.diagonal(), M.diagonal()
    if not np.all(m > 0):
        raise ValueError("problem: expected a positive definite mass matrix, got a diagonal entry "
                         f"{m.min():.3g} <= 0")
    return float(max(np.max(k / m), np.finfo(float).tiny))


def _dense(K, M, n_modes):
    """The modes of the lowest ``n_modes`` eigenvalues of the dense pencil (LAPACK)."""
    try:
        return eigh(K.toarray(), M.toarray(), subset_by_index=(0, n_modes - 1))[1]
    except LinAlgError as error:
        raise ValueError(f"problem: expected a positive definite mass matrix, the dense "
                         f"eigensolver failed ({error})") from None


def _sparse(K, M, n_modes, shift):
    """The modes of the ``n_modes`` eigenvalues nearest ``shift``: shift-invert Lanczos (ARPACK)."""
    return eigsh(sp.csc_matrix(K), n_modes, sp.csc_matrix(M), sigma=shift, which="LM")[1]


def _normalized(modes, M):
    """Columns scaled to phi^T M phi = 1, each with its largest-magnitude entry positive."""
    modes = modes / np.sqrt(np.einsum("ij,ij->j", modes, M @ modes))
    largest = modes[np.argmax(np.abs(modes), axis=0), np.arange(modes.shape[1])]
    return modes * np.sign(largest)
