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
def _build(dofs, dim, n_dofs, indptr, indices, offsets):
    """Fill the sorted column indices of every row and the offset of every element block.

    Row r holds the DOFs of every element that holds r (a marker per column
    avoids duplicates). ``offsets[t, i, j]`` is where the d columns of scalar
    function j start in the rows of scalar function i of element t, relative
    to the row's start. With ``indices`` empty only ``indptr`` is filled (the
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
        for i in range(offsets.shape[1]):
            row = dofs[t, i * dim]
            columns = indices[indptr[row]:indptr[row + 1]]
            for j in range(offsets.shape[2]):
                offsets[t, i, j] = np.searchsorted(columns, dofs[t, j * dim])


class Pattern:
    """CSR pattern of the elements ``element_dofs`` (n_local, n_elements) of a ``dim``-vector element.

    The local DOF i d + a of an element is component a of its scalar
    function i, and the global DOFs of the d components of one scalar DOF
    are consecutive (``ElementVector(s, d)`` on scikit-fem's Dofs). Then the
    d rows of a scalar DOF hold the same columns, and an element's block of
    scalar functions (i, j) lies in each of those rows as d consecutive
    entries: entry (i d + a, j d + b) of element t is stored at
    ``indptr[dofs[t, i d + a]] + offsets[t, i, j] + b``. So the kernels need
    ``dofs`` (n_elements, n_local) and ``offsets`` (n_elements, n, n), d^2
    times less than a map of every entry (26 MB instead of 230 MB for 1e5
    3243 elements). Indices and maps are int32 while the pattern can have
    fewer than 2^31 entries (n_elements n_local^2 does not reach it), int64
    otherwise. Built by a compiled two-pass count and fill, so that memory
    holds the pattern and its maps only.
    """

    def __init__(self, element_dofs, n_dofs, dim):
        element_dofs = np.asarray(element_dofs)
        n_local, n_elements = element_dofs.shape
        self.n_dofs, self.dim = int(n_dofs), int(dim)
        if n_local % self.dim:
            raise ValueError(f"element_dofs: expected a multiple of dim = {self.dim} local DOFs, "
                             f"got {n_local}")
        blocks = element_dofs.reshape(n_local // self.dim, self.dim, n_elements)
        if np.any(blocks - blocks[:, :1] != np.arange(self.dim)[:, None]):
            raise ValueError("element_dofs: expected the components of each scalar DOF on "
                             "consecutive global DOFs (d k, ..., d k + d - 1), as ElementVector "
                             "numbers them")
        dofs = np.ascontiguousarray(element_dofs.T, dtype=np.int64)
        indptr = np.empty(self.n_dofs + 1, dtype=np.int64)
        index_type = np.int32 if dofs.size**2 // n_elements < 2**31 else np.int64  # nnz bound
        n = n_local // self.dim
        _build(dofs, self.dim, self.n_dofs, indptr, np.empty(0, dtype=index_type),
               np.empty((0, 0, 0), dtype=index_type))
        self.indices = np.empty(indptr[-1], dtype=index_type)
        self.offsets = np.empty((n_elements, n, n), dtype=index_type)
        _build(dofs, self.dim, self.n_dofs, indptr, self.indices, self.offsets)
        self.indptr = indptr.astype(index_type)
        self.dofs = dofs.astype(index_type)

    def positions(self):
        """Where each element matrix entry (i, j) is stored: (n_elements, n_local, n_local).

        The full map, d^2 times larger than ``offsets``; for checks and
        :meth:`matrix`, not for the kernels.
        """
        d = self.dim
        blocks = np.repeat(np.repeat(self.offsets, d, axis=1), d, axis=2).astype(np.int64)
        components = np.tile(np.arange(d), self.offsets.shape[2])
        return self.indptr[self.dofs][:, :, None] + blocks + components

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
        return self.csr(np.bincount(self.positions().ravel(), weights=np.ravel(K),
                                    minlength=self.nnz))
