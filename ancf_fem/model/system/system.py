"""A multibody system: bodies in absolute coordinates, loads, joints (Shabana (2023), sec. 5.10, 5.11, 6.3).

Each body owns a block of the global coordinates e. Joints that are linear in
e (fixed and clamped nodes, spherical and revolute joints, rigid connections,
prescribed motions) are eliminated before the run, e = T q + g(t), unless
asked to keep them with Lagrange multipliers; nonlinear constraints (rigid-body
orthonormality, distances, user constraints) always use multipliers.
:meth:`System.reduce` returns the :class:`ReducedSystem` that the solvers see.

A body provides ``n_dofs``, ``e0``, ``mass_matrix()``, ``internal_force(e)``,
``internal_force_and_tangent(e)``, ``discrete_gradient_force_and_tangent(e_n, e)``
(for the energy-conserving integrator), ``gravity(g)``, ``strain_energy(e)``, and
for joints ``point_rows(point)`` (and ``direction_rows(point, direction)`` if
it has gradients); a body with constraints of its own (a rigid body) has
``orthonormality(offset)``. Damping components (:meth:`System.add_damping`,
e.g. :class:`~ancf_fem.model.loads.damping.KelvinVoigt`) act on one body each.
"""

import numpy as np
import scipy.sparse as sp

from ...validation import (CheckedFunction, direction, flag, float_array, index_array, real, vector,
                          vector3)
from .supports import clamp as clamp_dofs
from .supports import clamp_position as clamp_position_dofs
from .linear_constraints import Constant, LinearConstraint
from .reduced_system import ReducedSystem, check_satisfied
from .rigid_modes import skew
from ..assembly.system import SystemAssembly
from ..bodies.solid_selection import Face
from .nonlinear_constraints import NonlinearConstraint, QuadraticConstraint


def _require_nodes(body, joint, solids=False):
    """TypeError unless ``body`` has nodes of position and gradient vectors (beams, cables), or,
    with ``solids``, is a solid (whose faces are clamped)."""
    if not hasattr(body, "nodal_vectors") and not (solids and hasattr(body, "face")):
        bodies = "a beam, cable or solid" if solids else "a beam or cable"
        raise TypeError(f"body: expected {bodies} for {joint}, got a {type(body).__name__}"
                        + (": fix a rigid body's coordinates with fix(body, range(12)), or "
                           "drive it with prescribed_rotation"
                           if hasattr(body, "orientation") else ""))


#: What each kind of joint rows needs of a body, for the error of a body without it.
JOINT_ROWS = {"point_rows": "points (a beam, cable, solid or rigid body)",
              "direction_rows": "material directions (a beam or rigid body; not a cable or "
                                "solid)"}


def _in_block(value, block, n):
    """A body's vector ``value`` in its ``block`` of n system coordinates (zero elsewhere)."""
    placed = np.zeros(n)
    placed[block] = value
    return placed


def _is_point(value):
    """True for a body point (body, point); False for a position in space (the ground)."""
    return isinstance(value, tuple) and len(value) == 2 and hasattr(value[0], "n_dofs")


def _rotation(axis, angle):
    """Rotation matrix by ``angle`` about the unit ``axis`` and the skew matrix W of the axis."""
    W = skew(axis)
    return np.eye(3) + np.sin(angle) * W + (1 - np.cos(angle)) * W @ W, W


class System:
    """Bodies, loads and constraints of a multibody model.

    ``gravity`` is the uniform acceleration acting on every body (it can be
    assigned at any time). A :class:`~ancf_fem.model.system.reduced_system.ReducedSystem`
    follows the loads, gravity, damping and temperatures of its system; the
    bodies and constraints are those of :meth:`reduce`, and a reduced system
    whose system has gained or lost one since refuses to run
    (:meth:`structure`).
    """

    def __init__(self, gravity=(0.0, 0.0, 0.0)):
        self._gravity_force = None
        self.gravity = gravity
        self.bodies, self._offsets = [], [0]
        self.linear, self.nonlinear, self.loads = [], [], []
        self.damping = []
        self._system_assembly = None

    @property
    def gravity(self):
        """The uniform acceleration (3,) acting on every body (read-only array)."""
        return self._gravity

    @gravity.setter
    def gravity(self, value):
        self._gravity = vector3("gravity", value)
        self._gravity.flags.writeable = False
        self._gravity_force = None

    def structure(self):
        """What a reduced system is built from: the bodies and the constraints (their identities)."""
        return (tuple(id(b) for b in self.bodies), tuple(id(c) for c in self.linear),
                tuple(id(c) for c in self.nonlinear))

    # Bodies and coordinates -------------------------------------------------------------

    def add(self, body):
        """Add ``body`` (a Beam, RigidBody, SolidBody); returns it. Its constraints come along."""
        if isinstance(body, type):
            raise TypeError(f"body: expected a body (an instance), got the class {body.__name__}")
        if any(body is b for b in self.bodies):
            raise ValueError("body: expected a body not yet in this system, got one added before")
        for name in ("n_dofs", "e0", "mass_matrix", "internal_force_and_tangent", "gravity"):
            if not hasattr(body, name):
                raise TypeError(f"body: expected a body with {name}, got {type(body).__name__}")
        offset = self._offsets[-1]
        self._gravity_force = self._system_assembly = None
        self.bodies.append(body)
        self._offsets.append(offset + body.n_dofs)
        if hasattr(body, "orthonormality"):
            self.nonlinear.append(body.orthonormality(offset))
            self.nonlinear[-1].name = f"orthonormality of body {len(self.bodies) - 1}"
        return body

    def block(self, body):
        """Slice of the global coordinates that ``body`` owns."""
        for k, b in enumerate(self.bodies):
            if b is body:
                return slice(self._offsets[k], self._offsets[k + 1])
        raise ValueError(f"body: expected a body added to this system, got a "
                         f"{type(body).__name__} that is not in it")

    @property
    def n_coordinates(self):
        """N, the number of absolute coordinates of all bodies (a Python int)."""
        return int(self._offsets[-1])

    @property
    def e0(self):
        """Reference coordinates of all bodies."""
        return np.concatenate([body.e0 for body in self.bodies])

    def mass_matrix(self):
        """Constant block-diagonal mass matrix of the bodies."""
        return sp.block_diag([body.mass_matrix() for body in self.bodies], format="csr")

    def _assembly(self):
        """The :class:`~ancf_fem.model.assembly.system.SystemAssembly` of the bodies (built once)."""
        if self._system_assembly is None:
            self._system_assembly = SystemAssembly(self.bodies, self._offsets)
        return self._system_assembly

    def internal_force(self, e):
        """Internal force of all bodies (without tangents)."""
        return self._assembly().internal_force(e)

    def internal_force_and_tangent(self, e):
        """Internal force and tangent of all bodies (block diagonal, a fixed pattern).

        Continuum bodies with the same elastic terms are evaluated in one
        kernel call per term (:mod:`ancf_fem.model.assembly.system`).
        """
        return self._assembly().internal_force_and_tangent(e)

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Energy-conserving force f(e_n, e) of all bodies and its tangent d f / d e."""
        return self._assembly().discrete_gradient_force_and_tangent(previous, e)

    def add_damping(self, damping):
        """Add a damping component of a body of the system, e.g. a ``KelvinVoigt``; returns it.

        A component (:class:`~ancf_fem.model.loads.damping.KelvinVoigt`) has ``body``,
        ``force(e, e')`` and ``forces(e, e') -> (f_d, K_d, C)`` in the body's
        coordinates (f_d the residual term, K_d = d f_d / d e, C = d f_d / d e').
        The reduced system adds f_d to the forces, K_d to their position
        Jacobian and T^T C T as their velocity Jacobian D.
        """
        for name in ("body", "force", "forces"):
            if not hasattr(damping, name):
                raise TypeError(f"damping: expected a damping component with {name} (such as "
                                f"KelvinVoigt), got {type(damping).__name__}")
        self.block(damping.body)
        if any(damping is d for d in self.damping):
            raise ValueError("damping: expected a component not yet in this system, got one "
                             "added before")
        self.damping.append(damping)
        return damping

    def _embedded(self, body, K):
        """A body's matrix K (n_body, n_body) as a matrix of the system (N, N)."""
        start, K = self.block(body).start, sp.coo_matrix(K)
        return sp.csr_matrix((K.data, (K.row + start, K.col + start)),
                             shape=(self.n_coordinates,) * 2)

    def damping_force(self, e, edot):
        """Damping force f_d(e, e') of all components (zero without damping)."""
        f = np.zeros(self.n_coordinates)
        for damping in self.damping:
            block = self.block(damping.body)
            f[block] += damping.force(e[block], edot[block])
        return f

    def damping_forces(self, e, edot):
        """(f_d, K_d, C): the damping force and its Jacobians in e and e'; None without damping."""
        if not self.damping:
            return None
        f = np.zeros(self.n_coordinates)
        K = C = sp.csr_matrix((self.n_coordinates,) * 2)
        for damping in self.damping:
            block = self.block(damping.body)
            f_d, K_d, C_d = damping.forces(e[block], edot[block])
            f[block] += f_d
            K = K + self._embedded(damping.body, K_d)
            C = C + self._embedded(damping.body, C_d)
        return f, K, C

    def dissipation(self, e, edot):
        """Power e' . f_d(e, e') dissipated by the damping (zero without damping)."""
        return float(edot @ self.damping_force(e, edot))

    def gravity_force(self):
        """Generalized gravity force of all bodies (constant: computed once)."""
        if self._gravity_force is None:
            self._gravity_force = np.concatenate([body.gravity(self.gravity)
                                                  for body in self.bodies])
        return self._gravity_force

    def external_force(self, t):
        """Gravity and the loads at time ``t``."""
        force = self.gravity_force()
        for load in self.loads:
            force = force + (load(t) if callable(load) else load)
        return force

    def strain_energy(self, e):
        return self._assembly().strain_energy(e)

    def add_load(self, load, body=None):
        """A generalized force: a finite vector or a function of time returning one (its every
        value checked: :class:`~ancf_fem.validation.CheckedFunction`), of the system's N
        coordinates, or with ``body`` of that body's coordinates (``body.point_force(...)``,
        ``solid.surface_load(...)``), placed in its block."""
        if body is None:
            name, shape = f"load {len(self.loads)}", (self.n_coordinates,)
        else:
            name, shape = f"load {len(self.loads)} of the body", (int(body.n_dofs),)
            block = self.block(body)
        if callable(load):
            load = CheckedFunction(name, load, shape)
        else:
            load = float_array("load", load)
            if load.shape != shape or not np.all(np.isfinite(load)):
                raise ValueError(f"load: expected a finite vector of shape {shape}, got shape "
                                 f"{load.shape}" + ("" if load.shape != shape else
                                                    " with non-finite entries"))
        if body is not None and callable(load):
            body_load, n = load, self.n_coordinates

            def placed(t):
                return _in_block(body_load(t), block, n)
            load = placed
        elif body is not None:
            load = _in_block(load, block, self.n_coordinates)
        self.loads.append(load)

    # Constraints -------------------------------------------------------------------------

    def _global(self, body, rows):
        """Rows (k, n_body) of one body as sparse rows (k, N) of the system."""
        block = self.block(body)
        rows = sp.csr_matrix(rows)
        out = sp.lil_matrix((rows.shape[0], self.n_coordinates))
        out[:, block] = rows
        return out.tocsr()

    def _unused_name(self, name):
        """``name`` if it is a non-empty str that no constraint of this system has yet."""
        if not isinstance(name, str) or not name:
            raise TypeError(f"name: expected a non-empty str, got {type(name).__name__} {name!r}")
        if any(c.name == name for c in self.linear + self.nonlinear):
            raise ValueError(f"name: expected a constraint name not used yet, got {name!r}")
        return name

    def _add_linear(self, kind, name, A, rhs, eliminate):
        name = self._unused_name(
            f"{kind} {sum(c.kind == kind for c in self.linear)}" if name is None else name)
        self.linear.append(LinearConstraint(name, kind, sp.csr_matrix(A), rhs,
                                            flag("eliminate", eliminate)))
        return self.linear[-1]

    def _rows(self, endpoint, parts, name="a"):
        """Stacked rows of ``endpoint = (body, point)`` for ``parts``: [(method, extra args)].

        TypeError for an endpoint that is not (body, point) and for a body
        without the rows of a part (a joint it does not support).
        """
        if not _is_point(endpoint):
            raise TypeError(f"{name}: expected a body point (body, point), got "
                            f"{type(endpoint).__name__} {endpoint!r}")
        body, point = endpoint
        self.block(body)
        for method, _ in parts:
            if not callable(getattr(body, method, None)):
                raise TypeError(f"{name}: expected a body with {JOINT_ROWS[method]}, got a "
                                f"{type(body).__name__}, which has none")
        return sp.vstack([self._global(body, getattr(body, method)(point, *args))
                          for method, args in parts]).tocsr()

    def _joint(self, kind, a, b, parts, ground, name, eliminate):
        """rows(a) = rows(b), or rows(a) = ``ground`` values when ``b`` is not (body, point)."""
        rows = self._rows(a, parts)
        if _is_point(b):
            other = self._rows(b, parts, name="b")
            if other.shape != rows.shape:
                raise ValueError(f"b: expected a point of a body with the dimension of a's "
                                 f"({rows.shape[0]} rows), got one with {other.shape[0]} (a planar "
                                 "body cannot be joined to a 3D one)")
            return self._add_linear(kind, name, rows - other,
                                    Constant(np.zeros(rows.shape[0])), eliminate)
        return self._add_linear(kind, name, rows, Constant(vector("b", ground, rows.shape[0])),
                                eliminate)

    def fix(self, body, dofs, name=None, eliminate=True, kind="fixed"):
        """Fix the body's coordinates ``dofs`` (local indices) at their reference values."""
        dofs = index_array("dofs", dofs, body.n_dofs)
        return self.prescribe(body, dofs, Constant(body.e0[dofs]),
                              name, eliminate, kind)

    def clamp(self, body, where=None, *, at=None, name=None, eliminate=True):
        """Fully clamp a node (position and gradients), or a face of a solid, plate or brick.

        For a beam or cable ``where`` is the node index, or ``at`` its mesh
        coordinate (:func:`~ancf_fem.model.system.supports.clamp`); for a
        solid ``where`` is a face, ``solid.face(x=0.0)``, whose every DOF is
        fixed. A plate or brick takes either a node index (all its vectors
        fixed) or a face, ``plate.face(x1=0.0)``, whose positions are fixed
        (r and the in-face gradients; the normal gradient stays free:
        :meth:`~ancf_fem.model.bodies.plate_brick.IncompleteCubicBody.face`).
        """
        _require_nodes(body, "clamp", solids=True)
        if isinstance(where, Face) or not hasattr(body, "nodal_vectors"):
            if at is not None:
                raise TypeError(f"at: expected None when clamping a face (clamp(body, "
                                f"body.face(...))), got {at!r}")
            face = where if hasattr(body, "nodal_vectors") else body._face(where)
            return self.fix(body, face.dofs, name, eliminate, kind="clamp")
        return self.fix(body, clamp_dofs(body, where, at=at), name, eliminate, kind="clamp")

    def clamp_position(self, body, node=None, *, at=None, name=None, eliminate=True):
        """Partially clamp a beam node (its position only), :func:`~ancf_fem.model.system.supports.clamp_position`."""
        _require_nodes(body, "clamp_position")
        return self.fix(body, clamp_position_dofs(body, node, at=at), name, eliminate,
                        kind="partial clamp")

    def spherical(self, a, b, name=None, eliminate=True):
        """r_a = r_b: a spherical joint between two points (body, point), or a point and the ground.

        A point is a node index of a beam or solid, or body coordinates u of
        a rigid body (r = r0 + A u, linear in the reference-node coordinates).
        ``b`` may be a position in space instead (2 components for a point of
        a planar body, 3 otherwise).
        """
        return self._joint("spherical", a, b, [("point_rows", ())], None if _is_point(b) else b,
                           name, eliminate)

    def revolute(self, a, b, axis, name=None, eliminate=True):
        """Spatial revolute joint, Shabana (2023), eq. 9: r_a = r_b and equal gradients along ``axis``.

        ``axis`` is a reference (global) direction; at each point its image
        J J0^-1 axis is linear in the coordinates (the constant coordinate-line
        transformation), so any axis direction gives six linear equations.
        ``b`` may be a position in space: the axis then keeps its direction.
        """
        axis = direction("axis", axis)
        ground = None if _is_point(b) else np.concatenate([vector3("b", b), axis])
        return self._joint("revolute", a, b, [("point_rows", ()), ("direction_rows", (axis,))],
                           ground, name, eliminate)

    def rigid_connection(self, a, b, name=None, eliminate=True):
        """Two points moving as one: equal positions and equal J J0^-1 (gradient transformation, Shabana (2023), eq. 1).

        At a discontinuity (an L-shaped frame) the gradients of the two
        elements differ, but r_x^a = r_y^b (dy/dx) with the constant
        dy/dx = J0_b^-1 J0_a; equivalently J_a J0_a^-1 = J_b J0_b^-1: nine
        linear equations besides the three of the position (four besides two
        between planar beams).

        ``a`` may be a face of a solid, ``(solid, solid.face(...))``: each of
        its Lagrange nodes, at X_k in the reference state, is tied to the
        point ``b`` = (body, point) of a beam or rigid body as a material point
        of it, x_k = r_b + (J J0^-1)_b (X_k - X_b) (for a rigid body
        r + A A0^T (X_k - X_b)): 3 linear equations per node.
        """
        if _is_point(a) and isinstance(a[1], Face):
            if hasattr(a[0], "nodal_vectors"):
                raise TypeError(f"a: a face connection ties the Lagrange nodes of a solid's face, "
                                f"got a face of a {type(a[0]).__name__}: connect its nodes "
                                "(rigid_connection((body, node), b) for each)")
            return self._face_connection(a, b, name, eliminate)
        dim = getattr(a[0], "dim", 3) if _is_point(a) else 3  # planar beams: 2 + 4 equations
        parts = [("point_rows", ())] + [("direction_rows", (d,)) for d in np.eye(dim)]
        return self._joint("rigid connection", a, b, parts, None, name, eliminate)

    def _face_connection(self, a, b, name, eliminate):
        """The rows x_k - r_b - sum_i (X_k - X_b)_i D_i(b) of :meth:`rigid_connection` of a face."""
        solid, face = a
        face = solid._face(face)
        position = self._rows(b, [("point_rows", ())], name="b")
        directions = [self._rows(b, [("direction_rows", (d,))], name="b") for d in np.eye(3)]
        offsets = face.positions - (position @ self.e0)[:, None]  # X_k - X_b, (3, n)
        own = self._global(solid, sp.csr_matrix(
            (np.ones(face.dofs.size), (np.arange(face.dofs.size), face.dofs)),
            shape=(face.dofs.size, solid.n_dofs)))  # rows 3 k + c: component c of node k
        ties = sp.vstack([position + sum(d * D for d, D in zip(offset, directions))
                          for offset in offsets.T])
        return self._add_linear("rigid connection", name, (own - ties).tocsr(),
                                Constant(np.zeros(face.dofs.size)), eliminate)

    def prescribe(self, body, dofs, motion, name=None, eliminate=True, kind="prescribed"):
        """Prescribed coordinates: e[dofs](t) = x(t), with ``motion(t) -> (x, x', x'')``, three
        finite arrays of the shape of ``dofs`` (checked at every call)."""
        dofs = index_array("dofs", dofs, body.n_dofs)
        rows = sp.csr_matrix((np.ones(dofs.size), (np.arange(dofs.size), dofs)),
                             shape=(dofs.size, body.n_dofs))
        if not isinstance(motion, Constant):  # a constant is checked (and recognized as steady)
            motion = CheckedFunction("motion", motion, (dofs.size,), parts=3)
        return self._add_linear(kind, name, self._global(body, rows), motion, eliminate)

    def prescribed_rotation(self, body, node, angle, axis=(0.0, 0.0, 1.0), centre=(0.0, 0.0, 0.0),
                            name=None, eliminate=True):
        """A clamped beam node or a rigid body driven by a rotation R(theta(t)) about ``axis``.

        r(t) = c + R (r0 - c), r_xk(t) = R r_xk0 with c = ``centre``: twelve
        coordinates that are linear functions of time-dependent rotations (the
        spin-up drive). A rigid body's [r, a1, a2, a3] transform exactly like
        a clamped node's [r, r_x1, r_x2, r_x3]: pass ``node=None`` to drive the
        whole body (a crank). ``angle(t) -> (theta, theta', theta'')``.
        """
        axis = direction("axis", axis)
        centre = vector3("centre", centre)
        if not hasattr(body, "orientation") and (getattr(body, "dim", None) != 3 or len(
                getattr(body, "nodal_vectors", ())) != 4):
            raise TypeError(f"body: expected a rigid body or a 3D beam (nodes of a position and "
                            f"three gradients), got a {type(body).__name__}"
                            + (f" of {body.dim}-vectors {body.nodal_vectors}"
                               if hasattr(body, "nodal_vectors") else ""))
        if hasattr(body, "orientation"):  # a rigid body: all of [r, a1, a2, a3]
            if node is not None:
                raise ValueError(f"node: expected None for a rigid body (it turns as a whole), "
                                 f"got {node!r}")
            dofs = np.arange(body.n_dofs)
        else:
            dofs = clamp_dofs(body, node)
        reference = body.e0[dofs].reshape(4, 3) - np.vstack([centre, np.zeros((3, 3))])

        angle = CheckedFunction("angle", angle, (), parts=3)

        def motion(t):
            theta, rate, acceleration = angle(t)
            R, W = _rotation(axis, theta)
            x = reference @ R.T
            x[0] += centre
            velocity = rate * reference @ (W @ R).T
            accel = reference @ ((acceleration * W + rate**2 * W @ W) @ R).T
            return x.ravel(), velocity.ravel(), accel.ravel()
        return self.prescribe(body, dofs, motion, name or f"prescribed rotation {len(self.linear)}",
                              eliminate)

    def distance(self, a, b, length=None, name=None):
        """|r_a - r_b|^2 = length^2 with multipliers (default: the reference distance).

        ``b`` is a point (body, point) or a position in space. ``length`` must
        be finite and > 0: at zero distance the squared form has a zero
        gradient, so its multiplier is undetermined (ValueError; join the
        points with :meth:`spherical`).
        """
        rows = self._rows(a, [("point_rows", ())])
        if _is_point(b):
            rows, ground = rows - self._rows(b, [("point_rows", ())]), np.zeros(3)
        else:
            ground = vector3("b", b)
        indices = np.unique(rows.indices)
        D = rows[:, indices].toarray()  # r_a - r_b = D x - ground
        if length is None:
            length = float(np.linalg.norm(D @ self.e0[indices] - ground))
        length = real("length", length)
        if not (np.isfinite(length) and length > 0):
            raise ValueError(f"length: expected a finite distance > 0, got {length!r}" + (
                " (the points coincide: join them with spherical(a, b), whose rows are linear)"
                if length == 0 else ""))
        # |D x - p|^2 - L^2 = x^T (D^T D) x - 2 p^T D x + |p|^2 - L^2
        H = (2 * D.T @ D)[None]
        constraint = QuadraticConstraint(indices, H, (-2 * ground @ D)[None],
                                         [ground @ ground - length**2],
                                         f"distance {len(self.nonlinear)}" if name is None else name,
                                         "distance")
        return self.add_constraint(constraint)

    def add_constraint(self, constraint):
        """Add a :class:`~ancf_fem.model.system.nonlinear_constraints.NonlinearConstraint` (global indices)."""
        if not isinstance(constraint, NonlinearConstraint):
            raise TypeError(f"constraint: expected a NonlinearConstraint, got "
                            f"{type(constraint).__name__}")
        self._unused_name(constraint.name)
        constraint.indices = index_array("constraint.indices", constraint.indices,
                                         self.n_coordinates)
        self.nonlinear.append(constraint)
        return constraint

    def check_velocities(self, e, edot, t=0.0):
        """Raise ValueError naming the first constraint that the state (e, e') violates at ``t``
        (positions, and velocities: A e' = b'(t), C_e e' + C_t = 0)."""
        constraints = self.linear + self.nonlinear
        check_satisfied(constraints, e, t)
        check_satisfied(constraints, edot, t, level=1, name="edot", positions=e)

    def static_problem(self, e_start=None, free=None, f_ext=None, state_load=None, t=None):
        """The static problem of :meth:`reduce` at ``t`` (default 0) that ``solve_static(system)``
        solves (:meth:`ReducedSystem.static_problem`)."""
        return self.reduce(0.0 if t is None else t).static_problem(e_start, free, f_ext,
                                                                   state_load, t)

    def reduce(self, t0=0.0):
        """The :class:`ReducedSystem` that the solvers see, with the linear constraints eliminated.

        The constraints with ``eliminate=True`` become the map e = T q + g(t)
        from the independent coordinates q (checked at ``t0`` against the
        reference state e0; redundant and contradictory rows are named), the
        others stay rows with Lagrange multipliers. Its ``report`` counts the
        coordinates and the rows per constraint kind (what each count means:
        :class:`ReducedSystem`). Build it after the last body and constraint
        (it refuses to run once the system has changed); loads, gravity,
        damping and temperatures may change afterwards.
        """
        return ReducedSystem(self, t0)
