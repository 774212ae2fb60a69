"""The report's plots follow the field's conventions (a decade at least on log axes, signs
kept), and its timed rows carry their repeats and spread."""

import math

from matplotlib.figure import Figure

from ancf_fem.studies.report_parts import (at_least_a_decade, draw_errors, median_and_spread,
                                          plot_errors)


def test_a_log_axis_spans_a_decade_at_least():
    ax = Figure().subplots()
    ax.loglog([2e-3, 3e-3], [1e-4, 1e-2])
    ax.set_xlim(2e-3, 3e-3)
    ax.set_ylim(1e-4, 1e-2)
    at_least_a_decade(ax)
    low, high = ax.get_xlim()
    assert math.isclose(high / low, 10.0, rel_tol=1e-12)  # widened about the middle
    assert math.isclose(low * high, 2e-3 * 3e-3, rel_tol=1e-12)
    assert ax.get_ylim() == (1e-4, 1e-2)  # two decades already: unchanged


def test_signed_errors_keep_their_sign_in_the_markers(tmp_path):
    ax = Figure().subplots()
    line = draw_errors(ax, [10, 20, 40], [1e-2, -2e-3, 5e-4], "model")
    assert list(line.get_ydata()) == [1e-2, 2e-3, 5e-4]  # the axis shows the size
    faces = [marker.get_markerfacecolor() for marker in ax.lines[1:]]
    assert faces[1] == "none" and faces[0] != "none" and faces[2] != "none"
    series = {"above": [(10, 1e-2, 1e-3), (20, 1e-3, 2e-3)],
              "below": [(10, -2e-2, 1e-3), (20, -2e-3, 2e-3)]}
    assert plot_errors([("case", series)], tmp_path / "signed.png", "seconds",
                       signed=True).stat().st_size > 0


def test_a_timed_row_has_its_median_repeats_and_spread():
    assert median_and_spread([3.0, 1.0, 2.0]) == {"seconds": 2.0, "repeats": 3, "spread_s": 2.0}
    single = median_and_spread([1.5])
    assert single["seconds"] == 1.5 and single["repeats"] == 1 and math.isnan(single["spread_s"])
