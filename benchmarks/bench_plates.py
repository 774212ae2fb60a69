"""The plate benchmarks of the 3443 over mesh series (:mod:`ancf_fem.studies.plate_benchmarks`).

Parts (``--part``, default all):

* ``shear``: the cantilever strip of Sze, Liu and Lo (2004), problem 3.1
  (end shear, k = 4), n x 1 meshes, against the elastica;
* ``roll-up``: problem 3.2, the end moment 2 pi EI / L that rolls the strip
  into a full circle;
* ``frequencies``: the simply supported square plate's lowest frequencies
  of four mode families at a/h = 100 and 10 (nu = 0.3), with the plain
  St. Venant-Kirchhoff law (Poisson thickness locking) and the default
  split (``elasticity="ecm"``), n x n meshes, against Kirchhoff, Mindlin and
  the plate the element converges to;
* ``thickness``: every mode of a 4 x 4 plate at a/h = 10 (dense), the lowest
  of each kind (flexural, thickness-shear, in-plane, thickness-stretch)
  against its closed form.

Prints one JSON object per row (each with ``part``), then per strip part
a summary line (the Richardson limit of the three finest meshes and its
distance to the reference). ``--quick`` runs the smallest meshes only (the
strip 4 to 32 elements, the plate 4 and 8).

    python benchmarks/bench_plates.py [--quick] [--part shear|roll-up|frequencies|thickness ...]
"""

import argparse
import json

from ancf_fem.studies import plate_benchmarks as plates

PARTS = ("shear", "roll-up", "frequencies", "thickness")
QUICK_STRIP = (4, 8, 16, 32)
QUICK_PLATE = (4, 8)
#: (a/h, the Plate's elasticity) of the frequency series.
FREQUENCY_CASES = ((100.0, "svk"), (10.0, "svk"), (100.0, "ecm"), (10.0, "ecm"))


def run(part, quick=False):
    """The JSON rows (dicts) of one part."""
    if part not in PARTS:
        raise ValueError(f"part: expected one of {PARTS}, got {part!r}")
    if part in ("shear", "roll-up"):
        series = plates.tip_shear_series if part == "shear" else plates.roll_up_series
        rows, summary = series(QUICK_STRIP) if quick else series()
        return [{"part": part, **row} for row in rows + [summary]]
    if part == "frequencies":
        meshes = QUICK_PLATE if quick else plates.PLATE_MESHES
        return [{"part": part, **row} for slenderness, elasticity in FREQUENCY_CASES
                for row in plates.frequency_series(slenderness, meshes, elasticity=elasticity)]
    return [{"part": part, **row} for row in plates.thickness_modes(4, 10.0)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the smallest meshes only")
    parser.add_argument("--part", action="append", choices=PARTS,
                        help="a part to run (repeatable; default all)")
    args = parser.parse_args(argv)
    for part in args.part or PARTS:
        for row in run(part, args.quick):
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
