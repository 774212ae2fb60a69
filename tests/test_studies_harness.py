"""The study harness (ancf_fem.studies.harness): orders, references, costs, CSV, plots.

Manufactured cases with known error laws check the numbers the harness
computes; the planar cable cantilever of ancf_fem.studies.scenes.cantilever
checks it on a real ANCF case.
"""

import math
import time
from dataclasses import astuple, dataclass, replace
from typing import Callable

import numpy as np
import pytest

from ancf_fem.solvers.static import solve_static
from ancf_fem.studies import (Reference, Row, Sample, Stopwatch, Study, asymptotic_orders,
                              observed_orders, plot, read_csv, run_study, write_csv)
from ancf_fem.studies.scenes import cantilever

EPS = np.finfo(float).eps


@dataclass(frozen=True)
class PowerLaw:
    """a(h) = a0 + C h^p at h = 1 / n: the error against a0 is ||C|| h^p exactly."""

    levels: tuple = (3, 5, 8, 13, 21)  # ratios 1.67, 1.6, 1.63, 1.62: not a constant one
    a0: tuple = (1.0, -2.0)
    c: tuple = (0.3, 0.4)  # ||C|| = 0.5
    p: float = 3.0
    name: str = "power law"
    measure: str = "h = 1 / n"

    def run(self, n):
        h = 1.0 / n
        return Sample(np.array(self.a0) + np.array(self.c) * h**self.p, n_dofs=n + 1, h=h)


@dataclass(frozen=True)
class Tampered(PowerLaw):
    """A power law whose samples pass through ``change`` (for bad-input tests)."""

    change: Callable = staticmethod(lambda sample: sample)

    def run(self, n):
        return self.change(super().run(n))


@dataclass(frozen=True)
class Trapezoid:
    """The composite trapezoidal rule on n panels of int_0^1 exp(x) dx = e - 1."""

    levels: tuple = (4, 8, 16, 32, 64)
    name: str = "trapezoidal rule"
    measure: str = "h = 1 / n"

    def run(self, n):
        f = np.exp(np.linspace(0.0, 1.0, n + 1))
        return Sample((f.sum() - (f[0] + f[-1]) / 2) / n, n_dofs=n + 1, h=1.0 / n)


def trapezoid_error(h):
    """Its exact error: the rule sums a geometric series to (e - 1) (h/2) coth(h/2)."""
    return (math.e - 1) * ((h / 2) / math.tanh(h / 2) - 1)


@dataclass(frozen=True)
class Sleeper:
    """Sleeps 1 ms in assembly, 2 ms in a linear solve and 1 ms elsewhere (a Stopwatch)."""

    levels: tuple = (1.0, 0.5)
    report: bool = True  # report the phases in the Sample
    name: str = "sleeper"
    measure: str = "h"

    def run(self, h):
        watch = Stopwatch()
        watch.wrap("assembly", time.sleep)(1e-3)
        watch.wrap("linear_solve", time.sleep)(2e-3)
        time.sleep(1e-3)
        return Sample(h**2, n_dofs=1, h=h, iterations=1,
                      seconds=watch.seconds() if self.report else {})


@dataclass(frozen=True)
class CableCantilever:
    """The k = 3 planar cable cantilever (L/h = 100) of scenes.cantilever: tip / L."""

    levels: tuple = (2, 4, 8, 16)
    name: str = "planar cable cantilever k = 3"
    measure: str = "h = L / n_elements"

    def run(self, n):
        body, free, load = cantilever.build("ElementCableANCF2222", n)
        result = solve_static(body.internal_force_and_tangent, body.e0, free, load)
        length = cantilever.LENGTH
        return Sample(body.position(result.e, length) / length, body.n_dofs, length / n,
                      result.total_iterations, result.seconds)


def same(a, b):
    """Rows equal field by field, NaN equal to NaN."""
    return all(x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y))
               for x, y in zip(astuple(a), astuple(b), strict=True))


def test_power_law_orders_to_round_off():
    # e_k = 0.5 h_k^3 with unequal ratios h_{k-1} / h_k: the orders are 3 up to the rounding of
    # a0 + C h^p, eps |a0| / e_min = 2.2e-16 * 2.2 / (0.5 / 21^3) = 9e-12 relative in the error.
    case = PowerLaw()
    study = run_study(case, np.array(case.a0), repeats=0, progress=False)
    h = 1.0 / np.array(case.levels)
    np.testing.assert_allclose(study.column("error"), 0.5 * h**3, rtol=1e-11)
    assert math.isnan(study.rows[0].order)
    np.testing.assert_allclose(study.column("order")[1:], 3.0, rtol=0, atol=1e-10)
    assert study.reference == "exact" and math.isnan(study.reference_order)
    assert study.column("n_dofs").tolist() == [n + 1 for n in case.levels]
    assert study.measure == "h = 1 / n" and study.name == "power law"
    # accuracy only: no timings, no iterations reported
    assert np.all(np.isnan(study.column("t_total_s")))
    assert all(row.iterations is None for row in study.rows)
    assert all(row.peak_memory_bytes >= 0 for row in study.rows)


def test_trapezoidal_rule_orders_match_its_exact_error_law():
    # The harness's orders equal those of the rule's closed-form error to the rounding of the
    # sum (about eps sqrt(n) e / e_min = 1e-11 relative at n = 64), and approach 2 as
    # 2 - 0.018 h^2 (the next term of (x coth x - 1), x = h / 2: 1e-3 at h = 1/4).
    case = Trapezoid()
    study = run_study(case, math.e - 1, repeats=0, progress=False)
    h = study.column("h")
    exact = observed_orders([trapezoid_error(x) for x in h], h)
    np.testing.assert_allclose(study.column("error"), [trapezoid_error(x) for x in h], rtol=1e-9)
    np.testing.assert_allclose(study.column("order")[1:], exact[1:], rtol=0, atol=1e-8)
    np.testing.assert_allclose(study.column("order")[1:], 2.0, rtol=0, atol=2e-3)


def test_asymptotic_orders_need_three_levels_on_one_power_law_above_the_floor():
    h = 2.0 ** -np.arange(6)
    clean = 0.5 * h**2
    np.testing.assert_allclose(asymptotic_orders(clean, h)[1:], 2.0, rtol=1e-12)
    assert math.isnan(asymptotic_orders(clean, h)[0])
    assert np.isnan(asymptotic_orders(clean[:2], h[:2])).all()  # two levels: unchecked
    # a model difference reached: e = h^2 + 1e-3 flattens, and its orders drift below 2
    drifting = h**2 + 1e-3
    kept = asymptotic_orders(drifting, h)
    assert np.all(np.isnan(kept[-2:])) and 1.7 < kept[1] <= 2.0
    # round-off: errors below the floor give no order
    floored = np.maximum(clean, 1e-15) * (1 + 0.3 * np.array([0, 0, 0, 1, -1, 1]))
    assert np.isnan(asymptotic_orders(floored, h, floor=1e-13)[-1])


def test_timed_rows_report_their_repeats_and_spread():
    case = PowerLaw()
    three = run_study(case, np.array(case.a0), repeats=3, progress=False)
    assert all(row.repeats == 3 and 0 <= row.t_spread_s < math.inf for row in three.rows)
    one = run_study(case, np.array(case.a0), repeats=1, progress=False)
    assert all(row.repeats == 1 and math.isnan(row.t_spread_s) for row in one.rows)


def test_a_tolerance_series_reports_no_order():
    case = replace(PowerLaw(), measure="rtol")
    study = run_study(case, np.array(case.a0), repeats=0, progress=False)
    assert all(math.isnan(row.order) for row in study.rows)


def test_observed_orders_of_zero_errors_are_nan():
    orders = observed_orders([1.0, 0.25, 0.0, 0.0], [1.0, 0.5, 0.25, 0.125])
    np.testing.assert_array_equal(orders, [np.nan, 2.0, np.nan, np.nan])


def test_richardson_recovers_the_limit_of_a_power_law_and_is_labelled():
    # a(h) = a0 + C h^2.5 at unequal ratios: the fit is exact up to round-off.
    a0, c, p = np.array([1.0, -2.0]), np.array([0.3, 0.4]), 2.5
    h = (1 / 3, 1 / 5, 1 / 8)
    reference = Reference.richardson([a0 + c * x**p for x in h], h)
    assert reference.label == "richardson" and reference.h == h
    assert reference.order == pytest.approx(p, abs=1e-9)
    np.testing.assert_allclose(reference.value, a0, rtol=0, atol=1e-13)
    # Constant ratio 2 and a scalar: p = log2 of the ratio of the differences.
    scalar = Reference.richardson([3.0 + 0.5**k for k in (1, 2, 3)], (0.5, 0.25, 0.125))
    assert scalar.order == pytest.approx(1.0, abs=1e-12)
    assert float(scalar.value) == pytest.approx(3.0, abs=1e-14)


def test_richardson_with_a_further_term_is_accurate_to_that_term():
    # a(h) = a0 + C h^2 + D h^3 at h = 4 h3, 2 h3, h3: the three-level fit leaves an error of
    # order D h3^3 (measured 1.33, 1.52, 1.64 D h3^3, rising towards about 1.75; Richardson with
    # the known order 2 leaves 4/3 D h3^3), and the fitted order is 2 + O(h3) (2.8 to 3.2 h3).
    a0, c, d = 1.0, 1.0, 1.0
    for h3 in (1 / 16, 1 / 32, 1 / 64):
        h = (4 * h3, 2 * h3, h3)
        reference = Reference.richardson([a0 + c * x**2 + d * x**3 for x in h], h)
        assert abs(float(reference.value) - a0) <= 2 * d * h3**3
        assert 0 < reference.order - 2 <= 3.5 * h3


def test_run_study_with_a_richardson_reference():
    # With the exact limit extrapolated, the errors are those against the exact a0.
    case = replace(PowerLaw(), levels=(2, 4, 8, 16))
    study = run_study(case, repeats=0, progress=False)
    exact = run_study(case, np.array(case.a0), repeats=0, progress=False)
    assert study.reference == "richardson" and study.reference_order == pytest.approx(3.0)
    np.testing.assert_allclose(study.column("error"), exact.column("error"), rtol=1e-9)


def test_time_split_sums_to_the_total_and_is_non_negative():
    study = run_study(Sleeper(), 0.0, repeats=3, progress=False)
    for row in study.rows:
        parts = (row.t_assembly_s, row.t_linear_solve_s, row.t_rest_s)
        assert all(part >= 0 for part in parts)
        assert sum(parts) == pytest.approx(row.t_total_s, rel=0, abs=1e-12)
        # lower bounds from the sleeps (sleep never returns early); no upper limits
        assert row.t_assembly_s >= 1e-3 and row.t_linear_solve_s >= 2e-3 and row.t_rest_s >= 1e-3
        assert row.iterations == 1
    silent = run_study(Sleeper(report=False), 0.0, repeats=1, progress=False)
    for row in silent.rows:  # phases not reported: unknown, not zero
        assert np.isnan([row.t_assembly_s, row.t_linear_solve_s, row.t_rest_s]).all()
        assert row.t_total_s >= 4e-3


def test_parallel_and_serial_accuracy_sweeps_agree():
    serial = run_study(Trapezoid(), math.e - 1, repeats=0, progress=False)
    parallel = run_study(Trapezoid(), math.e - 1, repeats=0, parallel=2, progress=False)
    np.testing.assert_array_equal(parallel.column("error"), serial.column("error"))
    np.testing.assert_array_equal(parallel.column("n_dofs"), serial.column("n_dofs"))
    assert [row.level for row in parallel.rows] == list(Trapezoid().levels)


def test_csv_round_trips(tmp_path):
    study = run_study(Sleeper(), 0.0, repeats=1, progress=False)
    path = write_csv(study, tmp_path / "study.csv")
    back = read_csv(path)
    assert (back.name, back.measure, back.reference) == (study.name, study.measure,
                                                         study.reference)
    assert math.isnan(back.reference_order)
    assert all(same(a, b) for a, b in zip(back.rows, study.rows, strict=True))
    # Levels that are literals other than numbers, a Richardson order, missing iterations.
    rows = (Row((4, 0.01), 10, 0.25, 1e-3, math.nan, None, 0, *(math.nan,) * 4),
            Row("fine", 20, 0.125, 1.25e-4 / 3, 3.0 - 1e-15, 7, 12345, 0.1, 0.2, 0.3, 0.6))
    study = Study("made up", "h = L / n", "richardson", 2.9999999999999, rows)
    back = read_csv(write_csv(study, tmp_path / "made_up.csv"))
    assert back.reference_order == study.reference_order
    assert all(same(a, b) for a, b in zip(back.rows, study.rows, strict=True))


def test_plot_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    timed = run_study(Sleeper(), 0.0, repeats=1, progress=False)
    untimed = run_study(PowerLaw(), np.array(PowerLaw().a0), repeats=0, progress=False)
    path = plot([timed, untimed], tmp_path / "study.png", title="two studies")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plot(timed, tmp_path / "one.png").stat().st_size > 0


def test_planar_cable_cantilever_converges_at_fourth_order():
    # The tip of the cable converges at O(h^4) to the extensible elastica (measured orders
    # 3.86, 4.00, 3.98 from 2 to 16 elements). The elastica is accurate to 1e-13 and Newton
    # stops at increments below 1e-10 |e|, both far below the finest error (4e-7 L), so the
    # orders deviate from 4 by the next terms of the error only: 0.14 at 2 -> 4 elements, more
    # than ORDER_AGREEMENT from the next pair's, so that pair is not reported (outside the
    # checked asymptotic range), and 0.05 on the finer pairs.
    case = CableCantilever()
    reference = np.array(cantilever.reference_tip()) / cantilever.LENGTH
    study = run_study(case, Reference.exact(reference, "extensible elastica"), repeats=1,
                      progress=False)
    orders = study.column("order")
    assert math.isnan(orders[1])
    np.testing.assert_allclose(orders[2:], 4.0, rtol=0, atol=0.05)
    assert study.reference == "extensible elastica"
    assert study.column("n_dofs").tolist() == [4 * (n + 1) for n in case.levels]
    for row in study.rows:
        assert row.iterations > 0 and row.peak_memory_bytes > 0
        parts = (row.t_assembly_s, row.t_linear_solve_s, row.t_rest_s)
        assert min(parts) >= 0 and row.t_assembly_s > 0 and row.t_linear_solve_s > 0
        assert sum(parts) == pytest.approx(row.t_total_s, rel=0, abs=1e-12)


def test_stopwatch_counts_calls_that_raise():
    watch = Stopwatch()

    def fail():
        time.sleep(1e-3)
        raise RuntimeError("inside")

    with pytest.raises(RuntimeError, match="inside"):
        watch.wrap("assembly", fail)()
    seconds = watch.seconds()
    assert seconds.keys() == {"assembly", "total"}
    assert seconds["total"] >= seconds["assembly"] >= 1e-3


def _no_run():
    return type("NoRun", (), {"name": "x", "measure": "h", "levels": (1, 2)})()


@pytest.mark.parametrize("case, kwargs, error, match", [
    (_no_run(), {}, TypeError, r"^case\.run: expected a method run\(level\) -> Sample"),
    (replace(PowerLaw(), name=""), {}, ValueError, r"^case\.name: expected a non-empty str"),
    (replace(PowerLaw(), measure=None), {}, TypeError,
     r"^case\.measure: expected a str, got NoneType"),
    (replace(PowerLaw(), levels=(2,)), {}, ValueError,
     r"^case\.levels: expected a sequence of at least two refinement levels, got \(2,\)"),
    (replace(PowerLaw(), levels=(2, 4)), {}, ValueError,
     r"^reference: 'richardson' needs at least three levels, got 2"),
    (PowerLaw(), {"repeats": -1}, ValueError, r"^repeats: expected an integer >= 0, got -1"),
    (PowerLaw(), {"parallel": 0}, ValueError, r"^parallel: expected an integer >= 1, got 0"),
    (PowerLaw(), {"reference": "exact"}, ValueError,
     r"^reference: expected a Reference, a value or 'richardson', got 'exact'"),
    (PowerLaw(), {"reference": 1.0}, ValueError,
     r"^reference: expected the shape of the case's values \[\(2,\)\], got \(\)"),
    (replace(PowerLaw(), levels=(8, 4, 2)), {}, ValueError,
     r"^case\.levels: expected levels from coarse to fine \(h decreasing\)"),
    (Tampered(change=lambda s: s.value), {}, TypeError,
     r"^power law\.run\(3\): expected a Sample, got ndarray"),
    (Tampered(change=lambda s: replace(s, h=0.0)), {}, ValueError,
     r"^power law\.run\(3\)\.h: expected a finite number in \(0, inf\), got 0\.0"),
    (Tampered(change=lambda s: replace(s, n_dofs=2.5)), {}, TypeError,
     r"^power law\.run\(3\)\.n_dofs: expected an integer"),
    (Tampered(change=lambda s: replace(s, value=[np.nan, 1.0])), {}, ValueError,
     r"^power law\.run\(3\)\.value: expected finite values"),
    (Tampered(change=lambda s: replace(s, seconds={"solve": 1.0})), {}, ValueError,
     r"^power law\.run\(3\)\.seconds: expected phases among \('assembly', 'linear_solve'\)"),
    (Tampered(change=lambda s: replace(s, seconds={"assembly": 10.0})), {"repeats": 1},
     ValueError, r"^power law\.run\(3\)\.seconds: expected phases that sum to at most the run's"),
])
def test_bad_input_is_named(case, kwargs, error, match):
    with pytest.raises(error, match=match):
        run_study(case, **{"repeats": 0, "progress": False, **kwargs})


def test_bad_references_and_files_are_named(tmp_path):
    with pytest.raises(ValueError, match=r"^values: expected a sequence converging as C h\^p"):
        Reference.richardson([1.0, 2.0, 4.0], (0.5, 0.25, 0.125))  # diverging
    with pytest.raises(ValueError, match=r"^values: expected a sequence converging"):
        Reference.richardson([1.0, 1.0, 1.0], (0.5, 0.25, 0.125))  # nothing to extrapolate
    with pytest.raises(ValueError, match=r"^h: expected three decreasing sizes, got \[0\.25, "):
        Reference.richardson([1.0, 2.0, 3.0], (0.25, 0.5, 0.125))
    with pytest.raises(ValueError, match=r"^values: expected three values of one shape"):
        Reference.richardson([1.0, 2.0], (0.5, 0.25))
    with pytest.raises(ValueError, match=r"^label: expected a non-empty str"):
        Reference.exact(1.0, "")
    foreign = tmp_path / "foreign.csv"
    foreign.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match=r"^path: expected a CSV file written by write_csv"):
        read_csv(foreign)
    with pytest.raises(TypeError, match=r"^study: expected a Study, got list"):
        write_csv([], tmp_path / "x.csv")
    with pytest.raises(ValueError, match=r"^name: expected one of \["):
        Study("s", "h", "exact", math.nan, ()).column("errors")
    pytest.importorskip("matplotlib")
    with pytest.raises(TypeError, match=r"^studies: expected a Study or a non-empty sequence"):
        plot([], tmp_path / "x.png")
