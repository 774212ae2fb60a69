"""Roll-up of a cantilever under an end moment: the planar cable, the 3D cable and the 3243.

docs/benchmarks.rst sec. 2: a cantilever of length L = 1 (L/h = 200) clamped at
x = 0 under the tip moment M = lambda 2 pi E I / L rolls up into a circular
arc of angle 2 pi lambda, closed at lambda = 1. The model, the solves from the
straight state, the errors against the exact arc and what they measured are
:mod:`ancf_fem.studies.scenes.roll_up`.

Run ``python demos/roll_up.py`` to print the table and save ``roll_up.png``
(the shape sequence per element and the tip error against lambda).
"""

from pathlib import Path

from ancf_fem.studies.scenes.roll_up import plot, solve_series


def main(quick=False, output_dir=None):
    """:func:`~ancf_fem.studies.scenes.roll_up.solve_series` (its dict); with ``output_dir`` the
    plot ``roll_up.png`` is written there."""
    out = solve_series(quick)
    if output_dir is not None:
        plot(out["shapes"], out["rows"], Path(output_dir) / "roll_up.png")
    return out


def print_table(out):
    print(f"{out['n_elements']} elements, L/h = 200; the 3243's model difference to the "
          f"inextensible circle ~ 12 (h/L)^2 = {out['model_difference_3243']:.1e} L")
    print(f"{'element':>22} {'lambda':>6} {'tip error/L':>12} {'shape error/L':>13} "
          f"{'newton':>7} {'seconds':>8}")
    for row in out["rows"]:
        print(f"{row['element']:>22} {row['lambda']:6g} {row['tip_error']:12.3e} "
              f"{row['shape_error']:13.3e} {row['newton_iterations']:7d} {row['seconds']:8.2f}")


if __name__ == "__main__":
    print_table(main(output_dir="."))
    print("wrote roll_up.png")
