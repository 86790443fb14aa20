"""The driver's round trips, joint_states stamp -> the command answering it: the last few
recorded in a ring, their percentiles at the stop. Pure: the durations are passed in."""

from __future__ import annotations

import numpy as np


class RoundTrips:
    """The last ``size`` round trips [s]."""

    def __init__(self, size: int = 1 << 16):
        self.values = np.full(size, np.nan)
        self.count = 0  # recorded so far

    def record(self, seconds: float) -> None:
        self.values[self.count % len(self.values)] = seconds
        self.count += 1

    def summary(self) -> str | None:
        """'p50 .. ms p99 .. ms (last n commands)', or None before the first."""
        timed = self.values[np.isfinite(self.values)]
        if not len(timed):
            return None
        p50, p99 = np.percentile(timed, [50, 99]) * 1e3
        return f"p50 {p50:.3f} ms p99 {p99:.3f} ms (last {len(timed)} commands)"
