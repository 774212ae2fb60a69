"""A cantilever under an end-face shear traction: ANCF 3243 beams and 3843 bricks against solids.

The same weak forms (:mod:`ancf_fem.forms`) and the same Newton solver
(:func:`ancf_fem.solvers.static.solve_static`) run on a 3243 beam, on an ANCF
3843 brick and on scikit-fem hexahedral solids, so the differences are those
of the models. The bricks come at equal coordinates: each 3843 mesh has
within 2 % of the coordinates of a Hex2 mesh of the case
(:func:`brick_divisions`, counts in :func:`meshes`).

Problem
-------
A straight bar of length L along x with the square section h x h centred on
the axis (x2 = y, x3 = z in [-h/2, h/2]), St. Venant-Kirchhoff (E, nu), is
clamped at x = 0 and loaded on its end face x = L by the uniform dead shear
traction t = (0, -tau, 0), total force P = tau A (A = h^2). The load is given
by k = P L^2 / (E I), I = h^4 / 12. The result is the face-averaged end
displacement

    u_avg = (1 / A) int_{x = L} (r - X) dA,

whose y component is the end deflection (negative, along the load). A point
load on a solid has no converged answer (the displacement under it is
infinite in 3D elasticity); the traction and the face average have one.

Both the traction and the face average come from one (3, N) matrix G of
face-averaging rows: row i is (1 / A) int_{x = L} phi^T e_i dA over the
shape functions phi. Then u_avg = G (e - e0) and the traction load is
f_ext = A G^T t: a uniform traction is the work conjugate of the
face-averaged displacement.

- Solid (``ElementVector(ElementHex1())``, ``ElementVector(ElementHexS2())``
  20 nodes, ``ElementVector(ElementHex2())`` 27 nodes): G from
  :meth:`~ancf_fem.SolidBody.surface_load` (:func:`ancf_fem.forms.traction`)
  with t = e_i on the face x = L. Every node on the face x = 0 is fixed.
- 3843 brick (:class:`ancf_fem.Brick` on the parameter-space box, e0 the
  identity :func:`~ancf_fem.model.geometry.flat_coordinates`): G from
  :func:`end_face_rows`, (1 / A) int_{x = L} S^T e_i dA0 (a 2 x 2 Gauss rule on
  every end-face element, exact: on the face the functions are cubic in one
  of x2, x3 and linear in the other). Its clamp is the face clamp
  ``brick.face(x1=0.0)`` (what ``System.clamp(brick, face)`` fixes): r,
  r_x2 and r_x3 of the root nodes, the only nodal vectors that enter the
  field on the face x1 = 0, so the face can neither move nor deform in its
  plane, as the solid's clamp; r_x1, the gradient across the face, stays
  free. The node clamp (all twelve coordinates, ``System.clamp(body,
  node)``) would also hold F = I at the root nodes, the axial strain and
  the transverse shear at zero where the bending strain is largest: the
  end deflection came out low by 0.3 to 0.4 a1 / L (a1 = L / n_x), an
  O(a1) error that hid the element (measured on these meshes before the
  face clamp existed).
- 3243 beam: G from :meth:`ancf_fem.Beam.face_load` (int_A S(L, x2, x3)^T e_i dA).
  The section field is linear, r(L, x2, x3) = r(L) + x2 r_x2(L) + x3 r_x3(L),
  and int_A x2 dA = int_A x3 dA = 0, so the face average is r(L) - X(L) and
  the traction is the point force P at the centre on r, nothing on the
  gradients. The clamp fixes r, r_x1, r_x2, r_x3 of node 0: the section at
  x = 0 can neither move nor deform. The solid's clamped face cannot move
  either, but there the material next to the face is held at zero
  transverse strain while it would contract or expand by nu eps11 a little
  further in: the clamped-face boundary layer (a length ~h), which the
  beam's section at x = 0 does not resolve (its in-plane deformation is one
  linear field per node).

Timoshenko theory
-----------------
    delta_T = P L^3 / (3 E I) + P L / (kappa G A),  G = E / (2 (1 + nu)),

with Cowper's kappa = 10 (1 + nu) / (12 + 11 nu) of a rectangle
(:func:`ancf_fem.timoshenko_shear_factor`). The shear term is
E / (4 kappa G) (h / L)^2 of the bending term: 1.5e-3 at L/h = 20 and
nu = 0, 3.75e-2 at L/h = 4. The 3D solid differs from Timoshenko's beam by
end effects:

- at the clamped face, for nu > 0: the face holds the transverse strains at
  zero where the bent bar contracts and expands by -nu eps11, so the
  material within ~h of the face is stiffer (towards the plane-strain
  modulus E / (1 - nu^2)); a root effect of length ~h changes the tip
  deflection through the root rotation, i.e. by O(h / L), and the corner
  singularity makes the solids converge slowly (about n^-1.5) there;
- the clamp also suppresses the warping of the section that the shear
  flow needs, and the uniform end traction is not the parabolic
  Saint-Venant shear stress: effects of O((h / L)^2) of the deflection
  (at nu = 0 the fine Hex2 solutions are within 4e-6 (L/h = 20) and 8e-5
  (L/h = 4) of Timoshenko).

The 3243 (ECM) represents plane sections that may stretch and shear
linearly and converges to Timoshenko with Cowper's kappa; it cannot
represent warping nor the clamped-face boundary layer. Under the large
load (k = 1, ~0.3 L) Timoshenko's linear value does not apply; the fine
Hex2 solid is the reference (the inextensible, shear-rigid elastica gives
0.30172 L).

Running ``python -m ancf_fem.studies.cantilever_solids`` prints one JSON line
per (case, model, mesh) of the study (:func:`study`).
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass

import numpy as np
from skfem import ElementHex1, ElementHex2, ElementHexS2, ElementVector, MeshHex, MeshLine1

from ..model.bodies.beam import Beam
from ..model.bodies.plate_brick import Brick, gauss_rule, product_rule
from ..model.system.supports import clamp, free_coordinates
from ..model.geometry import flat_coordinates, straight_beam
from ..model.material import Material
from ..model.sections.rectangle import RectangularSection, timoshenko_shear_factor
from ..model.bodies.solid import SolidBody
from ..solvers.static import solve_static
from ..validation import positive, positive_int

#: Lagrange elements of the solids by name: (scalar element, quadrature order). Hex1 takes the
#: full 2 x 2 x 2 Gauss rule (the textbook trilinear brick, with its shear locking); the quadratic
#: bricks take 3 x 3 x 3 (order 4, SolidBody's default).
SOLID_ELEMENTS = {"hex1": (ElementHex1, 2), "hexs2": (ElementHexS2, 4), "hex2": (ElementHex2, 4)}

#: The 3243 variants by name: (elasticity, transverse) of :class:`ancf_fem.Beam`.
BEAM_VARIANTS = {"svk": ("svk", "gauss"), "ecm-gauss": ("ecm", "gauss"),
                 "ecm-nodal": ("ecm", "nodal")}

#: Gauss points per direction of the 3843's elastic rule (:class:`ancf_fem.Brick`'s
#: ``n_points``): 4 (degree 7, 64 points) instead of the body's default 7 (degree 13, exact for
#: the full St. Venant-Kirchhoff forms, 343 points). On these undistorted boxes the end
#: deflections of the two agree to 1e-10 under the small load and 5e-8 under k = 1 (measured on
#: 20 x 1 x 1 and 40 x 2 x 2) at a fifth of the cost, as Hex2's 3 x 3 x 3 rule integrates its
#: linear stiffness; 3 points under-integrate it (3e-4 off at 20 x 1 x 1).
BRICK_POINTS = 4
#: Gauss points per direction on each end-face element of a 3843 (:func:`end_face_rows`).
FACE_POINTS = 2


@dataclass(frozen=True)
class Cantilever:
    """The load case: slenderness L/h, Poisson's ratio, load k = P L^2 / (E I); square section.

    ``height`` h (= width) and ``E`` set the units only; results are
    compared as ratios (deflection / L).
    """

    slenderness: float
    nu: float
    load: float
    height: float = 0.1
    E: float = 2.1e11

    def __post_init__(self):
        positive("slenderness", self.slenderness)
        positive("load", self.load)
        positive("height", self.height)
        positive("E", self.E)
        if not 0.0 <= self.nu < 0.5:
            raise ValueError(f"nu: expected a Poisson's ratio in [0, 0.5), got {self.nu!r}")

    @property
    def length(self):
        return self.slenderness * self.height

    @property
    def section(self):
        return RectangularSection(self.height, self.height)

    @property
    def material(self):
        return Material(E=self.E, nu=self.nu, rho=1.0)

    @property
    def force(self):
        """P = k E I / L^2, I = h^4 / 12."""
        return self.load * self.E * self.section.second_moments[1] / self.length**2

    @property
    def traction(self):
        """t = (0, -P / A, 0)."""
        return np.array([0.0, -self.force / self.section.area, 0.0])

    def timoshenko_deflection(self):
        """delta_T = P L^3 / (3 E I) + P L / (kappa G A) (small loads), positive."""
        E, nu, L, P = self.E, self.nu, self.length, self.force
        G = E / (2 * (1 + nu))
        kappa = timoshenko_shear_factor(nu)
        return P * L**3 / (3 * E * self.section.second_moments[1]) + \
            P * L / (kappa * G * self.section.area)

    def describe(self):
        return {"L/h": self.slenderness, "nu": self.nu, "k": self.load}


@dataclass(frozen=True)
class Model:
    """A discretized cantilever: body, free coordinates, face-averaging rows G (3, N)."""

    name: str
    mesh: str
    body: object
    free: np.ndarray
    face: np.ndarray

    def load(self, case):
        """f_ext = A G^T t: the end-face traction of ``case``."""
        return case.section.area * self.face.T @ case.traction

    def end_displacement(self, e):
        """u_avg = G (e - e0): the face-averaged displacement of the end face."""
        return self.face @ (np.asarray(e) - self.body.e0)


@dataclass
class Result:
    """One solve: the model and mesh, unknowns, face-averaged end displacement, cost.

    ``seconds`` is the whole :func:`solve_static` call, including its
    support check at e0 and the stability count at the solution (about two
    factorizations each for large sparse tangents); ``stability_seconds`` is
    the latter.
    """

    case: dict
    model: str
    mesh: str
    n_dofs: int
    n_free: int
    end_displacement: list
    newton_iterations: int
    seconds: float
    stability_seconds: float

    @property
    def deflection(self):
        """-u_avg,y: the end deflection along the load (positive)."""
        return -self.end_displacement[1]


def beam_model(case, n_elements, variant="ecm-nodal"):
    """The 3243 cantilever on ``n_elements`` (variant in :data:`BEAM_VARIANTS`), clamped node 0."""
    n_elements = positive_int("n_elements", n_elements)
    if variant not in BEAM_VARIANTS:
        raise ValueError(f"variant: expected one of {tuple(BEAM_VARIANTS)}, got {variant!r}")
    elasticity, transverse = BEAM_VARIANTS[variant]
    mesh = MeshLine1.init_tensor(np.linspace(0.0, case.length, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), case.section, case.material,
                elasticity=elasticity, transverse=transverse)
    face = np.array([beam.face_load(case.length, unit) for unit in np.eye(3)]) / case.section.area
    return Model(f"3243 {variant}", f"{n_elements}", beam,
                 free_coordinates(beam, clamp(beam, at=0.0)), face)


def solid_model(case, element, divisions):
    """A solid cantilever of ``element`` (a key of :data:`SOLID_ELEMENTS`) on n_x x n_y x n_z bricks.

    The face x = 0 is clamped (every node on it fixed); the face-averaging
    rows are (1 / A) int_{x = L} phi^T e_i dA (``solid.surface_load`` with
    t = e_i on the face x = L).
    """
    if element not in SOLID_ELEMENTS:
        raise ValueError(f"element: expected one of {tuple(SOLID_ELEMENTS)}, got {element!r}")
    nx, ny, nz = (positive_int(f"divisions[{k}]", n) for k, n in enumerate(divisions))
    L, h = case.length, case.height
    mesh = MeshHex.init_tensor(np.linspace(0.0, L, nx + 1), np.linspace(-h / 2, h / 2, ny + 1),
                               np.linspace(-h / 2, h / 2, nz + 1))
    scalar, intorder = SOLID_ELEMENTS[element]
    solid = SolidBody(mesh, case.material, element=ElementVector(scalar()), intorder=intorder)
    end = solid.face(x=L)
    face = np.array([solid.surface_load(end, unit) for unit in np.eye(3)]) / case.section.area
    fixed = solid.face(x=0.0).dofs
    return Model(element, f"{nx}x{ny}x{nz}", solid, free_coordinates(solid, fixed), face)


def brick_divisions(case, n):
    """(n_x, n, n): the 3843 mesh with nearly as many coordinates as Hex2 (n L/h) x n x n.

    The 3843 has 12 coordinates at each of its (n_x + 1)(n + 1)^2 nodes, the
    Hex2 3 at each of its (2 n L/h + 1)(2 n + 1)^2; n_x is the nearest match
    with the same n bricks across the section (slender bar: 22, 55, 92 for
    n = 1, 2, 3; stubby bar: 4, 11, 26 for n = 1, 2, 4: within 2 % of the
    Hex2 counts, elements 0.6 .. 1 times as long as wide).
    """
    n = positive_int("n", n)
    ratio = int(round(case.slenderness))
    hex2 = 3 * (2 * ratio * n + 1) * (2 * n + 1) ** 2
    return (max(1, round(hex2 / (12 * (n + 1) ** 2)) - 1), n, n)


def brick_model(case, divisions, n_points=BRICK_POINTS):
    """The 3843 cantilever (:class:`ancf_fem.Brick`) on n_x x n_y x n_z elements, clamped at x = 0.

    The mesh is the parameter-space box [0, L] x [-h/2, h/2]^2 with the
    identity reference e0 (:func:`~ancf_fem.model.geometry.flat_coordinates`);
    the face x = 0 is clamped (``brick.face(x1=0.0)``: r, r_x2, r_x3 of its
    nodes, module docstring). The face-averaging rows are :func:`end_face_rows`.
    """
    nx, ny, nz = (positive_int(f"divisions[{k}]", n) for k, n in enumerate(divisions))
    L, h = case.length, case.height
    mesh = MeshHex.init_tensor(np.linspace(0.0, L, nx + 1), np.linspace(-h / 2, h / 2, ny + 1),
                               np.linspace(-h / 2, h / 2, nz + 1))
    brick = Brick(mesh, flat_coordinates(mesh), case.material, n_points=n_points)
    face = end_face_rows(brick, L) / case.section.area
    return Model("3843", f"{nx}x{ny}x{nz}", brick,
                 free_coordinates(brick, brick.face(x1=0.0).dofs), face)


def end_face_rows(brick, x1, n_points=FACE_POINTS):
    """(3, N): row i is int S^T e_i dA0 over the face x = ``x1`` of a :class:`~ancf_fem.Brick`.

    The face of the elements whose far end is at ``x1`` (local xi1 = 1), on
    a tensor Gauss rule of ``n_points`` per direction in (xi2, xi3), with
    the reference area element dA0 = |X_xi2 x X_xi3| dxi2 dxi3 from the
    brick's mapping. S^T e_i sums to e_i on the nodal positions r (the
    value functions sum to one), so A G^T t carries the resultant t A.
    """
    mesh, element = brick.mesh, brick.scalar_element
    sizes = brick.mapping.lengths  # (n_elements, 3) extents in parameter space
    low = mesh.p[0, mesh.t[0]]  # the elements' smallest corners (an ordered mesh)
    face = np.flatnonzero(np.isclose(low + sizes[:, 0], x1, rtol=0.0,
                                     atol=1e-12 * np.ptp(mesh.p[0])))
    if face.size == 0:
        raise ValueError(f"x1: expected the end coordinate of elements of the brick, got {x1!r}")
    line = gauss_rule(n_points)
    points, weights = product_rule(line, line)
    X = np.vstack([np.ones(weights.size), points])
    DF = brick.mapping.DF(X, tind=face)  # (3, 3, face elements, points)
    dA = np.linalg.norm(np.cross(DF[:, 1], DF[:, 2], axis=0), axis=0) * weights
    rows = np.zeros((3, brick.n_dofs))
    for i in range(element.n_shape_functions):
        integral = (element.shape_function(i, X, sizes[face])[0] * dA).sum(axis=1)
        for component in range(3):
            np.add.at(rows[component], brick.dofs.element_dofs[3 * i + component, face],
                      integral)
    return rows


def solve(case, model):
    """Solve ``model`` under the traction of ``case`` with :func:`solve_static`; a :class:`Result`."""
    start = time.perf_counter()
    result = solve_static(model.body.internal_force_and_tangent, model.body.e0, model.free,
                          model.load(case))
    seconds = time.perf_counter() - start
    return Result(case.describe(), model.name, model.mesh, int(model.body.n_dofs),
                  int(model.free.size), model.end_displacement(result.e).tolist(),
                  int(result.total_iterations), seconds, float(result.stability.seconds))


#: Cases of the study: slender and stubby, small (delta ~ 1e-4 L) and large (delta ~ 0.3 L) load.
CASES = tuple(Cantilever(slenderness, nu, load)
              for slenderness in (20.0, 4.0) for nu in (0.0, 0.3) for load in (3e-4, 1.0))


def meshes(case):
    """The discretizations of the study for ``case``: (builder, arguments) pairs, the finest Hex2 last.

    3243: 2 .. 64 elements. Solids: bricks of aspect ratio 1, n_x = n L/h
    by n_y = n_z = n; slender bar: Hex1 n = 1, 2, 4, HexS2 n = 1, 2, Hex2
    n = 1, 2, 3 (60 x 3 x 3, 17787 coordinates, the reference); stubby bar:
    Hex1 n = 1, 2, 4, 8, HexS2 n = 1, 2, 4, Hex2 n = 1, 2, 4 (16 x 4 x 4,
    8019 coordinates, the reference). The next Hex2 levels (80 x 4 x 4,
    24 x 6 x 6) cost 10 to 40 s per small-load solve on this machine class.
    3843: one mesh at the coordinates of each Hex2 (:func:`brick_divisions`):
    slender bar 22 x 1 x 1, 55 x 2 x 2, 92 x 3 x 3 (1104, 6048, 17856
    coordinates against Hex2's 1107, 6075, 17787); stubby bar 4 x 1 x 1,
    11 x 2 x 2, 26 x 4 x 4 (240, 1296, 8100 against 243, 1275, 8019).
    """
    ratio = int(round(case.slenderness))
    if ratio <= 4:
        levels = {"hex1": (1, 2, 4, 8), "hexs2": (1, 2, 4), "hex2": (1, 2, 4)}
    else:
        levels = {"hex1": (1, 2, 4), "hexs2": (1, 2), "hex2": (1, 2, 3)}
    out = [(beam_model, (n, variant)) for variant in BEAM_VARIANTS for n in (2, 4, 8, 16, 32, 64)]
    out += [(brick_model, (brick_divisions(case, n),)) for n in levels["hex2"]]
    for element, ns in levels.items():
        out += [(solid_model, (element, (ratio * n, n, n))) for n in ns]
    return out


def study(cases=CASES, emit=print):
    """Run every (case, model, mesh) of :func:`meshes`; ``emit`` one JSON line per result.

    Each line has the :class:`Result` fields plus ``deflection / L``, the
    Timoshenko value ``timoshenko / L`` (meaningful for the small load) and
    the relative error against the finest Hex2 of the case
    (``error_vs_reference``, filled once the reference is known: the
    reference runs first).
    """
    results = []
    for case in cases:
        runs = meshes(case)
        reference = solve(case, runs[-1][0](case, *runs[-1][1]))
        for builder, args in runs[:-1]:
            results.append(solve(case, builder(case, *args)))
            emit(json.dumps(_line(case, results[-1], reference)))
        results.append(reference)
        emit(json.dumps(_line(case, reference, reference)))
    return results


def _line(case, result, reference):
    """The JSON record of ``result``: its fields, deflection / L and its errors."""
    line = asdict(result)
    line.update({"deflection/L": result.deflection / case.length,
                 "timoshenko/L": case.timoshenko_deflection() / case.length,
                 "error_vs_reference": result.deflection / reference.deflection - 1,
                 "error_vs_timoshenko": result.deflection / case.timoshenko_deflection() - 1})
    return line


if __name__ == "__main__":
    study()
