"""Which joint_states a node uses: recent and in order. Pure: the times are passed in."""

from __future__ import annotations

from collections.abc import Callable
from enum import StrEnum


class StampVerdict(StrEnum):
    """What :meth:`StampGate.check` says of a stamp."""

    OK = "ok"
    RESTART = "restart"  # time went back with the node's clock: a restarted lock-step driver
    STALE = "stale"
    FROM_THE_FUTURE = "from_the_future"
    OUT_OF_ORDER = "out_of_order"

    @property
    def accepted(self) -> bool:
        return self in (StampVerdict.OK, StampVerdict.RESTART)


class StampGate:
    """Recent (within ``max_age`` of the node's clock, either way) and in order.

    Time going back is taken only when the node's own clock went back too: simulated time
    starting again from 0 (a restarted lock-step driver). A single stamp from the future
    would otherwise make every later state look out of order.
    """

    def __init__(self, max_age: float):
        self.max_age = max_age
        self.last: float | None = None

    def check(self, t: float, now: float) -> StampVerdict:
        """The verdict on a stamp ``t`` at the node's time ``now`` (seconds), nothing changed."""
        if now - t > self.max_age:
            return StampVerdict.STALE
        if t - now > self.max_age:
            return StampVerdict.FROM_THE_FUTURE
        if self.last is not None and t < self.last:
            return StampVerdict.RESTART if now < self.last else StampVerdict.OUT_OF_ORDER
        return StampVerdict.OK

    def accept(self, t: float) -> None:
        self.last = t

    def admit(self, t: float, now: float, warn: Callable[[str, str], None]) -> StampVerdict | None:
        """:meth:`check`, then for a drop ``warn(kind, message)`` and None; otherwise the stamp
        is accepted and its verdict (OK or RESTART) returned."""
        verdict = self.check(t, now)
        if not verdict.accepted:
            warn(f"joint_states/{verdict}", f"joint_states dropped: {self.explain(verdict, t, now)}")
            return None
        self.accept(t)
        return verdict

    def explain(self, kind: str, t: float, now: float) -> str:
        """A sentence on why a stamp was dropped."""
        if kind == StampVerdict.OUT_OF_ORDER:
            return f"joint_states stamp {t:.3f} s is before the last one, {self.last:.3f} s"
        return (
            f"joint_states stamp {t:.3f} s is {abs(now - t):.3f} s from the node's clock {now:.3f} s "
            f"(max_input_age {self.max_age:g} s)"
        )
