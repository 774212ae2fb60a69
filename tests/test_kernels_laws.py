"""The compiled pointwise laws and dense helpers of ``ancf_fem.kernels`` against numpy definitions.

Each law of :mod:`ancf_fem.kernels.laws` (S and dS/dE in Voigt form, the
energy density W) is compared with the law object of
:mod:`ancf_fem.forms.materials` it is compiled from
(:func:`~ancf_fem.model.assembly.continuum.compiled_law`), on random
symmetric strains: moderate ones (entries up to 0.2) and a few large ones
(E = (F^T F - I)/2 with F = I + G, entries of G up to about 1.5).

Tolerance 1e-13, relative to the sum of the magnitudes of the terms that make
up each quantity (the forward-error bound of a floating-point sum). Both sides
evaluate the same formulas in a different order (numpy: ``strain @ D.T``,
``np.linalg.inv`` by LU with pivoting, ``einsum``; the kernels: loops, C^-1 by
the adjugate), so they differ by a few n eps of those magnitudes (n <= 6 terms
per sum, eps = 2.2e-16), plus cond(C) eps for C^-1 and ln det C; the samples
keep cond(C) <= 100. That is <= about 2e-14 (measured <= 5e-15); 1e-13 leaves
a margin of 5 and still fails for any wrong modulus, index or sign (which are
O(1) errors). The magnitudes, not |S| itself, are the right scale: at small
strain the Neo-Hookean S = mu (I - C^-1) + lambda ln J C^-1 is a difference of
O(mu) terms that cancel to O(mu |E|), and W (O(mu |E|^2)) a difference of O(mu)
terms, so an error of eps mu is a large part of |S| or |W| there.
"""

import numpy as np
import pytest

from ancf_fem.forms.materials import (TRANSVERSE, TRANSVERSE_PLANAR, LinearElasticLaw, NeoHookean,
                                      enhanced_continuum, lame_parameters,
                                      planar_enhanced_continuum, st_venant_kirchhoff,
                                      torsion_correction)
from ancf_fem.forms.strain import to_voigt, voigt_pairs
from ancf_fem.kernels.dense import determinant, invert
from ancf_fem.kernels.laws import (LINEAR, NEO_HOOKEAN, NEO_HOOKEAN_PLANE_STRESS, energy_density,
                                   stress_and_moduli, voigt_pair)
from ancf_fem.model.assembly.continuum import compiled_law

from conftest import SECTION

YOUNG, POISSON = 2.1e11, 0.3
RTOL = 1e-13  # module docstring


def _random_voigt(n, seed):
    """A full non-symmetric n x n Voigt matrix: shows that D is read row by row (D_vw at vn + w)."""
    return YOUNG * np.random.default_rng(seed).uniform(-1.0, 1.0, (n, n))


def _laws():
    """Every law the continuum bodies build, by name (the ECM parts with distinct shear factors)."""
    full, centre = enhanced_continuum(YOUNG, POISSON, 0.8, 0.9)
    planar_full, planar_centre = planar_enhanced_continuum(YOUNG, POISSON, 0.8)
    along_x2, along_x3 = torsion_correction(YOUNG, POISSON, SECTION.torsion_constant,
                                            SECTION.second_moments, 0.8, 0.9)
    rest, block = full.split(TRANSVERSE)
    planar_rest, planar_block = planar_full.split(TRANSVERSE_PLANAR)
    return {
        "svk": st_venant_kirchhoff(YOUNG, POISSON),
        "svk-plane-stress": st_venant_kirchhoff(YOUNG, POISSON, plane_stress=True),
        "ecm-full": full, "ecm-centre": centre,
        "ecm-transverse-rest": rest, "ecm-transverse-block": block,
        "ecm-planar-full": planar_full, "ecm-planar-centre": planar_centre,
        "ecm-planar-transverse-rest": planar_rest, "ecm-planar-transverse-block": planar_block,
        "torsion-along-x2": along_x2, "torsion-along-x3": along_x3,
        "random-3d": LinearElasticLaw(_random_voigt(6, 1)),
        "random-planar": LinearElasticLaw(_random_voigt(3, 2)),
        "neo-hookean": NeoHookean(YOUNG, POISSON),
        "neo-hookean-plane-stress": NeoHookean(YOUNG, POISSON, plane_stress=True),
    }


LAWS = _laws()


def _symmetric(rng, dim, bound):
    A = rng.uniform(-bound, bound, (dim, dim))
    return 0.5 * (A + A.T)


def _admissible(E, law):
    """cond(C) <= 100 for C = I + 2 E (so the inverses agree to 100 eps); any E for a linear law."""
    if law.linear:
        return True
    eigenvalues = np.linalg.eigvalsh(np.eye(len(E)) + 2 * E)
    return eigenvalues[0] > 0 and eigenvalues[-1] <= 100 * eigenvalues[0]


def strains(law, regime, count, seed=0):
    """``count`` random symmetric strains (d, d): "moderate" (|E_ij| <= 0.2) or "large"."""
    rng, dim, found = np.random.default_rng(seed), law.dim, []
    while len(found) < count:
        if regime == "moderate":
            E = _symmetric(rng, dim, 0.2)
        else:
            F = np.eye(dim) + rng.uniform(-1.5, 1.5, (dim, dim))
            E = 0.5 * (F.T @ F - np.eye(dim))
        if _admissible(E, law):
            found.append(E)
    return found


def _frame(law):
    """The identity frame that a local law's numpy definition needs (the strain is given in it)."""
    return np.eye(law.dim) if law.local else None


def stress_and_energy_scales(law, E):
    """Sums of the magnitudes of the terms of S (and D) and of W: the scales of the tolerance."""
    if law.linear:
        strain, D = np.abs(to_voigt(E)), np.abs(law.voigt)
        return np.max(D @ strain), 0.5 * strain @ D @ strain
    lam, mu = lame_parameters(law.E, law.nu)
    C_inv, ln_J, trace, _ = law._state(E)  # the definition's own state (C^-1, ln J, tr C)
    largest = np.max(np.abs(C_inv))
    return (mu * (1 + largest) + lam * abs(ln_J) * largest,
            0.5 * mu * (trace + 3) + mu * abs(ln_J) + 0.5 * lam * ln_J**2)


def compiled(law, E, moduli=True):
    """(ok, S, D) of the compiled law; D starts as NaN so that unwritten entries show."""
    kind, params = compiled_law(law)
    n = len(voigt_pairs(law.dim))
    S, D = np.full(n, np.nan), np.full((n, n), np.nan)
    ok = stress_and_moduli(kind, params, np.ascontiguousarray(E), S, D, moduli, np.empty(n))
    return ok, S, D


def test_voigt_pair_matches_voigt_pairs():
    """The compiled Voigt order is the one of forms.strain in 3D and in the plane."""
    for dim in (2, 3):
        assert [tuple(voigt_pair(dim, v)) for v in range(len(voigt_pairs(dim)))] == \
            [tuple(pair) for pair in voigt_pairs(dim)]


@pytest.mark.parametrize("name", sorted(LAWS))
def test_compiled_law_kind_and_parameters(name):
    """compiled_law gives LINEAR with D row by row, or the Neo-Hookean kind with (lambda, mu)."""
    law = LAWS[name]
    kind, params = compiled_law(law)
    assert params.dtype == float and params.flags.c_contiguous
    if isinstance(law, LinearElasticLaw):
        assert kind == LINEAR
        np.testing.assert_array_equal(params.reshape(law.voigt.shape), law.voigt)
    else:
        assert kind == (NEO_HOOKEAN_PLANE_STRESS if law.plane_stress else NEO_HOOKEAN)
        np.testing.assert_array_equal(params, lame_parameters(law.E, law.nu))


def test_compiled_law_refuses_other_objects():
    """A law of another kind is a TypeError that names the argument."""
    with pytest.raises(TypeError, match="law"):
        compiled_law(object())


@pytest.mark.parametrize("regime, count", [("moderate", 200), ("large", 20)])
@pytest.mark.parametrize("name", sorted(LAWS))
def test_stress_and_moduli_match_numpy(name, regime, count):
    """S and D = dS/dE of the kernel equal voigt_stress_and_moduli of the law to 1e-13 of the sum of
    the magnitudes of their terms; S does not depend on whether D is requested."""
    law = LAWS[name]
    for E in strains(law, regime, count):
        ok, S, D = compiled(law, E)
        S_ref, D_ref = law.voigt_stress_and_moduli(to_voigt(E))
        scale, _ = stress_and_energy_scales(law, E)
        assert ok
        assert np.max(np.abs(S - S_ref)) <= RTOL * scale
        assert np.max(np.abs(D - D_ref)) <= RTOL * np.max(np.abs(D_ref))
        ok_force, S_force, _ = compiled(law, E, moduli=False)
        assert ok_force
        np.testing.assert_array_equal(S_force, S)


@pytest.mark.parametrize("regime, count", [("moderate", 200), ("large", 20)])
@pytest.mark.parametrize("name", sorted(LAWS))
def test_energy_density_matches_numpy(name, regime, count):
    """W of the kernel equals law.energy_density to 1e-13 of the sum of the magnitudes of its terms.
    """
    law = LAWS[name]
    kind, params = compiled_law(law)
    for E in strains(law, regime, count, seed=1):
        expected = float(law.energy_density(E, _frame(law)))
        _, scale = stress_and_energy_scales(law, E)
        assert abs(energy_density(kind, params, E) - expected) <= RTOL * scale


#: strains outside the Neo-Hookean domain det(I + 2 E) > 0, by what is wrong
COLLAPSED = {
    "zero volume": lambda dim: -0.5 * np.eye(dim),
    "inverted": lambda dim: np.diag([-0.6] + [0.1] * (dim - 1)),
    "not a number": lambda dim: np.full((dim, dim), np.nan),
}


@pytest.mark.parametrize("case", sorted(COLLAPSED))
@pytest.mark.parametrize("name", ["neo-hookean", "neo-hookean-plane-stress"])
def test_neo_hookean_refuses_collapsed_strain(name, case):
    """det(I + 2 E) <= 0 (or NaN): stress_and_moduli returns False and energy_density NaN, where the
    numpy law raises ValueError; a linear law has no such domain (the kernels check det F)."""
    law = LAWS[name]
    E = COLLAPSED[case](law.dim)
    kind, params = compiled_law(law)
    assert not compiled(law, E)[0]
    assert np.isnan(energy_density(kind, params, E))
    with pytest.raises(ValueError), np.errstate(invalid="ignore"):
        law.voigt_stress_and_moduli(to_voigt(E))
    if case != "not a number":
        linear = LAWS["svk" if law.dim == 3 else "svk-plane-stress"]
        assert compiled(linear, E)[0]


@pytest.mark.parametrize("dim", [2, 3])
def test_invert_and_determinant_match_numpy(dim):
    """The adjugate inverse and the determinant of 2 x 2 and 3 x 3 matrices equal numpy's (LU) to
    1e-13 relative, on random matrices of condition <= 100: both are backward stable, so the
    inverses differ by about cond eps <= 2.2e-14 of |A^-1|, the determinants by a few eps of the
    products they sum (bounded by the Hadamard bound prod |row|); every entry is written."""
    rng = np.random.default_rng(dim)
    tested = 0
    while tested < 200:
        A = rng.standard_normal((dim, dim))
        if np.linalg.cond(A) > 100:
            continue
        tested += 1
        A_inv = np.full((dim, dim), np.nan)
        det = invert(A, A_inv)
        expected = np.linalg.inv(A)
        assert det == determinant(A)
        assert abs(det - np.linalg.det(A)) <= RTOL * np.prod(np.linalg.norm(A, axis=1))
        assert np.max(np.abs(A_inv - expected)) <= RTOL * np.max(np.abs(expected))
