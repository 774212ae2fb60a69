"""The Saint-Venant problems of a cross-section, solved with P2 triangles: torsion and flexure.

Both are Neumann problems for the Laplacian on the section (centroidal
principal coordinates (x2, x3) = (x, y)); the solutions are defined up to a
constant, fixed by a zero mean (a Lagrange multiplier). The displacement
(warping) form is used rather than Prandtl's stress function: it needs no
constants on the boundaries of holes, so multiply connected sections (tubes)
come out right with the same code.

Torsion (Timoshenko and Goodier, Theory of Elasticity, 3rd ed. 1970, on the
torsion of prismatic bars; Pilkey, Analysis and Design of Elastic Beams,
2002, on the warping function). A twist rate phi' warps the section by
u1 = phi' psi(x, y),

    laplace(psi) = 0,    d psi / dn = y n_x - x n_y  on the boundary,

weakly int grad(psi) . grad(v) dA = int (y v_x - x v_y) dA for every v
(Green's formula; div (y, -x) = 0). The torque is G J phi' with

    J = int (x^2 + y^2 + x psi_y - y psi_x) dA = I_p - int |grad(psi)|^2 dA,

the second form by the weak equation with v = psi. The Galerkin solution
psi_h has less energy than psi, so J_h >= J and J_h - J =
int |grad(psi - psi_h)|^2 dA = O(h^4) for P2 on smooth solutions
(O(h^(2 pi / omega)) next to a re-entrant corner of angle omega).

Shear centre (E. Trefftz, Über den Schubmittelpunkt in einem durch eine
Einzellast gebogenen Balken, ZAMM 15, 1935; Pilkey). The warping about a point
(x_s, y_s) is psi_s = psi - y_s x + x_s y + const; Trefftz's shear centre is
the point whose warping does no work on the bending stresses,
int psi_s x dA = int psi_s y dA = 0, which in principal axes gives

    x_s = -int psi y dA / I_x,    y_s = int psi x dA / I_y,

with I_x = int y^2 dA, I_y = int x^2 dA. It does not depend on nu.

Flexure (Timoshenko and Goodier, on the bending of prismatic bars; G. R.
Cowper, The shear coefficient in Timoshenko's beam theory, J. Appl. Mech.
33, 1966). A shear force V along y with the bending stress sigma = M y / I,
dM/dz = V (I = I_x) and no torsion: the Poisson strains of sigma bend the
section in its plane, u_x = -nu M x y / (E I), u_y = nu M (x^2 - y^2) / (2 E I), and
the section warps by u1 = (V / (G I)) Phi(x, y). Equilibrium along the axis
and a traction-free mantle give

    laplace(Phi) = -y / (1 + nu),   d Phi / dn = c (x y n_x - (x^2 - y^2) n_y / 2),

c = nu / (2 (1 + nu)); weakly (div of the boundary field is 2 c y, and
1 / (1 + nu) + 2 c = 1) int grad(Phi) . grad(v) dA =
int y v + c (x y v_x - (x^2 - y^2) v_y / 2) dA, so Phi = Phi0 + c Phi1 with
two nu-free solutions. Cowper defines the shear strain of the beam by the
mean displacement W = int u_y dA / A and the mean rotation
int u1 y dA / I of the section; with Q = k A G (W' - rotation) his
shear factor is

    1 / k = (A / I^2) int Phi y dA + (nu / (4 (1 + nu))) (I_y - I_x) / I = alpha + c beta,

    alpha = (A / I^2) int Phi0 y dA,    beta = (A / I^2) int Phi1 y dA + (I_y - I_x) / (2 I).

A circle gives alpha = 7/6, beta = -1/3, i.e. k = 6 (1 + nu) / (7 + 6 nu),
and a rectangle alpha = 6/5, beta = -1/5, k = 10 (1 + nu) / (12 + 11 nu),
Cowper's values. alpha and beta are energies of Galerkin solutions
(int Phi0 y dA = int |grad(Phi0)|^2 dA): their error is O(h^4) too.
"""

from dataclasses import dataclass

import numpy as np
from scipy.sparse import bmat, csc_matrix
from scipy.sparse.linalg import splu
from skfem import Basis, ElementTriP2, LinearForm, asm
from skfem.models.poisson import laplace

#: Exact for the P2 stiffness (degree 2) and every load and moment below (degree 3).
_INTORDER = 4


@dataclass(frozen=True)
class SaintVenant:
    """What the Saint-Venant problems give a section (centroidal principal coordinates).

    ``flexure`` holds (alpha, beta) of Cowper's 1 / k = alpha + c beta,
    c = nu / (2 (1 + nu)), for the shear force along x3 (k2, the shear strain
    2 E13) and along x2 (k3, 2 E12).
    """

    torsion_constant: float
    shear_centre: tuple
    flexure: tuple

    def shear_factors(self, nu):
        """Cowper's (k2, k3) at Poisson's ratio ``nu``."""
        c = nu / (2 * (1 + nu))
        return tuple(1 / (alpha + c * beta) for alpha, beta in self.flexure)


def solve_saint_venant(mesh, area, second_moments):
    """Torsion constant, Trefftz shear centre and Cowper's flexure coefficients of the section ``mesh``.

    ``mesh`` is a ``skfem.MeshTri`` in centroidal principal coordinates,
    ``area`` and ``second_moments`` (I2, I3) = (int x3^2 dA, int x2^2 dA)
    its exact properties.
    """
    basis = Basis(mesh, ElementTriP2(), intorder=_INTORDER)
    solve = _neumann_solver(basis)
    moment = [asm(LinearForm(lambda v, w, k=k: w.x[k] * v), basis) for k in (0, 1)]
    twist = asm(LinearForm(lambda v, w: w.x[1] * v.grad[0] - w.x[0] * v.grad[1]), basis)
    psi = solve(twist)
    I2, I3 = second_moments
    torsion_constant = I2 + I3 - twist @ psi
    shear_centre = (-(moment[1] @ psi) / I2, (moment[0] @ psi) / I3)
    flexure = tuple(_flexure(basis, solve, moment[along], along, area, inertia, other)
                    for along, inertia, other in ((1, I2, I3), (0, I3, I2)))
    return SaintVenant(float(torsion_constant), tuple(map(float, shear_centre)), flexure)


def _flexure(basis, solve, moment, along, area, inertia, other):
    """Cowper's (alpha, beta) for the shear force along the coordinate ``along`` (y; x the other).

    ``moment`` is int y v dA, ``inertia`` I = int y^2 dA, ``other`` int x^2 dA.
    """
    across = 1 - along
    poisson = asm(LinearForm(lambda v, w: w.x[across] * w.x[along] * v.grad[across]
                             - (w.x[across]**2 - w.x[along]**2) / 2 * v.grad[along]), basis)
    scale = area / inertia**2
    alpha = scale * (moment @ solve(moment))
    beta = scale * (moment @ solve(poisson)) + (other - inertia) / (2 * inertia)
    return float(alpha), float(beta)


def _neumann_solver(basis):
    """The solution u of int grad(u) . grad(v) dA = b(v) with zero mean, as a function of b.

    The Laplacian's constant null space is closed by a Lagrange multiplier
    on int u dA; the loads above are compatible (they vanish for v = 1),
    so the multiplier is zero to round-off.
    """
    mean = asm(LinearForm(lambda v, w: v), basis)[:, None]
    system = bmat([[laplace.assemble(basis), csc_matrix(mean)], [csc_matrix(mean.T), None]])
    factor = splu(csc_matrix(system))
    return lambda load: factor.solve(np.append(load, 0.0))[:-1]
