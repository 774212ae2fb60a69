"""Initial velocities of a rigid motion, for a body or a whole system, checked against the constraints.

A rigid motion with the velocity v_c of the point c and the angular velocity
w moves a material point at x with x' = v_c + w x (x - c) and turns every
material direction d with d' = w x d. The absolute coordinates of every body
are positions and directions: the nodal positions r and the gradients r_xk
of the ANCF bodies (a gradient is the image of a reference direction, so it
turns as one), [r, a1, a2, a3] of a rigid body, the nodal positions of a
solid; each body says which of its vectors are positions
(``position_vectors``). So the velocities are exact for any state e of the
bodies, not only the reference one, and they leave every strain unchanged.
A planar body takes the in-plane part: v_c's x and y, w about z.
"""

import numpy as np

from ...validation import float_array, vector3


def rigid_motion_velocities(model, velocity=(0.0, 0.0, 0.0), angular_velocity=(0.0, 0.0, 0.0),
                            about=(0.0, 0.0, 0.0), e=None, t=None):
    """Coordinate velocities e' of the rigid motion (module docstring) of a body or a system.

    Parameters
    ----------
    model : body or System
        Any body with ``position_vectors`` (beams, cables, planar beams,
        rigid bodies, solids), or a :class:`~ancf_fem.model.system.system.System`
        (every body moves with the same rigid motion).
    velocity, angular_velocity, about : array_like, shape (3,)
        v_c, w and the point c. For a planar body (in the x-y plane) v_c must
        have no z component and w only one.
    e : array_like, optional
        The state the motion starts from (default e0 of the model).
    t : float, optional
        For a system: the time at which the velocities are checked against its
        constraints (default its reduced system's t0 = 0). A supported or
        jointed system is usually not free to move rigidly: velocities that
        violate a constraint (a clamped node that would move, a joint whose
        points would separate) raise ValueError naming the constraint; pass
        the result to ``reduced.initial_state(e, edot)``.

    Returns
    -------
    ndarray, shape (N,)
        e' of the body or of the system.
    """
    v_c, w, c = (vector3(name, value) for name, value in (
        ("velocity", velocity), ("angular_velocity", angular_velocity), ("about", about)))
    if hasattr(model, "bodies"):
        for body in model.bodies:
            _require_rates(body)
        e = model.e0 if e is None else _state(model, e)
        edot = np.concatenate([_body_rates(body, e[model.block(body)], v_c, w, c)
                               for body in model.bodies])
        model.check_velocities(e, edot, 0.0 if t is None else t)
        return edot
    _require_rates(model)
    return _body_rates(model, model.e0 if e is None else _state(model, e), v_c, w, c)


def _require_rates(body):
    if not hasattr(body, "position_vectors"):
        raise TypeError(f"model: expected a body with position_vectors (a beam, cable, planar "
                        f"beam, rigid body or solid) or a System, got {type(body).__name__}")


def _state(model, e):
    e = float_array("e", e)
    n = model.n_coordinates if hasattr(model, "bodies") else model.n_dofs
    if e.shape != (n,) or not np.all(np.isfinite(e)):
        raise ValueError(f"e: expected a finite vector of shape ({n},), got shape {e.shape}"
                         + ("" if e.shape != (n,) else " with non-finite entries"))
    return e


def _body_rates(body, e, v_c, w, c):
    """e' of one body: x' = v_c + w x (x - c) on its positions, d' = w x d on its directions."""
    dim = getattr(body, "dim", 3)
    if dim == 2 and (v_c[2] != 0 or w[0] != 0 or w[1] != 0):
        raise ValueError(f"velocity, angular_velocity: expected an in-plane motion for a planar "
                         f"body (no z velocity, rotation about z only), got velocity "
                         f"{v_c.tolist()} and angular velocity {w.tolist()}")
    vectors = np.zeros((body.n_dofs // dim, 3))
    vectors[:, :dim] = e.reshape(-1, dim)
    positions = body.position_vectors
    vectors[positions] -= c
    rates = np.cross(w, vectors)
    rates[positions] += v_c
    return rates[:, :dim].ravel()
