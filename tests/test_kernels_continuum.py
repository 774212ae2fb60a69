"""The compiled continuum kernels against scikit-fem's stock assembly of the forms (issue 16, 3).

Every compiled quantity of a continuum body, the internal force, tangent,
strain energy, discrete gradient of the energy-conserving scheme and its
tangent (linear laws) and the Kelvin-Voigt damping force with its position
and velocity Jacobians (linear laws), is compared with the stock assembly of
its weak forms (``assemble_forms``, ``elastic_form_energy``,
``assemble_damping_forms``: the definition) on random deformed states (a
large rigid motion plus random nodal perturbations), and checked for its own
properties: tangent = central differences of the compiled force, symmetry,
U(e) - U(e_n) = f(e_n, e) . (e - e_n).

The cases are element x model x reference x thermal:

- elements 3243, 3333 (:class:`Beam`), 2232 (:class:`PlanarBeam`), Hex1,
  HexS2 (20-node serendipity), Hex2 (:class:`SolidBody` with
  ``ElementVector(ElementHex...())``);
- models "svk" (transverse gauss), "ecm-nodal" (the default model),
  "ecm-gauss", "neo-hookean", "ecm-torsion" (torsion="saint-venant", 3D beams
  only); solids take the laws "svk" and "neo-hookean" only. The ECM models
  use distinct shear factors (k2, k3) = (0.8, 0.9) (planar k = 0.8), so that an
  exchange of the two would show;
- reference "straight" (skew straight beam, box mesh) or "curved" (quarter
  circle, or a box mesh with every vertex moved at random: non-affine
  trilinear element maps);
- thermal "off" or "on" (dT = 20 + 10 X_1 with alpha_T = 1.2e-5).

The default run takes a pairwise covering design of the 80 valid cases,
built greedily below (every pair of values of two factors that occurs in a
valid case occurs in the design); the other cases of the full product are
marked slow, so ``-m slow`` completes the product and ``-m "slow or not
slow"`` runs all of it once.

Tolerance of the comparisons with the forms: 1e-12 relative to the largest
entry of the reference (DESIGN.md, "Compiled core"). Both sides sum the same
quadrature terms in a different order (the forms as numpy arrays over all
points, the kernels point by point, the Voigt products with the zero rows of
D skipped), so on these 2-3 element meshes they differ by a few hundred eps
of the largest entry at most; measured over the full product: force 2.2e-14,
tangent 6e-15, energy 1.4e-14, discrete gradient 3.8e-14 (its tangent 6e-15),
damping force, K_d and C 6e-15, 1.5e-14 and 4.6e-15.
"""

import functools
import itertools
import json
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest
from skfem import ElementHex1, ElementHex2, ElementHexS2, ElementVector, MeshHex

from ancf_fem import Material, SolidBody
from ancf_fem.errors import PoissonLockingWarning
from ancf_fem.model.assembly.reference import elastic_form_energy
from ancf_fem.model.loads.damping import KelvinVoigt, assemble_damping_forms

from conftest import ELEMENTS, curved, deformed, rotation, run_without_jit, straight
import test_element_2232 as planar

#: steel that expands when heated (the same material with thermal "off" and "on")
HEATED = Material(E=2.1e11, nu=0.3, rho=7850.0, thermal_expansion=1.2e-5)
#: Kelvin-Voigt retardation time (s)
ALPHA = 2e-3
RTOL = 1e-12  # module docstring


def temperature(X):
    """dT(X) = 20 + 10 X_1: a heated body whose thermal strain varies along x."""
    return 20.0 + 10.0 * X[0]


# The design -----------------------------------------------------------------------------------

BEAM_MODELS = {
    3: {"svk": {"elasticity": "svk", "transverse": "gauss"},
        "ecm-nodal": {"shear_factors": (0.8, 0.9)},
        "ecm-gauss": {"shear_factors": (0.8, 0.9), "transverse": "gauss"},
        "neo-hookean": {"elasticity": "neo-hookean", "transverse": "gauss"},
        "ecm-torsion": {"shear_factors": (0.8, 0.9), "torsion": "saint-venant"}},
    2: {"svk": {"elasticity": "svk", "transverse": "gauss"},
        "ecm-nodal": {"shear_factor": 0.8},
        "ecm-gauss": {"shear_factor": 0.8, "transverse": "gauss"},
        "neo-hookean": {"elasticity": "neo-hookean", "transverse": "gauss"}},
}
SOLID_ELEMENTS = {"Hex1": ElementHex1, "HexS2": ElementHexS2, "Hex2": ElementHex2}
SOLID_LAWS = ("svk", "neo-hookean")
LINEAR_MODELS = ("svk", "ecm-nodal", "ecm-gauss", "ecm-torsion")

#: the factors and their values, in the order of the fields of :class:`Case`
FACTORS = {
    "element": ("3243", "3333", "2232", "Hex1", "HexS2", "Hex2"),
    "model": ("svk", "ecm-nodal", "ecm-gauss", "neo-hookean", "ecm-torsion"),
    "reference": ("straight", "curved"),
    "thermal": ("off", "on"),
}


class Case(NamedTuple):
    """One case of the product: a value of each factor of :data:`FACTORS`."""

    element: str
    model: str
    reference: str
    thermal: str

    @property
    def id(self):
        return "-".join(self)

    @property
    def solid(self):
        return self.element in SOLID_ELEMENTS

    @property
    def linear(self):
        return self.model in LINEAR_MODELS


def valid(case):
    """Solids take the laws "svk" and "neo-hookean"; the torsion correction is for 3D beams."""
    if case.solid:
        return case.model in SOLID_LAWS
    return case.model in BEAM_MODELS[2 if case.element == "2232" else 3]


def full_product():
    """Every valid case of element x model x reference x thermal."""
    return [case for case in itertools.starmap(Case, itertools.product(*FACTORS.values()))
            if valid(case)]


def value_pairs(case):
    """The pairs ((factor, value), (factor, value)) of two factors that ``case`` covers."""
    return set(itertools.combinations(zip(Case._fields, case), 2))


def pairwise_design(cases):
    """A covering design: greedily the case that covers most uncovered pairs, until none is left.

    Deterministic (ties go to the first case in ``cases``). Pairs that no
    valid case has (e.g. Hex2 with ecm-torsion) are never asked for.
    """
    uncovered = set().union(*map(value_pairs, cases))
    design = []
    while uncovered:
        best = max(cases, key=lambda case: len(value_pairs(case) & uncovered))
        design.append(best)
        uncovered -= value_pairs(best)
    return design


PRODUCT = full_product()
DESIGN = pairwise_design(PRODUCT)
CASES = [pytest.param(case, id=case.id, marks=() if case in DESIGN else pytest.mark.slow)
         for case in PRODUCT]
LINEAR_CASES = [param for param in CASES if param.values[0].linear]


def test_design_covers_every_pair():
    """The default cases cover every pair of factor values that a valid case has, with far fewer
    cases than the 80 of the product (the greedy design has 20, the lower bound set by the 20
    valid (element, model) pairs)."""
    assert all(valid(case) for case in DESIGN)
    assert set().union(*map(value_pairs, DESIGN)) == set().union(*map(value_pairs, PRODUCT))
    assert len(PRODUCT) == 80 and len(DESIGN) <= 30


# Bodies and states ----------------------------------------------------------------------------

def box(distorted, n_x=2):
    """A 1 x 0.5 x 0.4 box of n_x x 1 x 1 hexahedra; ``distorted``: each vertex moved by <= 0.06."""
    mesh = MeshHex.init_tensor(np.linspace(0.0, 1.0, n_x + 1), np.linspace(0.0, 0.5, 2),
                               np.linspace(0.0, 0.4, 2))
    if distorted:
        mesh = MeshHex(mesh.p + 0.06 * np.random.default_rng(7).uniform(-1, 1, mesh.p.shape),
                       mesh.t)
    return mesh


def solid_deformed(body, seed=0, amplitude=0.02):
    """A rigid motion x -> R x + c of e0 plus random nodal perturbations of ``amplitude``."""
    rng = np.random.default_rng(seed)
    R, c = rotation(rng.standard_normal(4)), rng.standard_normal(3)
    dofs = body.dofs.element_dofs  # local order i d + a: node i, component a
    points = body.e0[dofs].reshape(-1, 3, dofs.shape[1])
    e = np.empty(body.n_dofs)
    e[dofs] = (np.einsum('ab,ibt->iat', R, points) + c[:, None]).reshape(dofs.shape)
    return e + amplitude * rng.standard_normal(body.n_dofs)


@functools.lru_cache(maxsize=None)
def body_of(case):
    """The body of ``case``: 2 beam elements, or a 2 x 1 x 1 solid; heated if thermal is "on"."""
    if case.solid:
        body = SolidBody(box(case.reference == "curved"), HEATED,
                         element=ElementVector(SOLID_ELEMENTS[case.element]()), law=case.model)
    else:
        if case.element == "2232":
            build = {"straight": planar.straight, "curved": planar.curved}[case.reference]
            kwargs = BEAM_MODELS[2][case.model]
        else:
            build = functools.partial({"straight": straight, "curved": curved}[case.reference],
                                      element=ELEMENTS[case.element])
            kwargs = BEAM_MODELS[3][case.model]
        with warnings.catch_warnings():  # Neo-Hookean with nu > 0 locks, and says so
            warnings.simplefilter("ignore", PoissonLockingWarning)
            body = build(n_elements=2, material=HEATED, **kwargs)
    if case.thermal == "on":
        body.set_temperature_change(temperature)
    return body


def state(case, seed):
    """A random deformed state of the body of ``case`` (the tests' deformed() of each family)."""
    body = body_of(case)
    if case.solid:
        return solid_deformed(body, seed)
    return (planar.deformed if case.element == "2232" else deformed)(body, seed=seed)


def seed_of(case):
    """A seed per case, so that the cases see different states."""
    return PRODUCT.index(case)


def states(case):
    """(e, e_n, edot): the state, a previous state and a velocity (all random, of one seed)."""
    seed = seed_of(case)
    edot = np.random.default_rng(seed).standard_normal(body_of(case).n_dofs)
    return state(case, seed), state(case, seed + 1000), edot


def damping_terms(body):
    """[(law, basis, frame)] of each elastic term, as assemble_damping_forms takes them."""
    return [(body.law, body.basis, None)] if isinstance(body, SolidBody) else body.terms


@functools.lru_cache(maxsize=None)
def stock(case):
    """(f, K) of the stock form assembly at the state of ``case`` (cached: Hex2 takes 0.4 s)."""
    return body_of(case).assemble_forms(states(case)[0])


def relative_error(actual, expected):
    """max |actual - expected| / max |expected| (dense or sparse)."""
    return abs(actual - expected).max() / abs(expected).max()


# Against the forms ----------------------------------------------------------------------------

@pytest.mark.parametrize("case", CASES)
def test_force_and_tangent_match_forms(case):
    """Internal force and tangent equal the stock assembly of internal_force / tangent to 1e-12 of
    their largest entries; internal_force alone gives the force of internal_force_and_tangent."""
    body, e = body_of(case), states(case)[0]
    f, K = body.internal_force_and_tangent(e)
    f_forms, K_forms = stock(case)
    assert relative_error(f, f_forms) <= RTOL
    assert relative_error(K, K_forms) <= RTOL
    np.testing.assert_array_equal(body.internal_force(e), f)


@pytest.mark.parametrize("case", CASES)
def test_strain_energy_matches_forms(case):
    """The strain energy equals the stock assembly of strain_energy over the terms to 1e-12."""
    body, e = body_of(case), states(case)[0]
    expected = elastic_form_energy(body.form_terms(), e)
    assert abs(body.strain_energy(e) - expected) <= RTOL * abs(expected)


@pytest.mark.parametrize("case", CASES)
def test_discrete_gradient_matches_forms(case):
    """Linear laws: the discrete gradient f(e_n, e) and its tangent equal the stock assembly of
    discrete_gradient_force / discrete_gradient_tangent to 1e-12; other laws raise ValueError."""
    body, (e, previous, _) = body_of(case), states(case)
    if not case.linear:
        with pytest.raises(ValueError, match="linear"):
            body.discrete_gradient_force_and_tangent(previous, e)
        return
    f, K = body.discrete_gradient_force_and_tangent(previous, e)
    f_forms, K_forms = body.assemble_forms(e, previous)
    assert relative_error(f, f_forms) <= RTOL
    assert relative_error(K, K_forms) <= RTOL


@pytest.mark.parametrize("case", CASES)
def test_damping_matches_forms(case):
    """Linear laws: the Kelvin-Voigt force and its Jacobians K_d, C equal assemble_damping_forms to
    1e-12, and force() alone is the force of forces(); other laws are refused (ValueError)."""
    body, (e, _, edot) = body_of(case), states(case)
    if not case.linear:
        with pytest.raises(ValueError, match="linear"):
            KelvinVoigt(body, ALPHA)
        return
    damping = KelvinVoigt(body, ALPHA)
    expected = assemble_damping_forms(damping_terms(body), ALPHA, e, edot)
    computed = damping.forces(e, edot)
    for actual, reference in zip(computed, expected):
        assert relative_error(actual, reference) <= RTOL
    np.testing.assert_array_equal(damping.force(e, edot), computed[0])


# Properties of the compiled quantities ---------------------------------------------------------

#: Step and tolerance of the central differences. The error of (f(e + h d) - f(e - h d)) / 2h
#: against K d (directions with max |d_i| = 1, coordinates of order 1) is the truncation
#: h^2 |f'''| / 6 plus the round-off eps |terms of f| / h. Measured over the product: the error
#: falls as h^2 down to h = 1e-5 (largest on the Hex2, whose nodes are 0.25 apart, so that
#: |f'''| ~ |K| / spacing^2: 1.1e-8 of max |K d| at h = 1e-5) and grows as 1/h below h = 1e-6
#: (at most 3.4e-9 at h = 1e-7); at h = 1e-6 it is at most 4e-10 of max |K d|. 1e-8 is 25 times
#: that, and far below the effect of a wrong or missing term (the geometric stiffness alone is
#: of relative size ~ strain ~ 1e-2).
CD_STEP, CD_RTOL = 1e-6, 1e-8


@pytest.mark.parametrize("case", CASES)
def test_tangent_matches_central_differences(case):
    """K d equals central differences of the compiled force in three random directions d."""
    body, e = body_of(case), states(case)[0]
    K = body.internal_force_and_tangent(e)[1]
    rng = np.random.default_rng(seed_of(case))
    for _ in range(3):
        d = rng.standard_normal(body.n_dofs)
        d /= np.abs(d).max()
        difference = (body.internal_force(e + CD_STEP * d)
                      - body.internal_force(e - CD_STEP * d)) / (2 * CD_STEP)
        assert relative_error(difference, K @ d) <= CD_RTOL


#: Symmetry tolerance: K_ij and K_ji sum the same products B_vi (D B)_vj in a different order
#: (and the ECM centre moduli are indefinite), so they differ by a few eps of the largest term;
#: measured at most 5e-16 of max |K| (C: 2e-16) over the product.
SYMMETRY_RTOL = 1e-14


@pytest.mark.parametrize("case", CASES)
def test_tangent_is_symmetric(case):
    """The tangent of a hyperelastic energy is symmetric to round-off (1e-14 of its largest entry),
    and so is the damping matrix C = alpha sum B^T D B of a linear law."""
    body, (e, _, edot) = body_of(case), states(case)
    K = body.internal_force_and_tangent(e)[1]
    assert relative_error(K.T, K) <= SYMMETRY_RTOL
    if case.linear:
        C = KelvinVoigt(body, ALPHA).forces(e, edot)[2]
        assert relative_error(C.T, C) <= SYMMETRY_RTOL


@pytest.mark.parametrize("case", LINEAR_CASES)
def test_discrete_gradient_conserves_energy(case):
    """U(e) - U(e_n) = f(e_n, e) . (e - e_n) for every linear law (Simo and Tarnow), to 1e-12 of
    |U(e)| + |U(e_n)| + sum |f_i (e - e_n)_i| (the sizes of what is summed)."""
    body, (e, previous, _) = body_of(case), states(case)
    f = body.discrete_gradient_force_and_tangent(previous, e)[0]
    work = f * (e - previous)
    U, U_previous = body.strain_energy(e), body.strain_energy(previous)
    scale = abs(U) + abs(U_previous) + np.abs(work).sum()
    assert abs(U - U_previous - work.sum()) <= RTOL * scale


# The kernels as plain Python ------------------------------------------------------------------

def plain_python_bodies():
    """{name: (body, state)}: a 2-element curved heated 3243 (default ECM + nodal, three terms)
    and a 1-element distorted Hex1 Neo-Hookean solid, small enough for uncompiled kernels."""
    beam = curved(n_elements=2, material=HEATED)
    beam.set_temperature_change(temperature)
    solid = SolidBody(box(True, n_x=1), HEATED, element=ElementVector(ElementHex1()),
                      law="neo-hookean")
    return {"beam": (beam, deformed(beam, seed=3)), "solid": (solid, solid_deformed(solid, 3))}


#: run in a subprocess with NUMBA_DISABLE_JIT=1: force and tangent of plain_python_bodies()
PLAIN_PYTHON = """
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from ancf_fem.kernels import continuum
import test_kernels_continuum as t
for name, (body, e) in t.plain_python_bodies().items():
    f, K = body.internal_force_and_tangent(e)
    np.save({out!r} + f"/{{name}}-f.npy", f)
    np.save({out!r} + f"/{{name}}-K.npy", K.toarray())
with open({out!r} + "/kernel.json", "w") as file:
    json.dump({{"kernel": type(continuum.internal_forces).__name__}}, file)
"""


def test_plain_python_kernels_match_compiled(tmp_path):
    """With NUMBA_DISABLE_JIT=1 the kernels run as Python functions and give the compiled force and
    tangent to 1e-13 of their largest entries: the same operations in the same order (numba keeps
    IEEE semantics without fastmath), so they can differ at most in the last bits of a few sums
    (measured: bitwise equal)."""
    code = PLAIN_PYTHON.format(tests=str(Path(__file__).parent), out=str(tmp_path))
    run_without_jit(code, timeout=600)
    assert json.loads((tmp_path / "kernel.json").read_text()) == {"kernel": "function"}
    for name, (body, e) in plain_python_bodies().items():
        f, K = body.internal_force_and_tangent(e)
        assert relative_error(np.load(tmp_path / f"{name}-f.npy"), f) <= 1e-13
        assert relative_error(np.load(tmp_path / f"{name}-K.npy"), K.toarray()) <= 1e-13
