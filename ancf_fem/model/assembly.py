"""Structured fast path for the elastic force and tangent of vector bases.

For a basis ``ElementVector(e, dim=d)`` (d = 3, or 2 for a planar body)
the shape-function matrix is S = s (x) I_d, so the position gradient is
F = sum_i x_i (x) grad s_i with the nodal d-vectors x_i. The kernel below
evaluates the internal force int (F S) : grad v and the tangent
int (grad du S + F dS) : grad v of :mod:`ancf_fem.forms.elasticity` for all
elements at once with the scalar gradients only (the stock form loop calls
the form once per pair of the d n vector functions). It reproduces the form assembly to round-off and keeps
the sparsity pattern fixed. :class:`FormAssembler` sums the stock assembly of
forms: the reference path of elements with their own kernel (the cables,
:mod:`ancf_fem.model.cable_assembly`).
"""

import numpy as np
from scipy.sparse import csr_matrix
from skfem import asm

from ..errors import InadmissibleStateError
from ..forms.strain import voigt_pairs
from ..mapping import nodal_vectors


#: Elements per chunk of the tangent assembly: the temporaries (about 170 kB per 3243 element
#: with the default rule) stay bounded, so the cost per element does not grow with the mesh
#: (measured: 150 us per element from 100 to 4000 elements with 128, 37 MB of temporaries at
#: 4000; with 4096, 260 us and 680 MB).
CHUNK = 128


def _symmetric_index(dim):
    """Index into a Voigt vector giving the dim x dim symmetric tensor."""
    index = np.empty((dim, dim), dtype=int)
    for k, (i, j) in enumerate(voigt_pairs(dim)):
        index[i, j] = index[j, i] = k
    return index


class _Term:
    """One (law, basis) pair: scalar gradients, weights, Voigt matrix and its index pairs."""

    def __init__(self, law, basis, frame):
        dim = basis.elem.dim
        if law.dim != dim:
            raise ValueError(f"law: expected a law for {dim}D strains on this {dim}D basis, got a "
                             f"{len(law.voigt)} x {len(law.voigt)} Voigt matrix ({law.dim}D)")
        n_scalar = basis.Nbfun // dim
        # Vector function d i is s_i e_1: its gradient row 0 is grad s_i.
        G = np.stack([basis.basis[dim * i][0].grad[0] for i in range(n_scalar)])
        if law.local:
            # Material gradients in the local frame: Q^T grad s_i.
            G = np.einsum('ai...,na...->ni...', frame, G)
        self.G = np.ascontiguousarray(np.transpose(G, (2, 3, 1, 0)))  # (t, q, b, i)
        self.dx = basis.dx[..., None, None]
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
        n_local = element_dofs.shape[0]
        rows = np.repeat(element_dofs.T, n_local, axis=1).ravel()
        cols = np.tile(element_dofs.T, (1, n_local)).ravel()
        keys, self._position = np.unique(rows.astype(np.int64) * n_dofs + cols,
                                         return_inverse=True)
        self._indices = (keys % n_dofs).astype(np.int32)
        self._indptr = np.searchsorted(keys // n_dofs, np.arange(n_dofs + 1)).astype(np.int32)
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

    def add(self, start, f, K, vector, data):
        """Add the arrays f (c, n_local) and K (c, n_local, n_local) of elements start .. start + c - 1.

        Into the global ``vector`` (n_dofs,) and the stored values ``data``
        (nnz,) of :meth:`csr`; the sums run over the range of positions the
        chunk touches only, so a chunked assembly costs the same per element
        whatever the number of elements.
        """
        for positions, values, out in ((self._force_position, f, vector),
                                       (self._position, K, data)):
            size = values.size
            chunk = positions[start * (size // len(values)):][:size]
            low, high = chunk.min(), chunk.max() + 1
            out[low:high] += np.bincount(chunk - low, weights=values.ravel(), minlength=high - low)


class StructuredAssembler:
    """Fast internal force and tangent for a sum of (law, basis) terms.

    ``terms`` is a list of ``(law, basis, frame)``: each law
    (:class:`~ancf_fem.forms.materials.LinearElasticLaw`) is integrated with its
    own basis (e.g. full and centreline quadrature), ``frame`` the local frame
    at that basis' points (used by local laws, may be None otherwise). All
    bases share the same mesh and Dofs. ``inadmissible_note`` is appended to
    the message of an inadmissible state (what the model knows about it).
    The dimension d (3, or 2 for a planar body) is that of the vector basis,
    ``basis.elem.dim``; the laws must be d-dimensional (6 x 6 or 3 x 3 Voigt
    matrices).
    """

    def __init__(self, terms, inadmissible_note=""):
        self.inadmissible_note = inadmissible_note
        basis = terms[0][1]
        self.n_dofs = basis.N
        self.element_dofs = basis.element_dofs
        self.dim = basis.elem.dim
        self.n_scalar = basis.Nbfun // self.dim
        self.terms = [_Term(*term) for term in terms]
        self.scatter = ElementScatter(self.element_dofs, self.n_dofs)

    def _gradient(self, term, x, elements=slice(None)):
        """F = sum_i x_i (x) grad s_i at every point: (t, q, d, d)."""
        return np.swapaxes(x, 1, 2)[:, None] @ np.swapaxes(term.G[elements], 2, 3)

    @staticmethod
    def _strain(F):
        """Green-Lagrange strain E = (F^T F - I)/2: (t, q, d, d)."""
        return 0.5 * (np.swapaxes(F, 2, 3) @ F - np.eye(F.shape[-1]))

    @staticmethod
    def _mechanical(term, E):
        """E_m = E - theta I (the thermal eigenstrain of the term, if any): (t, q, d, d)."""
        return E if term.thermal is None else E - term.thermal * np.eye(E.shape[-1])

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
        self._check_admissible(F)
        E = self._mechanical(term, self._strain(F))
        if x_previous is None:
            return (F, F, *self._stress(term, E), 1.0)
        if not term.law.linear:
            raise ValueError(f"previous: the discrete gradient S_a = D (E_n + E)/2 is exact only "
                             f"for laws linear in E, got {type(term.law).__name__}")
        F_previous = self._gradient(term, x_previous, elements)
        E_average = 0.5 * (E + self._mechanical(term, self._strain(F_previous)))
        return (0.5 * (F + F_previous), F, *self._stress(term, E_average), 0.5)

    def _check_admissible(self, F):
        """Raise InadmissibleStateError unless det F > 0 at every point.

        det = F_0 . F_1 x F_2 for the columns F_k in 3D, F_00 F_11 - F_01 F_10
        in the plane.
        """
        if F.shape[-1] == 2:
            det = F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0]
        else:
            det = np.einsum('...i,...i->...', F[..., 0], np.cross(F[..., 1], F[..., 2]))
        if not np.all(det > 0):
            t, q = np.unravel_index(np.argmin(np.where(np.isnan(det), -np.inf, det)), det.shape)
            raise InadmissibleStateError(
                f"e: not an admissible state: det F = {det[t, q]:.3g} <= 0 in element {t} at "
                f"quadrature point {q} (the material is inverted or collapsed)"
                + self.inadmissible_note)

    def _force(self, term, F, S, elements=slice(None)):
        """Element forces int (F S) : grad(s_i e_a) dV: (t, i, a)."""
        P = (F @ S) * term.dx[elements]
        return np.swapaxes(_flat(term.G[elements]), 1, 2) @ _flat(np.swapaxes(P, 2, 3))

    def _nodal(self, e):
        return None if e is None else nodal_vectors(e, self.element_dofs, self.n_scalar)

    def internal_force(self, e):
        """Global internal force vector for the coordinates ``e``."""
        x = self._nodal(e)
        f = 0.0
        for term in self.terms:
            F, _, S, _, _ = self._state(term, x, None, slice(None))
            f = f + self._force(term, F, S)
        return self.scatter.vector(f)

    def strain_energy(self, e):
        """Strain energy sum int W(E_m) dV of the terms (E_m : D : E_m / 2 for linear laws)."""
        x = self._nodal(e)
        energy = 0.0
        for term in self.terms:
            E = self._mechanical(term, self._strain(self._gradient(term, x)))
            if term.law.linear:
                density = 0.5 * np.einsum('...ij,...ij->...', self._stress(term, E)[0], E)
            else:
                density = term.law.energy_density(np.moveaxis(E, (2, 3), (0, 1)))
            energy += np.sum(density * term.dx[..., 0, 0])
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
        for start in range(0, len(x), CHUNK):
            elements = slice(start, start + CHUNK)
            f_e, K_e = self._element_tangents(
                x[elements], None if x_previous is None else x_previous[elements], elements)
            self.scatter.add(start, f_e, K_e, f, data)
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
