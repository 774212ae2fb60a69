"""Boundary conditions on ANCF nodes (Shabana (2023), sec. 5.10), and the free coordinates they leave."""

import numpy as np

from ...validation import integer, real

POSITION = ["u^1", "u^2", "u^3"]


def node_index(beam, node, at=None):
    """The node index given either by ``node`` (index) or ``at`` (its mesh coordinate x1)."""
    if (node is None) == (at is None):
        raise TypeError(f"node, at: expected exactly one of a node index or a node coordinate, "
                        f"got node={node!r}, at={at!r}")
    n = beam.n_nodes
    if at is not None and beam.mesh.p.shape[0] > 1:
        raise TypeError(f"at: expected None for a body on a {beam.mesh.p.shape[0]}D parameter "
                        f"mesh (a coordinate x1 names a line of nodes there, not one node): give "
                        f"the node index, got at={at!r}")
    if at is not None:
        x1 = beam.mesh.p[0]
        at = real("at", at)
        gap = np.abs(x1 - at)
        k = int(np.argmin(gap))
        if gap[k] > 1e-9 * max(np.ptp(x1), abs(at)):
            raise ValueError(f"at: expected the coordinate of a mesh node in [{x1.min()}, "
                             f"{x1.max()}], got {at!r} (nearest node {k} at {float(x1[k])!r})")
        return k
    node = integer("node", node)
    if not -n <= node < n:
        raise ValueError(f"node: expected an integer node index in [{-n}, {n - 1}], got {node!r}")
    return node % n


def clamp(beam, node=None, *, at=None):
    """DOFs of a fully clamped node: position and all its gradients fixed.

    The node is given by its index ``node`` or by its mesh coordinate ``at``
    (the reference arc length x1). On the 3243, fixing r, r_x1, r_x2, r_x3 at
    their current values keeps the nodal position-gradient matrix J, hence
    zero strain at the node relative to the fixed state (Shabana (2023), sec. 5.10). The
    3333 carries r, r_x2, r_x3: its clamp holds the position and the section,
    and the slope of the centreline follows from the transverse shear (the
    clamp of a Timoshenko beam). On a cable it fixes r and r_x (which also
    fixes the axial stretch at the node, see :mod:`ancf_fem.forms.cable`).
    Returns sorted global DOF indices.
    """
    k = node_index(beam, node, at)
    return np.sort(beam.dofs.get_vertex_dofs(np.array([k])).all())


def clamp_position(beam, node=None, *, at=None):
    """DOFs of a partially clamped node: the position r only (a spherical joint).

    The node is given as in :func:`clamp`. The gradients stay free, so the
    node may rotate and strain. Returns sorted global DOF indices.
    """
    k = node_index(beam, node, at)
    return np.sort(beam.dofs.get_vertex_dofs(np.array([k])).all(POSITION[:beam.dim]))


def free_coordinates(beam, *supports):
    """Sorted indices of the coordinates that none of the ``supports`` fixes.

    Each support is an array of DOF indices, such as :func:`clamp` or
    :func:`clamp_position` return; supports may overlap.
    """
    fixed = [np.zeros(0, dtype=int)]
    for k, support in enumerate(supports):
        support = np.asarray(support)
        if support.ndim != 1 or not (support.size == 0 or np.issubdtype(support.dtype, np.integer)):
            raise TypeError(f"supports[{k}]: expected a 1D array of DOF indices, got "
                            f"{support.dtype} array of shape {support.shape}")
        if support.size and not (0 <= support.min() and support.max() < beam.n_dofs):
            raise ValueError(f"supports[{k}]: expected DOF indices in [0, {beam.n_dofs}), "
                             f"got values in [{support.min()}, {support.max()}]")
        fixed.append(support)
    return np.setdiff1d(np.arange(beam.n_dofs), np.concatenate(fixed))
