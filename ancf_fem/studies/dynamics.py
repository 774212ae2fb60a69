"""Work-precision of the time integrators: the flexible pendulum and the spin-up beam.

Three models, from the scenes :mod:`~ancf_fem.studies.scenes.pendulum` and
:mod:`~ancf_fem.studies.scenes.spin_up` (those of ``demos/pendulum.py`` and
``demos/spin_up.py``):

* ``pendulum 3243``: the flexible pendulum of Berzeri and Shabana, 3243 beam,
  released from rest at the horizontal under gravity (conservative);
* ``pendulum 2222``: the same pendulum as a planar 2222 cable;
* ``spin-up 3243``: the beam of Simo and Vu-Quoc on a hub whose rotation is
  prescribed (driven: its energy is not conserved).

Each model runs every integrator that applies and that it can afford
(:func:`integrators`): generalized-alpha with rho_inf = 1 (the trapezoidal
rule) and 0.8, the energy-conserving scheme (not for the cable: it has no
discrete gradient of its strain energy) with halved fixed steps (measure
``"dt"``), and the explicit DOP853 and Adams in Cholesky coordinates with
tightened tolerances (measure ``"rtol"``; ``Sample.h`` is the rtol). A
:class:`DynamicsCase` is a harness :class:`~ancf_fem.studies.harness.Case`
of one (model, integrator).

Results
-------
* the end-time tip position / L against a reference run of the same model
  (:func:`reference`): DOP853 at rtol ``REFERENCE_RTOL`` for the pendulums,
  for the spin-up generalized-alpha (rho_inf = 0.8, the demo's scheme) at
  the finest step / ``SPIN_UP_REFERENCE_REFINEMENT`` (DOP853 is unaffordable
  there, see below); a second-order scheme at h / 8 leaves 1/64 of the
  finest level's error in the reference. One reference per model, cached
  within the process.
* the energy error max_t |E(t) - E(0)| / (m g L / 2) of the pendulums (the
  demo's ``energy_error``), E = kinetic + gravitational + strain energy. The
  spin-up has none: the drive does work on the beam, and the demo provides no
  work-energy balance (the work of the drive would need its reaction torque).

What is skipped, and why (:func:`skipped` measures it)
------------------------------------------------------
* the explicit integrators on the spin-up: the 3243's section modes (the
  thickness and width stretches of the 0.0775 m x 5.2 mm section, omega up to
  ~1e6 rad/s) bound their stable step. DOP853 takes a mean step of 1.0e-6 s
  (193 steps and 3180 force evaluations, 3.2 s, over the first 2e-4 s on 4
  elements): 3e7 steps over the demo's 30 s, days of wall time;
* in quick mode only, the explicit integrators on the 3243 pendulum: their
  step is set by the same section modes (DOP853 3.7e-4 s on 4 elements,
  Adams 7e-5 s), not by the tolerance, so each run costs ~3 s for 0.1 s
  regardless of rtol (the full mode runs them).

Timing: the harness times each ``run(level)`` (the models and references are
built once and cached, so a run is the integration and its postprocessing);
the force calls of the integrator (``forces``, ``residual``,
``discrete_gradient_forces``) are reported as the phase ``"assembly"``
through a :class:`~ancf_fem.solvers.timing.Stopwatch`; the linear solves
happen inside the integrators and are not split out (NaN). Run serially
(the energy errors are recorded by the cases in this process) with one BLAS
thread: ``OPENBLAS_NUM_THREADS=1`` before numpy is imported.

Quick mode (:data:`QUICK`: 4 elements, 0.1 s of the pendulums, 0.5 s of the
spin-up to omega_s = 4, two levels, one timed repeat) takes about 20 s;
full mode (:data:`FULL`) the demos' settings (16 elements over 1 s for the
pendulums, the demo's steps and tolerances; the spin-up to omega_s = 10 on 8
elements over 30 s, the demo's convergence check) and 3 repeats.

API (for ``ancf_fem.studies.report``)
-------------------------------------
``work_precision(quick=True, repeats=None, progress=False) -> list[Study]``
    Every :class:`DynamicsCase` of :func:`cases` through
    :func:`~ancf_fem.studies.harness.run_study`: for each case its tip-error
    study (named ``"<model>, <integrator>"``, reference label naming the
    reference run) and, for the pendulums, its energy-error study (named
    ``"<model>, <integrator>, energy"``, reference :data:`ENERGY_REFERENCE`;
    its ``error`` column is the energy error, the cost columns are those of
    the tip study). :func:`is_energy_study` tells them apart. ``repeats``:
    timed runs per level, default 1 (quick) or 3 (full).
``write_work_precision(folder, studies=None, *, quick=True, repeats=None, progress=False)
-> dict[str, Path]``
    Runs :func:`work_precision` unless ``studies`` are given, and writes one
    CSV per study (:func:`~ancf_fem.studies.harness.write_csv`, file named
    by :func:`file_stem`), ``skipped.csv`` (:func:`skipped`) and the PNGs
    ``work_precision_error.png`` (tip error against seconds) and
    ``work_precision_energy.png`` (energy error against seconds), one panel
    per model. Returns {file name: path}.
``cases(quick=True) -> list[DynamicsCase]``, ``reference(model) -> Reference``,
``skipped(quick=True) -> list[dict]``, ``plot_work_precision(studies, path, title)``.
"""

from __future__ import annotations

import csv
import functools
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..solvers import Scheme, integrate, integrate_explicit
from ..solvers.timing import Stopwatch
from ..validation import positive_int
from .harness import (TOLERANCE_MEASURES, Reference, Sample, Study, asymptotic_orders,
                      run_study, write_csv)
from .report_parts import at_least_a_decade
from .scenes import pendulum, spin_up

__all__ = ["ENERGY_REFERENCE", "FAILED", "FULL", "QUICK", "DynamicsCase", "Model", "cases", "file_stem",
           "integrators", "is_energy_study", "plot_work_precision", "reference", "skipped",
           "work_precision", "write_work_precision"]

#: The reference label of the energy-error studies: the error is |E(t) - E(0)| at its largest.
ENERGY_REFERENCE = "E(0)"
#: The round-off level of the energy errors (relative to m g L / 2): no order below it; the
#: energy-conserving scheme's errors are 1e-17 to 4e-17.
ENERGY_FLOOR = 1e-13
#: The start of the ``reference`` of a study whose runs failed (:func:`work_precision`).
FAILED = "failed: "
#: DOP853's relative tolerance in the pendulums' reference runs (the demo's).
REFERENCE_RTOL = 1e-12
#: The spin-up's reference: generalized-alpha (rho_inf = SPIN_UP_REFERENCE_RHO_INF) at the
#: finest step of the study divided by this.
SPIN_UP_REFERENCE_REFINEMENT = 8
SPIN_UP_REFERENCE_RHO_INF = 0.8
#: Simulated seconds of the probe runs of :func:`skipped` (enough for tens of explicit steps).
PROBE_SPAN = {"pendulum": 2e-2, "spin-up": 5e-5}
#: Newton tolerance of the implicit runs (integrate's default, the demos' setting).
NEWTON_TOL = 1e-10


@dataclass(frozen=True)
class Model:
    """One model of the study and its refinement levels.

    ``demo`` is ``"pendulum"`` or ``"spin-up"``, ``element`` ``"3243"`` or
    ``"2222"`` (the pendulum only), ``omega_s`` the spin-up's final hub speed
    (rad/s, the spin-up only); ``steps`` are the implicit levels (halving),
    ``rtols`` the explicit ones (decreasing; empty: explicit skipped).
    """

    demo: str
    element: str
    n_elements: int
    t_end: float
    steps: tuple[float, ...]
    rtols: tuple[float, ...] = ()
    omega_s: float | None = None

    def __post_init__(self):
        if self.demo not in ("pendulum", "spin-up"):
            raise ValueError(f"demo: expected 'pendulum' or 'spin-up', got {self.demo!r}")
        elements = pendulum.ELEMENTS if self.demo == "pendulum" else ("3243",)
        if self.element not in elements:
            raise ValueError(f"element: expected one of {elements} for the {self.demo}, got "
                             f"{self.element!r}")
        if (self.omega_s is None) != (self.demo == "pendulum"):
            raise ValueError(f"omega_s: expected a hub speed for the spin-up only, got "
                             f"{self.omega_s!r} for the {self.demo}")
        positive_int("n_elements", self.n_elements, 1)
        for name in ("steps", "rtols"):
            levels = getattr(self, name)
            if not all(a > b > 0 for a, b in zip(levels, levels[1:])):
                raise ValueError(f"{name}: expected decreasing positive levels, got {levels}")

    @property
    def label(self) -> str:
        """``"pendulum 3243"``, ``"pendulum 2222"`` or ``"spin-up 3243"``."""
        return f"{self.demo} {self.element}"

    @property
    def length(self) -> float:
        """The beam's length L (the tip error is divided by it)."""
        return (pendulum if self.demo == "pendulum" else spin_up).LENGTH

    @property
    def conservative(self) -> bool:
        """Whether the total energy is conserved (the pendulum; the spin-up is driven)."""
        return self.demo == "pendulum"


def integrators(model: Model) -> dict[str, object]:
    """{name: scheme} of the implicit integrators, {name: None} of the explicit ones of ``model``.

    The implicit ones are the pendulum scene's (``pendulum.implicit_integrators``:
    no energy-conserving scheme for the cable); the explicit ones only if
    the model has tolerance levels.
    """
    implicit = pendulum.implicit_integrators(model.element)
    return {**implicit, **{method: None for method in pendulum.EXPLICIT if model.rtols}}


@functools.lru_cache(maxsize=None)
def _built(model: Model):
    """(body, reduced system) of ``model``, built once per process (the levels do not change it)."""
    if model.demo == "pendulum":
        return pendulum.build(model.n_elements, model.element)
    body, reduced, _ = spin_up.build(model.omega_s, model.n_elements)
    return body, reduced


def _tip(model: Model, result) -> np.ndarray:
    """The tip position / L of the last stored state of ``result``."""
    body, reduced = _built(model)
    return body.point_rows(-1) @ reduced.coordinates(result.q[-1], result.t[-1]) / model.length


class _TimedForces:
    """A dynamic problem whose force calls count as the phase ``"assembly"`` of ``stopwatch``."""

    FORCE_METHODS = ("forces", "residual", "discrete_gradient_forces")

    def __init__(self, problem, stopwatch: Stopwatch):
        self._problem, self._stopwatch = problem, stopwatch

    def __getattr__(self, name):
        attribute = getattr(self._problem, name)
        return self._stopwatch.wrap("assembly", attribute) if name in self.FORCE_METHODS \
            else attribute


def _integrate(model: Model, integrator: str, level: float, problem):
    """The run of ``integrator`` at the step or rtol ``level`` on ``problem`` (a DynamicsResult).

    The pendulum stores every state (the energy error is a maximum over the
    run) through the scene's ``simulate`` and ``simulate_explicit``; the
    spin-up stores the first and the last state and retries failed steps
    with half the size (``adaptive``), as its demo does.
    """
    scheme = integrators(model)[integrator]
    if model.demo == "pendulum":
        if scheme is None:
            return pendulum.simulate_explicit(problem, integrator, level, model.t_end)
        return pendulum.simulate(_built(model)[0], problem, scheme, level, model.t_end)
    return _spin_up_run(model, problem, integrator, scheme, level)


def _spin_up_run(model: Model, problem, name: str, scheme, step: float):
    """The spin-up integrated by ``scheme`` with the step ``step``, adaptive, storing the first
    and the last state; RuntimeError if it fails."""
    result = integrate(problem, *problem.initial_state(), model.t_end, step, scheme=scheme,
                       adaptive=True, tol=NEWTON_TOL,
                       store_every=max(1, round(model.t_end / step)), progress=False)
    if not result.success:
        raise RuntimeError(f"{model.label}, {name} with h = {step:g}: {result.message}")
    return result


@functools.lru_cache(maxsize=None)
def reference(model: Model) -> Reference:
    """The end-time tip / L of the reference run of ``model`` (cached per model in the process).

    The pendulums: DOP853 at rtol REFERENCE_RTOL. The spin-up: generalized-alpha
    with rho_inf = SPIN_UP_REFERENCE_RHO_INF at the finest step of the model
    divided by SPIN_UP_REFERENCE_REFINEMENT (explicit runs are unaffordable
    there: module docstring).
    """
    _, reduced = _built(model)
    if model.demo == "pendulum":
        result = pendulum.simulate_explicit(reduced, "DOP853", REFERENCE_RTOL, model.t_end)
        return Reference.exact(_tip(model, result), f"DOP853 rtol={REFERENCE_RTOL:g}")
    step = model.steps[-1] / SPIN_UP_REFERENCE_REFINEMENT
    name = f"generalized-alpha rho_inf={SPIN_UP_REFERENCE_RHO_INF:g}"
    result = _spin_up_run(model, reduced, f"reference {name}",
                          Scheme.generalized_alpha(SPIN_UP_REFERENCE_RHO_INF), step)
    return Reference.exact(_tip(model, result), f"{name} dt={step:g}")


@dataclass
class DynamicsCase:
    """The harness case of one (model, integrator): halved steps or tightened tolerances.

    ``run(level)`` integrates the model and returns the end-time tip / L as
    the value, the independent coordinates as ``n_dofs``, the step or rtol
    as ``h``, the Newton iterations (None for the explicit integrators) and
    the force-call seconds as ``"assembly"``. For a conservative model it
    also records the energy error of the run in ``energy_errors[level]``
    (the integrators are deterministic: every run of a level gives the same).
    """

    model: Model
    integrator: str
    energy_errors: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self):
        names = tuple(integrators(self.model))
        if self.integrator not in names:
            raise ValueError(f"integrator: expected one of {names} for {self.model.label}, got "
                             f"{self.integrator!r}")

    @property
    def explicit(self) -> bool:
        return integrators(self.model)[self.integrator] is None

    @property
    def name(self) -> str:
        return f"{self.model.label}, {self.integrator}"

    @property
    def measure(self) -> str:
        return "rtol" if self.explicit else "dt"

    @property
    def levels(self) -> tuple[float, ...]:
        return self.model.rtols if self.explicit else self.model.steps

    def run(self, level) -> Sample:
        _, reduced = _built(self.model)
        stopwatch = Stopwatch()
        result = _integrate(self.model, self.integrator, level, _TimedForces(reduced, stopwatch))
        if self.model.conservative:
            self.energy_errors[level] = pendulum.energy_error(result)
        return Sample(_tip(self.model, result), reduced.n_coordinates, level,
                      None if self.explicit else result.newton_iterations, stopwatch.seconds())


#: Quick mode: coarse models, short runs, two levels (about 20 s with one timed repeat).
QUICK = (Model("pendulum", "3243", 4, 0.1, (1e-2, 5e-3)),
         Model("pendulum", "2222", 4, 0.1, (1e-2, 5e-3), (1e-5, 1e-7)),
         Model("spin-up", "3243", 4, 0.5, (0.04, 0.02), omega_s=4.0))
#: Full mode: the demos' settings (the pendulum's steps, the cable's CABLE_STEPS, the rtols;
#: the spin-up's convergence check: omega_s = 10 on N_ELEMENTS over T_END with 2 STEP, STEP and
#: STEP / 2).
FULL = (Model("pendulum", "3243", pendulum.N_ELEMENTS, pendulum.T_END, pendulum.STEPS,
              pendulum.RTOLS),
        Model("pendulum", "2222", pendulum.N_ELEMENTS, pendulum.T_END, pendulum.CABLE_STEPS,
              pendulum.RTOLS),
        Model("spin-up", "3243", spin_up.N_ELEMENTS, spin_up.T_END,
              (2 * spin_up.STEP, spin_up.STEP, spin_up.STEP / 2), omega_s=max(spin_up.OMEGAS)))


def cases(quick: bool = True) -> list[DynamicsCase]:
    """A :class:`DynamicsCase` for every model of QUICK or FULL and each of its integrators."""
    return [DynamicsCase(model, name) for model in (QUICK if quick else FULL)
            for name in integrators(model)]


def is_energy_study(study: Study) -> bool:
    """Whether ``study`` is an energy-error study of :func:`work_precision`."""
    return study.reference == ENERGY_REFERENCE


def _energy_study(case: DynamicsCase, tips: Study) -> Study:
    """The energy errors the case recorded, in the rows (and with the costs) of its tip study."""
    errors = [case.energy_errors[row.level] for row in tips.rows]
    orders = (np.full(len(errors), np.nan) if tips.measure in TOLERANCE_MEASURES
              else asymptotic_orders(errors, tips.column("h"), ENERGY_FLOOR))
    rows = tuple(replace(row, error=error, order=float(order))
                 for row, error, order in zip(tips.rows, errors, orders))
    return Study(f"{tips.name}, energy", tips.measure, ENERGY_REFERENCE, math.nan, rows)


def work_precision(quick: bool = True, repeats: int | None = None,
                   progress: bool = False) -> list[Study]:
    """The tip-error study of every case of :func:`cases` and the energy-error study of the
    conservative ones (module docstring); ``repeats`` timed runs per level (default 1 quick,
    3 full), serial.

    A case with a run that does not reach t_end (the scene's RuntimeError, with the
    integrator's message) gives a Study without rows whose ``reference`` is
    ``FAILED + message``, and the other cases go on; :func:`write_work_precision`
    lists it in ``failed.csv``.
    """
    repeats = (1 if quick else 3) if repeats is None else positive_int("repeats", repeats, 0)
    studies = []
    for case in cases(quick):
        try:
            tips = run_study(case, reference(case.model), repeats=repeats, progress=progress)
        except RuntimeError as failure:  # a run (or the reference) did not reach t_end
            studies.append(Study(case.name, case.measure, f"{FAILED}{failure}", math.nan, ()))
            continue
        studies.append(tips)
        if case.model.conservative:
            studies.append(_energy_study(case, tips))
    return studies


def _probe(model: Model, method: str) -> dict:
    """``method``'s steps over PROBE_SPAN of ``model``: the mean step and the cost per step."""
    _, reduced = _built(model)
    span = PROBE_SPAN[model.demo]
    result = integrate_explicit(reduced, *reduced.initial_state(), span, method=method,
                                rtol=1e-6, store_every=10**9, progress=False)
    if not result.success:
        raise RuntimeError(f"{model.label}, {method} probe over {span:g} s: {result.message}")
    mean_step = span / result.n_steps
    return {"mean_step_s": mean_step, "force_evaluations_per_step":
            result.force_evaluations / result.n_steps,
            "estimated_seconds": result.seconds / span * model.t_end}


def skipped(quick: bool = True) -> list[dict]:
    """The (model, explicit integrator) pairs left out of :func:`cases`, with the reason and what
    a probe run measured: each integrator over PROBE_SPAN at rtol 1e-6 (mean step, force
    evaluations per step, and the wall time extrapolated to the model's t_end)."""
    rows = []
    for model in (QUICK if quick else FULL):
        if model.rtols:
            continue
        reason = ("the section modes of the 3243 bound the stable step"
                  + (" (quick mode only: the full mode runs it)" if model.demo == "pendulum"
                     else ""))
        for method in pendulum.EXPLICIT:
            rows.append({"model": model.label, "integrator": method, "reason": reason,
                         "t_end_s": model.t_end, **_probe(model, method)})
    return rows


def file_stem(name: str) -> str:
    """A file name of a study name: lower case, runs of other characters than [a-z0-9.] as '_'."""
    return re.sub(r"[^a-z0-9.]+", "_", name.lower()).strip("_")


def plot_work_precision(studies, path, title: str) -> Path:
    """Error against the median seconds per run (log-log), one panel per model, one line per study.

    The model is the part of the study name before the first comma, the
    integrator the part after it (one colour each across the panels). Levels
    without timings or with a zero error are left out. Needs matplotlib;
    draws on a ``matplotlib.figure.Figure`` (no pyplot, backend unchanged).
    """
    from matplotlib.figure import Figure
    studies = list(studies)
    if not studies:
        raise ValueError("studies: expected at least one Study, got none")
    models = list(dict.fromkeys(study.name.split(",")[0] for study in studies))
    labels = [study.name.split(", ")[1] for study in studies]
    colors = {label: f"C{i}" for i, label in enumerate(dict.fromkeys(labels))}  # one per integrator
    figure = Figure(figsize=(5.0 * len(models), 4.2), layout="constrained")
    panels = np.atleast_1d(figure.subplots(1, len(models)))
    for axes, model in zip(panels, models):
        for study, label in zip(studies, labels):
            if study.name.split(",")[0] != model:
                continue
            error, seconds = study.column("error"), study.column("t_total_s")
            shown = (error > 0) & np.isfinite(seconds)
            axes.loglog(seconds[shown], error[shown], "o-", color=colors[label],
                        label=f"{label} ({study.measure})")
        axes.set(xlabel="wall time per run [s] (median)", title=model)
        axes.grid(True, which="both", alpha=0.3)
        at_least_a_decade(axes)
    # one legend for all panels, below them: no line hides under it
    entries = {}
    for axes in panels:
        for handle, label in zip(*axes.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    if entries:
        figure.legend(entries.values(), entries.keys(), loc="outside lower center", ncols=3,
                      fontsize="small")
    panels[0].set_ylabel("energy error max|E(t) - E(0)| / (m g L / 2)"
                         if all(map(is_energy_study, studies)) else "tip error at t_end / L")
    figure.suptitle(title)
    path = Path(path)
    figure.savefig(path, dpi=120)
    return path


def write_work_precision(folder, studies=None, *, quick: bool = True, repeats: int | None = None,
                         progress: bool = False) -> dict[str, Path]:
    """Write the CSVs of ``studies`` (default: :func:`work_precision` run now), ``skipped.csv``,
    ``failed.csv`` (the failed studies, if any) and the two PNGs into ``folder`` (created);
    {file name: path} of what was written."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if studies is None:
        studies = work_precision(quick, repeats, progress)
    failed = [study for study in studies if study.reference.startswith(FAILED)]
    studies = [study for study in studies if study not in failed]
    written = {}
    for study in studies:
        path = write_csv(study, folder / f"{file_stem(study.name)}.csv")
        written[path.name] = path
    if failed:
        path = folder / "failed.csv"
        with path.open("w", newline="") as file:
            writer = csv.writer(file)
            writer.writerow(["study", "message"])
            writer.writerows([study.name, study.reference[len(FAILED):]] for study in failed)
        written[path.name] = path
    rows = skipped(quick)
    path = folder / "skipped.csv"
    with path.open("w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=["model", "integrator", "reason", "t_end_s",
                                                  "mean_step_s", "force_evaluations_per_step",
                                                  "estimated_seconds"])
        writer.writeheader()
        writer.writerows(rows)
    written[path.name] = path
    for stem, chosen, what in (
            ("work_precision_error", [s for s in studies if not is_energy_study(s)],
             "tip error at t_end against a reference run of the same model"),
            ("work_precision_energy", [s for s in studies if is_energy_study(s)],
             "energy error of the flexible pendulum")):
        if chosen:
            path = plot_work_precision(chosen, folder / f"{stem}.png", what)
            written[path.name] = path
    return written
