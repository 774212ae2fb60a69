"""The stock scikit-fem assembly of an element's forms: the reference path of the compiled kernels.

:class:`FormAssembler` sums ``asm(form, basis)`` over an element's energy
terms (each on its own basis): the definition that the compiled kernels of
:mod:`ancf_fem.kernels` are tested against (the cables'
:attr:`~ancf_fem.model.bodies.cable.Cable.form_assembler`). The continuum bodies
(beams, solids) give their terms as ``form_terms()``, which
:func:`assemble_elastic_forms` and :func:`elastic_form_energy` assemble.
"""

from scipy.sparse import csr_matrix
from skfem import asm

from ... import forms


def assemble_elastic_forms(terms, e, previous=None):
    """(f, K) of the elastic ``terms`` [(law, basis, keywords)] by the stock assembly of the forms.

    :func:`~ancf_fem.forms.internal_force` and :func:`~ancf_fem.forms.tangent`
    of each law on its basis with its fixed ``keywords`` (frame, thermal
    strain); with ``previous`` (e_n) the discrete gradient
    :func:`~ancf_fem.forms.discrete_gradient_force` and its tangent.
    """
    force, tangent = forms.internal_force, forms.tangent
    if previous is not None:
        force, tangent = forms.discrete_gradient_force, forms.discrete_gradient_tangent
    f, K = 0.0, 0.0
    for law, basis, keywords in terms:
        state = {"position": basis.interpolate(e)}
        if previous is not None:
            state["previous"] = basis.interpolate(previous)
        f = f + asm(force(law), basis, **keywords, **state)
        K = K + asm(tangent(law), basis, **keywords, **state)
    return f, K


def elastic_form_energy(terms, e):
    """Strain energy of the elastic ``terms`` by the stock assembly of :func:`~ancf_fem.forms.strain_energy`."""
    return float(sum(asm(forms.strain_energy(law), basis, position=basis.interpolate(e), **keywords)
                     for law, basis, keywords in terms))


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
