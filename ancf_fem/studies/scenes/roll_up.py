"""Roll-up of a cantilever under an end moment: the planar cable, the 3D cable and the 3243.

docs/benchmarks.rst sec. 2: a cantilever of length L = 1 clamped at x = 0 under the
moment M = lambda 2 pi E I / L about z at its tip. The inextensible rod bends
into a circular arc of angle phi = 2 pi lambda, radius L / phi: the tip is at
(L sin(phi)/phi, L (1 - cos(phi))/phi), back at the clamp for lambda = 1.
Steel-like E = 2.1e11, nu = 0, a square section of side h = L / 200.

The moment is a generalized moment (Shabana (2023), sec. 6.6, ``ancf_fem.model.loads.moments``):
on the cables Q = M x r' / |r'|^2 on the tip tangent, on the 3243 Q = G^T M
through the spin tensor of the nodal gradients (Shabana (2023), eq. 19). With M normal to the
plane of bending a moment that follows the section is the same vector, so the
dead moment does roll the beam up (a couple of two dead forces would not). Each
lambda is solved from the straight state with ``solve_static`` (the cables
with divergence_factor=1e12: the first Newton step, the linearized rotation of
a full circle, overshoots by far).

The table gives, per element and lambda, the tip error |r_tip - exact| / L
and the largest distance of the nodes from the exact arc (at the same arc
length) / L, with the Newton iterations. The cables model the extensible
Euler-Bernoulli rod, which under a pure moment is the exact arc up to the
axial strain (zero here: the moment leaves no axial force with the elastica
curvature); the 3243 is a continuum beam whose model difference to the
inextensible circle is about 12 (h/L)^2 L = 3e-4 L at L/h = 200.

Measured (full mode, 32 elements): the planar and the 3D cable close the
circle (lambda = 1) to 6.2e-6 L, converging at O(h^4) (tests/test_moments.py);
the 3243 reaches 1.05e-2 L at 32 elements (2.5e-2 at 16, 3.0e-3 at 64: O(h^2)
with a large constant, its tip over-rotating by 1.1 % at 32 elements), so it
needs about 128 elements to come within 1e-3 L of the closed circle. At
lambda = 0.25 the 3243 is 4.9e-4 L off at 32 elements.

:func:`solve_series` solves every element for each lambda and :func:`plot`
draws the shapes and tip errors; ``demos/roll_up.py`` prints the table.
"""

import time

import numpy as np
from skfem import MeshLine1

from ... import Beam, Cable, Material, RectangularSection, straight_beam
from ...elements import cable_coordinates
from ...model.system.supports import clamp, free_coordinates
from ...model.loads.moments import nodal_moment, tangent_moment
from ...solvers.static import solve_static

LENGTH = 1.0
SECTION = RectangularSection(LENGTH / 200, LENGTH / 200)
MATERIAL = Material(E=2.1e11, nu=0.0, rho=7850.0)
EI = MATERIAL.E * SECTION.second_moments[1]
ELEMENTS = ("ElementCableANCF2222", "ElementCableANCF3223", "ElementBeamANCF3243")
LAMBDAS = (0.25, 0.5, 0.75, 1.0)
FULL = {"n_elements": 32, "lambdas": LAMBDAS}
QUICK = {"n_elements": 16, "lambdas": (0.5, 1.0)}


def exact_arc(s, lam):
    """Points (len(s), 2) of the exact arc at the arc lengths ``s`` for lambda."""
    phi = 2 * np.pi * lam
    radius = LENGTH / phi
    return radius * np.column_stack([np.sin(s / radius), 1 - np.cos(s / radius)])


def build(element, n_elements):
    """(body, free coordinates, state load of a unit-lambda moment as a function of lambda)."""
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    moment = 2 * np.pi * EI / LENGTH
    if element == "ElementBeamANCF3243":
        beam = Beam(mesh, straight_beam(mesh), SECTION, MATERIAL)
        return beam, free_coordinates(beam, clamp(beam, 0)), \
            lambda lam: nodal_moment(beam, -1, (0.0, 0.0, lam * moment))
    dim = 2 if element == "ElementCableANCF2222" else 3
    d = np.eye(dim)[0]
    cable = Cable(mesh, cable_coordinates(mesh, lambda x: (np.outer(d, x),
                                                          np.outer(d, np.ones_like(x)))),
                  SECTION, MATERIAL)
    tangent = 2 * dim * n_elements + dim + np.arange(dim)  # r_x of the tip node
    return cable, np.arange(2 * dim, cable.n_dofs), \
        lambda lam: tangent_moment(tangent, cable.n_dofs,
                                   lam * moment if dim == 2 else (0.0, 0.0, lam * moment))


def solve(element, n_elements, lam):
    """Solve one roll-up; returns (node positions (n_nodes, 2), Newton iterations, seconds)."""
    body, free, load = build(element, n_elements)
    start = time.perf_counter()
    options = {} if element == "ElementBeamANCF3243" else {"divergence_factor": 1e12}
    result = solve_static(body.internal_force_and_tangent, body.e0, free, np.zeros(body.n_dofs),
                          state_load=load(lam), **options)
    seconds = time.perf_counter() - start
    nodes = np.array([body.position(result.e, s)[:2] for s in body.mesh.p[0]])
    return nodes, result.total_iterations, seconds


def solve_series(quick=False):
    """Roll up every element for each lambda; returns a dict.

    Keys: ``rows`` (element, lambda, tip_error and shape_error relative to L,
    newton_iterations, seconds), ``shapes`` ({element: {lambda: nodes}}),
    ``n_elements``, ``model_difference_3243`` (12 (h/L)^2). ``quick`` runs 16
    elements and lambda = 0.5, 1.
    """
    settings = QUICK if quick else FULL
    n = settings["n_elements"]
    s = np.linspace(0.0, LENGTH, n + 1)
    rows, shapes = [], {}
    for element in ELEMENTS:
        shapes[element] = {}
        for lam in settings["lambdas"]:
            nodes, iterations, seconds = solve(element, n, lam)
            exact = exact_arc(s, lam)
            rows.append({"element": element, "lambda": lam,
                         "tip_error": float(np.linalg.norm(nodes[-1] - exact[-1]) / LENGTH),
                         "shape_error": float(np.linalg.norm(nodes - exact, axis=1).max()
                                              / LENGTH),
                         "newton_iterations": iterations, "seconds": seconds})
            shapes[element][lam] = nodes
    return {"rows": rows, "shapes": shapes, "n_elements": n,
            "model_difference_3243": 12 * (SECTION.height / LENGTH) ** 2}


def plot(shapes, rows, path):
    """The shape sequence of each element against the exact arcs (dotted), and the tip errors.

    A grid of two columns, readable at the size it is shown: one panel per element, then the
    tip error against lambda, where elements with equal errors (the two cables) are told
    apart by their markers and line styles.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n_panels = len(shapes) + 1
    n_rows = (n_panels + 1) // 2
    figure, axes = plt.subplots(n_rows, 2, figsize=(10, 4.2 * n_rows), squeeze=False,
                                layout="constrained")
    axes = axes.ravel()
    s = np.linspace(0.0, LENGTH, 200)
    for ax, (element, by_lambda) in zip(axes, shapes.items()):
        for lam, nodes in by_lambda.items():
            exact = exact_arc(s, lam)
            ax.plot(exact[:, 0], exact[:, 1], "k:", lw=0.8)
            ax.plot(nodes[:, 0], nodes[:, 1], "o-", ms=2, label=f"lambda = {lam:g}")
        ax.set(title=element, xlabel="x [m]", ylabel="y [m]", aspect="equal")
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    errors = axes[len(shapes)]
    styles = ("o-", "s--", "^-.", "v:")
    for k, element in enumerate(shapes):
        own = [row for row in rows if row["element"] == element]
        errors.semilogy([row["lambda"] for row in own], [row["tip_error"] for row in own],
                        styles[k % len(styles)], ms=6 - k, label=element)
    errors.set(title="tip error / L against the exact arc", xlabel="lambda",
               ylabel="tip error / L")
    errors.grid(True, which="both", alpha=0.3)
    errors.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    for ax in axes[n_panels:]:
        ax.set_visible(False)
    figure.suptitle("Roll-up under an end moment: the shapes against the exact arcs (dotted), "
                    "and the tip errors")
    figure.savefig(path, dpi=110)
    plt.close(figure)
