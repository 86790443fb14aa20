"""The controller's reference buffer: the streamed samples kept by time, a re-planned stretch
replacing what it overlaps, what is past dropped. Pure: the times are passed in."""

from __future__ import annotations

import bisect

import numpy as np

from nao_coop_dynamics.control.control import reference_sample


class ReferenceBuffer:
    """Reference samples (q, qd, qdd stacked in a (3, n) array: one interpolation per cycle) at
    increasing times [s]."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.samples: list[np.ndarray] = []

    def add(self, t: float, sample: np.ndarray) -> None:
        """A sample for time ``t``; one at or before the last replaces everything from ``t`` on
        (a re-planned reference)."""
        if self.times and t <= self.times[-1]:
            cut = bisect.bisect_left(self.times, t)
            del self.times[cut:], self.samples[cut:]
        self.times.append(t)
        self.samples.append(sample)

    def at(self, t: float, tolerance: float) -> np.ndarray | None:
        """The reference for time ``t`` (control.reference_sample, ``tolerance`` past the last
        sample); the samples before the one at or before ``t`` are dropped."""
        k = bisect.bisect_right(self.times, t + 1e-9) - 1
        if k > 0:  # keep the sample at or before t
            del self.times[:k], self.samples[:k]
        return reference_sample(self.times, self.samples, t, tolerance)

    def clear(self) -> None:
        """Everything dropped (a restarted driver: the reference is streamed again for its time line)."""
        self.times.clear()
        self.samples.clear()
