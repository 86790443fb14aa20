"""Input freshness counted in control cycles. Pure: the times are passed in."""

from __future__ import annotations


class Watchdog:
    """Stale when nothing arrived for ``cycles`` periods of ``period`` seconds."""

    def __init__(self, period: float, cycles: int):
        self.period, self.cycles = period, cycles
        self.last: float | None = None

    def feed(self, now: float) -> None:
        """An input arrived at ``now``."""
        self.last = now

    def stale(self, now: float) -> bool:
        """True once fed and then starved for more than ``cycles`` periods."""
        return self.last is not None and now - self.last > self.cycles * self.period

    def missed_cycles(self, now: float) -> int:
        """Whole periods since the last input (0 before the first)."""
        return 0 if self.last is None else int((now - self.last) / self.period)
