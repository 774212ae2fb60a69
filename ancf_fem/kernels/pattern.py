"""Fixed CSR sparsity patterns of element matrices and the index maps the kernels write through.

Built once per body: the pattern of a set of
elements holds (r, c) iff an element holds both DOFs, and every later matrix
of the same elements is written into its ``data`` array in place, so the
pattern never changes between calls (scikit-fem's COO -> CSR conversion can
drop entries that happen to be zero).
"""

import numpy as np
from numba import njit
from scipy.sparse import csr_matrix


@njit(cache=True)
def _elements_of_dofs(dofs, n_dofs):
    """CSR lists (pointer, elements) of the elements that hold each DOF."""
    pointer = np.zeros(n_dofs + 1, dtype=np.int64)
    for t in range(dofs.shape[0]):
        for i in range(dofs.shape[1]):
            pointer[dofs[t, i] + 1] += 1
    pointer = np.cumsum(pointer)
    elements, filled = np.empty(pointer[-1], dtype=np.int64), pointer[:-1].copy()
    for t in range(dofs.shape[0]):
        for i in range(dofs.shape[1]):
            elements[filled[dofs[t, i]]] = t
            filled[dofs[t, i]] += 1
    return pointer, elements


@njit(cache=True)
def _build(dofs, n_dofs, indptr, indices, positions):
    """Fill the sorted column indices of every row and the position of every element entry.

    Row r holds the DOFs of every element that holds r (a marker per column
    avoids duplicates). With ``indices`` empty only ``indptr`` is filled (the
    first pass, which sizes the pattern).
    """
    pointer, elements = _elements_of_dofs(dofs, n_dofs)
    marker = np.full(n_dofs, -1, dtype=np.int64)
    fill = indices.shape[0] > 0
    indptr[0] = 0
    for r in range(n_dofs):
        size = 0
        for k in range(pointer[r], pointer[r + 1]):
            t = elements[k]
            for j in range(dofs.shape[1]):
                c = dofs[t, j]
                if marker[c] != r:
                    marker[c] = r
                    if fill:
                        indices[indptr[r] + size] = c
                    size += 1
        if fill:
            indices[indptr[r]:indptr[r] + size].sort()
        else:
            indptr[r + 1] = indptr[r] + size
    if not fill:
        return
    for t in range(dofs.shape[0]):
        for i in range(dofs.shape[1]):
            row = indices[indptr[dofs[t, i]]:indptr[dofs[t, i] + 1]]
            for j in range(dofs.shape[1]):
                positions[t, i, j] = indptr[dofs[t, i]] + np.searchsorted(row, dofs[t, j])


class Pattern:
    """CSR pattern of the elements ``element_dofs`` (n_local, n_elements) on ``n_dofs`` DOFs.

    ``dofs`` (n_elements, n_local) and ``positions`` (n_elements, n_local,
    n_local) are the maps of the kernels: local DOF i of element t is global
    ``dofs[t, i]``, and the element matrix entry (i, j) is stored at
    ``data[positions[t, i, j]]``. Indices and maps are int32 while the
    pattern can have fewer than 2^31 entries (n_elements n_local^2 does not
    reach it), int64 otherwise. Built by a compiled
    two-pass count and fill, so that memory holds the pattern and its maps
    only (a sparse product E^T E of the element-DOF incidence E needed twice
    as much at 1e5 3243 elements).
    """

    def __init__(self, element_dofs, n_dofs):
        element_dofs = np.asarray(element_dofs)
        n_local, n_elements = element_dofs.shape
        self.n_dofs = int(n_dofs)
        dofs = np.ascontiguousarray(element_dofs.T, dtype=np.int64)
        indptr = np.empty(self.n_dofs + 1, dtype=np.int64)
        index_type = np.int32 if dofs.size**2 // n_elements < 2**31 else np.int64  # nnz bound
        _build(dofs, self.n_dofs, indptr, np.empty(0, dtype=index_type),
               np.empty((0, 0, 0), dtype=index_type))
        self.indices = np.empty(indptr[-1], dtype=index_type)
        self.positions = np.empty((n_elements, n_local, n_local), dtype=index_type)
        _build(dofs, self.n_dofs, indptr, self.indices, self.positions)
        self.indptr = indptr.astype(index_type)
        self.dofs = dofs.astype(index_type)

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
