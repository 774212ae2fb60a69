"""The elastic terms of a continuum body (beam or Lagrange solid) and the compiled kernels they call.

A body's elastic energy is a sum of terms, each a law on its own quadrature
rule (the full and centre parts of the locking-relieved split, the nodal
transverse block, the torsion correction). :class:`ContinuumAssembler` holds
what the kernels of :mod:`ancf_fem.kernels.continuum` need, built once: the
local derivatives of the reference functions at each rule's points (one
table per rule, shared by all elements), the reference nodal vectors and
element lengths, the compiled form of each law and the fixed CSR pattern.
It evaluates the internal force, tangent, strain energy, the discrete
gradient of the energy-conserving scheme and the Kelvin-Voigt damping of
the terms by calling the kernels; the stock scikit-fem assembly of the
forms (:mod:`ancf_fem.forms`) is their definition and reference
(tests/test_kernels_continuum.py).
"""

from dataclasses import dataclass, field, replace

import numpy as np

from ...errors import InadmissibleStateError
from ...forms.materials import LinearElasticLaw, NeoHookean, lame_parameters
from ...kernels import continuum, geometry
from ...kernels.laws import LINEAR, NEO_HOOKEAN, NEO_HOOKEAN_PLANE_STRESS
from ...kernels.pattern import Pattern

#: An empty thermal-strain table: the kernels' "no thermal strain".
_NO_THERMAL = np.zeros((0, 0))


def compiled_law(law):
    """(kind, params) of a law of :mod:`ancf_fem.forms.materials` for :mod:`ancf_fem.kernels.laws`."""
    if isinstance(law, LinearElasticLaw):
        return LINEAR, np.ascontiguousarray(law.voigt, dtype=float).ravel()
    if isinstance(law, NeoHookean):
        kind = NEO_HOOKEAN_PLANE_STRESS if law.plane_stress else NEO_HOOKEAN
        return kind, np.array(lame_parameters(law.E, law.nu), dtype=float)
    raise TypeError(f"law: expected a LinearElasticLaw or a NeoHookean law, got "
                    f"{type(law).__name__}")


#: Extents per element the kernels take (``lengths`` (t, 3), ``powers`` (n, 3)): a beam's
#: length, a plate's two sides, a brick's three; the unused ones are 1 with power 0.
EXTENTS = 3


def extents(lengths):
    """Element extents (t,) or (t, k), k <= 3, as the kernels' (t, 3), padded with ones."""
    lengths = np.asarray(lengths, dtype=float)
    lengths = lengths[:, None] if lengths.ndim == 1 else lengths
    padded = np.ones((lengths.shape[0], EXTENTS))
    padded[:, :lengths.shape[1]] = lengths
    return padded


def reference_derivatives(element, X):
    """Local derivatives of the scalar functions of unit extents at the points X: ((q, d, n), powers (n, 3)).

    An ANCF element (``shape_function(i, X, sizes)``) is evaluated at unit
    extents with its ``size_powers`` (n, k), s_i = prod_k l_k^p_ik s_i(1), or
    a beam's ``length_powers`` (n,) (its one extent, the length); a
    scikit-fem Lagrange element through ``lbasis`` (no extent, p_i = 0).
    """
    if hasattr(element, "shape_function"):
        n = element.n_shape_functions
        if hasattr(element, "size_powers"):
            powers = np.asarray(element.size_powers, dtype=float)
            unit = np.ones((1, powers.shape[1]))
        else:  # a beam: one extent, its length
            powers = np.asarray(element.length_powers, dtype=float)[:, None]
            unit = np.ones(1)
        dN = np.stack([element.shape_function(i, X, unit)[1][:, 0] for i in range(n)], -1)
    else:
        n = element.doflocs.shape[0]
        dN = np.stack([element.lbasis(X, i)[1] for i in range(n)], -1)
        powers = np.zeros((n, 1))
    padded = np.zeros((n, EXTENTS))
    padded[:, :powers.shape[1]] = powers
    return np.ascontiguousarray(np.transpose(dN, (1, 0, 2)), dtype=float), padded


def elastic_term(law, rule, element):
    """The :class:`ElasticTerm` of ``law`` on ``rule`` (X, W) of ``element``: the law compiled, the rule's tables."""
    X, W = rule
    derivatives, powers = reference_derivatives(element, X)
    return ElasticTerm(law, *compiled_law(law), derivatives, np.ascontiguousarray(W, dtype=float),
                       powers)


@dataclass
class ElasticTerm:
    """One law on one rule: the law, its compiled form and the rule's tables."""

    law: object
    kind: int
    params: np.ndarray
    derivatives: np.ndarray  # (q, d, n)
    weights: np.ndarray  # (q,)
    powers: np.ndarray  # (n, 3)
    #: theta = alpha_T dT at the points (t, q), or the empty table
    thermal: np.ndarray = field(default_factory=lambda: _NO_THERMAL)


class ContinuumAssembler:
    """Force, tangent, energy, discrete gradient and damping of the elastic terms of a body.

    Parameters
    ----------
    element_dofs
        (n_local, n_elements) global DOFs of each element, local order
        i d + a (component a of scalar function i), as scikit-fem's Dofs of
        ``ElementVector(s, d)``.
    n_dofs
        Number of global DOFs.
    x0
        Reference nodal vectors (n_elements, n, d).
    lengths
        Element extents in parameter space, (n_elements,) (a beam's lengths;
        ones for a Lagrange solid) or (n_elements, k) (a plate's two sides, a
        brick's three): :func:`extents`.
    terms
        ``(law, (X, W), element)`` per term: a law of
        :mod:`ancf_fem.forms.materials` (d-dimensional), its rule in the
        element's local coordinates and the scalar element s; or an
        :class:`ElasticTerm` (:func:`elastic_term`).
    inadmissible_note
        Appended to the message of an inadmissible state (what the model knows).
    """

    def __init__(self, element_dofs, n_dofs, x0, lengths, terms, inadmissible_note=""):
        self.x0 = np.ascontiguousarray(x0, dtype=float)
        self.n_elements, self.n_scalar, self.dim = self.x0.shape
        self.pattern = Pattern(element_dofs, n_dofs, self.dim)
        self.n_dofs = int(n_dofs)
        self.element_dofs = element_dofs
        self.lengths = np.ascontiguousarray(extents(lengths))
        self.inadmissible_note = inadmissible_note
        self.terms = [term if isinstance(term, ElasticTerm) else elastic_term(*term)
                      for term in terms]
        for term in self.terms:
            if term.law.dim != self.dim:
                raise ValueError(f"law: expected a law for {self.dim}D strains on this "
                                 f"{self.dim}D body, got one for {term.law.dim}D strains")
        #: incremented by every change of a thermal strain (for the batches of a system)
        self.version = 0
        #: (first element, body number) of the bodies of a batch (:meth:`batched`), or None
        self.members = None

    def signature(self):
        """What bodies must share to be evaluated in one call: dimension, functions, terms."""
        return (self.dim, self.n_scalar, self.inadmissible_note, tuple(
            (term.kind, term.law.local, term.params.tobytes(), term.derivatives.tobytes(),
             term.weights.tobytes(), term.powers.tobytes()) for term in self.terms))

    @classmethod
    def batched(cls, assemblers, offsets, n_dofs, numbers):
        """One assembler for the bodies of ``assemblers`` (equal :meth:`signature`) in a system.

        Their elements are numbered one after another, their DOFs shifted by
        their ``offsets`` in the system's ``n_dofs`` coordinates; ``numbers``
        are the bodies' numbers in the system (for the messages). The thermal
        strains are those of the bodies when called (:meth:`refresh_thermal`).
        """
        first = assemblers[0]
        batch = cls(np.hstack([a.element_dofs + offset for a, offset in zip(assemblers, offsets)]),
                    n_dofs, np.concatenate([a.x0 for a in assemblers]),
                    np.concatenate([a.lengths for a in assemblers]),
                    [replace(term, thermal=_NO_THERMAL) for term in first.terms],
                    first.inadmissible_note)
        starts = np.cumsum([0] + [a.n_elements for a in assemblers[:-1]])
        batch.members = list(zip(starts, numbers))
        batch.refresh_thermal(assemblers)
        return batch

    def refresh_thermal(self, assemblers):
        """Take the thermal strains of the batch's bodies ``assemblers`` (zero where one has none)."""
        for k, term in enumerate(self.terms):
            parts = [a.terms[k].thermal for a in assemblers]
            if all(part.size == 0 for part in parts):
                term.thermal = _NO_THERMAL
                continue
            term.thermal = np.concatenate([
                part if part.size else np.zeros((a.n_elements, len(term.weights)))
                for part, a in zip(parts, assemblers)])

    @property
    def linear(self):
        """Every term's law is linear in E (S = D E)."""
        return all(term.law.linear for term in self.terms)

    def set_thermal_strain(self, index, theta):
        """theta = alpha_T dT (n_elements, n_points) at the points of term ``index``."""
        term = self.terms[index]
        self.version += 1
        term.thermal = np.ascontiguousarray(
            np.broadcast_to(theta, (self.n_elements, len(term.weights))), dtype=float)

    def term_arguments(self, term):
        """The arguments of the continuum kernels for one of :attr:`terms`, after ``indptr``.

        (dofs, offsets, dN, W, powers, lengths, x0, local, theta, kind, params):
        :func:`ancf_fem.kernels.continuum.internal_forces` takes them between
        ``indptr`` and its output arrays.
        """
        return (self.pattern.dofs, self.pattern.offsets, *self._geometry(term), term.thermal,
                term.kind, term.params)

    def _geometry(self, term):
        return (term.derivatives, term.weights, term.powers, self.lengths, self.x0,
                term.law.local)

    def _element_name(self, t):
        """``element t``, or ``element t of body k`` in a batch of several bodies."""
        if self.members is None or len(self.members) == 1:
            return f"element {t}"
        start, number = next((start, number) for start, number in reversed(self.members)
                             if start <= t)
        return f"element {t - start} of body {number}"

    def _check(self, info):
        """Raise InadmissibleStateError for the point a kernel reported in ``info``."""
        if info[1] >= 0:
            raise InadmissibleStateError(
                f"e: not an admissible state: det F = {info[0]:.3g} <= 0 in "
                f"{self._element_name(int(info[1]))} at quadrature point {int(info[2])} (the "
                "material is inverted or collapsed)" + self.inadmissible_note)

    def add_forces(self, mode, e, previous, f, data, indptr):
        """Add the force (and tangent) of ``mode`` into ``f`` and ``data`` (the values of a pattern
        with the row starts ``indptr`` whose rows of these elements are those of :attr:`pattern`)."""
        if mode == continuum.DISCRETE_GRADIENT:
            for term in self.terms:
                if not term.law.linear:
                    raise ValueError(f"previous: the discrete gradient S_a = D (E_n + E)/2 is "
                                     f"exact only for laws linear in E, got "
                                     f"{type(term.law).__name__}")
        info = np.empty(3)
        for term in self.terms:
            dofs, offsets, *rest = self.term_arguments(term)
            continuum.internal_forces(mode, e, e if previous is None else previous, dofs, indptr,
                                      offsets, *rest, f, data, info)
            self._check(info)

    def _forces(self, mode, e, previous=None):
        f = np.zeros(self.n_dofs)
        data = self.pattern.zeros() if mode != continuum.FORCE else np.zeros(0)
        self.add_forces(mode, e, previous, f, data, self.pattern.indptr)
        return f, data

    def internal_force(self, e):
        """Global internal force vector of the coordinates ``e``."""
        return self._forces(continuum.FORCE, e)[0]

    def internal_force_and_tangent(self, e):
        """Internal force and tangent K = d f / d e (CSR, fixed pattern)."""
        f, data = self._forces(continuum.FORCE_AND_TANGENT, e)
        return f, self.pattern.csr(data)

    def discrete_gradient_force_and_tangent(self, previous, e):
        """Discrete gradient f(e_n, e) = int (F_m S_a) : grad v dV and its tangent d f / d e.

        F_m = F((e_n + e)/2), S_a = D (E(e_n) + E(e))/2: for the quadratic
        strain energy of S = D E, U(e) - U(e_n) = f(e_n, e) . (e - e_n)
        exactly (Simo and Tarnow 1992). The tangent is not symmetric.
        """
        f, data = self._forces(continuum.DISCRETE_GRADIENT, e, previous)
        return f, self.pattern.csr(data)

    def strain_energy(self, e):
        """Strain energy sum int W(E_m) dV of the terms."""
        energy, info = 0.0, np.empty(3)
        for term in self.terms:
            energy += continuum.strain_energy(e, self.pattern.dofs, *self._geometry(term),
                                              term.thermal, term.kind, term.params, info)
            self._check(info)
        return energy

    @property
    def _maps(self):
        """The pattern's (dofs, indptr, offsets): where the kernels write."""
        return self.pattern.dofs, self.pattern.indptr, self.pattern.offsets

    def element_tangent(self, e, element):
        """The tangent (n_local, n_local) of one element alone, at the coordinates ``e``."""
        n_local = self.n_scalar * self.dim
        one = slice(element, element + 1)
        local = Pattern(np.arange(n_local)[:, None], n_local, self.dim)  # one dense element
        e_local = np.asarray(e, dtype=float)[self.pattern.dofs[element]]
        f, data, info = np.zeros(n_local), local.zeros(), np.empty(3)
        for term in self.terms:
            thermal = term.thermal[one] if term.thermal.size else term.thermal
            continuum.internal_forces(continuum.FORCE_AND_TANGENT, e_local, e_local, local.dofs,
                                      local.indptr, local.offsets, term.derivatives, term.weights,
                                      term.powers, self.lengths[one], self.x0[one], term.law.local,
                                      thermal, term.kind, term.params, f, data, info)
            self._check(info)
        return local.csr(data).toarray()

    def material_gradients(self, index):
        """(G (t, q, d, n), dx (t, q)): the material gradients g_i and weights of term ``index``.

        In the beam frame for a local law. The kernels recompute them at each
        point; this table is for checks against a scikit-fem basis.
        """
        term = self.terms[index]
        G = np.empty((self.n_elements, len(term.weights), self.dim, self.n_scalar))
        dx = np.empty(G.shape[:2])
        geometry.material_gradient_table(*self._geometry(term), G, dx)
        return G, dx

    def _damping(self, tangent, alpha, e, edot):
        f = np.zeros(self.n_dofs)
        size = self.pattern.nnz if tangent else 0
        data_K, data_C = np.zeros(size), np.zeros(size)
        n_voigt = 3 if self.dim == 2 else 6
        for term in self.terms:  # a linear law's params are its Voigt matrix D, row by row
            continuum.damping_forces(tangent, alpha, e, edot, *self._maps, *self._geometry(term),
                                     term.params.reshape(n_voigt, n_voigt), f, data_K, data_C)
        return f, data_K, data_C

    def damping_force(self, e, edot, alpha):
        """Kelvin-Voigt force f_d of S_d = alpha D dE/dt on every term (linear laws)."""
        return self._damping(False, alpha, e, edot)[0]

    def damping_forces(self, e, edot, alpha):
        """(f_d, K_d = d f_d / d e, C = d f_d / d e'), CSR with the pattern of the tangent."""
        f, data_K, data_C = self._damping(True, alpha, e, edot)
        return f, self.pattern.csr(data_K), self.pattern.csr(data_C)
