"""Strain energy, internal force and tangent of ANCF cables (gradient-deficient Euler-Bernoulli rods).

A cable is its centreline r(x), x the arc length of the reference centreline (Gerstmayr and
Shabana 2006; Shabana (2023), sec. 3.3). The state enters as the assembly keyword ``position`` (the
interpolated field of e) and the reference state as ``reference`` (the field of e0). On a cable
basis (``ElementVector`` of :class:`~ancf_fem.elements.hermite_cubic.ElementLineHermiteCubic`)
``grad[:, 0]`` of such a field is r' = dr/dx and ``hess[:, 0, 0]`` is r'', and dx is the reference
arc length. The strain energy per unit reference length,

    W = EA eps^2 / 2 + EI |kappa - kappa_0|^2 / 2,

is split into an axial and a bending term, so that each is integrated with its own rule.

Axial strain (``measure`` of the axial forms), measured from the reference state, so that a
curved e0, whose interpolated |r0'| differs from 1 inside the elements, is stress-free:

- ``"engineering"``: eps = |r'| - |r0'| (|r'| - 1 for an exact reference);
- ``"green"``: eps = (|r'|^2 - |r0'|^2) / 2.

A temperature change dT enters as the optional keyword ``thermal_strain`` theta = alpha_T dT,
eps_m = eps - theta: a free cable stretches by 1 + alpha_T dT with the engineering strain and
by sqrt(1 + 2 alpha_T dT) with the Green strain.

Curvature (``measure`` of the bending forms), with kappa_0 the same measure of the reference:

- ``"elastica"``: kappa = r' x r'' / |r'|^2, the rotation of the tangent per unit reference length;
  with the engineering strain the continuum limit is the extensible elastica of
  :mod:`ancf_fem.elastica` (bending moment EI dtheta/dx);
- ``"geometric"``: kappa = r' x r'' / |r'|^3, the curvature per unit deformed length.

In 2D the cross product is the scalar r'_1 r''_2 - r'_2 r''_1: kappa is the signed curvature and the
bending energy EI (kappa - kappa_0)^2 / 2 is smooth through kappa = 0. In 3D kappa is the curvature
vector (normal to r'), and the bending energy is EI (|kappa| - |kappa_0|)^2 / 2: a cable has no
section frame to carry the reference vector kappa_0 along, and EI |kappa - kappa_0|^2 / 2 with a fixed
kappa_0 would change under rigid rotations. For a straight reference (|kappa_0| h <= 1e-8 with h the
element length, :data:`STRAIGHT_TOLERANCE`, below which kappa_0 is round-off) the energy is
EI |kappa|^2 / 2, smooth at kappa = 0; for a curved one it has a kink at kappa = 0, where the plane of
curvature is undetermined and the forms take the moment direction kappa/|kappa| as 0.

Supports: the rod's stretch at a clamped end is not 1 wherever the axial force is not zero there
(an axial load; with the geometric curvature also any bending, which adds -EI kappa^2/|r'| to the
axial force). A clamp therefore fixes r and the direction of r' (its components normal to the axis).
Fixing all of r' forces |r'| = 1 at the root, a boundary layer: measured on a cantilever, the tip
elongation under an axial load is (1 - 1/(6 n)) P L/(EA) with n elements (axial rule of
:func:`~ancf_fem.elements.hermite_cubic.cable_quadrature`), and with the geometric
curvature the tip under a transverse load converges at O(h) instead of O(h^4).

Every tangent is the exact second derivative of its energy (symmetric). Assemble the bending
forms with 3 Gauss points and the axial forms with 3 Gauss-Lobatto points (the default: no
membrane locking in slender statics) or 3 or 5 Gauss points (dynamics of moderately slender
cables): :func:`ancf_fem.elements.hermite_cubic.cable_quadrature` gives the rules and the
measurements.
"""

import numpy as np
from skfem import BilinearForm, Functional, LinearForm

from .damping import damping_coefficient

#: Names of the axial strain measures.
AXIAL_STRAINS = ("engineering", "green")
#: Names of the curvature measures and the power p of |r'| in kappa = r' x r'' / |r'|^p.
CURVATURES = {"elastica": 2, "geometric": 3}
#: A 3D reference curvature with |kappa_0| h at or below this is round-off: the reference is straight.
STRAIGHT_TOLERANCE = 1e-8


def _dot(a, b):
    return np.sum(a * b, axis=0)


def _cross(a, b):
    """a x b, shape (1, ...) in 2D (the scalar a_1 b_2 - a_2 b_1) and (3, ...) in 3D."""
    if a.shape[0] == 2:
        return (a[0] * b[1] - a[1] * b[0])[None]
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _choice(name, value, options):
    if not isinstance(value, str) or value not in options:
        raise ValueError(f"{name}: expected one of {', '.join(map(repr, options))}, got {value!r}")
    return value


def _stiffness(name, value):
    ok = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool)
    if not (ok and np.isfinite(value) and value > 0):
        raise ValueError(f"{name}: expected a finite positive number, got {value!r}")
    return float(value)


def centreline_derivatives(field, name="position"):
    """(r', r'') of an interpolated cable field: ``grad[:, 0]`` and ``hess[:, 0, 0]``.

    Both have shape (dim, n_elements, n_points), dim = 2 or 3. ``name`` names
    the field in the error raised for anything else.
    """
    grad, hess = getattr(field, 'grad', None), getattr(field, 'hess', None)
    if grad is None or hess is None or grad.ndim != 4 or grad.shape[:2] not in ((2, 1), (3, 1)):
        shape = None if grad is None else grad.shape
        raise ValueError(f"{name}: expected the interpolated field of a 2D or 3D cable (grad of "
                         "shape (2 or 3, 1, n_elements, n_points) and hess), got "
                         f"{type(field).__name__} with grad of shape {shape}"
                         + (" and no hess" if grad is not None and hess is None else ""))
    return grad[:, 0], hess[:, 0, 0]


class _AxialStrain:
    """eps(a) of the tangent a = r' and its first and second directional derivatives."""

    def __init__(self, a, measure):
        self.a, self.green = a, measure == "green"
        self.norm = np.sqrt(_dot(a, a))
        self.value = 0.5 * (self.norm**2 - 1) if self.green else self.norm - 1

    def first(self, da):
        """d eps [da]: a . da (green) or a . da / |a| (engineering)."""
        return _dot(self.a, da) if self.green else _dot(self.a, da) / self.norm

    def second(self, da, db):
        """d2 eps [da, db]: da . db (green) or (da . db - (t . da)(t . db)) / |a|, t = a / |a|."""
        if self.green:
            return _dot(da, db)
        return (_dot(da, db) - _dot(self.a, da) * _dot(self.a, db) / self.norm**2) / self.norm


class _Curvature:
    """kappa = (a x b) g, g = |a|^-p, of a = r', b = r'' and its directional derivatives."""

    def __init__(self, a, b, measure):
        self.a, self.b, self.p = a, b, CURVATURES[measure]
        self.aa = _dot(a, a)
        self.g = self.aa ** (-self.p / 2)
        self.cross = _cross(a, b)
        self.value = self.cross * self.g

    def _dg(self, da):
        return -self.p * self.g * _dot(self.a, da) / self.aa

    def _dcross(self, da, db):
        return _cross(da, self.b) + _cross(self.a, db)

    def first(self, da, db):
        """d kappa [(da, db)] in the direction da of r' and db of r''."""
        return self._dcross(da, db) * self.g + self.cross * self._dg(da)

    def second(self, du, dv):
        """d2 kappa [(du1, du2), (dv1, dv2)]; (a x b) is bilinear, so d2(a x b) = du1 x dv2 + dv1 x du2."""
        (u1, u2), (v1, v2) = du, dv
        ddg = self.p * self.g / self.aa * ((self.p + 2) * _dot(self.a, u1) * _dot(self.a, v1) / self.aa
                                           - _dot(u1, v1))
        return (self.g * (_cross(u1, v2) + _cross(v1, u2)) + self._dg(u1) * self._dcross(v1, v2)
                + self._dg(v1) * self._dcross(u1, u2) + self.cross * ddg)


class _Bending:
    """The bending moment per EI, s = dW/dkappa / EI, of a curvature kappa from its reference kappa_0.

    2D: s = kappa - kappa_0 and W = EI s^2 / 2. 3D: s = kappa - |kappa_0| n,
    n = kappa / |kappa|, so that W = EI |s|^2 / 2 = EI (|kappa| - |kappa_0|)^2 / 2,
    and d2W/dkappa2 = EI ((1 - rho) I + rho n n^T) with rho = |kappa_0| / |kappa|.
    """

    def __init__(self, kappa, kappa_0, h):
        self.planar = kappa.shape[0] == 1
        if self.planar:
            self.moment = kappa - kappa_0
            return
        size = np.sqrt(_dot(kappa, kappa))
        size_0 = np.sqrt(_dot(kappa_0, kappa_0))
        size_0 = np.where(size_0 * h <= STRAIGHT_TOLERANCE, 0.0, size_0)
        self.n = np.divide(kappa, size, out=np.zeros_like(kappa), where=size > 0)
        self.rho = np.divide(size_0, size, out=np.zeros_like(size), where=size > 0)
        self.moment = kappa - size_0 * self.n

    def energy(self):
        return 0.5 * _dot(self.moment, self.moment)

    def stiffness(self, dkappa_u, dkappa_v):
        """dkappa_u . (d2W/dkappa2 / EI) dkappa_v."""
        if self.planar:
            return _dot(dkappa_u, dkappa_v)
        return ((1 - self.rho) * _dot(dkappa_u, dkappa_v)
                + self.rho * _dot(self.n, dkappa_u) * _dot(self.n, dkappa_v))


def _field(w, name):
    field = w.get(name)
    if field is None:
        raise ValueError(f"{name}: expected the assembly keyword {name!r} (the interpolated field "
                         "of the coordinates), got None")
    return centreline_derivatives(field, name)


def _axial_state(w, measure):
    """(eps(r') of the state, eps = eps(r') - eps(r0') - theta), theta the keyword ``thermal_strain``."""
    strain = _AxialStrain(_field(w, 'position')[0], measure)
    eps = strain.value - _AxialStrain(_field(w, 'reference')[0], measure).value
    theta = w.get('thermal_strain')
    return strain, eps if theta is None else eps - theta


def bending_change(kappa, kappa_0, h):
    """The curvature change s whose bending energy is EI |s|^2 / 2 (:class:`_Bending`):
    kappa - kappa_0 in the plane, kappa - |kappa_0| kappa / |kappa| in 3D (a rigid rotation
    leaves it zero); ``h`` the element length of the straight-reference tolerance."""
    return _Bending(kappa, kappa_0, h).moment


def _bending_state(w, measure):
    """(kappa of the state, the bending moment per EI from the reference curvature)."""
    kappa = _Curvature(*_field(w, 'position'), measure)
    kappa_0 = _Curvature(*_field(w, 'reference'), measure)
    return kappa, _Bending(kappa.value, kappa_0.value, w.h)


def _rates(v):
    """(v', v'') of a test or trial function of a cable basis."""
    return v.grad[:, 0], v.hess[:, 0, 0]


def axial_strain(field, measure="engineering"):
    """eps of the interpolated field: |r'| - 1 ("engineering") or (|r'|^2 - 1)/2 ("green")."""
    measure = _choice("measure", measure, AXIAL_STRAINS)
    return _AxialStrain(centreline_derivatives(field, "field")[0], measure).value


def curvature(field, measure="elastica"):
    """kappa = r' x r'' / |r'|^p, p = 2 ("elastica") or 3 ("geometric"), shape (1 or 3, ...)."""
    measure = _choice("measure", measure, CURVATURES)
    return _Curvature(*centreline_derivatives(field, "field"), measure).value


def axial_strain_energy(EA, measure="engineering"):
    """Functional  U_a = int EA eps^2 / 2 dx, eps of ``measure`` (module docstring)."""
    EA, measure = _stiffness("EA", EA), _choice("measure", measure, AXIAL_STRAINS)

    @Functional
    def axial_strain_energy(w):
        return 0.5 * EA * _axial_state(w, measure)[1] ** 2
    return axial_strain_energy


def axial_internal_force(EA, measure="engineering"):
    """LinearForm  Q_a(v) = int EA eps d eps[v'] dx, the derivative of :func:`axial_strain_energy`."""
    EA, measure = _stiffness("EA", EA), _choice("measure", measure, AXIAL_STRAINS)

    @LinearForm
    def axial_internal_force(v, w):
        strain, eps = _axial_state(w, measure)
        return EA * eps * strain.first(_rates(v)[0])
    return axial_internal_force


def axial_tangent(EA, measure="engineering"):
    """BilinearForm  K_a(u, v) = int EA (d eps[u'] d eps[v'] + eps d2 eps[u', v']) dx."""
    EA, measure = _stiffness("EA", EA), _choice("measure", measure, AXIAL_STRAINS)

    @BilinearForm
    def axial_tangent(u, v, w):
        strain, eps = _axial_state(w, measure)
        u1, v1 = _rates(u)[0], _rates(v)[0]
        return EA * (strain.first(u1) * strain.first(v1) + eps * strain.second(u1, v1))
    return axial_tangent


def bending_strain_energy(EI, measure="elastica"):
    """Functional  U_b = int EI |kappa - kappa_0|^2 / 2 dx (2D), int EI (|kappa| - |kappa_0|)^2 / 2 dx (3D)."""
    EI, measure = _stiffness("EI", EI), _choice("measure", measure, CURVATURES)

    @Functional
    def bending_strain_energy(w):
        return EI * _bending_state(w, measure)[1].energy()
    return bending_strain_energy


def bending_internal_force(EI, measure="elastica"):
    """LinearForm  Q_b(v) = int EI s . d kappa[v', v''] dx, s the moment per EI (kappa - kappa_0 in 2D)."""
    EI, measure = _stiffness("EI", EI), _choice("measure", measure, CURVATURES)

    @LinearForm
    def bending_internal_force(v, w):
        kappa, bending = _bending_state(w, measure)
        return EI * _dot(bending.moment, kappa.first(*_rates(v)))
    return bending_internal_force


def bending_tangent(EI, measure="elastica"):
    """BilinearForm  K_b(u, v) = int EI (d kappa[u] . C d kappa[v] + s . d2 kappa[u, v]) dx.

    C = d2W/dkappa2 / EI: the identity in 2D, (1 - rho) I + rho n n^T in 3D
    (rho = |kappa_0| / |kappa|, n = kappa / |kappa|); s the moment per EI.
    """
    EI, measure = _stiffness("EI", EI), _choice("measure", measure, CURVATURES)

    @BilinearForm
    def bending_tangent(u, v, w):
        kappa, bending = _bending_state(w, measure)
        du, dv = _rates(u), _rates(v)
        return EI * (bending.stiffness(kappa.first(*du), kappa.first(*dv))
                     + _dot(bending.moment, kappa.second(du, dv)))
    return bending_tangent



def _velocity_rates(w):
    """(u', u'') of the velocity field (keyword ``velocity``) of the Kelvin-Voigt forms."""
    return _field(w, 'velocity')


def axial_damping_force(EA, alpha, measure="engineering"):
    """LinearForm  Q_a,d(v) = int alpha EA eps' d eps[v'] dx, eps' = d eps[u'] (Kelvin-Voigt).

    u is the velocity field (keyword ``velocity``) at the state ``position``:
    the viscous part of EA (eps_m + alpha eps_m'). The reference path of the
    axial part of
    :meth:`~ancf_fem.model.assembly.cable.CableAssembler.damping_forces`.
    """
    EA, measure = _stiffness("EA", EA), _choice("measure", measure, AXIAL_STRAINS)
    alpha = damping_coefficient(alpha)

    @LinearForm
    def axial_damping_force(v, w):
        strain = _AxialStrain(_field(w, 'position')[0], measure)
        return alpha * EA * strain.first(_velocity_rates(w)[0]) * strain.first(_rates(v)[0])
    return axial_damping_force


def bending_damping_force(EI, alpha, measure="elastica"):
    """LinearForm  Q_b,d(v) = int alpha EI kappa' . d kappa[v', v''] dx, kappa' = d kappa[u', u''].

    As :func:`axial_damping_force` for the curvature. A planar cable's kappa
    does not change under rigid motions, so this does not damp them; a 3D
    curved cable's curvature vector turns with them, which is why
    :class:`~ancf_fem.model.loads.damping.KelvinVoigt` takes planar cables only.
    """
    EI, measure = _stiffness("EI", EI), _choice("measure", measure, CURVATURES)
    alpha = damping_coefficient(alpha)

    @LinearForm
    def bending_damping_force(v, w):
        kappa = _Curvature(*_field(w, 'position'), measure)
        return alpha * EI * _dot(kappa.first(*_velocity_rates(w)), kappa.first(*_rates(v)))
    return bending_damping_force
