"""A sequence of planned reference paths on one time axis, holding at rest at the end. Pure."""
from __future__ import annotations

import numpy as np

from .reference import ReferencePath


class Timeline:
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
        return self.segments[-1][1].q[-1] if self.segments else self.q_rest

    def append(self, start: float, path: ReferencePath) -> None:
        self.segments.append((start, path))

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        for start, path in reversed(self.segments):
            if t >= start - 1e-12:
                return path.sample(t - start)
        return self.q_rest, np.zeros(10), np.zeros(10)

    def at_rest(self, t: float) -> bool:
        end = self.end_time
        return end is None or t >= end - 1e-12

    def prune(self, t: float) -> None:
        """Forget segments that ended before t (keeping the last, which holds)."""
        while len(self.segments) > 1 and self.segments[1][0] <= t:
            self.segments.pop(0)
