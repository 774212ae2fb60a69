"""The report's shell section: the rows of its hook on the shell benchmarks of the 3433, 3443, 3423.

One hook function (the contract is in :mod:`ancf_fem.studies.report`'s module
docstring), :func:`shell_rows`, with the report.md columns of its table
(:data:`SHELL_ROWS_COLUMNS`): the Scordelis-Lo roof and the pinched cylinder
(:mod:`~ancf_fem.studies.cylinder_shells`) and the pinched hemisphere
(:mod:`~ancf_fem.studies.hemisphere_shell`), each with every element
(:data:`~ancf_fem.studies.surface_bodies.ELEMENTS`) on n x n meshes, against
MacNeal and Harder's 0.3024, the thin-shell 1.8248e-5 and MacNeal and Harder's
rounded 0.094.

``quick`` runs the meshes 2, 4 and 8 (:data:`QUICK_MESHES`) without the
extrapolated limits, as ``benchmarks/bench_shells.py --quick``; otherwise
:data:`FULL_MESHES` (to 32 x 32). A row is one solve, timed once (its
``seconds``: the build and the linear solve).
"""

from __future__ import annotations

from . import cylinder_shells as shells
from . import hemisphere_shell as hemisphere
from .surface_bodies import ELEMENTS

__all__ = ["SHELL_ROWS_COLUMNS", "shell_rows"]

#: The scenes: (name, the solve of one mesh).
SCENES = (("Scordelis-Lo roof", shells.solve_roof),
          ("pinched cylinder", shells.solve_pinched),
          ("pinched hemisphere", hemisphere.solve_hemisphere))
QUICK_MESHES = (2, 4, 8)
FULL_MESHES = (2, 4, 8, 16, 32)
#: The table's columns in report.md (the CSV has every key of the rows).
SHELL_ROWS_COLUMNS = ("model", "reference", "mesh", "n_dofs", "deflection", "error", "order",
                      "error_to_limit", "order_to_limit", "seconds")


def shell_rows(quick: bool = True) -> list[dict]:
    """One row per scene, element and mesh of the shell series.

    ``model`` names the scene and the element, ``reference`` is the deflection
    that ``error`` (deflection / reference - 1, with its observed ``order``)
    is measured against; ``error_to_limit`` and ``order_to_limit`` are against
    the Richardson limit of the series' three finest meshes (the element's
    own converged deflection; None with ``quick``, whose coarse meshes are
    not yet asymptotic, and where the three finest do not fit one).
    ``mesh`` is ``"n x n"``; the other keys are those of
    :func:`~ancf_fem.studies.cylinder_shells.series`' rows.
    """
    meshes = QUICK_MESHES if quick else FULL_MESHES
    rows = []
    for scene, solve in SCENES:
        for element in ELEMENTS:
            own, _ = shells.series(solve, meshes, element, extrapolate=not quick)
            for row in own:
                rows.append({"model": f"{scene}, {element}", "reference": row["reference"],
                             "mesh": f"{row['mesh'][0]} x {row['mesh'][1]}",
                             "n_dofs": row["n_dofs"], "deflection": row["deflection"],
                             "error": row["error"], "order": row["order"],
                             "error_to_limit": row.get("error_to_limit"),
                             "order_to_limit": row.get("order_to_limit"),
                             "seconds": row["seconds"], "element": element})
    return rows
