"""The frame a cable is drawn with: its centreline and two section axes that do not twist about it.

A cable has no section vectors and no torsion, so the orientation of its
drawn section about the tangent is a visualization choice, not part of the
model (:func:`cable_frame`); :mod:`ancf_fem.model.output.vtu` sweeps the
section's cells along it.
"""

import numpy as np


def centreline_field(cable, e, xi):
    """The field S(xi) e of a cable and its gradient at ``xi`` in every element (scikit-fem)."""
    return cable._basis((xi[None], np.ones(xi.size))).interpolate(e)


def _centreline(cable, e, xi):
    """Positions r and unit tangents t = r_x / |r_x| at ``xi``: (dim, n_elements, k) each."""
    field = centreline_field(cable, e, xi)
    r, r_x = np.asarray(field), field.grad[:, 0]
    return r, r_x / np.linalg.norm(r_x, axis=0)


def cable_frame(cable, e, xi):
    """Centreline r and section axes (n, m) of a cable's drawing at ``xi``: (3, n_elements, k) each.

    The section's orientation about the tangent is a visualization choice,
    not part of the model: a cable has no section vectors and no torsion.
    A planar cable (x-y plane) draws its height along n = t turned by +90
    degrees, n = (-t_y, t_x, 0), and its width along m = z. A 3D cable uses
    a rotation-minimizing frame (no twist about the tangent), transported by
    the double reflection method of Wang, Juettler, Zheng and Liu (ACM TOG
    27, 2008; :func:`_double_reflection`) along the samples of the
    centreline, element after element in the order of the mesh coordinate.
    It starts from the reference normal n0 at the first sample (the unit part
    normal to the reference tangent t0 of the global axis least aligned with
    t0: y for a cable along x), carried to the deformed tangent by the
    smallest rotation taking t0 to t (the reflections with v1 = t0); m = t x n.
    On a straight reference the frame is constant, on a plane curve with n0 in
    its plane it stays there (n = t turned in the plane).
    """
    r, t = _centreline(cable, e, xi)
    if cable.dim == 2:
        zero, one = np.zeros_like(t[0]), np.ones_like(t[0])
        return (np.concatenate([r, zero[None]]), np.stack([-t[1], t[0], zero]),
                np.stack([zero, zero, one]))
    order = np.argsort(cable.mesh.p[0, cable.mesh.t[0]])
    t0 = _centreline(cable, cable.e0, xi[:1])[1][:, order[0], 0]
    axis = np.eye(3)[np.argmin(np.abs(t0))]
    n0 = axis - (axis @ t0) * t0
    n0 /= np.linalg.norm(n0)
    # The samples in order along the cable, each element boundary once: (1 + n_elements (k - 1), 3).
    points = np.vstack([r[:, order[0], 0], r[:, order, 1:].reshape(3, -1).T])
    tangents = np.vstack([t[:, order[0], 0], t[:, order, 1:].reshape(3, -1).T])
    normals = np.empty_like(points)
    normals[0] = _double_reflection(t0, n0, t0, tangents[0])
    for i in range(len(points) - 1):
        normals[i + 1] = _double_reflection(points[i + 1] - points[i], normals[i], tangents[i],
                                            tangents[i + 1])
    k = xi.size
    samples = (k - 1) * np.arange(order.size)[:, None] + np.arange(k)  # (n_elements, k) in order
    n = np.empty_like(t)
    n[:, order] = np.moveaxis(normals[samples], -1, 0)
    return r, n, np.cross(t, n, axis=0)


def _double_reflection(v1, normal, tangent, next_tangent):
    """The normal carried from ``tangent`` to ``next_tangent`` by two reflections (Wang et al.).

    With H_v x = x - 2 (v . x) / (v . v) v, the reflection in the plane
    normal to v: reflect by v1 (the chord to the next point), which gives
    t_L = H_v1 t, then by v2 = t_next - t_L, which maps t_L to t_next (both
    unit); r_next = H_v2 H_v1 r. The product of two reflections is a rotation,
    so the frame stays right-handed and orthonormal. A reflection with v = 0
    is skipped (coincident points; t_L already equal to t_next).
    """
    normal, tangent = _reflect(v1, normal, tangent)
    return _reflect(next_tangent - tangent, normal)[0]


def _reflect(v, *vectors):
    """H_v x for each of ``vectors``; unchanged for v = 0."""
    length = v @ v
    if length == 0:
        return vectors
    return tuple(x - (2 / length) * (v @ x) * v for x in vectors)
