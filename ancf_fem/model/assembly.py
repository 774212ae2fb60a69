"""Structured fast path for the elastic force and tangent of vector elements.

For a vector element ``ElementVector(s, dim=d)`` (d = 3, or 2 for a planar
body) the shape-function matrix is S = s (x) I_d, so the position gradient is
F = sum_i x_i (x) grad s_i with the nodal d-vectors x_i. The kernel below
evaluates the internal force int (F S) : grad v and the tangent
int (grad du S + F dS) : grad v of :mod:`ancf_fem.forms.elasticity` with the
gradients of the scalar functions s_i only, which it evaluates itself from
the scalar element and the mapping (the stock form loop calls the form once
per pair of the d n vector functions of a vector basis, which also holds all
their values and gradients: about 100 kB per 3243 element at 5 x 3 x 3
points against 9 kB here). Everything runs in chunks of :data:`CHUNK`
elements, so time and temporary memory per element do not grow with the
mesh. It reproduces the form assembly to round-off and keeps the sparsity
pattern fixed. :class:`FormAssembler` sums the stock assembly of forms: the
reference path of elements with their own kernel (the cables,
:mod:`ancf_fem.model.cable_assembly`).
"""

import numpy as np
from scipy.sparse import csr_matrix
from skfem import asm

from ..errors import InadmissibleStateError
from ..forms.strain import voigt_pairs
from ..mapping import nodal_vectors


#: Elements per chunk of the assembly (and of the evaluation of the scalar gradients): the
#: temporaries (about 170 kB per 3243 element with the default rule) stay bounded, so the cost
#: per element does not grow with the mesh (measured: 150 us per element from 100 to 4000
#: elements with 128, 37 MB of temporaries at 4000; with 4096, 260 us and 680 MB).
CHUNK = 128


def _chunks(n_elements):
    """Slices of :data:`CHUNK` consecutive elements covering ``n_elements``."""
    return (slice(start, min(start + CHUNK, n_elements)) for start in range(0, n_elements, CHUNK))


def _symmetric_index(dim):
    """Index into a Voigt vector giving the dim x dim symmetric tensor."""
    index = np.empty((dim, dim), dtype=int)
    for k, (i, j) in enumerate(voigt_pairs(dim)):
        index[i, j] = index[j, i] = k
    return index


class _Term:
    """One elastic term: a law on its own rule, with the scalar gradients and weights at its points.

    ``quadrature`` (X, W) is in the reference coordinates of the scalar
    element s of ``dofs.element = ElementVector(s, d)``. G = grad s_i and
    dx = |det DF| W are those of a scikit-fem basis of s on the rule,
    evaluated with ``s.gbasis`` and ``mapping`` :data:`CHUNK` elements at a
    time (the mapping's arrays for all elements are never held at once).
    ``frame(X, tind)`` is the local frame (d, d, t, q) of a local law.
    """

    def __init__(self, law, quadrature, dofs, mapping, frame):
        element, dim = dofs.element.elem, dofs.element.dim
        n_local, n_elements = dofs.element_dofs.shape
        n_scalar = n_local // dim
        if law.dim != dim:
            raise ValueError(f"law: expected a law for {dim}D strains on this {dim}D basis, got a "
                             f"{len(law.voigt)} x {len(law.voigt)} Voigt matrix ({law.dim}D)")
        X, W = quadrature
        self.G = np.empty((n_elements, X.shape[-1], dim, n_scalar))  # (t, q, b, i)
        dx = np.empty((n_elements, X.shape[-1]))
        for chunk in _chunks(n_elements):
            tind = np.arange(chunk.start, chunk.stop)
            G = np.stack([element.gbasis(mapping, X, i, tind=tind)[0].grad
                          for i in range(n_scalar)])  # (i, b, t, q)
            if law.local:
                # Material gradients in the local frame: Q^T grad s_i.
                G = np.einsum('ai...,na...->ni...', frame(X, tind), G)
            self.G[chunk] = np.transpose(G, (2, 3, 1, 0))
            dx[chunk] = np.abs(mapping.detDF(X, tind=tind)) * W
        self.dx = dx[..., None, None]
        self.law = law
        #: the Voigt matrix of a linear law (None for a nonlinear one)
        self.D = law.voigt if law.linear else None
        self.P, self.Q = np.array(voigt_pairs(dim)).T
        self.symmetric = _symmetric_index(dim)
        #: theta = alpha_T dT at the points (t, q, 1, 1), or None: E_m = E - theta I
        self.thermal = None


def _flat(A):
    """(t, q, m, n) -> (t, q m, n): a product A^T B of two such arrays sums over q and m."""
    return A.reshape(A.shape[0], -1, A.shape[-1])


class ElementScatter:
    """Sums element vectors and matrices into global ones with a fixed CSR pattern.

    ``element_dofs`` (n_local, n_elements) as in scikit-fem; element arrays
    are ordered like its rows. The pattern is computed once, so every matrix
    has the same indices and indptr (scikit-fem's COO -> CSR conversion can
    drop entries that happen to be zero).
    """

    def __init__(self, element_dofs, n_dofs):
        self.n_dofs = n_dofs
        n_local, n_elements = element_dofs.shape
        # (r, c) is stored iff an element holds both DOFs: the pattern of E^T E for the
        # element-DOF incidence matrix E (n_elements, n_dofs).
        incidence = csr_matrix((np.ones(element_dofs.size, dtype=np.int32), element_dofs.T.ravel(),
                                np.arange(0, element_dofs.size + 1, n_local)),
                               shape=(n_elements, n_dofs))
        pattern = (incidence.T @ incidence).tocsr()
        pattern.sort_indices()
        self._indices = pattern.indices.astype(np.int32)
        self._indptr = pattern.indptr.astype(np.int32)
        # The stored entry of element pair (i, j) (row-major, as K.ravel()): the rank of
        # its key r n_dofs + c among the sorted keys of the pattern, element chunk by chunk
        # among the entries of the rows the chunk touches (no sort of all the pairs).
        self._position = np.empty((n_elements, n_local, n_local), dtype=np.int32)
        for chunk in _chunks(n_elements):
            local = element_dofs[:, chunk].T.astype(np.int64)
            first, last = local.min(), local.max() + 1
            low, high = self._indptr[first], self._indptr[last]
            rows = np.repeat(np.arange(first, last), np.diff(self._indptr[first:last + 1]))
            keys = rows * n_dofs + self._indices[low:high]
            self._position[chunk] = low + np.searchsorted(
                keys, local[:, :, None] * n_dofs + local[:, None, :])
        self._position = self._position.ravel()
        self._force_position = element_dofs.T.ravel()

    def vector(self, f):
        """Global vector of the element vectors f (n_elements, n_local) (any shape of that size)."""
        return np.bincount(self._force_position, weights=f.ravel(), minlength=self.n_dofs)

    def matrix(self, K):
        """Global CSR matrix of the element matrices K (n_elements, n_local, n_local)."""
        return self.csr(np.bincount(self._position, weights=K.ravel(),
                                    minlength=len(self._indices)))

    def csr(self, data):
        """The CSR matrix of the fixed pattern with the stored values ``data`` (nnz,)."""
        return csr_matrix((data, self._indices, self._indptr), shape=(self.n_dofs, self.n_dofs))

    @property
    def nnz(self):
        return len(self._indices)

    def add(self, start, f, vector, K=None, data=None):
        """Add the element arrays f (c, n_local) (and K (c, n_local, n_local)) of a chunk.

        The chunk holds the elements start .. start + c - 1; f goes into the
        global ``vector`` (n_dofs,), K into the stored values ``data`` (nnz,)
        of :meth:`csr`. The sums run over the range of positions the
        chunk touches only, so a chunked assembly costs the same per element
        whatever the number of elements. The sums equal those of
        :meth:`vector` and :meth:`matrix` bit for bit (both add the element
        arrays in element order).
        """
        for positions, values, out in ((self._force_position, f, vector),
                                       (self._position, K, data)):
            if values is None:
                continue
            size = values.size
            chunk = positions[start * (size // len(values)):][:size]
            low, high = chunk.min(), chunk.max() + 1
            out[low:high] += np.bincount(chunk - low, weights=values.ravel(), minlength=high - low)


class StructuredAssembler:
    """Fast internal force and tangent for a sum of (law, rule) terms.

    ``dofs`` are the Dofs of the body's vector element ``ElementVector(s, d)``
    (d = 3, or 2 for a planar body), ``mapping`` the mapping of the scalar
    element s. ``terms`` is a list of ``(law, quadrature)``: each law
    (:class:`~ancf_fem.forms.materials.LinearElasticLaw`) is integrated with
    its own rule (X, W) (e.g. full and centreline quadrature) from the scalar
    gradients grad s_i alone (:class:`_Term`): no vector basis is built.
    ``frame(X, tind)`` gives the local frame at points of elements ``tind``
    (used by local laws, may be None otherwise). The laws must be
    d-dimensional (6 x 6 or 3 x 3 Voigt matrices). ``inadmissible_note`` is
    appended to the message of an inadmissible state (what the model knows
    about it).
    """

    def __init__(self, dofs, mapping, terms, frame=None, inadmissible_note=""):
        self.inadmissible_note = inadmissible_note
        self.n_dofs = dofs.N
        self.element_dofs = dofs.element_dofs
        self.n_elements = self.element_dofs.shape[1]
        self.dim = dofs.element.dim
        self.n_scalar = self.element_dofs.shape[0] // self.dim
        self.terms = [_Term(law, quadrature, dofs, mapping, frame) for law, quadrature in terms]
        self.scatter = ElementScatter(self.element_dofs, self.n_dofs)

    def _gradient(self, term, x, elements):
        """F = sum_i x_i (x) grad s_i at the points of ``elements`` (x: theirs): (t, q, d, d)."""
        return np.swapaxes(x, 1, 2)[:, None] @ np.swapaxes(term.G[elements], 2, 3)

    @staticmethod
    def _strain(F):
        """Green-Lagrange strain E = (F^T F - I)/2: (t, q, d, d)."""
        return 0.5 * (np.swapaxes(F, 2, 3) @ F - np.eye(F.shape[-1]))

    @staticmethod
    def _mechanical(term, E, elements):
        """E_m = E - theta I in ``elements`` (the term's thermal eigenstrain): (t, q, d, d)."""
        return E if term.thermal is None else E - term.thermal[elements] * np.eye(E.shape[-1])

    @staticmethod
    def _stress(term, E):
        """(S (t, q, d, d), D) of the mechanical strain E: D = dS/dE in Voigt form, (n, n) or per point."""
        P, Q = term.P, term.Q
        S, D = term.law.voigt_stress_and_moduli(E[..., P, Q] * (2 - (P == Q)))
        return S[..., term.symmetric], D

    def _state(self, term, x, x_previous, elements):
        """(F_left, F, S, D, factor) of the force int (F_left S) : grad v and its tangent.

        One state: F_left = F, S = S(E_m(F)), D = dS/dE, factor 1. Two states (the
        discrete gradient of Simo and Tarnow 1992): F_left = (F_n + F)/2 and
        S = D (E_n + E)/2, whose derivative with respect to the new state
        carries the factor 1/2 (DESIGN.md, Dynamics).
        """
        F = self._gradient(term, x, elements)
        self._check_admissible(F, elements)
        E = self._mechanical(term, self._strain(F), elements)
        if x_previous is None:
            return (F, F, *self._stress(term, E), 1.0)
        if not term.law.linear:
            raise ValueError(f"previous: the discrete gradient S_a = D (E_n + E)/2 is exact only "
                             f"for laws linear in E, got {type(term.law).__name__}")
        F_previous = self._gradient(term, x_previous, elements)
        E_average = 0.5 * (E + self._mechanical(term, self._strain(F_previous), elements))
        return (0.5 * (F + F_previous), F, *self._stress(term, E_average), 0.5)

    def _check_admissible(self, F, elements):
        """Raise InadmissibleStateError unless det F > 0 at every point of F (t, q, d, d).

        det = F_0 . F_1 x F_2 for the columns F_k in 3D, F_00 F_11 - F_01 F_10
        in the plane; the message names the element by its index in the mesh
        (F holds the selected ``elements``).
        """
        if F.shape[-1] == 2:
            det = F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0]
        else:
            det = np.einsum('...i,...i->...', F[..., 0], np.cross(F[..., 1], F[..., 2]))
        if not np.all(det > 0):
            t, q = np.unravel_index(np.argmin(np.where(np.isnan(det), -np.inf, det)), det.shape)
            element = np.arange(self.n_elements)[elements][t]
            raise InadmissibleStateError(
                f"e: not an admissible state: det F = {det[t, q]:.3g} <= 0 in element {element} at "
                f"quadrature point {q} (the material is inverted or collapsed)"
                + self.inadmissible_note)

    def _force(self, term, F, S, elements):
        """Element forces int (F S) : grad(s_i e_a) dV: (t, i, a)."""
        P = (F @ S) * term.dx[elements]
        return np.swapaxes(_flat(term.G[elements]), 1, 2) @ _flat(np.swapaxes(P, 2, 3))

    def _nodal(self, e):
        return None if e is None else nodal_vectors(e, self.element_dofs, self.n_scalar)

    def internal_force(self, e):
        """Global internal force vector for the coordinates ``e`` (element chunk by chunk)."""
        x = self._nodal(e)
        f = np.zeros(self.n_dofs)
        for elements in _chunks(self.n_elements):
            f_e = 0.0
            for term in self.terms:
                F, _, S, _, _ = self._state(term, x[elements], None, elements)
                f_e = f_e + self._force(term, F, S, elements)
            self.scatter.add(elements.start, f_e, f)
        return f

    def strain_energy(self, e):
        """Strain energy sum int W(E_m) dV of the terms (E_m : D : E_m / 2 for linear laws)."""
        x = self._nodal(e)
        energy = 0.0
        for elements in _chunks(self.n_elements):
            for term in self.terms:
                E = self._mechanical(
                    term, self._strain(self._gradient(term, x[elements], elements)), elements)
                if term.law.linear:
                    density = 0.5 * np.einsum('...ij,...ij->...', self._stress(term, E)[0], E)
                else:
                    density = term.law.energy_density(np.moveaxis(E, (2, 3), (0, 1)))
                energy += np.sum(density * term.dx[elements][..., 0, 0])
        return energy

    def strain_matrix(self, G, F):
        """B[v, (i, a)] = dE_v / dx_ia with dE = sym(F^T (e_a (x) grad s_i)): (t, q, 6 or 3, n)."""
        pairs = voigt_pairs(self.dim)
        B = np.empty(G.shape[:2] + (len(pairs), self.n_scalar, self.dim))
        for v, (p, r) in enumerate(pairs):
            B[..., v, :, :] = G[..., r, :, None] * F[..., None, :, p]
            if p != r:
                B[..., v, :, :] += G[..., p, :, None] * F[..., None, :, r]
        return B.reshape(G.shape[:2] + (len(pairs), self.dim * self.n_scalar))

    def element_tangents(self, e, elements=slice(None), previous=None):
        """Element forces (t, n_scalar, d) and tangents (t, n, n) of the selected ``elements``.

        With ``previous`` (the coordinates e_n of the last step) the force is
        the discrete gradient f(e_n, e) of :meth:`discrete_gradient_force_and_tangent`
        and the tangent its (unsymmetric) derivative with respect to e.
        """
        return self._element_tangents(self._nodal(e)[elements],
                                      None if previous is None else self._nodal(previous)[elements],
                                      elements)

    def _element_tangents(self, x, x_previous, elements):
        """:meth:`element_tangents` of the nodal vectors x (and x_previous) of ``elements``."""
        n_elements, n = x.shape[0], self.dim * self.n_scalar
        f = np.zeros((n_elements, self.n_scalar, self.dim))
        K = np.zeros((n_elements, n, n))
        blocks = K.reshape(n_elements, self.n_scalar, self.dim, self.n_scalar, self.dim)
        for term in self.terms:
            F_left, F, S, D, factor = self._state(term, x, x_previous, elements)
            f += self._force(term, F_left, S, elements)
            G, dx = term.G[elements], term.dx[elements]
            B = self.strain_matrix(G, F)
            B_left = B if F_left is F else self.strain_matrix(G, F_left)
            K += np.swapaxes(_flat(B_left), 1, 2) @ _flat((D @ B) * (factor * dx))
            geometric = np.swapaxes(_flat((S @ G) * (factor * dx)), 1, 2) @ _flat(G)
            for a in range(self.dim):
                blocks[:, :, a, :, a] += geometric
        return f, K

    def _assemble(self, e, previous=None):
        """Global force and tangent, element chunk by element chunk (:data:`CHUNK`)."""
        x, x_previous = self._nodal(e), self._nodal(previous)
        f, data = np.zeros(self.n_dofs), np.zeros(self.scatter.nnz)
        for elements in _chunks(self.n_elements):
            f_e, K_e = self._element_tangents(
                x[elements], None if x_previous is None else x_previous[elements], elements)
            self.scatter.add(elements.start, f_e, f, K_e, data)
        return f, self.scatter.csr(data)

    def internal_force_and_tangent(self, e):
        """Internal force and tangent K = d f / d e (CSR, fixed pattern)."""
        return self._assemble(e)

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Discrete gradient f(e_n, e) = int (F_m S_a) : grad v dV and its tangent d f / d e.

        F_m = F((e_n + e)/2), S_a = D (E(e_n) + E(e))/2: for the quadratic
        strain energy of S = D E, U(e) - U(e_n) = f(e_n, e) . (e - e_n)
        exactly (Simo and Tarnow 1992). The tangent is not symmetric.
        """
        return self._assemble(e, previous)


class FormAssembler:
    """Internal force, tangent and strain energy by scikit-fem's stock assembly of forms.

    ``terms`` is a list of ``(basis, forms, keywords)``: ``forms`` maps
    ``"force"``, ``"tangent"`` and ``"energy"`` to a LinearForm, BilinearForm
    and Functional of the state keyword ``position``, each term on its own
    basis (quadrature), with the fixed assembly ``keywords`` (e.g. the
    reference field): the reference path that a structured kernel is tested
    against. ``no_discrete_gradient`` says why the element has none.
    """

    def __init__(self, terms, no_discrete_gradient):
        self.terms, self.no_discrete_gradient = terms, no_discrete_gradient

    def _sum(self, kind, e):
        return sum(asm(forms[kind], basis, position=basis.interpolate(e), **keywords)
                   for basis, forms, keywords in self.terms)

    def internal_force(self, e):
        return self._sum("force", e)

    def internal_force_and_tangent(self, e):
        return self._sum("force", e), csr_matrix(self._sum("tangent", e))

    def strain_energy(self, e):
        return float(self._sum("energy", e))

    def discrete_gradient_force_and_tangent(self, previous, e):
        refuse_discrete_gradient(self.no_discrete_gradient)


def refuse_discrete_gradient(reason):
    """Raise the ValueError of an assembler without a discrete gradient; ``reason`` says why."""
    raise ValueError(f"scheme: the energy-conserving scheme needs a discrete gradient of the "
                     f"strain energy, {reason}; integrate with generalized-alpha "
                     "(Scheme.generalized_alpha)")
