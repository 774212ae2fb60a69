"""Stress-strain laws: linear S = D : E (St. Venant-Kirchhoff type, 3D and planar) and Neo-Hookean.

A law holds a Voigt matrix D with engineering shear strains: 6 x 6 in 3D,
order (11, 22, 33, 23, 13, 12), or 3 x 3 in the plane, order (11, 22, 12)
(plane stress, :func:`plane_stress_voigt`). It acts either in the material
frame of the basis (``local=False``) or in a local orthonormal frame Q
supplied by the assembly keyword ``frame`` (``local=True``): E_loc = Q^T E Q,
S = Q (D E_loc) Q^T.
"""

import numbers
from dataclasses import dataclass

import numpy as np

from .strain import from_voigt, to_voigt, voigt_pairs

#: Voigt rows of the transverse strains E22, E33, 2 E23 of a beam (local frame).
TRANSVERSE = (1, 2, 3)
#: Voigt row of the transverse strain E22 of a planar beam (local frame, order (11, 22, 12)).
TRANSVERSE_PLANAR = (1,)
#: Dimension of the strain tensor for each size of the Voigt matrix.
_DIMENSION = {3: 2, 6: 3}


def isotropic_voigt(E, nu):
    """Voigt matrix of the isotropic St. Venant-Kirchhoff law (lambda, mu)."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[:3, :3] += 2 * mu * np.eye(3)
    D[3:, 3:] = mu * np.eye(3)
    return D


def plane_stress_voigt(E, nu):
    """Voigt matrix (11, 22, 12) of the isotropic law in plane stress (S33 = S13 = S23 = 0).

        D = E / (1 - nu^2) [[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]],

    the 3D law with the out-of-plane normal strain eliminated; its shear
    entry is G = E / (2 (1 + nu)).
    """
    D = np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, (1 - nu) / 2]])
    return E / (1 - nu**2) * D


@dataclass(frozen=True)
class LinearElasticLaw:
    """S = D E in the material frame, or in a local frame if ``local``.

    ``voigt`` is 6 x 6 (3D strains) or 3 x 3 (planar strains); :attr:`dim` is
    the dimension of the strain tensors it acts on.
    """

    voigt: np.ndarray
    local: bool = False

    def __post_init__(self):
        shape = np.shape(self.voigt)
        if len(shape) != 2 or shape[0] != shape[1] or shape[0] not in _DIMENSION:
            raise ValueError(f"voigt: expected a 3 x 3 (planar) or 6 x 6 (3D) Voigt matrix, got "
                             f"shape {shape}")

    @property
    def dim(self):
        """Dimension d of the strain and stress tensors (d, d, ...): 2 or 3."""
        return _DIMENSION[len(self.voigt)]

    def stress(self, E, frame=None):
        """Second Piola-Kirchhoff stress of the Green-Lagrange strain E (d, d, ...)."""
        if np.shape(E)[:2] != (self.dim, self.dim):
            raise ValueError(f"E: expected a strain of shape ({self.dim}, {self.dim}, ...) for "
                             f"this {len(self.voigt)} x {len(self.voigt)} law, got shape "
                             f"{np.shape(E)}")
        if not self.local:
            return from_voigt(np.tensordot(self.voigt, to_voigt(E), axes=1))
        if frame is None:
            raise ValueError(f"frame: a local law needs the assembly keyword "
                             f"'frame' ({self.dim}, {self.dim}, n_elements, n_points), got None")
        Q = np.asarray(frame)
        E_local = np.einsum('ai...,ab...,bj...->ij...', Q, E, Q)
        S_local = from_voigt(np.tensordot(self.voigt, to_voigt(E_local), axes=1))
        return np.einsum('ia...,ab...,jb...->ij...', Q, S_local, Q)

    def split(self, rows):
        """``(rest, block)``: ``block`` keeps D[rows][:, rows], ``rest`` = D - block.

        Used to integrate a group of strains with its own rule (see
        :data:`TRANSVERSE`, :data:`TRANSVERSE_PLANAR`). Both parts act in the local frame, so the law
        must be local, and the rows must be decoupled from the other strains
        so that each part stays positive semi-definite.
        """
        if not self.local:
            raise ValueError("split: the strain rows refer to the local frame, "
                             "expected a law with local=True, got local=False")
        others = [k for k in range(len(self.voigt)) if k not in rows]
        if np.any(self.voigt[np.ix_(rows, others)] != 0):
            raise ValueError(
                f"split: D couples the strain rows {tuple(rows)} to the others (e.g. an SVK "
                "law with nu != 0); integrated with different rules the coupled parts can "
                "make the tangent indefinite: use a decoupled law (ECM, or nu = 0)")
        index = np.ix_(rows, rows)
        block = np.zeros_like(self.voigt)
        block[index] = self.voigt[index]
        return (LinearElasticLaw(self.voigt - block, local=True),
                LinearElasticLaw(block, local=True))

    def energy_density(self, E, frame=None):
        """Strain energy density E : D : E / 2."""
        return 0.5 * np.einsum('ij...,ij...->...', self.stress(E, frame), E)

    #: S is linear in E: the energy is quadratic and has an exact discrete gradient.
    linear = True

    def linearized_stress(self, E, dE, frame=None):
        """dS = D dE, the derivative of :meth:`stress` at E in the direction dE."""
        return self.stress(dE, frame)

    def voigt_stress_and_moduli(self, strain):
        """S and dS/dE in Voigt form for strains ``strain`` (..., n_voigt): (S (..., n), D (n, n))."""
        return strain @ self.voigt.T, self.voigt


def st_venant_kirchhoff(E, nu, local=False, plane_stress=False):
    """Isotropic St. Venant-Kirchhoff law S = lambda tr(E) I + 2 mu E.

    With ``plane_stress`` the planar law of :func:`plane_stress_voigt` (3 x 3,
    for 2 x 2 strains) instead of the 3D one. Isotropy makes the result
    frame-independent; ``local=True`` only matters when the law is
    :meth:`~LinearElasticLaw.split`.
    """
    voigt = plane_stress_voigt(E, nu) if plane_stress else isotropic_voigt(E, nu)
    return LinearElasticLaw(voigt, local=local)


def _enhanced_split(E, voigt, shear):
    """``(full, centre)`` of the locking-relieved split of ``voigt`` with the shear moduli ``shear``.

    ``full`` = diag(E, ..., E, shear) over the normal strains and the shear
    strains, ``centre`` = (normal block of ``voigt``) - E I; both local.
    """
    n_normal = len(voigt) - len(shear)
    full = np.diag([E] * n_normal + list(shear))
    centre = np.zeros_like(voigt)
    centre[:n_normal, :n_normal] = voigt[:n_normal, :n_normal] - E * np.eye(n_normal)
    return LinearElasticLaw(full, local=True), LinearElasticLaw(centre, local=True)


def enhanced_continuum(E, nu, k2=1.0, k3=1.0):
    """Locking-relieved split of the SVK law (Nachbagauer, Gruber, Gerstmayr 2013).

    Returns ``(full, centre)``, both in the local beam frame (axis 1 along
    the beam): ``full`` = diag(E, E, E, G, k2 G, k3 G), integrated over the
    whole cross-section (k2, k3 are Timoshenko shear factors of the 13 and
    12 shear strains: shear in the plane of x1 and x3 / x2), and ``centre``
    = (normal block of the isotropic D) - diag(E, E, E), integrated at the
    section centre only. For uniform strain their sum is the isotropic law.
    """
    G = E / (2 * (1 + nu))
    return _enhanced_split(E, isotropic_voigt(E, nu), (G, k2 * G, k3 * G))


def planar_enhanced_continuum(E, nu, k=1.0):
    """The split of :func:`enhanced_continuum` for a planar beam in plane stress.

    Returns ``(full, centre)`` in the local beam frame, order (11, 22, 12):
    ``full`` = diag(E, E, k G), integrated over the whole section (k the
    Timoshenko shear factor of 2 E12), and ``centre`` = (normal block of
    :func:`plane_stress_voigt`) - diag(E, E), integrated at the section
    centre only. For uniform strain (k = 1) their sum is the plane-stress
    law; in bending the axial stress is E E11 across the height, the
    uniaxial modulus of beam theory, instead of E / (1 - nu^2) of the
    plane-stress law, whose transverse strain E22 is constant across the
    height of a 2232 element (r_x2 does not depend on x2) and cannot relieve
    it (Poisson locking; planar version of Nachbagauer, Gruber and Gerstmayr,
    J. Comput. Nonlinear Dyn. 8 (2013) 021004).
    """
    G = E / (2 * (1 + nu))
    return _enhanced_split(E, plane_stress_voigt(E, nu), (k * G,))


def plate_enhanced_continuum(E, nu):
    """Poisson-thickness locking relief of the fully parameterized plate: a split of the SVK law.

    Returns ``(full, mid)`` in the plate's local frame (axes 1, 2 in the
    mid-surface, 3 its normal; Voigt order 11, 22, 33, 23, 13, 12): ``full``
    is the plane-stress law of the in-plane strains (E / (1 - nu^2) [[1, nu],
    [nu, 1]] and G on 2 E12), E on E33 and G on the transverse shears 2 E23,
    2 E13, integrated through the whole thickness; ``mid`` = (isotropic D) -
    ``full``, integrated at the mid-surface only. For uniform strain their sum
    is the isotropic law. The plate's r_x3 is independent of x3, so its
    thickness strain E33 cannot vary through the thickness, and in bending
    the isotropic coupling lambda (E11 + E22) E33 would stiffen the plate to
    the plane-strain modulus (Poisson thickness locking); on the full rule the
    in-plane stresses of bending are those of plane stress, the Kirchhoff
    plate's (the beams' split of :func:`enhanced_continuum`, Nachbagauer,
    Gruber and Gerstmayr 2013, carried over with the plane-stress block kept).
    """
    G = E / (2 * (1 + nu))
    full = np.diag([0.0, 0.0, E, G, G, G])
    full[:2, :2] = E / (1 - nu**2) * np.array([[1.0, nu], [nu, 1.0]])
    return (LinearElasticLaw(full, local=True),
            LinearElasticLaw(isotropic_voigt(E, nu) - full, local=True))


def torsion_correction(E, nu, J, second_moments, k2=1.0, k3=1.0):
    """Terms that give the locking-relieved law the torsional stiffness G J.

    The section field of the 3243, r = r0(x1) + x2 r_x2(x1) + x3 r_x3(x1),
    cannot warp. On a straight reference (F = J in the beam frame) its shear
    strains are exactly linear in the section coordinates,

        2 E12 = r0'.r_x2 + x2 r_x2'.r_x2 + x3 p,    p = r_x3'.r_x2,
        2 E13 = r0'.r_x3 + x2 q + x3 r_x3'.r_x3,    q = r_x2'.r_x3.

    The section-constant parts are the transverse shear strains, the
    "parallel" slopes r_x2'.r_x2 = E22' and r_x3'.r_x3 = E33' the axial
    change of the transverse stretches, and the "cross" slopes p, q carry
    the twist: a twist rate phi' gives q = -p = phi', i.e. 2 E12 = -phi' x3
    and 2 E13 = phi' x2. The shear terms of :func:`enhanced_continuum`
    integrated over the section store G (k3 I2 p^2 + k2 I3 q^2) / 2 per unit
    length, with (I2, I3) = (int x3^2 dA, int x2^2 dA): for twist
    G (k3 I2 + k2 I3) phi'^2 / 2 instead of G J phi'^2 / 2 (Saint-Venant),
    since nothing relieves the shear by warping. With k2 = k3 = 1 a square is
    1.19 and a 4:1 rectangle 5.04 times too stiff in torsion (J / (I2 + I3) =
    0.843 and 0.198).

    The correction multiplies the energy of the cross slopes by

        c = J / (k3 I2 + k2 I3),

    i.e. adds (c - 1) G (k3 I2 p^2 + k2 I3 q^2) / 2 per unit length, so that
    a twist stores G J phi'^2 / 2. It consists of two laws of this module:
    ``along_x3`` with (c - 1) k3 G on 2 E12 and ``along_x2`` with
    (c - 1) k2 G on 2 E13 (local frame), each integrated over the axis with
    the section rule :meth:`~ancf_fem.model.sections.rectangle.RectangularSection.slope_rule`
    along x3 or x2, for which sum w f^2 = I f_axis^2 for every linear f:
    the squared cross slope alone. The section-constant shear strains, the
    parallel slopes and all other strains keep their energy, so bending and
    transverse shear (in which p = q = 0 to first order, and exactly for
    bending in a symmetry plane) do not change. The terms are quadratic
    energies of the Green-Lagrange strain like the others: the forces are
    exact energy gradients, the tangents symmetric, rigid motions stay
    stress-free, and the form assembly and the compiled kernels integrate them
    unchanged (negative quadrature weights included).

    The factor acts on both cross slopes, so it also scales the symmetric
    combination s = (p + q) / 2 = (r_x2.r_x3)' / 2 = E23', not only the twist
    t = (q - p) / 2; its energy is that of an in-plane shear distortion of
    the section that varies along the axis, a gradient term (against the
    energy of E23 itself it weighs I / (A l^2) over a length l), which in the
    continuum is relieved by warping too (the warping u1 = w x2 x3 adds w to
    both p and q). Scaling t alone is not possible with terms of this form:
    they are sums over points of quadratic forms of the strain at one point,
    and the only source of the product p q that t^2 needs is the product
    2 E12 2 E13 at one point, whose x2 x3 coefficient is p q + E22' E33', so
    p q never comes without E22' E33'. It would need a term that couples the
    points of a section (t from section moments of the shear strains, with a
    material tangent coupling those points), which neither the laws nor the
    compiled kernels have. On a curved
    reference F = J J0^-1 is not exactly linear in (x2, x3); the slope rule
    then also sees the quadratic part of the strain across the section,
    which changes the corrected shear energy by a relative O(h / R) for a
    section height h and a radius of curvature R.

    Parameters
    ----------
    E, nu
        Young's modulus and Poisson ratio, G = E / (2 (1 + nu)).
    J
        Torsion constant, e.g. the Saint-Venant constant
        :attr:`~ancf_fem.model.sections.rectangle.RectangularSection.torsion_constant`.
    second_moments
        (I2, I3) = (int x3^2 dA, int x2^2 dA).
    k2, k3
        The shear factors of 2 E13 and 2 E12 in :func:`enhanced_continuum`.

    Returns
    -------
    (along_x2, along_x3)
        Local laws, to be integrated with the slope rules along x2 and x3.

    References
    ----------
    B. de Saint-Venant, Memoire sur la torsion des prismes, 1855; S. P.
    Timoshenko and J. N. Goodier, Theory of Elasticity, 3rd ed., 1970,
    sec. 109 (J of a rectangle); K. Nachbagauer, P. Gruber and J. Gerstmayr,
    J. Comput. Nonlinear Dyn. 8 (2013) 021004 (the locking-relieved split).
    """
    I2, I3 = second_moments
    for name, value in (("J", J), ("second_moments[0]", I2), ("second_moments[1]", I3),
                        ("k2", k2), ("k3", k3)):
        if not (isinstance(value, numbers.Real) and np.isfinite(value) and value > 0):
            raise ValueError(f"{name}: expected a finite number in (0, inf), got {value!r}")
    G = E / (2 * (1 + nu))
    c = J / (k3 * I2 + k2 * I3)
    along_x2, along_x3 = np.zeros((6, 6)), np.zeros((6, 6))
    along_x2[4, 4] = (c - 1) * k2 * G
    along_x3[5, 5] = (c - 1) * k3 * G
    return LinearElasticLaw(along_x2, local=True), LinearElasticLaw(along_x3, local=True)


def lame_parameters(E, nu):
    """(lambda, mu) of Young's modulus and Poisson's ratio."""
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


@dataclass(frozen=True)
class NeoHookean:
    """Compressible Neo-Hookean law, 3D or in plane stress, in the material frame.

    With C = I + 2 E, J = sqrt(det C) and the Lame parameters (lambda, mu) of
    (E, nu) (:func:`lame_parameters`),

        W = mu / 2 (tr C - 3) - mu ln J + lambda / 2 (ln J)^2,
        S = dW/dE = mu (I - C^-1) + lambda ln J C^-1,
        dS = 2 (mu - lambda ln J) C^-1 dE C^-1 + lambda (C^-1 : dE) C^-1

    (the compressible extension of Bonet and Wood, Nonlinear Continuum
    Mechanics for Finite Element Analysis, 2nd ed., sec. 6.4.3). For small
    strain it is the St. Venant-Kirchhoff law with the same (E, nu); for large
    strain it differs: it resists compression to zero volume (W -> inf as
    J -> 0), where St. Venant-Kirchhoff softens and carries at most
    E / (3 sqrt 3) in uniaxial compression.

    ``plane_stress``: 2 x 2 strains of a thin body in the x-y plane with
    S33 = 0. The out-of-plane C33 = c solves mu (c - 1) + lambda ln J = 0
    (ln J = (ln det C_2 + ln c) / 2, monotone in c: Newton per point to
    round-off); S and W are those of the 3D law at C = diag(C_2, c), and the
    moduli add dS/dc dc/dE, which turns lambda C^-1 (x) C^-1 into
    (lambda - lambda^2 / (2 c mu + lambda)) C^-1 (x) C^-1 (at c = 1 the
    plane-stress lambda* = 2 mu lambda / (2 mu + lambda)).

    Isotropic, so it needs no local frame; its energy is not quadratic in E,
    so it has no exact discrete gradient (:attr:`linear` is False).
    """

    E: float
    nu: float
    plane_stress: bool = False
    local = False
    linear = False

    def __post_init__(self):
        for name, value, low, high in (("E", self.E, 0.0, np.inf), ("nu", self.nu, -1.0, 0.5)):
            if not (isinstance(value, numbers.Real) and low < value < high):
                raise ValueError(f"{name}: expected a number in ({low:g}, {high:g}), got {value!r}")

    @property
    def dim(self):
        """Dimension d of the strain and stress tensors: 2 in plane stress, else 3."""
        return 2 if self.plane_stress else 3

    def _state(self, E):
        """(C^-1 (..., d, d), ln J (...), tr C (...) of the 3D C, c = C33 or None) of E (..., d, d)."""
        d = self.dim
        C = 2 * E + np.eye(d)
        det = np.linalg.det(C)
        if not np.all(det > 0):
            raise ValueError(f"E: expected a strain with det(I + 2 E) > 0, got "
                             f"{np.min(det):.3g} (an inverted or collapsed material)")
        trace = np.trace(C, axis1=-2, axis2=-1)
        if not self.plane_stress:
            return np.linalg.inv(C), 0.5 * np.log(det), trace, None
        lam, mu = lame_parameters(self.E, self.nu)
        c = np.ones_like(det)
        for _ in range(50):  # g(c) = mu (c - 1) + lambda (ln det + ln c) / 2, g' >= mu
            step = (mu * (c - 1) + 0.5 * lam * (np.log(det) + np.log(c))) / (mu + 0.5 * lam / c)
            c = np.maximum(c - step, 0.5 * c)
            if np.all(np.abs(step) <= 4 * np.finfo(float).eps * c):
                break
        return np.linalg.inv(C), 0.5 * (np.log(det) + np.log(c)), trace + c, c

    def _stress_tensor(self, C_inv, ln_J):
        lam, mu = lame_parameters(self.E, self.nu)
        return mu * (np.eye(self.dim) - C_inv) + (lam * ln_J)[..., None, None] * C_inv

    def _check(self, E):
        if np.shape(E)[:2] != (self.dim, self.dim):
            raise ValueError(f"E: expected a strain of shape ({self.dim}, {self.dim}, ...), got "
                             f"shape {np.shape(E)}")
        return np.moveaxis(E, (0, 1), (-2, -1))

    def stress(self, E, frame=None):
        """Second Piola-Kirchhoff stress S = mu (I - C^-1) + lambda ln J C^-1 of E (d, d, ...)."""
        C_inv, ln_J, _, _ = self._state(self._check(E))
        return np.moveaxis(self._stress_tensor(C_inv, ln_J), (-2, -1), (0, 1))

    def energy_density(self, E, frame=None):
        """W = mu / 2 (tr C - 3) - mu ln J + lambda / 2 (ln J)^2 of E (d, d, ...)."""
        lam, mu = lame_parameters(self.E, self.nu)
        _, ln_J, trace, _ = self._state(self._check(E))
        return 0.5 * mu * (trace - 3) - mu * ln_J + 0.5 * lam * ln_J**2

    def linearized_stress(self, E, dE, frame=None):
        """dS = D(E) dE with the moduli of :meth:`voigt_stress_and_moduli`."""
        pairs = voigt_pairs(self.dim)
        _, D = self.voigt_stress_and_moduli(np.moveaxis(to_voigt(E), 0, -1))
        dS = np.einsum('...vw,w...->v...', D, to_voigt(dE))
        return from_voigt(dS.reshape((len(pairs),) + np.shape(E)[2:]))

    def voigt_stress_and_moduli(self, strain):
        """S (..., n) and the moduli D (..., n, n) of the Voigt strains (..., n) (engineering shear).

        D_vw = a C^-1_pq C^-1_rs + (mu - lambda ln J) (C^-1_pr C^-1_qs + C^-1_ps C^-1_qr)
        for v = (p, q), w = (r, s); a = lambda in 3D, lambda - lambda^2 / (2 c mu + lambda)
        in plane stress.
        """
        lam, mu = lame_parameters(self.E, self.nu)
        p, q = np.array(voigt_pairs(self.dim)).T
        half = np.where(p == q, 1.0, 0.5)
        E = np.moveaxis(from_voigt(np.moveaxis(strain * half, -1, 0)), (0, 1), (-2, -1))
        C_inv, ln_J, _, c = self._state(E)
        S = self._stress_tensor(C_inv, ln_J)
        a = lam if c is None else lam - lam**2 / (2 * c * mu + lam)
        rows_p, rows_q = C_inv[..., p, :], C_inv[..., q, :]
        product = rows_p[..., :, p] * rows_q[..., :, q] + rows_p[..., :, q] * rows_q[..., :, p]
        diagonal = C_inv[..., p, q]
        D = (np.asarray(a)[..., None, None] * diagonal[..., :, None] * diagonal[..., None, :]
             + (mu - lam * ln_J)[..., None, None] * product)
        return S[..., p, q], D
