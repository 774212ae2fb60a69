"""Large-deflection cantilever under a dead tip load against the Euler elastica.

A straight, slender (L/h = 100) 3243 beam, nu = 0 (the beam of
:mod:`ancf_fem.studies.scenes.cantilever`), fully clamped at x = 0, carries
a vertical dead force P at the tip, k = P L^2 / (E I) = 1, 3, 10.
For a mesh series and both integrations of the transverse strains
(``Beam(transverse=...)``: "gauss", the textbook element, and "nodal", free
of the transverse locking under large rotations) the table gives the tip
position error against the inextensible elastica (relative to L), the
Newton iterations and the wall time. Against the elastica the error levels
off at the O((h/L)^2) model difference (the element is extensible and shear
deformable): 7e-5 L at k = 3, 1.8e-4 L at k = 10. The two variants approach
that limit from opposite sides, so an error below it is a sign change of the
error on the way (the Gauss variant at 64 elements), not extra accuracy.

Run ``python demos/cantilever.py`` to print the table, save
``cantilever.png`` (deformed shapes against the elastica) and write the
finest deformed beams as ``cantilever_k*.vtu``.
"""

import time
from pathlib import Path

import numpy as np
from skfem import MeshLine1

from ancf_fem import Beam, straight_beam
from ancf_fem.model.system.supports import clamp, free_coordinates
from ancf_fem.elastica import elastica_tip_load
from ancf_fem.model.output.vtu import write_vtu
from ancf_fem.solvers.static import solve_static
from ancf_fem.studies.scenes.cantilever import LENGTH, MATERIAL, SECTION

LOADS = (1.0, 3.0, 10.0)
MESHES = (2, 4, 8, 16, 32, 64)
TRANSVERSE = ("gauss", "nodal")


def solve_cantilever(k, n_elements, transverse="nodal"):
    """Solve the cantilever with ``n_elements`` and the given ``Beam(transverse=...)``.

    Returns (beam, result, tip position).
    """
    mesh = MeshLine1.init_tensor(np.linspace(0.0, LENGTH, n_elements + 1))
    beam = Beam(mesh, straight_beam(mesh), SECTION, MATERIAL, transverse=transverse)
    bending_stiffness = MATERIAL.E * SECTION.second_moments[1]
    load = beam.point_force(LENGTH, (0.0, -k * bending_stiffness / LENGTH**2, 0.0))
    free = free_coordinates(beam, clamp(beam, 0))
    result = solve_static(beam.internal_force_and_tangent, beam.e0, free, load)
    return beam, result, beam.position(result.e, LENGTH)


def main(quick=False, output_dir=None):
    """Run the mesh series; returns a list of table rows (dicts).

    ``quick`` runs k = 3 on 2, 4, 8 elements only. With ``output_dir`` the
    plot and the VTU files of the finest "nodal" meshes are written there.
    """
    loads, meshes = ((3.0,), MESHES[:3]) if quick else (LOADS, MESHES)
    rows, shapes = [], {}
    for k in loads:
        exact = elastica_tip_load(k)
        exact_tip = LENGTH * np.array([1 - exact.tip_shortening, -exact.tip_deflection, 0.0])
        for transverse in TRANSVERSE:
            for n in meshes:
                start = time.perf_counter()
                beam, result, tip = solve_cantilever(k, n, transverse)
                seconds = time.perf_counter() - start
                rows.append({"k": k, "transverse": transverse, "elements": n,
                             "dofs": beam.n_dofs,
                             "tip_error": float(np.linalg.norm(tip - exact_tip) / LENGTH),
                             "newton_iterations": result.total_iterations,
                             "seconds": seconds})
        shapes[k] = (beam, result.e, exact)
    if output_dir is not None:
        output_dir = Path(output_dir)
        for k, (beam, e, _) in shapes.items():
            write_vtu(beam, e, output_dir / f"cantilever_k{k:g}.vtu")
        plot(shapes, output_dir / "cantilever.png")
    return rows


def plot(shapes, path):
    """Deformed centrelines of the finest meshes (every 4th node) against the elastica."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(6, 5))
    node_points = np.zeros((3, 1))  # xi = 0 on the centreline: the element start nodes
    for k, (beam, e, exact) in shapes.items():
        r = beam.positions(e, node_points)[:, ::4, 0]
        axes.plot(r[0], r[1], "o", ms=4, label=f"ANCF 3243, {beam.mesh.t.shape[1]} elements, k = {k:g}")
        axes.plot(exact.x * LENGTH, exact.y * LENGTH, "k-", lw=1)
    axes.plot([], [], "k-", lw=1, label="elastica")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_aspect("equal")
    axes.legend(loc="upper right")
    figure.savefig(path, dpi=150)
    plt.close(figure)


def print_table(rows):
    print(f"{'k':>5} {'transverse':>10} {'elements':>8} {'dofs':>6} {'tip error/L':>12} "
          f"{'newton':>7} {'seconds':>8}")
    for row in rows:
        print(f"{row['k']:5g} {row['transverse']:>10} {row['elements']:8d} {row['dofs']:6d} "
              f"{row['tip_error']:12.3e} {row['newton_iterations']:7d} {row['seconds']:8.3f}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote cantilever.png and cantilever_k*.vtu")
