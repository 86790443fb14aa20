"""runtime/plan_worker.py: a job is computed off the caller's thread and taken once; the newest
job waiting replaces an older one; a planner that raises is one line, and the thread goes on;
stop ends the thread; with ``ready`` each result is handed over instead."""

from __future__ import annotations

import threading
import time

from nao_coop_kinematics.runtime.plan_worker import PlanWorker


def taken(worker: PlanWorker, timeout: float = 10.0):
    """The worker's next result (waits on the condition of a result, never a fixed time)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if (done := worker.take()) is not None:
            return done
        time.sleep(0.001)
    raise AssertionError("no result")


def test_a_job_is_computed_on_another_thread_and_taken_once():
    threads = []
    worker = PlanWorker(lambda job: (threads.append(threading.current_thread()), job * 2)[1])
    worker.submit(21)
    assert taken(worker) == (21, 42, None)
    assert worker.take() is None and threads[0] is not threading.current_thread()
    assert worker.stop()


def test_the_newest_waiting_job_replaces_an_older_one():
    gate, started = threading.Event(), threading.Event()
    seen = []

    def run(job):
        seen.append(job)
        if job == "first":
            started.set()
            gate.wait(10)
        return job

    worker = PlanWorker(run)
    worker.submit("first")
    assert started.wait(10)
    worker.submit("second")  # waits behind the first
    worker.submit("third")  # replaces it
    assert worker.wanted == "third"
    gate.set()
    # the first's result may be overwritten by the third's before it is taken: only the newest counts
    while (done := taken(worker))[0] != "third":
        assert done[0] == "first"
    assert seen == ["first", "third"] and worker.stop()


def test_a_planner_that_raises_is_one_line_and_the_thread_goes_on():
    worker = PlanWorker(lambda job: 1 / job)
    worker.submit(0)
    job, result, failed = taken(worker)
    assert (job, result, failed) == (0, None, "ZeroDivisionError: division by zero")
    worker.submit(4)
    assert taken(worker) == (4, 0.25, None)
    assert worker.stop()


def test_with_ready_each_result_is_handed_over_on_the_worker_thread():
    handed, event = [], threading.Event()

    def ready(*done):
        handed.append((*done, threading.current_thread()))
        event.set()

    worker = PlanWorker(lambda job: 1 / job, ready=ready)
    worker.submit(0)
    assert event.wait(10)
    ((job, result, failed, thread),) = handed
    assert (job, result, failed) == (0, None, "ZeroDivisionError: division by zero")
    assert thread is worker.thread and worker.take() is None and worker.stop()


def test_unthreaded_it_computes_in_submit_and_stop_needs_no_thread():
    worker = PlanWorker(lambda job: job + 1, threaded=False)
    worker.submit(1)
    assert worker.take() == (1, 2, None) and worker.thread is None and worker.stop()
