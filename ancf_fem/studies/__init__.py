"""Convergence and work-precision studies: the harness, the cases and the report.

:mod:`ancf_fem.studies.harness` runs a case over a refinement series and records
errors, observed orders and costs (see its docstring); cases measure their
phases with :class:`~ancf_fem.solvers.timing.Stopwatch`. The models the studies
run (and the demos and benchmarks import) are :mod:`ancf_fem.studies.scenes`;
:mod:`ancf_fem.studies.report` writes the report.
"""

from ..solvers.timing import Stopwatch
from .harness import (PHASES, Case, Reference, Row, Sample, Study, asymptotic_orders,
                      observed_orders, plot, read_csv, run_study, write_csv)

__all__ = ["PHASES", "Case", "Reference", "Row", "Sample", "Stopwatch", "Study",
           "asymptotic_orders", "observed_orders", "plot", "read_csv", "run_study", "write_csv"]
