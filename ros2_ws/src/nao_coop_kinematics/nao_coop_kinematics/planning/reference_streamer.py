"""The reference a kinematics node streams: one sample per control step on the measured time
axis, ``lookahead`` steps ahead of the last measured time. Pure: the measured times are passed in.

Sample ``k`` is for ``t0 + k dt``, ``t0`` the first measured time; each measured time ``t``
makes every sample up to ``floor((t - t0) / dt) + lookahead`` due. The node's time ("now", where
goals start and the plan is published from) is the measured time at which the next sample falls due.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from nao_coop_kinematics.planning.reference import ReferencePath
from nao_coop_kinematics.planning.timeline import Timeline

Sample = tuple[np.ndarray, np.ndarray, np.ndarray]  # (q, qd, qdd), MDH


class ReferenceStreamer:
    """The planned timeline and where its stream is.

    Args:
        q_rest: where the reference holds before any path and after a restart (the grasp).
        dt: the control step [s].
        lookahead: samples streamed ahead of the measured time (>= 1).
        passive_rate: most passive-joint solves per second of measured time (0: at every state).
    """

    def __init__(self, q_rest: np.ndarray, dt: float, lookahead: int, passive_rate: float = 0.0):
        self.q_rest = np.array(q_rest, float)
        self.dt, self.lookahead, self.passive_rate = dt, lookahead, passive_rate
        self.timeline = Timeline(self.q_rest)
        self.t0: float | None = None  # the first measured time: sample 0's
        self.next_k = 0  # the next sample to stream
        self.passive_slot: int | None = None

    def reset(self) -> None:
        """Time went back (a restarted driver, simulated time from 0): start again at rest."""
        self.t0, self.next_k, self.passive_slot = None, 0, None
        self.timeline = Timeline(self.q_rest)

    def begin(self, t: float) -> bool:
        """A measured time; True when it is the first (the stream starts there)."""
        if self.t0 is not None:
            return False
        self.t0 = t
        return True

    def now(self) -> float:
        """The node's time: the measured time at which the next sample falls due (0 before the start)."""
        if self.t0 is None:
            return 0.0
        return self.t0 + (self.next_k - self.lookahead) * self.dt

    def start_time(self) -> float:
        """When a new path starts: now, or when the timeline comes to rest if later."""
        now = self.now()
        return max(now, self.timeline.end_time or now)

    def due(self, t: float) -> list[tuple[float, Sample]]:
        """The samples to stream at measured time ``t`` (after :meth:`begin`), each (stamp, sample);
        the paths that ended before ``t`` are forgotten."""
        horizon = int(np.floor((t - self.t0) / self.dt + 1e-9)) + self.lookahead
        samples = []
        while self.next_k <= horizon:
            stamp = self.t0 + self.next_k * self.dt
            samples.append((stamp, self.timeline.sample(stamp)))
            self.next_k += 1
        self.timeline.prune(t)
        return samples

    def passive_due(self, t: float) -> bool:
        """Whether the passive joints are solved at measured time ``t``: at every state, or the
        first of each ``1 / passive_rate`` slot of measured time."""
        slot = None if self.passive_rate == 0.0 else int((t - self.t0) * self.passive_rate + 1e-6)
        if slot is not None and slot == self.passive_slot:
            return False
        self.passive_slot = slot
        return True

    def tracking_error(self, t: float, q: np.ndarray, actuated) -> float:
        """The largest distance of the ``actuated`` joints of ``q`` from the reference at ``t`` [rad]."""
        return float(np.abs(self.timeline.sample(t)[0][actuated] - q[actuated]).max())

    def append(self, path: ReferencePath) -> float:
        """Follow the timeline with ``path`` from :meth:`start_time`; returns that start."""
        start = self.start_time()
        self.timeline.append(start, path)
        return start

    def plan_demo(self, start: float, plan: Callable[[np.ndarray, np.ndarray], ReferencePath], goals) -> None:
        """The demo trajectory from ``start``: one planned move to each actuated-joint goal in turn.

        Raises:
            PlanningError: a move cannot be planned (the moves before it stay).
        """
        q = self.q_rest
        for goal in goals:
            path = plan(q, goal)
            self.timeline.append(start, path)
            start += path.duration
            q = path.q[-1]

    def restart(self, q: np.ndarray, path: ReferencePath | None = None) -> float:
        """Replace the reference from the next sample on: at rest at ``q``, then ``path`` if any.
        The samples already streamed ahead are streamed again (the controller drops what a
        re-planned reference overlaps).

        Returns:
            The time of that next sample (the path's start).
        """
        self.next_k = max(0, self.next_k - self.lookahead) + 1
        self.timeline = Timeline(q)
        start = self.t0 + self.next_k * self.dt
        if path is not None:
            self.timeline.append(start, path)
        return start

    def remaining(self, step: float):
        """The plan ahead from now (Timeline.remaining)."""
        return self.timeline.remaining(self.now(), step)
