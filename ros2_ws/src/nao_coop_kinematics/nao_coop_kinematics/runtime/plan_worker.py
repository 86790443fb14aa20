"""Recovery plans computed off the kinematics node's callback, on a thread of its own.

A way back for a described pair takes 0.1 to 0.5 s to plan (a closure solve per sample, in
Python); planned in the callback, it stopped the node from answering joint_states for that
long, and a lock-step loop stepped on without a reference meanwhile. The reference holds at
the measured pose while the plan is computed (runtime/reference_keeper.py), and the node takes
the result at its next state. Only the newest job is computed: one superseded while waiting is
dropped, and the keeper drops a result whose reference changed meanwhile. No ROS.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Generic, TypeVar

Job = TypeVar("Job")


class PlanWorker(Generic[Job]):
    """Runs ``run(job)`` on a daemon thread, the newest job first; :meth:`take` gives the results.

    Args:
        run: a job to its result (an exception is caught and given as ``failed``).
        threaded: False runs each job in :meth:`submit` itself (tests).
    """

    def __init__(self, run: Callable[[Job], object], threaded: bool = True):
        self.run_job, self.threaded = run, threaded
        self.wanted: Job | None = None
        self.done: tuple[Job, object, str | None] | None = None
        self.wake = threading.Condition()
        self.stopped = self.computing = False
        self.thread: threading.Thread | None = None

    def submit(self, job: Job) -> None:
        """Compute ``job`` next (a job still waiting is dropped for it)."""
        if not self.threaded:
            self.done = (job, *self.compute(job))
            return
        with self.wake:
            self.wanted = job
            if self.thread is None:  # started at the first job: most runs never need one
                self.thread = threading.Thread(target=self.loop, name="recovery_plans", daemon=True)
                self.thread.start()
            self.wake.notify()

    def take(self) -> tuple[Job, object, str | None] | None:
        """The last result since the last call, once: (job, result, failed), failed a line or None."""
        with self.wake:
            done, self.done = self.done, None
        return done

    @property
    def busy(self) -> bool:
        """A job waits or is being computed."""
        return self.wanted is not None or self.computing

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

    def loop(self) -> None:
        while True:
            with self.wake:
                while self.wanted is None and not self.stopped:
                    self.wake.wait()
                if self.stopped:
                    return
                job, self.wanted = self.wanted, None
                self.computing = True
            result = self.compute(job)
            with self.wake:
                self.computing = False
                self.done = (job, *result)
