"""What every fully parameterized ANCF body shares (beams 3243, 3333, 2232; plate 3443; brick 3843).

Each carries the position and a full set of gradients at its nodes, so the
reference geometry is the mapping X = S e0 (:class:`~ancf_fem.mapping.MappingANCF`)
and a node's J = [r_x1, r_x2, r_x3] maps reference directions to current
ones: the rows of joints (Shabana (2023), eq. 1, 9).
"""

import numpy as np
import scipy.sparse as sp

from ...mapping import nodal_vectors
from ..system.supports import node_index
from .ancf_body import ANCFBody


class FullyParameterizedBody(ANCFBody):
    """Base of the fully parameterized bodies (module docstring); not used on its own."""

    #: terms of ``rules`` that act with the strain of the section centre (a beam's ECM centre
    #: term, :func:`~ancf_fem.model.output.results.material_point`); none unless a body says so
    centre_terms = ()

    def positions(self, e, X):
        """Positions at local points ``X`` (rows as the element's) in every element: (d, n_elements, n_points)."""
        nodal = nodal_vectors(self._coordinates(e), self.dofs.element_dofs,
                              self.scalar_element.n_shape_functions)
        return self.mapping.evaluate(nodal, np.asarray(X, dtype=float))[0]

    def direction_rows(self, node, direction):
        """Rows (d, N) giving J J0^-1 d at ``node``: the image of the reference direction d.

        J = [r_x1, r_x2, r_x3] at the node (planar: [r_x1, r_x2]), J0 its
        reference value: the rows hold the constant weights w = J0^-1 d of the
        gradients (Shabana (2023), eq. 1, 9). The 3333 carries only r_x2, r_x3 at its nodes
        (its r_x1 is C0 between elements): there d must lie in the plane of
        the reference section vectors.
        """
        k = node_index(self, node, None)
        dim = self.dim
        start, m = self.node_size * k + dim, len(self.nodal_vectors) - 1
        J0 = self._e0[start:start + dim * m].reshape(m, dim).T
        d = self._vector("direction", direction)
        w = np.linalg.lstsq(J0, d, rcond=None)[0]
        if np.linalg.norm(J0 @ w - d) > 1e-12 * np.linalg.norm(d):
            raise ValueError(
                f"direction: the {type(self.scalar_element).__name__} has no r_x1 at its nodes, "
                "expected a direction in the plane of the section vectors "
                f"{', '.join(self.nodal_vectors[1:])} of node {k}, got {tuple(d)}")
        columns = start + dim * np.arange(m)[:, None] + np.arange(dim)  # [gradient, component]
        return sp.csr_matrix((np.repeat(w, dim), (np.tile(np.arange(dim), m), columns.ravel())),
                             shape=(dim, self.n_dofs))

    def moment(self, node, moment, kind="dead"):
        """A moment at ``node`` (a vector; a planar beam's the scalar about z) as a ``state_load``:
        :func:`~ancf_fem.model.loads.moments.nodal_moment`."""
        from ..loads.moments import nodal_moment  # on use: the moments module checks the body
        return nodal_moment(self, node, moment, kind)
