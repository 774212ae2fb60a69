"""Shell benchmarks of the thin plate 3433, the plate 3443 and the shell 3423 over mesh series.

Parts (``--part``, default all):

* ``roof``: the Scordelis-Lo roof (:mod:`ancf_fem.studies.cylinder_shells`), quarter model on
  n x n meshes, the free edge's midside deflection against MacNeal and Harder's 0.3024;
* ``pinched``: the pinched cylinder, octant model, the radial deflection under the load
  against 1.8248e-5;
* ``hemisphere``: the pinched hemisphere with an 18-degree hole
  (:mod:`ancf_fem.studies.hemisphere_shell`), quadrant model, the radial deflection under a
  load against MacNeal and Harder's 0.094;
* ``strip``: the Sze strip under end shear (:mod:`ancf_fem.studies.plate_strip`, problem 3.1)
  with the 3433 and the 3423 (the 3443's rows are ``bench_plates.py``'s), n x 1 meshes to 64,
  against the elastica;

each against the reference and the element's own Richardson limit, with a summary line per
element (the limit, its order, its distance to the reference).

Prints one JSON object per row (each with ``part``); ``--quick`` runs the meshes up to 8 x 8,
without the extrapolated limits (coarse meshes are not in the asymptotic range).

    python benchmarks/bench_shells.py [--quick] [--part roof|pinched|hemisphere|strip ...]
"""

import argparse
import json

from ancf_fem.studies import cylinder_shells, hemisphere_shell, plate_strip
from ancf_fem.studies.surface_bodies import ELEMENTS

PARTS = ("roof", "pinched", "hemisphere", "strip")
QUICK_MESHES = (2, 4, 8)
STRIP_MESHES = (4, 8, 16, 32, 64)
#: The strip's elements here (the 3443's rows are ``bench_plates.py``'s).
STRIP_ELEMENTS = ("3433", "3423")


def run(part, quick=False):
    """The JSON rows (dicts) of one part."""
    if part not in PARTS:
        raise ValueError(f"part: expected one of {PARTS}, got {part!r}")
    rows = []
    if part == "strip":
        for element in STRIP_ELEMENTS:
            series, summary = plate_strip.tip_shear_series(
                plate_strip.QUICK_MESHES["shear"] if quick else STRIP_MESHES, element=element)
            rows += [{"part": part, **row} for row in series + [summary]]
        return rows
    meshes = QUICK_MESHES if quick else cylinder_shells.MESHES
    solve = {"roof": cylinder_shells.solve_roof, "pinched": cylinder_shells.solve_pinched,
             "hemisphere": hemisphere_shell.solve_hemisphere}[part]
    for element in ELEMENTS:
        series, summary = cylinder_shells.series(solve, meshes, element, extrapolate=not quick)
        rows += [{"part": part, **row} for row in series + [summary]]
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the meshes up to 8 x 8")
    parser.add_argument("--part", action="append", choices=PARTS,
                        help="a part to run (repeatable; default all)")
    args = parser.parse_args(argv)
    for part in args.part or PARTS:
        for row in run(part, args.quick):
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
