"""Work computed off a node's callback, on a thread of its own, the newest job first.

Its users:
- the kinematics node's recovery plans. A way back for a described pair takes 0.1 to 0.5 s to
  plan (a closure solve per sample, in Python); planned in the callback in real time, it stopped
  the node from answering joint_states for that long. The reference holds at the measured pose
  meanwhile (runtime/reference_keeper.py), and the node takes the result at its next state.
- the controller's fallback tables (nao_coop_dynamics runtime/fallback_worker.py), each handed
  to a callback on the worker's thread.

Only the newest job is computed: one superseded while waiting is dropped (the keeper also drops
a result whose reference changed meanwhile). No ROS.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Generic, TypeVar

Job = TypeVar("Job")
Done = tuple  # (job, result, failed): failed a line or None


class PlanWorker(Generic[Job]):
    """Runs ``run(job)`` on a daemon thread, the newest job first; :meth:`take` gives the results,
    or ``ready`` is called with each.

    Args:
        run: a job to its result (an exception is caught and given as ``failed``).
        threaded: False runs each job in :meth:`submit` itself (simulated time, a compiled planner).
        ready: called with (job, result, failed) on the thread that computed it; None: the result
            is kept for :meth:`take`.
    """

    def __init__(self, run: Callable[[Job], object], threaded: bool = True, ready: Callable[..., None] | None = None):
        self.run_job, self.threaded, self.ready = run, threaded, ready
        self.wanted: Job | None = None
        self.done: Done | None = None
        self.wake = threading.Condition()
        self.stopped = False
        self.thread: threading.Thread | None = None

    def submit(self, job: Job) -> None:
        """Compute ``job`` next (a job still waiting is dropped for it)."""
        if not self.threaded:
            self.finish((job, *self.compute(job)))
            return
        with self.wake:
            self.wanted = job
            if self.thread is None:  # started at the first job: most runs never need one
                self.thread = threading.Thread(target=self.loop, name="plan_worker", daemon=True)
                self.thread.start()
            self.wake.notify()

    def take(self) -> Done | None:
        """The last result since the last call, once: (job, result, failed), failed a line or None."""
        with self.wake:
            done, self.done = self.done, None
        return done

    def stop(self, timeout: float = 2.0) -> bool:
        """Stop the thread after the job it computes; True when it ended within ``timeout``."""
        with self.wake:
            self.stopped, self.wanted = True, None
            self.wake.notify()
        if self.thread is None:
            return True
        self.thread.join(timeout)
        return not self.thread.is_alive()

    def compute(self, job: Job) -> tuple[object, str | None]:
        try:
            return self.run_job(job), None
        except Exception as error:  # noqa: BLE001 - a planner's bug must not end the node's thread
            return None, f"{type(error).__name__}: {error}"

    def finish(self, done: Done) -> None:
        if self.ready is not None:
            self.ready(*done)
            return
        with self.wake:
            self.done = done

    def loop(self) -> None:
        while True:
            with self.wake:
                while self.wanted is None and not self.stopped:
                    self.wake.wait()
                if self.stopped:
                    return
                job, self.wanted = self.wanted, None
            self.finish((job, *self.compute(job)))
