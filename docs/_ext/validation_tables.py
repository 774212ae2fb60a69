"""Sphinx extension: the validation page's tables, generated from the CSVs of a recorded report run.

``docs/validation/`` holds the CSVs that ``python -m ancf_fem.studies.report`` wrote in one
run and its ``provenance.json`` (commit, versions, machine, threads, workers), with the
command and the date added (the plate tables' CSVs, ``plate_strip.csv`` and
``plate_frequencies.csv``, are from a run of those two sections alone, whose record is
``plates_provenance.json``; the shell table's ``shells.csv`` likewise, with
``shells_provenance.json``). At every build this
extension reads them and writes ``docs/_generated/validation_tables.rst`` (not committed),
which ``validation.rst`` includes: the numbers on the page are the run's, never typed.
"""

import csv
import json
import math
from pathlib import Path

from ancf_fem.studies.provenance import describe

HERE = Path(__file__).resolve().parent.parent
DATA = HERE / "validation"
OUT = HERE / "_generated" / "validation_tables.rst"


def rows(name):
    with open(DATA / name, newline="") as file:
        return list(csv.DictReader(file))


def number(text, digits=3):
    """A CSV value as printed: blank for a missing value, ``digits`` significant digits."""
    if text in ("", "nan", "None"):
        return ""
    value = float(text)
    return "" if math.isnan(value) else f"{value:.{digits}g}"


def short(element):
    """``ElementCableANCF2222`` as ``cable 2222``, ``ElementBeamANCF3243`` as ``beam 3243``."""
    for prefix, word in (("ElementCableANCF", "cable"), ("ElementBeamANCF", "beam")):
        if element.startswith(prefix):
            return f"{word} {element[len(prefix):]}"
    return element


def table(header, body):
    """An RST list-table."""
    lines = [".. list-table::", "   :header-rows: 1", ""]
    for row in [header] + body:
        lines.append("   * - " + str(row[0]))
        lines.extend(f"     - {cell}" for cell in row[1:])
    return "\n".join(lines) + "\n"


def cantilever():
    """Tip error against the reference, by element (columns) and number of elements (rows)."""
    series = {}
    for row in rows("cantilever.csv"):
        name = short(row["element"]) if row["code"] == "ancf_fem" else \
            f"{row['code']} {row['element']}"
        if row["variant"] != "default":
            name += f" ({row['variant']})"
        series.setdefault(name, {})[int(row["n_elements"])] = row
    names = list(series)
    sizes = sorted({n for values in series.values() for n in values})
    body = [[n] + [number(series[name][n]["error"]) if n in series[name] else "" for name in names]
            for n in sizes]
    converges = {name: next(iter(series[name].values()))["converges_to"] for name in names}
    notes = "".join(f"- {name}: against the {target}\n" for name, target in converges.items())
    return table(["elements"] + names, body) + "\n" + notes


def roll_up():
    body = [[r["element"], r["lambda"], number(r["tip_error"]), r["newton_iterations"],
             number(r["seconds"], 2)] for r in rows("roll_up.csv")]
    return table(["element", "lambda", "tip error / L", "Newton iterations", "seconds"], body)


def solids():
    body = [[r["case"], r["model"], r["mesh"], r["n_dofs"], number(r["error_vs_reference"]),
             number(r["error_vs_timoshenko"]), number(r["seconds"], 2)] for r in rows("solids.csv")]
    return table(["case", "model", "mesh", "coordinates", "vs the finest Hex2", "vs Timoshenko",
                  "seconds"], body)


def plate_strip():
    """The strip's tip by problem, model (the 3443's thickness strain, or the element) and mesh,
    from a run of its own (below)."""
    body = [[r["model"], r["mesh"], r["n_dofs"], number(r["u"], 5), number(r["w"], 5),
             number(r["error"]), number(r["order"]), number(r["error_to_limit"]),
             number(r["order_to_limit"]), r["load_steps"], number(r["seconds"], 2)]
            for r in rows("plate_strip.csv")]
    return provenance(PLATES_PROVENANCE) + "\n" + table(
        ["problem, model", "mesh", "coordinates", "u", "w", "error vs reference",
         "order", "error vs limit", "order", "load steps", "seconds"], body)


def plate_frequencies():
    """The square plate's (1, 1) frequency and the other families' errors, by case and mesh."""
    body = [[r["model"], r["mesh"], r["n_dofs"], number(r["omega"], 6), number(r["error"]),
             number(r["order"]), number(r["error_kirchhoff"]), number(r["error_mindlin"]),
             number(r["error_1_2"]), number(r["error_2_2"]), number(r["error_1_3"]),
             number(r["seconds"], 2)] for r in rows("plate_frequencies.csv")]
    return f"From the run recorded in ``{PLATES_PROVENANCE}`` (its note on this table).\n\n" + table(
        ["a/h, law", "mesh", "coordinates", "omega (1, 1) [rad/s]", "vs limit", "order",
         "vs Kirchhoff", "vs Mindlin", "(1, 2) vs limit", "(2, 2) vs limit", "(1, 3) vs limit",
         "seconds"], body)


def shells():
    """The shells' deflections by scene, element and mesh, from a run of their own (below)."""
    body = [[r["model"], r["mesh"], r["n_dofs"], number(r["deflection"], 5), number(r["error"]),
             number(r["order"]), number(r["error_to_limit"]), number(r["order_to_limit"]),
             number(r["seconds"], 2)] for r in rows("shells.csv")]
    return provenance(SHELLS_PROVENANCE) + "\n" + table(
        ["scene, element", "mesh", "coordinates", "deflection", "error vs reference", "order",
         "error vs limit", "order", "seconds"], body)


def modal():
    body = [[r["model"], r["mesh"], r["n_dofs"], number(r["f1_over_euler_bernoulli"], 5),
             number(r["error"]), r["reference"]] for r in rows("modal.csv")]
    return table(["model", "mesh", "coordinates", "f1 / f1 Euler-Bernoulli",
                  "f1 error vs the reference", "reference"], body)


SECTIONS = (
    ("Cantilever under a tip load (k = 3)",
     "The distance of the tip to the extensible elastica, / L, for the static cantilever of "
     ":doc:`benchmarks` sec. 1: the error of the cables, which converge to it, and error plus "
     "model difference of the shear-deformable beams, which converge to their own model (each "
     "element's limit below the table).", cantilever),
    ("Roll-up under an end moment",
     "The tip error / L of the roll-up (:doc:`benchmarks` sec. 2) at 32 elements against the "
     "circular arc of the inextensible rod.", roll_up),
    ("ANCF beams against Lagrange solids",
     "The end deflection of a cantilever under an end-face shear traction, relative to the "
     "finest Hex2 solid of its case and to Timoshenko's small-load formula "
     "(``ancf_fem.studies.cantilever_solids``).", solids),
    ("Free-beam frequencies",
     "The first bending frequency of a free-free beam, L/h = 20, against Euler-Bernoulli "
     "(:doc:`benchmarks` sec. 3) and the finest Hex2 solid.", modal),
    ("Plate strip under an end shear and an end moment",
     "The tip displacement (u, w) of the cantilever strip of Sze, Liu and Lo (:doc:`benchmarks` "
     "sec. 6, ``ancf_fem.studies.plate_strip``) under the end shear k = 4 and rolled up by the "
     "end moment 2 pi EI / L: 3443 plate elements with the thickness strain at the nodes (the "
     "default) and on the Gauss points, thin plate 3433 and shell 3423 elements: the tip's "
     "distance / L to the inextensible "
     "elastica and to the closed circle, and to the strip's own Richardson limit of its three "
     "finest meshes, whose distance to the reference is the model's.", plate_strip),
    ("Square plate frequencies",
     "The lowest frequency of the simply supported square plate of 3443's (nu = 0.3, "
     "``ancf_fem.studies.plate_frequencies``), plain St. Venant-Kirchhoff (``svk``: Poisson "
     "thickness locking) and the default split law (``ecm``), relative to the plate the element "
     "converges to (Mindlin's closed form with kappa^2 = 1, bending stiffness D, or D* for "
     "``svk``), to Kirchhoff and to Mindlin with kappa^2 = pi^2 / 12; the next three mode "
     "families against their limits.", plate_frequencies),
    ("Shells: Scordelis-Lo roof, pinched cylinder, pinched hemisphere",
     "The linear deflection of the Scordelis-Lo roof's free-edge midpoint (quarter model), of "
     "the pinched cylinder under its load (octant) and of the pinched hemisphere with an "
     "18-degree hole under its load (quadrant) of thin plate 3433, plate 3443 and shell 3423 "
     "elements on "
     "n x n meshes (``ancf_fem.studies.cylinder_shells``, "
     "``ancf_fem.studies.hemisphere_shell``): deflection / reference - 1 against MacNeal and "
     "Harder's 0.3024, the thin-shell 1.8248e-5 and MacNeal and Harder's rounded 0.094, and "
     "against the element's own Richardson limit of its three finest meshes, blank where "
     "those three do not converge as C h^p.", shells),
)


#: The plate tables come from a run of their sections only, recorded beside the main run.
PLATES_PROVENANCE = "plates_provenance.json"
#: The shell table comes from a run of its section only, recorded beside the main run.
SHELLS_PROVENANCE = "shells_provenance.json"


def provenance(name="provenance.json"):
    """A recorded run's provenance (its ``name`` in docs/validation/) as a sentence and a list."""
    record = json.loads((DATA / name).read_text())
    return "\n".join([f"Recorded with ``{record['command']}`` on {record['date']}:", "",
                      *describe(record), ""])


def write_tables(app=None):
    """Write the tables file (the builder-inited hook; also callable alone)."""
    parts = [provenance()]
    for title, sentence, build in SECTIONS:
        parts += [title, "~" * len(title), "", sentence, "", build()]
    OUT.parent.mkdir(exist_ok=True)
    OUT.write_text("\n".join(parts) + "\n")


def setup(app):
    app.connect("builder-inited", write_tables)
    return {"parallel_read_safe": True}
