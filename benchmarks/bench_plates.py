"""The plate benchmarks of the 3443 over mesh series (:mod:`ancf_fem.studies.plate_strip`,
:mod:`ancf_fem.studies.plate_frequencies`).

Parts (``--part``, default all):

* ``shear``: the cantilever strip of Sze, Liu and Lo (2004), problem 3.1
  (end shear, k = 4), n x 1 meshes, against the elastica;
* ``roll-up``: problem 3.2, the end moment 2 pi EI / L that rolls the strip
  into a full circle;

  both strip parts with the thickness strain at the nodes (the default of
  the split law) and on the Gauss points (``thickness_strain``, whose
  large-rotation locking the series show), rows labelled by it;
* ``frequencies``: the simply supported square plate's lowest frequencies
  of four mode families at a/h = 100 and 10 (nu = 0.3), with the plain
  St. Venant-Kirchhoff law (Poisson thickness locking) and the default
  split (``elasticity="ecm"``), n x n meshes, against Kirchhoff, Mindlin and
  the plate the element converges to;
* ``thickness``: every mode of a 4 x 4 plate at a/h = 10 (dense), the lowest
  of each kind (flexural, thickness-shear, in-plane, thickness-stretch)
  against its closed form.

Prints one JSON object per row (each with ``part``), then per strip series
a summary line (the Richardson limit of the three finest meshes and its
distance to the reference, with the series' ``thickness_strain``).
``--quick`` runs the smallest meshes only (the end shear on 4 to 16
elements, the roll-up on 4 and 8, the plate on 4 and 8: the short series of
the report's plate sections).

    python benchmarks/bench_plates.py [--quick] [--part shear|roll-up|frequencies|thickness ...]
"""

import argparse
import json

from ancf_fem.studies import plate_frequencies as plates
from ancf_fem.studies import plate_strip as strips

PARTS = ("shear", "roll-up", "frequencies", "thickness")


def run(part, quick=False):
    """The JSON rows (dicts) of one part."""
    if part not in PARTS:
        raise ValueError(f"part: expected one of {PARTS}, got {part!r}")
    if part in strips.STRIP_SERIES:
        series = strips.STRIP_SERIES[part]
        out = []
        for rule in strips.THICKNESS_STRAINS:
            rows, summary = (series(strips.QUICK_MESHES[part], thickness_strain=rule) if quick
                             else series(thickness_strain=rule))
            out += [{"part": part, **row} for row in rows]
            out.append({"part": part, **summary, "thickness_strain": rule})
        return out
    if part == "frequencies":
        meshes = plates.QUICK_MESHES if quick else plates.PLATE_MESHES
        return [{"part": part, **row} for slenderness, elasticity in plates.FREQUENCY_CASES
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
