"""Wall-clock accounting of the phases of a run (assembly, linear solves, ...).

A :class:`Stopwatch` accumulates ``time.perf_counter`` seconds per named
phase. Solvers wrap the callables they spend their time in
(``assemble = stopwatch.wrap("assembly", assemble)``) and report
:meth:`Stopwatch.seconds`; the study harness (:mod:`ancf_fem.studies`) turns
those into the split assembly / linear solves / rest of a run. It lives with
the solvers because they measure with it and may not import the studies.
A wrapped call costs two ``perf_counter`` calls and a dictionary update,
0.33 us more than the bare call (measured); ``solve_static`` makes about 20
timed calls per solve (2 ms for the 16-element planar cable): 0.3 %.
"""

from __future__ import annotations

import time
from typing import Callable

__all__ = ["Stopwatch"]


class Stopwatch:
    """Seconds spent per phase since the stopwatch was created.

    Phases must not nest: a phase wrapped inside another one would be
    counted twice in their sum.
    """

    def __init__(self):
        self._start = time.perf_counter()
        self._seconds: dict[str, float] = {}

    def wrap(self, phase: str, function: Callable) -> Callable:
        """``function`` with the time of every call added to ``phase`` (also when it raises)."""
        seconds = self._seconds
        seconds.setdefault(phase, 0.0)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                seconds[phase] += time.perf_counter() - start

        return timed

    def seconds(self) -> dict[str, float]:
        """A new dict: the seconds of every phase wrapped so far and ``"total"`` since creation."""
        return {**self._seconds, "total": time.perf_counter() - self._start}
