"""The controller's fallback table kept fresh off the control cycle: computed on a thread of its
own (a table takes 0.2 to 0.5 s, 20 to 50 cycles) at each scheme change, each health change and
every ``period``; the cycle only looks the newest up. Pure (no ROS): times are passed in.

Only the newest request is computed (one superseded while waiting is dropped): a table is for
the scheme in force, and the loop uses no table of another. A change must have held for ``settle``
before its table is asked for: a flood of switches (one every 20 ms) would otherwise keep the
worker computing tables nobody uses, a core's worth of CPU and the GIL away from the cycle; a
motor lost meanwhile has its table computed at once (runtime/fault_loop.py).
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.control.fallbacks import FallbackTable, JointSet, Reference, fallback_table
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.runtime.plan_worker import PlanWorker


@dataclass(frozen=True)
class TableRequest:
    """What a table is computed for: the scheme in force, the reference ahead, the peak torques
    now (0 for a lost motor) and the joints lost (no fallback actuates them)."""

    current: JointSet
    reference: Reference
    peak: np.ndarray
    lost: frozenset[int]

    def key(self) -> tuple:
        """What makes a new table due at once (the reference aside: it is renewed by the period)."""
        return self.current, self.lost, tuple(np.round(self.peak, 9))


def held_reference(t: float, q: np.ndarray) -> Reference:
    """A hold at ``q`` (two samples at rest): the reference when none is buffered."""
    rest = (np.asarray(q, float), np.zeros(len(q)), np.zeros(len(q)))
    return [(t, rest), (t + 1.0, rest)]


class FallbackWorker:
    """Computes tables on a daemon thread (runtime/plan_worker.py in nao_coop_kinematics), the newest
    request first, and hands each to ``ready``.

    Args:
        compute: a request to its table (control/fallbacks.fallback_table with the suite's model).
        ready: called with each table, on the worker's thread (an attribute set: the GIL makes it atomic).
        period: a table older than this is renewed for the reference ahead [s].
        threaded: False computes in the caller's thread (tests, and the first table at start).
        settle: a changed scheme, health or peak is asked for once it has held this long [s].
    """

    def __init__(
        self,
        compute: Callable[[TableRequest], FallbackTable],
        ready: Callable[[FallbackTable], None],
        period: float,
        threaded: bool = True,
        settle: float = 0.0,
    ):
        self.compute, self.ready, self.period, self.settle = compute, ready, period, settle
        self.changed: tuple | None = None  # a changed key, and since when it has been asked for
        self.changed_since = 0.0
        self.last_key: tuple | None = None
        self.last_at = -float("inf")
        self.failures = 0
        self.error: str | None = None  # the last computation's failure, one line
        # one computation at a time: a table computed at once (fault_loop) shares the model's data with the thread's
        self.computing = threading.Lock()
        self.worker = PlanWorker(self.locked_compute, threaded, ready=self.finished)

    def due(self, request: TableRequest, now: float) -> bool:
        """A new table is due: the scheme, the lost joints or the peaks changed and held ``settle``,
        or ``period`` passed."""
        key = request.key()
        if key == self.last_key:
            self.changed = None  # back before it held: a change starts again from here
            return now - self.last_at >= self.period
        if key != self.changed:
            self.changed, self.changed_since = key, now
        return now - self.changed_since >= self.settle

    def compute_now(self, request: TableRequest, now: float) -> None:
        """A table computed in the caller's thread (the first, at start: the loop never runs without
        one; a lost motor's when none is for the scheme in force), after the thread's computation under way."""
        self.last_key, self.last_at = request.key(), now
        self.work(request)

    def request(self, request: TableRequest, now: float) -> bool:
        """Ask for a table when one is due (see :meth:`due`); True when asked."""
        if not self.due(request, now):
            return False
        self.last_key, self.last_at = request.key(), now
        self.worker.submit(request)
        return True

    def work(self, request: TableRequest) -> None:
        self.finished(request, *self.worker.compute(request))

    def locked_compute(self, request: TableRequest) -> FallbackTable:
        with self.computing:
            return self.compute(request)

    def finished(self, request: TableRequest, table: FallbackTable | None, failed: str | None) -> None:
        """A table computed, or its failure (one line, an exception's type and text)."""
        if failed is not None:
            self.failures += 1
            self.error = f"fallback table for {request.current} not computed: {failed}"
            return
        self.error = None
        self.ready(table)

    def stop(self, timeout: float = 5.0) -> bool:
        """End the thread (at the node's shutdown); a table being computed is finished first,
        for up to ``timeout`` s (a supervisor escalates to SIGTERM after 5 s: launch does).

        Returns:
            True when the thread has ended (or there is none). False: it is still computing,
            and the process must not finalize the interpreter under it: a daemon thread inside
            the compiled kernel (the GIL released) is then ended by pthread_exit through C++
            frames, which aborts the process (exit -6). ros/runner.py ends such a process with
            os._exit after its clean-up.
        """
        return self.worker.stop(timeout)


def table_computer(
    dynamics: ClosedLoopDynamics,
    redundant: RedundantDynamics | None,
    census: AdmissibleSchemes,
    joint_names: Sequence[str],
    margin: Callable[[], float],
) -> Callable[[TableRequest], FallbackTable]:
    """The suite's :func:`fallback_table` for a request: the census' cooperative schemes as
    candidates, ``margin()`` read at each table (a live parameter)."""

    def compute(request: TableRequest) -> FallbackTable:
        return fallback_table(
            dynamics,
            request.current,
            census.cooperative,
            census.admissible,
            request.reference,
            margin(),
            request.peak,
            redundant,
            request.lost,
            joint_names,
        )

    return compute
