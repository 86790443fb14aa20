"""The fallback tables off the cycle (runtime/fallback_worker.py): due at a change of scheme,
health or peaks and every period, the newest request computed on the worker's thread, a failure
one line, a hold when no reference is buffered."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from nao_coop_dynamics.control.fallbacks import FallbackTable
from nao_coop_dynamics.runtime.fallback_worker import FallbackWorker, TableRequest, held_reference
from nao_coop_kinematics.schemes import parse_mask

FIRST, OTHER = parse_mask("11100-00100"), parse_mask("10100-10001")
PEAK = np.ones(10)


def request(current=FIRST, lost=(), peak=PEAK):
    return TableRequest(current, held_reference(0.0, np.zeros(10)), np.asarray(peak, float), frozenset(lost))


def fake(req: TableRequest) -> FallbackTable:
    return FallbackTable(req.current, ())


# (what changed since the last request, seconds later) -> due
DUE = [
    ("nothing", {}, 0.5, False),
    ("the period passed", {}, 1.0, True),
    ("the scheme", {"current": OTHER}, 0.1, True),
    ("a lost joint", {"lost": (2,)}, 0.1, True),
    ("a peak", {"peak": [1.0] * 9 + [0.5]}, 0.1, True),
]


@pytest.mark.parametrize("name, change, later, due", DUE, ids=[c[0] for c in DUE])
def test_a_table_is_due_at_a_change_or_after_the_period(name, change, later, due):
    tables = []
    worker = FallbackWorker(fake, tables.append, 1.0, threaded=False)
    assert worker.request(request(), 10.0) and len(tables) == 1
    assert worker.request(request(**change), 10.0 + later) == due
    assert len(tables) == 1 + due


def test_a_change_is_asked_for_once_it_has_held_settle():
    """A flood of switches asks for no table; the scheme that stays gets one after ``settle``."""
    tables = []
    worker = FallbackWorker(fake, tables.append, 10.0, threaded=False, settle=0.3)
    worker.compute_now(request(), 10.0)  # the first, at start
    for k in range(40):  # a switch every 20 ms, back and forth, for 0.8 s
        assert not worker.request(request(current=OTHER if k % 2 == 0 else FIRST), 11.0 + 0.02 * k)
    assert not worker.request(request(current=OTHER), 12.0)
    assert not worker.request(request(current=OTHER), 12.29)
    assert worker.request(request(current=OTHER), 12.3) and len(tables) == 2


def test_the_worker_computes_off_the_callers_thread_and_hands_the_table_over():
    done, threads = threading.Event(), []

    def compute(req):
        threads.append(threading.current_thread())
        return fake(req)

    worker = FallbackWorker(compute, lambda table: done.set(), 1.0)
    try:
        worker.compute_now(request(), 0.0)  # the first, in the caller's thread
        assert threads == [threading.current_thread()]
        done.clear()
        assert worker.request(request(OTHER), 0.1)
        assert done.wait(10.0) and threads[-1] is worker.worker.thread
    finally:
        worker.stop()
    assert not worker.worker.thread.is_alive()


def test_a_failed_table_is_one_line_and_no_table():
    def compute(req):
        raise ValueError("a fallback table needs two reference samples at least, got 1")

    tables = []
    worker = FallbackWorker(compute, tables.append, 1.0, threaded=False)
    worker.request(request(), 0.0)
    assert tables == [] and worker.failures == 1 and "not computed: ValueError: a fallback table needs" in worker.error


def test_a_hold_is_two_samples_at_rest():
    q = np.arange(10.0)
    (t0, (q0, qd0, qdd0)), (t1, (q1, _, _)) = held_reference(2.0, q)
    assert t1 > t0 == 2.0 and np.array_equal(q0, q) and np.array_equal(q1, q) and not qd0.any() and not qdd0.any()


def test_stop_waits_for_the_table_under_way_and_says_whether_the_thread_ended():
    started, release = threading.Event(), threading.Event()

    def slow(req):
        started.set()
        release.wait(10.0)
        return fake(req)

    worker = FallbackWorker(slow, lambda table: None, 1.0)
    assert worker.request(request(), 0.0) and started.wait(10.0)
    assert not worker.stop(timeout=0.05)  # still computing: not ended, and said so
    release.set()
    assert worker.stop(timeout=10.0) and not worker.worker.thread.is_alive()
    assert FallbackWorker(fake, lambda table: None, 1.0, threaded=False).stop()  # no thread: ended
