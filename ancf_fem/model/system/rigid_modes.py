"""Infinitesimal rigid motions in absolute nodal coordinates."""

import numpy as np


def skew(w):
    """The cross-product matrix [w]_x: [w]_x v = w x v; batched, w (..., 3) gives (..., 3, 3)."""
    return -np.swapaxes(np.cross(np.eye(3), np.asarray(w)[..., None, :]), -1, -2)


def rigid_motion_modes(e, vectors_per_node):
    """The six rigid motions (N, 6) of coordinates made of nodes [r, v_1, ..., v_k].

    ``e`` holds ``vectors_per_node`` 3-vectors per node, the position r first
    and then gradients or orientation columns. Columns 0-2 translate along
    x, y, z (positions only); columns 3-5 rotate about the x, y, z axes
    through the origin: every vector v, position or not, changes by omega x v.
    """
    nodal = np.asarray(e, dtype=float).reshape(-1, vectors_per_node, 3)
    modes = np.zeros(nodal.shape + (6,))
    modes[:, 0, :, :3] = np.eye(3)
    for k, omega in enumerate(np.eye(3)):
        modes[..., 3 + k] = np.cross(omega, nodal)
    return modes.reshape(-1, 6)
