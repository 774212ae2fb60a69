"""The cantilever strip of Sze, Liu and Lo: the 3443 and 3433 in large rotations, mesh series.

The :class:`~ancf_fem.model.bodies.plate_brick.Plate` strip of K. Y. Sze,
X. H. Liu and S. H. Lo, Popular benchmark problems for geometric nonlinear
analysis of shells, Finite Elements in Analysis and Design 40 (2004)
1551-1569, problems 3.1 and 3.2 (docs/benchmarks.rst sec. 6): each a
refinement series of rows (mesh, coordinates, result, error against the
reference, observed order, seconds). L = 10 (3.2: 12), b = 1, h = 0.1,
E = 1.2e6, nu = 0, so EI = E b h^3 / 12 = 100; meshes of n x 1 elements
(nu = 0: the strip bends cylindrically, one element across the width
suffices). Clamp: every nodal vector of the nodes at x1 = 0 fixed
(:func:`strip`): r, r_x1, r_x2 and r_x3, so the normal fibre at the root
neither turns nor stretches (no transverse shear and no thickness strain
E33 there) and the root edge keeps its length. The thin plate 3433
(``element="3433"``) has r, r_x1, r_x2 per node, all three fixed: the root
keeps its slope (n = r_x1 x r_x2 / |.|) and its membrane metric. :func:`tip_shear_series`
loads the end x1 = L by P = 4 (k = P L^2 / EI = 4) as a dead line load
along the edge (:func:`end_force`) against the inextensible elastica
(-u = 3.2894, w = 6.6996); :func:`roll_up_series` loads it by the end
moment M = 2 pi EI / L, which rolls an Euler-Bernoulli strip into a full
circle, the tip back at the root (:func:`end_moments`: the spin-tensor
moments of Shabana (2023), eq. 19 at the end nodes, with J_def of eq. 14
on the 3433). Both solve from the
flat state by :func:`~ancf_fem.solvers.static.solve_static` with its
adaptive load steps; :data:`STRIP_SERIES` names them (and
:data:`QUICK_MESHES` their short series), and each runs with both rules of
the thickness strain (:data:`THICKNESS_STRAINS`).

What the strip converges to. The position field of the 3443 through the
thickness is r(x1, x2) + x3 r_x3(x1, x2), r_x3 bilinear: a Mindlin plate
with a director that may stretch (:mod:`~ancf_fem.studies.plate_frequencies`
measures the plate's side of it: Poisson thickness locking and the shear
locking of the plate in bending). On the strip:

* at nu = 0 the Plate's two laws are one: the split ``"ecm"`` is the plain
  St. Venant-Kirchhoff ``"svk"`` (its mid-surface part vanishes);
* the transverse shear is constant through the thickness, G h without a
  shear factor (kappa^2 = 1): the linear strip converges to the
  shear-flexible beam w = P L^3 / (3 EI) + P L / (G A);
* the linear strip is free of the plate's shear locking (its constrained
  space, C1 quadratics, is rich enough): it converges at O(l^2) from 2
  elements on, l the element length (:func:`tip_shear_series` with a small
  load: the error falls 4.0-fold per halving);
* large rotations lock the strip when the thickness strain is integrated
  on the Gauss points (``thickness_strain="gauss"``): the bilinear r_x3
  between nodal normals that differ by an angle dtheta has the length
  cos(dtheta / 2) in between, a spurious thickness strain -dtheta^2 / 8
  whose energy against bending is of order (l / h)^2 (kappa l)^2: an
  error of order l^4 / h^2 that refinement removes, O(l^2) beyond
  (measured: |r_x3| - 1 alternates between +5.5e-3 at the nodes and
  -3.2e-3 at the element middles of the 4-element strip under k = 4). The
  default of the split law integrates it at the nodes
  (``thickness_strain="nodes"``), where r_x3 is a nodal vector: the
  coarse strips are 10 to 40 times closer to the elastica (2.3e-3 L
  against 9.7e-2 L at 8 elements), and the series converges at O(l^2)
  (the corner rule) to a limit as close to the elastica.

:func:`edge_nodes` (the nodes of a mesh line) serves the square plate's
supports too. ``benchmarks/bench_plates.py`` prints the rows as JSON lines,
the report's plate sections (:mod:`~ancf_fem.studies.report_plates`) tabulate
them; docs/howto/plates.md has the measured tables.
"""

import time

import numpy as np
from skfem import MeshQuad

from ..elastica import elastica_tip_load
from ..model.geometry import flat_coordinates
from ..model.loads.surface_loads import edge_load
from ..model.material import Material
from ..model.system.system import System
from ..solvers.static import solve_static
from ..validation import number_in, positive, positive_int, vector3
from .harness import Reference, observed_orders
from .surface_bodies import surface_body

__all__ = ["COARSEST", "EI", "QUICK_MESHES", "ROLL_UP", "ROLL_UP_MESHES", "SHEAR", "SHEAR_MESHES",
           "STRIP_MATERIAL", "STRIP_SERIES", "THICKNESS", "THICKNESS_STRAINS", "WIDTH",
           "edge_nodes", "end_force", "end_moments", "roll_up_series", "series_meshes",
           "solve_strip", "strip", "tip_shear_series"]

#: The strip of Sze, Liu and Lo (2004): width, thickness, material (rho is not used by statics).
WIDTH, THICKNESS = 1.0, 0.1
STRIP_MATERIAL = Material(E=1.2e6, nu=0.0, rho=1.0)
EI = STRIP_MATERIAL.E * WIDTH * THICKNESS**3 / 12
#: Problem 3.1: length and end shear (k = P L^2 / EI = 4); problem 3.2: length.
SHEAR = {"length": 10.0, "force": 4.0}
ROLL_UP = {"length": 12.0}
SHEAR_MESHES = (4, 8, 16, 32, 64, 128, 256, 512)
ROLL_UP_MESHES = (4, 8, 16, 32, 64, 128, 256, 512)
#: The short series of each problem (the benchmark's and the report's quick mode; the roll-up's
#: adaptive load steps make its meshes the dearer, 8 steps of 1 to 3 Newton iterations at 8).
QUICK_MESHES = {"shear": (4, 8, 16), "roll-up": (4, 8)}
#: The coarsest mesh of an element's series where it is coarser than 4 (:func:`series_meshes`).
COARSEST = {("roll-up", "3423"): 8}
#: The Plate's rules of the thickness strain that the series compare (module docstring).
THICKNESS_STRAINS = ("nodes", "gauss")


def edge_nodes(plate, axis, value):
    """Mesh nodes on the line x_axis = ``value`` (axis 0: x1, 1: x2), sorted along the other."""
    p = plate.mesh.p
    on = np.flatnonzero(np.abs(p[axis] - value) <= 1e-12 * np.abs(p).max())
    if not on.size:
        raise ValueError(f"value: expected a mesh line x{axis + 1} = const in "
                         f"[{p[axis].min():g}, {p[axis].max():g}], got {value!r}")
    return on[np.argsort(p[1 - axis, on])]


def strip(n_elements, length, n_width=1, element="3443", **options):
    """(system, plate): the strip of ``n_elements`` x ``n_width`` elements, clamped at x1 = 0.

    ``element`` "3443" (a :class:`~ancf_fem.model.bodies.plate_brick.Plate`),
    "3433" (a :class:`~ancf_fem.model.bodies.thin_plate.ThinPlate`) or "3423"
    (a :class:`~ancf_fem.model.bodies.shell.Shell`). Every coordinate of the
    root nodes is fixed (``System.clamp``: r and the gradients, the 3443's
    and 3423's r_x3 included, module docstring). ``options`` are the body's
    (:func:`~ancf_fem.studies.surface_bodies.surface_body`: a Plate's
    ``elasticity``, ``thickness_strain``); at nu = 0 the split ``"ecm"`` is
    plain ``"svk"`` (on the same rule: ``thickness_strain="gauss"``).
    """
    mesh = MeshQuad.init_tensor(np.linspace(0.0, positive("length", length),
                                            positive_int("n_elements", n_elements) + 1),
                                np.linspace(0.0, WIDTH, positive_int("n_width", n_width) + 1))
    plate = surface_body(element, mesh, flat_coordinates(mesh), THICKNESS, STRIP_MATERIAL,
                         **options)
    system = System()
    system.add(plate)
    for node in edge_nodes(plate, 0, 0.0):
        system.clamp(plate, int(node))
    return system, plate


def end_force(plate, x1, force):
    """Generalized force of the dead ``force`` (3,) spread uniformly along the edge x1 = const.

    The line load q = force / b (b the edge's length) on the mid-surface,
    :func:`~ancf_fem.model.loads.surface_loads.edge_load`: int S^T q dx2. On
    the edge the functions of the edge nodes are those of a cubic Hermite
    beam in x2 (s_r = H, s_x2 = b_e G; ElementPlateANCF3443, conformity) and
    the others vanish, so the integrand is cubic in each edge segment of
    length b_e and its Gauss rule exact: q b_e / 2 on r of each of the
    segment's nodes and +-q b_e^2 / 12 on their r_x2 (nothing on r_x3:
    s_x3 = x3 L vanishes on the mid-surface).
    """
    force = vector3("force", force)
    x2 = plate.mesh.p[1, edge_nodes(plate, 0, x1)]
    return edge_load(plate, force / (x2[-1] - x2[0]), x1=x1)


def end_moments(plate, x1, moment):
    """The dead moment ``moment`` (3,) spread along the edge x1 = const: ``state_load`` pairs.

    Node k of the edge carries M w_k, w_k its share of a uniform line moment
    M / b (the integral of its linear hat function along the edge, b_e / 2
    per segment end, over b), as the generalized moment G^T M_k of its nodal
    gradient matrix (Shabana (2023), eq. 19): J = [r_x1 r_x2 r_x3] on the
    3443 (``plate.moment``, i.e. :func:`~ancf_fem.model.loads.moments.nodal_moment`),
    J_def = [r_x1 r_x2 n] (eq. 14) on the 3433
    (``plate.moment``, i.e. :func:`~ancf_fem.model.loads.surface_loads.node_moment`),
    J = [r_x1 r_x2 r_x3] of the 3423's element at the node, whose r_x1, r_x2
    come from the positions of its nodes. With nu = 0
    and the load uniform across the width the strip bends cylindrically,
    every edge node turns alike, and the lumped moments do the line
    moment's work. For bending in the plane normal to M a dead moment stays
    normal to that plane (a follower too), so M = 2 pi EI / L rolls the
    strip up.
    """
    moment = vector3("moment", moment)
    nodes = edge_nodes(plate, 0, x1)
    segments = np.diff(plate.mesh.p[1, nodes])
    weights = (np.r_[segments, 0.0] + np.r_[0.0, segments]) / (2 * segments.sum())
    return [(plate, plate.moment(int(node), w * moment)) for node, w in zip(nodes, weights)]


def solve_strip(n_elements, length, *, force=None, moment=None, **options):
    """Solve the strip of ``n_elements`` x 1 under the end ``force`` (:func:`end_force`) or
    ``moment`` (:func:`end_moments`), both (3,) at x1 = ``length``, ``options`` those of
    :func:`strip`; a dict: ``mesh``, ``element`` (the scalar element's name), ``elasticity``
    and ``thickness_strain`` (the 3443's; None for the 3433), ``n_dofs`` (all
    coordinates), ``n_free`` (after the clamp), ``tip`` (3,), the displacement of the
    mid-surface point (L, b/2), ``load_steps``, ``rejected_steps``, ``newton_iterations``
    and the seconds to build (``t_build_s``, with the reduction) and to
    solve (``t_solve_s``)."""
    start = time.perf_counter()
    system, plate = strip(n_elements, length, **options)
    state_load = None
    if force is not None:
        system.add_load(end_force(plate, length, force), plate)
    if moment is not None:
        state_load = end_moments(plate, length, moment)
    n_free = system.reduce().n_coordinates
    built = time.perf_counter()
    result = solve_static(system, state_load=state_load)
    solved = time.perf_counter()
    tip = result.body(plate).position((length, WIDTH / 2)) - (length, WIDTH / 2, 0.0)
    return {"mesh": [int(n_elements), 1], "element": plate.scalar_element.name,
            "elasticity": getattr(plate, "elasticity", None),
            "thickness_strain": getattr(plate, "thickness_strain", None),
            "n_dofs": int(plate.n_dofs),
            "n_free": int(n_free), "tip": [float(x) for x in tip],
            "load_steps": len(result.load_levels), "rejected_steps": int(result.rejected_steps),
            "newton_iterations": int(result.total_iterations), "t_build_s": built - start,
            "t_solve_s": solved - built}


def _strip_series(problem, meshes, length, reference, options, **load):
    """Rows of a strip series (:func:`tip_shear_series`) and its summary."""
    meshes = [positive_int("meshes[]", n) for n in meshes]
    if len(meshes) < 2 or sorted(set(meshes)) != meshes:
        raise ValueError(f"meshes: expected at least two increasing element counts, got "
                         f"{meshes}")
    rows = [solve_strip(n, length, **options, **load) for n in meshes]
    tips = np.array([[row["tip"][0], row["tip"][2]] for row in rows])  # (u, w)
    reference = np.asarray(reference, dtype=float)
    h = length / np.array(meshes, dtype=float)
    fit = Reference.richardson(tips[-3:], h[-3:]) if len(meshes) >= 3 else None
    limit = None if fit is None else fit.value
    errors = {"": np.linalg.norm(tips - reference, axis=1) / length}
    if limit is not None:
        errors["_to_limit"] = np.linalg.norm(tips - limit, axis=1) / length
    for name, error in errors.items():
        for row, value, order in zip(rows, error, observed_orders(error, h)):
            row[f"error{name}"], row[f"order{name}"] = float(value), float(order)
    for row, (u, w) in zip(rows, tips):
        row.update(problem=problem, u=float(u), w=float(w))
    summary = {"problem": problem, "summary": "limit", "reference": reference.tolist(),
               "limit": None if limit is None else limit.tolist(),
               "limit_order": None if fit is None else float(fit.order),
               "model_difference": None if limit is None
               else float(np.linalg.norm(limit - reference) / length)}
    return rows, summary


def tip_shear_series(meshes=SHEAR_MESHES, force=SHEAR["force"], **options):
    """Problem 3.1: the strip (L = 10) under the end shear ``force`` (z) on n x 1 meshes.

    Returns (rows, summary). A row is :func:`solve_strip`'s with ``problem``,
    the tip displacement ``u``, ``w`` (x and z), ``error`` |(u, w) - reference| / L
    against the inextensible elastica of k = force L^2 / EI and its observed
    ``order`` log(e_{i-1} / e_i) / log(h_{i-1} / h_i) (NaN first), and with
    three meshes or more the same against the Richardson limit of the three
    finest (``error_to_limit``, ``order_to_limit``;
    :meth:`~ancf_fem.studies.harness.Reference.richardson`). The summary has
    the reference, the ``limit``, the order the extrapolation fitted
    (``limit_order``) and the ``model_difference`` |limit - reference| / L.
    """
    length = SHEAR["length"]
    force = positive("force", force)
    exact = elastica_tip_load(force * length**2 / EI)
    reference = (-length * exact.tip_shortening, length * exact.tip_deflection)
    return _strip_series(f"3.1 end shear k = {force * length**2 / EI:g}", meshes, length,
                         reference, options, force=(0.0, 0.0, force))


def roll_up_series(meshes=ROLL_UP_MESHES, fraction=1.0, **options):
    """Problem 3.2: the strip (L = 12) under the end moment ``fraction`` 2 pi EI / L, n x 1 meshes.

    The moment (0, -M, 0) bends the strip towards +z; the Euler-Bernoulli
    strip becomes an arc of angle phi = 2 pi ``fraction`` with the tip at
    (u, w) = (L sin(phi) / phi - L, L (1 - cos(phi)) / phi), for
    ``fraction`` = 1 back at the root. Rows and summary as
    :func:`tip_shear_series`; ``options`` those of :func:`strip`
    (``element="3433"`` for the thin plate).
    """
    length = ROLL_UP["length"]
    phi = 2 * np.pi * number_in("fraction", fraction, 0.0)
    reference = (length * np.sin(phi) / phi - length, length * (1 - np.cos(phi)) / phi)
    return _strip_series(f"3.2 end moment {fraction:g} x 2 pi EI / L", meshes, length,
                         reference, options,
                         moment=(0.0, -fraction * 2 * np.pi * EI / length, 0.0))



def series_meshes(part, element="3443", quick=False):
    """The meshes of ``part`` ("shear" or "roll-up") for ``element``: :data:`QUICK_MESHES` or the
    full series, from :data:`COARSEST` on where it says so. The shell 3423's bilinear elements
    cannot turn by 90 degrees each: on 4 elements its roll-up stalls at 64 % of the moment
    (measured), from 8 on it converges."""
    if part not in QUICK_MESHES:
        raise ValueError(f"part: expected one of {tuple(QUICK_MESHES)}, got {part!r}")
    meshes = QUICK_MESHES[part] if quick else {"shear": SHEAR_MESHES,
                                              "roll-up": ROLL_UP_MESHES}[part]
    coarsest = COARSEST.get((part, element), 0)
    kept = tuple(n for n in meshes if n >= coarsest)
    return kept if len(kept) >= 2 else (coarsest, 2 * coarsest)


#: The two problems by their names in the benchmark and the report.
STRIP_SERIES = {"shear": tip_shear_series, "roll-up": roll_up_series}
