"""A rigid body as an ANCF reference node (Shabana (2023), sec. 5.10).

The body has 12 coordinates e = [r, a1, a2, a3]: the position r of its
reference point and the columns of its orientation matrix A = [a1 a2 a3]. A
body point with body coordinates u (relative to the reference point) is at
r_P = r + A u = S(u) e, S(u) = [I3, u1 I3, u2 I3, u3 I3], linear in e; so the
mass matrix is constant and the rigidity is six quadratic constraints
a_i . a_j = delta_ij, kept with Lagrange multipliers.
"""

import numpy as np
from scipy.sparse import csr_matrix

from ...validation import float_array, positive, positive_int, vector, vector3
from ..system.nonlinear_constraints import QuadraticConstraint
from ..system.rigid_modes import rigid_motion_modes

#: Order of the orthonormality constraints a_i . a_j - delta_ij = 0 (0-based i, j).
PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
#: Relative round-off allowed in the inertia tensor (symmetry, I1 + I2 > I3).
INERTIA_TOLERANCE = 1e-12
#: Allowed deviation of A^T A from the identity in the reference orientation.
ORTHONORMALITY_TOLERANCE = 1e-10


def _matrix3(name, value):
    matrix = float_array(name, value)
    if matrix.shape != (3, 3):
        raise ValueError(f"{name}: expected a 3x3 matrix, got shape {matrix.shape}")
    if not np.all(np.isfinite(matrix)):
        raise ValueError(f"{name}: expected finite entries, got {matrix.tolist()}")
    return matrix


def _inertia(value):
    """The inertia tensor I_C about the centre of mass, of a body that fills 3D space."""
    I_C = _matrix3("inertia", value)
    if np.abs(I_C - I_C.T).max() > INERTIA_TOLERANCE * np.abs(I_C).max():
        raise ValueError(f"inertia: expected a symmetric matrix, got {I_C.tolist()}")
    I_C = (I_C + I_C.T) / 2
    # Sorted moments (eigvalsh) I1 <= I2 <= I3: I3 <= I1 + I2 gives all three triangle inequalities
    # and I1 >= I3 - I2 >= 0 (positive semi-definite). The smallest eigenvalue of
    # int rho w w^T dV = tr(I_C)/2 1 - I_C (w from the centre of mass) is (I1 + I2 - I3)/2,
    # so equality (a plate, rod or point mass) leaves M singular whatever c is.
    moments = np.linalg.eigvalsh(I_C)
    gap = moments[0] + moments[1] - moments[2]
    if gap <= INERTIA_TOLERANCE * abs(moments).sum():
        body = ("a plate, rod or point mass, whose mass matrix is singular on the orientation"
                if gap >= -INERTIA_TOLERANCE * abs(moments).sum() else "no real mass distribution")
        raise ValueError(f"inertia: expected principal moments with I1 + I2 > I3 (a solid "
                         f"body), got principal moments "
                         f"{moments.tolist()}: {body}")
    return I_C


def _rotation(name, value):
    A = _matrix3(name, value)
    if np.abs(A.T @ A - np.eye(3)).max() > ORTHONORMALITY_TOLERANCE:
        raise ValueError(f"{name}: expected an orthonormal matrix (A^T A = I to "
                         f"{ORTHONORMALITY_TOLERANCE:g}), got A^T A = {(A.T @ A).tolist()}")
    if np.linalg.det(A) < 0:
        raise ValueError(f"{name}: expected a proper rotation (det +1), got det -1")
    return A


class RigidBody:
    """A rigid body on the 12 coordinates e = [r, a1, a2, a3] (Shabana (2023), sec. 5.10).

    ``mass`` m > 0; ``inertia`` the symmetric tensor I_C about the centre of
    mass in body axes; ``centre_of_mass`` c, body coordinates relative to the
    reference point; ``position`` and ``orientation`` (a proper rotation) give
    the reference state e0. The mass matrix is M = int rho S^T S dV =
    kron(Mbar, I3) with the scalar Mbar = [[m, m c^T], [m c, J]] and
    J = int rho u u^T dV = tr(I_C)/2 1 - I_C + m c c^T. Mbar is positive
    definite iff its Schur complement J - m c c^T = tr(I_C)/2 1 - I_C is, i.e.
    iff the principal moments satisfy I1 + I2 > I3 strictly: a plate, rod or
    point mass leaves M singular on the orientation, wherever the reference
    point is, and is refused.
    """

    n_dofs = 12

    def __init__(self, mass, inertia, centre_of_mass=(0.0, 0.0, 0.0),
                 position=(0.0, 0.0, 0.0), orientation=np.eye(3)):
        self.mass = positive("mass", mass)
        self.inertia = _inertia(inertia)
        self.centre_of_mass = vector3("centre_of_mass", centre_of_mass)
        m, c = self.mass, self.centre_of_mass
        J = np.trace(self.inertia) / 2 * np.eye(3) - self.inertia + m * np.outer(c, c)
        self.scalar_mass = np.block([[np.array([[m]]), m * c[None, :]], [m * c[:, None], J]])
        A = _rotation("orientation", orientation)
        self._e0 = np.concatenate([vector3("position", position), A.T.ravel()])
        for array in (self.inertia, self.centre_of_mass, self.scalar_mass, self._e0):
            array.flags.writeable = False
        self._mass = None

    @property
    def e0(self):
        """Reference coordinates [position, columns of orientation] (read-only)."""
        return self._e0

    def _coordinates(self, name, e):
        return vector(name, e, self.n_dofs)

    def mass_matrix(self):
        """Constant mass matrix M = int rho S^T S dV = kron(Mbar, I3), CSR (12, 12)."""
        if self._mass is None:
            self._mass = csr_matrix(np.kron(self.scalar_mass, np.eye(3)))
        return self._mass

    def gravity(self, g):
        """Generalized force int rho S^T g dV = S(c)^T m g of the uniform acceleration ``g``."""
        return self.point_force(self.centre_of_mass, self.mass * vector3("g", g))

    def point_matrix(self, u):
        """S(u) = [I3, u1 I3, u2 I3, u3 I3] (3, 12): r_P = S(u) e for body coordinates ``u``."""
        return np.kron(np.concatenate([[1.0], vector3("u", u)]), np.eye(3))

    def point_rows(self, u):
        """S(u) as sparse rows (3, 12), for joints: r_P = rows @ e."""
        return csr_matrix(self.point_matrix(u))

    def direction_rows(self, u, direction):
        """Rows (3, 12) giving A A0^T d, the image of the reference direction d (any ``u``)."""
        weights = self._e0[3:].reshape(3, 3) @ vector3("direction", direction)  # a_i0 . d
        return csr_matrix(np.kron(np.concatenate([[0.0], weights]), np.eye(3)))

    def point_force(self, u, force):
        """Generalized force S(u)^T F of a force ``force`` at the body point ``u``."""
        return self.point_matrix(u).T @ vector3("force", force)

    def moment(self, moment):
        """A dead moment vector M on the body, as a ``state_load``: ``load(e) -> (Q, dQ/de)``.

        The reference node's [a1 a2 a3] = A plays the part of the gradient
        matrix J of a beam node (Shabana (2023), eqs. 17-19): with A^-1 = A^T
        the spin is omega = (1/2) sum_l a_l x a_l', so Q = G^T M is
        (1/2) M x a_l on a_l (:func:`~ancf_fem.model.loads.moments.moment_force`
        with J = A; on r nothing).
        """
        from ..loads.moments import moment_force  # on use: the moments module checks the bodies
        M = vector3("moment", moment)
        rows, cols = np.repeat(np.arange(3, 12), 9), np.tile(np.arange(3, 12), 9)

        def load(e):
            Q = np.zeros(12)
            Q[3:], jacobian = moment_force(self.orientation(e), M)
            return Q, csr_matrix((jacobian.ravel(), (rows, cols)), shape=(12, 12))
        return load

    #: One flag per 3-vector of e = [r, a1, a2, a3]: r is a position, the a_i are directions.
    position_vectors = np.array([True, False, False, False])

    def position(self, e, u=(0.0, 0.0, 0.0)):
        """Position r_P = r + A u = S(u) e of the body point ``u``."""
        return self.point_matrix(u) @ self._coordinates("e", e)

    def orientation(self, e):
        """Orientation matrix A = [a1 a2 a3] (3, 3) from ``e``."""
        return self._coordinates("e", e)[3:].reshape(3, 3).T

    def kinetic_energy(self, v):
        """Kinetic energy v^T M v / 2 of the velocities ``v`` = de/dt."""
        v = self._coordinates("v", v)
        return 0.5 * v @ (self.mass_matrix() @ v)

    def angular_momentum(self, e, v, about=(0.0, 0.0, 0.0)):
        """Angular momentum int rho (r_P - p) x dr_P/dt dV about the fixed point p = ``about``.

        With r_P - p = sum_I N_I (e_I - p delta_I0) and dr_P/dt = sum_J N_J v_J,
        N = [1, u1, u2, u3], the integral is exactly
        sum_IJ Mbar_IJ (e_I - p delta_I0) x v_J over the four vectors of e and v.
        """
        vectors = self._coordinates("e", e).reshape(4, 3).copy()
        vectors[0] -= vector3("about", about)
        velocities = self._coordinates("v", v).reshape(4, 3)
        return np.cross(vectors, self.scalar_mass @ velocities).sum(axis=0)

    def internal_force(self, e):
        """Zero: a rigid body stores no strain energy."""
        self._coordinates("e", e)
        return np.zeros(self.n_dofs)

    def internal_force_and_tangent(self, e):
        """Zero internal force and tangent: a rigid body stores no strain energy."""
        self._coordinates("e", e)
        return np.zeros(self.n_dofs), csr_matrix((self.n_dofs, self.n_dofs))

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Zero, as :meth:`internal_force_and_tangent` (the energy-conserving integrator's force)."""
        self._coordinates("previous", previous)
        return self.internal_force_and_tangent(e)

    def strain_energy(self, e):
        """Zero: a rigid body stores no strain energy."""
        self._coordinates("e", e)
        return 0.0

    def rigid_body_modes(self, e=None):
        """The six infinitesimal rigid motions at the state ``e`` (default e0): (12, 6).

        Columns 0-2 translate along x, y, z (r only); columns 3-5 rotate about
        the x, y, z axes through the origin: r and every a_i change by omega x v.
        """
        return rigid_motion_modes(self._e0 if e is None else self._coordinates("e", e), 4)

    def orthonormality(self, offset=0):
        """The six constraints a_i . a_j - delta_ij = 0 in the order of :data:`PAIRS`.

        (1,1), (2,2), (3,3), (1,2), (1,3), (2,3), as a
        :class:`~ancf_fem.model.system.nonlinear_constraints.QuadraticConstraint` on the
        global coordinates ``offset + arange(12)``: a_i . a_j = x^T H_k x / 2 with
        H_k = P_i^T P_j + P_j^T P_i, P_i the 3 x 12 selection of a_i.
        """
        offset = positive_int("offset", offset, minimum=0)
        P = np.eye(self.n_dofs)[3:].reshape(3, 3, self.n_dofs)
        H = np.array([P[i].T @ P[j] + P[j].T @ P[i] for i, j in PAIRS])
        c = -np.array([float(i == j) for i, j in PAIRS])
        return QuadraticConstraint(offset + np.arange(self.n_dofs), H,
                                   np.zeros((len(PAIRS), self.n_dofs)), c, name="orthonormality",
                                   kind="orthonormality")
