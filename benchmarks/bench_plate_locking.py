"""Locking of the 3443: the nodal thickness strain and the reduced rules that were not adopted.

Parts (``--part``, default all):

* ``ring``: the quarter ring at R / h = 100 (:mod:`ancf_fem.studies.plate_locking`) on
  1 x 2 to 1 x 32 meshes, against the thin ring, for the thickness strain on the nodes (the
  default) and on the Gauss points, and for two alternatives measured and not adopted: the
  membrane strains or the transverse shears on a 2 x 2 in-plane Gauss rule
  (:class:`ReducedRulePlate`, with the nodal thickness strain);
* ``spectrum``: the tangent at e0 of a free 2 x 2 plate (flat and cylindrical, nu = 0.3):
  the number of zero eigenvalues (six are the rigid motions) and the smallest, for each
  variant; the 2 x 2 shear rule opens zero-energy modes, which is why it is not offered.

Prints one JSON object per row.

    python benchmarks/bench_plate_locking.py [--part ring|spectrum ...]
"""

import argparse
import json

import numpy as np
from skfem import MeshQuad

from ancf_fem.forms import LinearElasticLaw
from ancf_fem.model.bodies.plate_brick import Plate, gauss_rule, product_rule
from ancf_fem.model.geometry import flat_coordinates
from ancf_fem.model.material import Material
from ancf_fem.model.surfaces import cylinder
from ancf_fem.studies.plate_locking import quarter_ring_series

PARTS = ("ring", "spectrum")
#: Voigt rows (11, 22, 33, 23, 13, 12) of the strain groups a variant integrates with fewer points.
GROUPS = {"membrane": [0, 1, 5], "transverse shear": [3, 4]}


class ReducedRulePlate(Plate):
    """The split-law plate with one strain group on an n x n in-plane Gauss rule (not adopted).

    ``reduced`` = (group, n), group a key of :data:`GROUPS`. The transverse
    shears are decoupled in the full part and move to the coarse rule through
    the thickness. The membrane strains are those of the mid-surface: their
    full-rule energy at x3 = 0 (weight h) is taken out and put back on the
    coarse rule, so that the bending part keeps the full rule.
    """

    def __init__(self, *args, reduced, **options):
        self.reduced = reduced
        super().__init__(*args, **options)

    def _elastic_terms(self, n_points, n_thickness):
        terms = super()._elastic_terms(n_points, n_thickness)
        group, n = self.reduced
        (full, rule), others = terms[0], terms[1:]
        coarse = gauss_rule(n)
        if group == "transverse shear":
            kept, shear = full.split(GROUPS[group])
            across = gauss_rule(n_thickness, -self.thickness / 2, self.thickness / 2)
            return [(kept, rule), *others, (shear, product_rule(coarse, coarse, across))]
        membrane = np.zeros_like(full.voigt)
        rows = np.ix_(GROUPS[group], GROUPS[group])
        membrane[rows] = full.voigt[rows]
        mid = (np.zeros(1), np.array([self.thickness]))
        line = gauss_rule(n_points)
        return [*terms, (LinearElasticLaw(-membrane, local=True), product_rule(line, line, mid)),
                (LinearElasticLaw(membrane, local=True), product_rule(coarse, coarse, mid))]


#: name: (Plate class, its options)
VARIANTS = {
    "nodes": (Plate, {"thickness_strain": "nodes"}),
    "gauss": (Plate, {"thickness_strain": "gauss"}),
    "nodes, membrane 2 x 2": (ReducedRulePlate, {"reduced": ("membrane", 2)}),
    "nodes, transverse shear 2 x 2": (ReducedRulePlate, {"reduced": ("transverse shear", 2)}),
    "nodes, transverse shear 3 x 3": (ReducedRulePlate, {"reduced": ("transverse shear", 3)}),
}


def spectrum(variant, curved):
    """Zero eigenvalues (below 1e-10 of the largest) and the smallest, of a free 2 x 2 plate."""
    plate_class, options = VARIANTS[variant]
    mesh = MeshQuad.init_tensor(np.linspace(0.0, 0.4, 3), np.linspace(0.0, 0.4, 3))
    plate = plate_class(mesh, cylinder(mesh, 0.5) if curved else flat_coordinates(mesh), 0.05,
                        Material(E=1.0e7, nu=0.3, rho=1.0), **options)
    eigenvalues = np.linalg.eigvalsh(plate.internal_force_and_tangent(plate.e0)[1].toarray())
    scale = eigenvalues.max()
    return {"variant": variant, "reference": "cylinder R = 0.5" if curved else "flat",
            "zero_eigenvalues": int(np.sum(np.abs(eigenvalues) < 1e-10 * scale)),
            "smallest_over_largest": float(eigenvalues.min() / scale),
            "seventh_over_largest": float(np.sort(eigenvalues)[6] / scale)}


def run(part):
    """The JSON rows (dicts) of one part."""
    if part not in PARTS:
        raise ValueError(f"part: expected one of {PARTS}, got {part!r}")
    if part == "ring":
        return [{"part": part, "variant": name, **row}
                for name, (plate_class, options) in VARIANTS.items()
                if name != "nodes, transverse shear 3 x 3"
                for row in quarter_ring_series(plate_class=plate_class, **options)]
    return [{"part": part, **spectrum(name, curved)} for name in VARIANTS
            for curved in (False, True)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", action="append", choices=PARTS,
                        help="a part to run (repeatable; default all)")
    args = parser.parse_args(argv)
    for part in args.part or PARTS:
        for row in run(part):
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
