"""The report's plate sections: the rows of its hooks on the plate benchmarks (3443, 3433, 3423).

Two hook functions (the contract is in :mod:`ancf_fem.studies.report`'s
module docstring), each with the report.md columns of its table:

* :func:`strip_rows` (:data:`STRIP_ROWS_COLUMNS`): the cantilever strip of
  Sze, Liu and Lo (:mod:`~ancf_fem.studies.plate_strip`) under the end shear
  (k = 4, against the inextensible elastica) and rolled up by the end moment
  2 pi EI / L (against the closed circle), each of 3443's with the thickness
  strain at the nodes and on the Gauss points
  (:data:`~ancf_fem.studies.plate_strip.THICKNESS_STRAINS`), of the thin
  plate 3433's and of the shell 3423's (:data:`STRIP_MODELS`);
* :func:`frequency_rows` (:data:`FREQUENCY_ROWS_COLUMNS`): the simply
  supported square plate's lowest frequencies
  (:mod:`~ancf_fem.studies.plate_frequencies`) at a/h = 100 and 10 with both
  laws (:data:`~ancf_fem.studies.plate_frequencies.FREQUENCY_CASES`), against
  the plate the element converges to (the continuum limit), Kirchhoff and
  Mindlin.

``quick`` runs the short series (the end shear on 4, 8, 16 elements, the
roll-up on 4 and 8, the plate on 4 x 4 and 8 x 8:
:data:`~ancf_fem.studies.plate_strip.QUICK_MESHES`,
:data:`~ancf_fem.studies.plate_frequencies.QUICK_MESHES`), otherwise the series of
``benchmarks/bench_plates.py`` (the strip to 512 elements, the plate to
32 x 32). A row is one solve, timed once (its ``seconds``: the build with
the reduction and the solve; no ``repeats``: the report's medians are not
taken here).
"""

from __future__ import annotations

from . import plate_frequencies as plates
from . import plate_strip as strips

__all__ = ["FREQUENCY_ROWS_COLUMNS", "STRIP_MODELS", "STRIP_ROWS_COLUMNS", "frequency_rows",
           "strip_rows"]

#: The references of the strip's problems (the keys of ``plate_strip.STRIP_SERIES``).
STRIP_REFERENCES = {"shear": "inextensible elastica", "roll-up": "closed circle"}
#: The strip table's columns in report.md (the CSV has every key of the rows).
STRIP_ROWS_COLUMNS = ("model", "mesh", "n_dofs", "u", "w", "error", "order", "error_to_limit",
                      "order_to_limit", "load_steps", "seconds")
#: The strip's models: (label, options of the series); the 3443 with each thickness strain, then
#: the thin plate 3433 and the shell 3423, which have no choice of it.
STRIP_MODELS = (*((rule, {"thickness_strain": rule}) for rule in strips.THICKNESS_STRAINS),
                ("3433", {"element": "3433"}), ("3423", {"element": "3423"}))
#: The families of :data:`~ancf_fem.studies.plate_frequencies.FAMILIES` after the first, whose
#: errors against the limit have columns of their own (``error_1_2``, ...).
OTHER_FAMILIES = plates.FAMILIES[1:]
#: The frequency table's columns in report.md (the CSV has every key of the rows).
FREQUENCY_ROWS_COLUMNS = ("model", "mesh", "n_dofs", "omega", "error", "order",
                          "error_kirchhoff", "error_mindlin",
                          *(f"error_{m}_{n}" for m, n in OTHER_FAMILIES), "seconds")


def strip_rows(quick: bool = True) -> list[dict]:
    """One row per problem, model (:data:`STRIP_MODELS`) and mesh of the strip series.

    ``model`` names the problem and the thickness strain of the 3443 or the
    element (3433, 3423), ``element`` the element, ``reference`` what ``error``
    (|(u, w) - reference| / L, with its observed ``order``) is measured
    against; ``error_to_limit`` and ``order_to_limit`` are against the
    Richardson limit of the series' three finest meshes (the strip's own
    limit, whose distance to the reference is the model's; None with
    ``quick``, whose coarse meshes are not yet asymptotic). ``mesh`` is
    ``"n x 1"``; the other keys are those of
    :func:`~ancf_fem.studies.plate_strip.tip_shear_series`' rows, with
    ``seconds`` their build and solve (``elasticity`` and
    ``thickness_strain`` None for the 3433).
    """
    rows = []
    for part, series in strips.STRIP_SERIES.items():
        for label, options in STRIP_MODELS:
            meshes = strips.series_meshes(part, options.get("element", "3443"), quick)
            own, _ = series(meshes, **options)
            for row in own:
                if quick:  # a limit extrapolated from coarse, locked meshes would be no reference
                    row["error_to_limit"] = row["order_to_limit"] = None
                rows.append({"model": f"{row['problem']}, {label}",
                             "reference": STRIP_REFERENCES[part],
                             "mesh": f"{row['mesh'][0]} x {row['mesh'][1]}",
                             "n_dofs": row["n_dofs"], "n_free": row["n_free"],
                             "u": row["u"], "w": row["w"],
                             "error": row["error"], "order": row["order"],
                             "error_to_limit": row.get("error_to_limit"),
                             "order_to_limit": row.get("order_to_limit"),
                             "load_steps": row["load_steps"],
                             "rejected_steps": row["rejected_steps"],
                             "newton_iterations": row["newton_iterations"],
                             "seconds": row["t_build_s"] + row["t_solve_s"],
                             "element": row["element"], "elasticity": row["elasticity"],
                             "thickness_strain": row["thickness_strain"]})
    return rows


def frequency_rows(quick: bool = True) -> list[dict]:
    """One row per case (a/h, law) and mesh of the square plate's frequency series.

    The headline is the (1, 1) mode: ``omega`` [rad/s], its ``error`` against
    the continuum limit (:func:`~ancf_fem.studies.plate_frequencies.continuum_limit_frequencies`,
    the ``reference``) with its observed ``order``, and against Kirchhoff
    (``error_kirchhoff``) and Mindlin with kappa^2 = pi^2 / 12
    (``error_mindlin``); the other families' omega, error against the limit
    and order are ``omega_m_n``, ``error_m_n``, ``order_m_n``. ``seconds`` is
    the build (with the reduction) and the modal analysis of the mesh, which
    gives every family at once.
    """
    meshes = plates.QUICK_MESHES if quick else plates.PLATE_MESHES
    rows = []
    for slenderness, law in plates.FREQUENCY_CASES:
        series = plates.frequency_series(slenderness, meshes, elasticity=law)
        for n in meshes:
            family = {tuple(row["family"]): row for row in series if row["mesh"][0] == n}
            first = family[plates.FAMILIES[0]]
            row = {"model": f"a/h = {slenderness:g}, {law}",
                   "reference": "continuum limit", "mesh": f"{n} x {n}",
                   "n_dofs": first["n_dofs"], "n_free": first["n_free"],
                   "omega": first["omega"], "error": first["error_limit"],
                   "order": first["order"], "error_kirchhoff": first["error_kirchhoff"],
                   "error_mindlin": first["error_mindlin"]}
            for m, k in OTHER_FAMILIES:
                other = family[m, k]
                row.update({f"omega_{m}_{k}": other["omega"],
                            f"error_{m}_{k}": other["error_limit"],
                            f"order_{m}_{k}": other["order"]})
            row.update({"seconds": first["t_build_s"] + first["t_modal_s"],
                        "method": first["method"], "slenderness": slenderness, "nu": first["nu"],
                        "elasticity": law, "thickness_strain": first["thickness_strain"]})
            rows.append(row)
    return rows
