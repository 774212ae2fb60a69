"""The BLAS thread policy (ancf_fem/threads.py): the limit inside every public solver call, its
restoration on return and on exceptions, nested calls, the setter's checks, the default.

Most tests run with the process at OUTSIDE BLAS threads (threadpoolctl's own limit around the
test), a value no policy here uses, so that a limit not applied or not restored shows whatever the
machine's core count. The tests of calls in two threads run at the process's own setting instead,
with a policy of other threads than that: threadpoolctl lets one thread at a time change OpenBLAS's
shared pool, and the fixture's limit would hold it for the main thread.
"""

import os
import re
import subprocess
import sys
import threading

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from ancf_fem.solvers import integrate, integrate_explicit, modal_analysis, solve_static
from ancf_fem.threads import (BLAS_THREAD_VARIABLES, get_blas_threads, set_blas_threads,
                              with_blas_thread_policy)
from dynamics_problems import Oscillator

#: The BLAS threads of the process around each test.
OUTSIDE = 3


def blas_threads():
    """The set of thread counts of the BLAS libraries loaded in this process."""
    return {library["num_threads"] for library in threadpool_info()
            if library["user_api"] == "blas"}


needs_blas = pytest.mark.skipif(not blas_threads(),
                                reason="threadpoolctl sees no BLAS library in this process")


@pytest.fixture
def outside():
    """The process at OUTSIDE BLAS threads; the policy as it was restored afterwards."""
    previous = get_blas_threads()
    with threadpool_limits(OUTSIDE, user_api="blas"):
        assert blas_threads() == {OUTSIDE}
        yield OUTSIDE
    set_blas_threads(previous)


@pytest.fixture
def process_setting():
    """The process at its own BLAS threads (no threadpoolctl limit held by the main thread) and a
    policy of other threads than that: (the process's threads, the policy's)."""
    before = blas_threads()
    threads = 1 if before != {1} else 2
    previous = get_blas_threads()
    set_blas_threads(threads)
    yield before, threads
    set_blas_threads(previous)


@with_blas_thread_policy
def threads_inside():
    """A solver stand-in: the BLAS threads it runs with."""
    return blas_threads()


class RecordingOscillator(Oscillator):
    """Two oscillators whose force evaluations record the BLAS threads they run with."""

    def __init__(self):
        super().__init__([1.0, 2.0])
        self.seen = set()

    def forces(self, q, v, t):
        self.seen |= blas_threads()
        return super().forces(q, v, t)


def run_static(problem):
    def assemble(e):
        f_int, K, _ = problem.forces(e, np.zeros_like(e), 0.0)
        return f_int, K
    solve_static(assemble, np.zeros(2), np.arange(2), np.array([1.0, -1.0]))


def run_implicit(problem):
    integrate(problem, np.array([1.0, 0.0]), np.zeros(2), 0.03, 0.01, progress=False)


def run_explicit(problem):
    integrate_explicit(problem, np.array([1.0, 0.0]), np.zeros(2), 0.03, progress=False)


def run_modal(problem):
    modal_analysis(problem, np.zeros(2), 2)


@needs_blas
@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("run", [run_static, run_implicit, run_explicit, run_modal],
                         ids=["solve_static", "integrate", "integrate_explicit", "modal_analysis"])
def test_every_public_solver_runs_with_the_policys_threads(outside, run, threads):
    set_blas_threads(threads)
    problem = RecordingOscillator()
    run(problem)
    assert problem.seen == {threads}
    assert blas_threads() == {outside}


@needs_blas
def test_the_limit_is_restored_after_an_exception(outside):
    set_blas_threads(1)
    seen = set()

    @with_blas_thread_policy
    def failing():
        seen.update(blas_threads())
        raise RuntimeError("inside the solver")

    with pytest.raises(RuntimeError, match="inside the solver"):
        failing()
    assert seen == {1}
    assert blas_threads() == {outside}
    assert threads_inside() == {1}  # and the next call sets the limit again


@needs_blas
def test_a_solver_that_raises_restores_the_limit(outside):
    set_blas_threads(1)
    with pytest.raises(ValueError, match="n_modes"):
        modal_analysis(Oscillator([1.0, 2.0]), np.zeros(2), 3)
    assert blas_threads() == {outside}


@needs_blas
def test_nested_calls_set_the_limit_once(outside):
    """Only the outermost call sets and restores the limit: a policy changed inside it reaches
    neither the inner call nor the rest of the outer one, and the inner call's return restores
    nothing."""
    set_blas_threads(1)
    seen = []

    @with_blas_thread_policy
    def outer():
        seen.append(blas_threads())
        set_blas_threads(2)
        seen.append(threads_inside())
        seen.append(blas_threads())

    outer()
    assert seen == [{1}, {1}, {1}]
    assert blas_threads() == {outside}
    assert threads_inside() == {2}  # the new policy, from the next outermost call on


@needs_blas
def test_a_public_solver_called_inside_another_keeps_the_outer_limit(outside):
    set_blas_threads(1)
    problem = RecordingOscillator()

    @with_blas_thread_policy
    def outer():
        set_blas_threads(2)
        run_static(problem)
        return blas_threads()

    assert outer() == {1}
    assert problem.seen == {1}
    assert blas_threads() == {outside}


@needs_blas
def test_a_call_in_another_thread_runs_under_the_held_limit(outside):
    """A call that starts and ends in another thread while one holds the limit neither sets
    nor restores it."""
    set_blas_threads(1)
    seen = {}

    def other_call():
        set_blas_threads(2)
        seen["other thread"] = threads_inside()

    @with_blas_thread_policy
    def long_call():
        worker = threading.Thread(target=other_call)
        worker.start()
        worker.join(timeout=30)
        seen["after the other call"] = blas_threads()

    long_call()
    assert seen == {"other thread": {1}, "after the other call": {1}}
    assert blas_threads() == {outside}


@needs_blas
def test_the_limit_ends_with_the_call_that_set_it(process_setting):
    """A worker thread's call sets the limit, a call of the main thread starts under it and
    outlives it: the worker's return restores the process setting, the main call's return
    changes nothing. (Under the outside fixture the main thread would hold threadpoolctl's
    control, and the worker's limit would be a no-op.)"""
    before, threads = process_setting
    worker_inside, worker_may_leave = threading.Event(), threading.Event()
    seen = {}

    @with_blas_thread_policy
    def worker_call():
        worker_inside.set()
        worker_may_leave.wait(timeout=30)

    @with_blas_thread_policy
    def main_call(worker):
        seen["worker inside"] = blas_threads()
        worker_may_leave.set()
        worker.join(timeout=30)
        seen["worker gone"] = blas_threads()

    worker = threading.Thread(target=worker_call)
    worker.start()
    worker_inside.wait(timeout=30)
    try:
        main_call(worker)
    finally:
        worker_may_leave.set()
    assert seen == {"worker inside": {threads}, "worker gone": before}
    assert blas_threads() == before


@needs_blas
def test_a_call_releases_threadpoolctls_control_for_the_next_thread(process_setting):
    """threadpoolctl lets one thread at a time change OpenBLAS's shared pool, the one that set
    it last until it releases control: a main-thread call must release it on return, or a later
    call in a worker thread would run without its limit."""
    before, threads = process_setting
    seen = {}

    def worker_call():
        seen["worker"] = threads_inside()

    seen["main"] = threads_inside()
    worker = threading.Thread(target=worker_call)
    worker.start()
    worker.join(timeout=30)
    assert seen == {"main": {threads}, "worker": {threads}}
    assert blas_threads() == before


@needs_blas
def test_none_leaves_the_process_setting_alone(outside):
    set_blas_threads(None)
    assert get_blas_threads() is None
    assert threads_inside() == {outside}
    problem = RecordingOscillator()
    run_static(problem)
    assert problem.seen == {outside}
    assert blas_threads() == {outside}


def test_the_setter_stores_what_the_getter_returns():
    previous = get_blas_threads()
    try:
        for threads in (1, np.int64(4), None):
            set_blas_threads(threads)
            assert get_blas_threads() == threads
        set_blas_threads(np.int64(4))
        assert type(get_blas_threads()) is int
    finally:
        set_blas_threads(previous)


@pytest.mark.parametrize("threads, error", [
    (0, ValueError), (-2, ValueError),
    (1.0, TypeError), ("2", TypeError), (True, TypeError), (np.True_, TypeError)])
def test_the_setter_refuses_what_is_not_none_or_a_positive_integer(threads, error):
    previous = get_blas_threads()
    with pytest.raises(error, match=r"^threads: expected None or an integer >= 1, got .*"
                                    + re.escape(repr(threads))):
        set_blas_threads(threads)
    assert get_blas_threads() == previous


@pytest.mark.parametrize("variable", [None, *BLAS_THREAD_VARIABLES])
def test_the_default_is_one_thread_unless_the_environment_chooses(variable):
    """A fresh process: one thread with none of BLAS_THREAD_VARIABLES set, None (the
    environment's choice) with any of them."""
    environment = {name: value for name, value in os.environ.items()
                   if name not in BLAS_THREAD_VARIABLES}
    if variable is not None:
        environment[variable] = "2"
    printed = subprocess.run(
        [sys.executable, "-c", "from ancf_fem.threads import get_blas_threads; "
                               "print(get_blas_threads())"],
        env=environment, capture_output=True, text=True, check=True).stdout.strip()
    assert printed == ("1" if variable is None else "None")
