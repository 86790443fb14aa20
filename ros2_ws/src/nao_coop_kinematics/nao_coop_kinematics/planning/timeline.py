"""A sequence of planned reference paths on one time axis, holding at rest at the end. Pure."""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.planning.reference import ReferencePath


class Timeline:
    """Reference paths one after the other, each from its start time; before the first and
    after the last the reference holds at rest (``q_rest``, then the last path's end)."""

    def __init__(self, q_rest: np.ndarray):
        self.segments: list[tuple[float, ReferencePath]] = []  # (start time, path)
        self.q_rest = np.array(q_rest, float)

    @property
    def end_time(self) -> float | None:
        if not self.segments:
            return None
        start, path = self.segments[-1]
        return start + path.duration

    def end_configuration(self) -> np.ndarray:
        """Where the reference comes to rest."""
        return self.segments[-1][1].q[-1] if self.segments else self.q_rest

    def append(self, start: float, path: ReferencePath) -> None:
        self.segments.append((start, path))

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) at time t."""
        for start, path in reversed(self.segments):
            if t >= start - 1e-12:
                return path.sample(t - start)
        return self.q_rest, np.zeros_like(self.q_rest), np.zeros_like(self.q_rest)

    def at_rest(self, t: float) -> bool:
        end = self.end_time
        return end is None or t >= end - 1e-12

    def prune(self, t: float) -> None:
        """Forget segments that ended before t (keeping the last, which holds)."""
        while len(self.segments) > 1 and self.segments[1][0] <= t:
            self.segments.pop(0)

    def remaining(self, t: float, step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The reference from t to where it comes to rest, every ``step`` seconds and at each
        path's start and end (where a move turns, or rests at a possibly singular pose).

        Returns:
            (times (n,), q (n, 10), qd (n, 10), qdd (n, 10)).
        """
        end = max(t, self.end_time if self.end_time is not None else t)
        times = set(np.arange(t, end, step).tolist()) | {t, end}
        for start, path in self.segments:
            times |= {s for s in (start, start + path.duration) if t <= s <= end}
        ordered = np.array(sorted(times))
        samples = [self.sample(s) for s in ordered]
        return ordered, *(np.array([sample[i] for sample in samples]) for i in range(3))
