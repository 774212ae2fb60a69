"""Boundary conditions on ANCF nodes (seed sec. 5.10)."""

import numbers

import numpy as np

POSITION = ["u^1", "u^2", "u^3"]


def _node(beam, node):
    n = beam.n_nodes
    if not isinstance(node, numbers.Integral) or isinstance(node, bool) or not -n <= node < n:
        raise ValueError(f"node: expected an integer node index in [{-n}, {n - 1}], got {node!r}")
    return int(node) % n


def clamp(beam, node):
    """DOFs of a fully clamped node: position and all three gradients fixed.

    Fixing r, r_x1, r_x2, r_x3 at their current values keeps the nodal
    position-gradient matrix J, hence zero strain at the node relative to
    the fixed state (seed sec. 5.10). Returns sorted global DOF indices.
    """
    return np.sort(beam.basis.get_dofs(nodes=np.array([_node(beam, node)])).all())


def clamp_position(beam, node):
    """DOFs of a partially clamped node: the position r only (a spherical joint).

    The gradients stay free, so the node may rotate and strain. Returns
    sorted global DOF indices.
    """
    return np.sort(beam.basis.get_dofs(nodes=np.array([_node(beam, node)])).all(POSITION))
