"""Fixed CSR sparsity patterns of element matrices and the index maps the kernels write through.

Built once per body with numpy (no compiled code): the pattern of a set of
elements holds (r, c) iff an element holds both DOFs, and every later matrix
of the same elements is written into its ``data`` array in place, so the
pattern never changes between calls (scikit-fem's COO -> CSR conversion can
drop entries that happen to be zero).
"""

import numpy as np
from scipy.sparse import csr_matrix

#: Elements per chunk when the position map is built (bounds its temporaries).
CHUNK = 4096


class Pattern:
    """CSR pattern of the elements ``element_dofs`` (n_local, n_elements) on ``n_dofs`` DOFs.

    ``dofs`` (n_elements, n_local) and ``positions`` (n_elements, n_local,
    n_local) are the maps of the kernels: local DOF i of element t is global
    ``dofs[t, i]``, and the element matrix entry (i, j) is stored at
    ``data[positions[t, i, j]]``. Both are int32 while the pattern has fewer
    than 2^31 entries, int64 otherwise.
    """

    def __init__(self, element_dofs, n_dofs):
        element_dofs = np.asarray(element_dofs)
        n_local, n_elements = element_dofs.shape
        self.n_dofs = int(n_dofs)
        # The pattern of E^T E for the element-DOF incidence matrix E (n_elements, n_dofs).
        incidence = csr_matrix((np.ones(element_dofs.size, dtype=np.int32), element_dofs.T.ravel(),
                                np.arange(0, element_dofs.size + 1, n_local)),
                               shape=(n_elements, self.n_dofs))
        pattern = (incidence.T @ incidence).tocsr()
        pattern.sort_indices()
        index_type = np.int32 if pattern.nnz < 2**31 else np.int64
        self.indices = pattern.indices.astype(index_type)
        self.indptr = pattern.indptr.astype(index_type)
        self.dofs = np.ascontiguousarray(element_dofs.T, dtype=index_type)
        # Entry (i, j) of element t: the rank of the key r n_dofs + c among the sorted keys
        # of the rows its chunk touches (no sort of all the pairs at once).
        self.positions = np.empty((n_elements, n_local, n_local), dtype=index_type)
        for start in range(0, n_elements, CHUNK):
            local = self.dofs[start:start + CHUNK].astype(np.int64)
            first, last = local.min(), local.max() + 1
            low, high = self.indptr[first], self.indptr[last]
            rows = np.repeat(np.arange(first, last), np.diff(self.indptr[first:last + 1]))
            keys = rows * self.n_dofs + self.indices[low:high]
            self.positions[start:start + CHUNK] = low + np.searchsorted(
                keys, local[:, :, None] * self.n_dofs + local[:, None, :])

    @property
    def nnz(self):
        """Number of stored entries."""
        return len(self.indices)

    def zeros(self):
        """A zero ``data`` array (nnz,) of the pattern."""
        return np.zeros(self.nnz)

    def csr(self, data):
        """The CSR matrix of the pattern with the stored values ``data`` (nnz,)."""
        return csr_matrix((data, self.indices, self.indptr), shape=(self.n_dofs, self.n_dofs))

    def vector(self, f):
        """Global vector of the element vectors f (n_elements, n_local) (any shape of that size)."""
        return np.bincount(self.dofs.ravel(), weights=np.ravel(f), minlength=self.n_dofs)

    def matrix(self, K):
        """Global CSR matrix of the element matrices K (n_elements, n_local, n_local)."""
        return self.csr(np.bincount(self.positions.ravel(), weights=np.ravel(K),
                                    minlength=self.nnz))
