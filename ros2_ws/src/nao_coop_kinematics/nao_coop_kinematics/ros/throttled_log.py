"""One warning per kind of problem per period, counted: what /diagnostics reports."""
from __future__ import annotations

import time

from rclpy.node import Node


class ThrottledLog:
    """One log line per kind of problem per period, with the count of the suppressed ones.

    Kinds with a slash (``topic/kind``) are dropped inputs; the others are events (a failed
    step, a saturation, a switch). Every call is counted in :attr:`counts`.
    """

    def __init__(self, node: Node, period: float = 2.0):
        self.node, self.period = node, period
        self.last: dict[str, float] = {}
        self.suppressed: dict[str, int] = {}
        self.counts: dict[str, int] = {}

    def warn(self, kind: str, message: str) -> None:
        """Count a problem of ``kind`` and log it at WARN unless one was logged this period."""
        self._log(kind, message, self.node.get_logger().warning)

    def info(self, kind: str, message: str) -> None:
        """Count an event of ``kind`` and log it at INFO, throttled like :meth:`warn`."""
        self._log(kind, message, self.node.get_logger().info)

    def _log(self, kind: str, message: str, write) -> None:
        self.counts[kind] = self.counts.get(kind, 0) + 1
        now = time.monotonic()
        if now - self.last.get(kind, -1e9) >= self.period:
            extra = self.suppressed.pop(kind, 0)
            suffix = f" ({extra} more since the last report)" if extra else ""
            write(f"[{kind}] {message}{suffix}")
            self.last[kind] = now
        else:
            self.suppressed[kind] = self.suppressed.get(kind, 0) + 1
