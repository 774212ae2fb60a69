"""The library's BLAS thread policy, applied once per public solver call.

The library's matrices are small or sparse: its BLAS calls are small, and
OpenBLAS's threads cost more than they give. With every core a thread, the
default, a Hex2 40 x 1 x 1 force and tangent took 112-669 ms on a 2-core
machine, and 22 ms with one thread. So the public solver calls
(:func:`~ancf_fem.solvers.static.solve_static`,
:func:`~ancf_fem.solvers.integrate`,
:func:`~ancf_fem.solvers.integrate_explicit`,
:func:`~ancf_fem.solvers.modal_analysis`) limit the BLAS libraries to
:func:`get_blas_threads` threads while they run, and restore the previous
limits on return, also when they raise. The limit covers everything the
call runs, user callbacks included; code outside the solver calls keeps the
process's setting.

The policy
----------
``set_blas_threads(n)`` chooses ``n`` threads; ``set_blas_threads(None)``
leaves the process's setting alone. The default is one thread, unless one of
:data:`BLAS_THREAD_VARIABLES` is set in the environment when this module is
first imported: an explicit environment setting is the user's choice (the
report and the peer studies restart themselves with
``OPENBLAS_NUM_THREADS=1``, or keep the caller's value, and record it), so
the default is then None. A new policy applies from the next outermost
solver call on.

Cost
----
The limit is set through one :class:`threadpoolctl.ThreadpoolController`,
created on first use (it lists the BLAS libraries loaded by then: numpy's
and scipy's, both imported with :mod:`ancf_fem.solvers`) and reused. A
decorated call costs 11-19 us more than the bare call, about what entering
and leaving the controller's limit costs (11-17 us), against 0.85-2.5 ms
for ``threadpoolctl.threadpool_limits``, which inspects the process on
every entry (measured on a loaded 2-core machine); a nested call, or any
call under the policy None, costs 0.3-0.7 us. Nested solver calls (one
public solver calling another) set the limit once: only the outermost call
of a thread sets and restores it. Never applied per iteration.

Threads
-------
The BLAS setting is process-wide, and threadpoolctl lets one Python thread
at a time change it. So the first solver call to enter, in any thread, sets
the limit; a call that starts in another thread meanwhile runs under it and
sets nothing; the limit lasts until the call that set it returns (a call of
another thread still running then continues with the process's setting).
Inside a ``threadpoolctl`` limit held by another thread the policy has no
effect (threadpoolctl ignores the change).
"""

from __future__ import annotations

import functools
import numbers
import os
import threading

from threadpoolctl import ThreadpoolController

__all__ = ["BLAS_THREAD_VARIABLES", "get_blas_threads", "set_blas_threads",
           "with_blas_thread_policy"]

#: Environment variables that choose the BLAS threads at load time (OpenBLAS reads the
#: first and the third, MKL the second and the third); any of them set makes the
#: default policy None.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS")

_threads: int | None = (None if any(name in os.environ for name in BLAS_THREAD_VARIABLES)
                        else 1)
_controller: ThreadpoolController | None = None
_lock = threading.Lock()  # guards _controller and _limit_held
_limit_held = False  # a solver call, in some thread, holds the policy's limit


class _ThreadCalls(threading.local):
    """The public solver calls running in the current thread."""

    depth = 0


_calls = _ThreadCalls()


def get_blas_threads() -> int | None:
    """The BLAS threads inside the public solver calls; None: the process's setting."""
    return _threads


def set_blas_threads(threads: int | None) -> None:
    """Run the public solver calls with ``threads`` BLAS threads (None: leave the setting alone).

    Takes effect from the next outermost solver call on (a call already
    running keeps its limit).

    Raises
    ------
    TypeError
        ``threads`` is neither None nor an integer (bools are refused).
    ValueError
        ``threads`` is an integer < 1.
    """
    global _threads
    expected = "None or an integer >= 1"
    if threads is not None:
        if not isinstance(threads, numbers.Integral) or isinstance(threads, bool):
            raise TypeError(f"threads: expected {expected}, got {type(threads).__name__} "
                            f"{threads!r}")
        if threads < 1:
            raise ValueError(f"threads: expected {expected}, got {threads!r}")
        threads = int(threads)
    _threads = threads


def with_blas_thread_policy(solver):
    """Decorate a public solver: it runs under the thread policy, set by the outermost call."""
    @functools.wraps(solver)
    def solver_under_policy(*args, **kwargs):
        limiter = _enter()
        try:
            return solver(*args, **kwargs)
        finally:
            _leave(limiter)
    return solver_under_policy


def _enter():
    """Count a solver call in; the threadpoolctl limiter it entered, None if it set no limit.

    Only a thread's outermost call sets the limit, and only if no call of
    another thread holds it already.
    """
    global _controller, _limit_held
    limiter = None
    if _calls.depth == 0 and _threads is not None:
        with _lock:
            if not _limit_held:
                if _controller is None:
                    _controller = ThreadpoolController()
                limiter = _controller.limit(limits=_threads, user_api="blas")
                limiter.__enter__()  # so that __exit__ releases this thread's control of OpenBLAS
                _limit_held = True
    _calls.depth += 1
    return limiter


def _leave(limiter):
    """Count a solver call out; the call that set the limit restores the limits it found."""
    global _limit_held
    _calls.depth -= 1
    if limiter is not None:
        with _lock:
            limiter.__exit__(None, None, None)
            _limit_held = False
