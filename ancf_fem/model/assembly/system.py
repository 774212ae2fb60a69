"""The internal forces of a system's bodies: one kernel call per family of bodies, one fixed pattern.

Continuum bodies (beams, planar beams, solids) whose elastic terms are the
same (:meth:`~ancf_fem.model.assembly.continuum.ContinuumAssembler.signature`:
element, laws, rules), such as the links of a chain, are one batch: their
elements are concatenated once, and each evaluation is one kernel call per
term for all of them, on the system's coordinates, writing into the system's
force vector and CSR values in place (a chain of 12 links paid a Python and
scipy.sparse overhead per body and per call before). The other bodies (rigid
bodies, cables) are evaluated on their own; their tangents, whose patterns
are fixed, are copied into their rows. The system's pattern is the block
diagonal of the bodies' patterns, built on the first evaluation of a
tangent, and every later tangent has exactly that pattern.
"""

import numpy as np
import scipy.sparse as sp

from ...kernels import continuum
from .continuum import ContinuumAssembler


class SystemAssembly:
    """Internal force, tangent, discrete gradient and strain energy of ``bodies`` at ``offsets``.

    ``offsets`` (n_bodies + 1,) are the first coordinates of the bodies in the
    system's coordinates and their total number last.
    """

    def __init__(self, bodies, offsets):
        self.bodies, self.offsets = bodies, offsets
        self.n_dofs = offsets[-1]
        families = {}
        for k, body in enumerate(bodies):
            if isinstance(getattr(body, "assembler", None), ContinuumAssembler):
                families.setdefault(body.assembler.signature(), []).append(k)
        #: [(body numbers, batched assembler, versions of the bodies' thermal strains)]
        self.batches = [[members, ContinuumAssembler.batched(
            [bodies[k].assembler for k in members], [offsets[k] for k in members],
            self.n_dofs, members), None] for members in families.values()]
        batched = {k for members, _, _ in self.batches for k in members}
        #: bodies evaluated on their own
        self.others = [k for k in range(len(bodies)) if k not in batched]
        self._pattern = None  # (indptr, indices, entries of the others) of the first tangent

    def _block(self, k):
        return slice(self.offsets[k], self.offsets[k + 1])

    def _refresh(self):
        """Take the bodies' thermal strains into their batches if one changed since the last call."""
        for batch in self.batches:
            members, assembler, versions = batch
            current = [self.bodies[k].assembler.version for k in members]
            if current != versions:
                assembler.refresh_thermal([self.bodies[k].assembler for k in members])
                batch[2] = current

    def _build_pattern(self, tangents):
        """The block-diagonal pattern of the batches' patterns and the others' ``tangents``."""
        lengths = np.zeros(self.n_dofs, dtype=np.int64)
        # (rows, source indptr, source indices, the source's own rows or the system's)
        sources = [(self._block(k), assembler.pattern.indptr, assembler.pattern.indices, False)
                   for members, assembler, _ in self.batches for k in members]
        sources += [(self._block(k), K.indptr, K.indices + self.offsets[k], True)
                    for k, K in zip(self.others, tangents)]
        for block, source_indptr, _, local in sources:
            rows = np.diff(source_indptr)
            lengths[block] = rows if local else rows[block]
        indptr = np.concatenate([[0], np.cumsum(lengths)])
        index_type = np.int32 if indptr[-1] < 2**31 else np.int64
        indices = np.empty(indptr[-1], dtype=index_type)
        entries = []
        for block, source_indptr, source_indices, local in sources:
            first, last = (0, block.stop - block.start) if local else (block.start, block.stop)
            destination = slice(indptr[block.start], indptr[block.stop])
            indices[destination] = source_indices[source_indptr[first]:source_indptr[last]]
            if local:
                entries.append(destination)
        self._pattern = (indptr.astype(index_type), indices, entries)

    def _evaluate(self, mode, e, previous, method):
        """(f, data) of every body: the batches by the kernels, the others by ``method``."""
        self._refresh()
        others = [getattr(self.bodies[k], method)(*(
            [] if previous is None else [previous[self._block(k)]]), e[self._block(k)])
            for k in self.others]
        tangents = [sp.csr_matrix(K) for _, K in others]
        if self._pattern is None:
            self._build_pattern(tangents)
        indptr, indices, entries = self._pattern
        f, data = np.zeros(self.n_dofs), np.zeros(len(indices))
        for _, assembler, _ in self.batches:
            assembler.add_forces(mode, e, previous, f, data, indptr)
        for k, (f_k, _), K, entry in zip(self.others, others, tangents, entries):
            block = self._block(k)
            if K.nnz != entry.stop - entry.start or not np.array_equal(
                    K.indices + block.start, indices[entry]):
                raise ValueError(f"body {k}: expected a tangent with the sparsity pattern of its "
                                 f"first one ({entry.stop - entry.start} entries), got "
                                 f"{K.nnz} entries elsewhere")
            f[block] += f_k
            data[entry] = K.data
        return f, sp.csr_matrix((data, indices, indptr), shape=(self.n_dofs, self.n_dofs))

    def internal_force_and_tangent(self, e):
        """Internal force and tangent of all bodies (block diagonal, a fixed pattern)."""
        return self._evaluate(continuum.FORCE_AND_TANGENT, e, None, "internal_force_and_tangent")

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Energy-conserving force f(e_n, e) of all bodies and its tangent d f / d e."""
        return self._evaluate(continuum.DISCRETE_GRADIENT, e, previous,
                              "discrete_gradient_force_and_tangent")

    def internal_force(self, e):
        """Internal force of all bodies (without tangents)."""
        self._refresh()
        f = np.zeros(self.n_dofs)
        for _, assembler, _ in self.batches:
            assembler.add_forces(continuum.FORCE, e, None, f, np.zeros(0), assembler.pattern.indptr)
        for k in self.others:
            f[self._block(k)] += self.bodies[k].internal_force(e[self._block(k)])
        return f

    def strain_energy(self, e):
        """Strain energy of all bodies."""
        self._refresh()
        return (sum(assembler.strain_energy(e) for _, assembler, _ in self.batches)
                + sum(self.bodies[k].strain_energy(e[self._block(k)]) for k in self.others))
