"""One warning per kind of problem per period, counted: what /diagnostics reports."""

from __future__ import annotations

import time

from rclpy.node import Node

from nao_coop_kinematics.runtime.log_line import LogLine, Severity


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
        line = self._admit(kind, message)
        if line is not None:
            self.node.get_logger().warning(line)

    def info(self, kind: str, message: str) -> None:
        """Count an event of ``kind`` and log it at INFO, throttled like :meth:`warn`."""
        line = self._admit(kind, message)
        if line is not None:
            # a line of its own: rclpy refuses two severities from one call site
            self.node.get_logger().info(line)

    def emit(self, line: LogLine) -> None:
        """A core's line: throttled and counted under its kind, or a plain line when it has none."""
        if line.kind is not None and line.severity == Severity.WARN:
            self.warn(line.kind, line.text)
        elif line.kind is not None:
            self.info(line.kind, line.text)
        elif line.severity == Severity.ERROR:  # each severity on a line of its own (see info)
            self.node.get_logger().error(line.text)
        elif line.severity == Severity.WARN:
            self.node.get_logger().warning(line.text)
        else:
            self.node.get_logger().info(line.text)

    def _admit(self, kind: str, message: str) -> str | None:
        """Count; the line to log, or None when this kind was logged less than a period ago."""
        self.counts[kind] = self.counts.get(kind, 0) + 1
        now = time.monotonic()
        if now - self.last.get(kind, -1e9) < self.period:
            self.suppressed[kind] = self.suppressed.get(kind, 0) + 1
            return None
        extra = self.suppressed.pop(kind, 0)
        self.last[kind] = now
        return f"[{kind}] {message}" + (f" ({extra} more since the last report)" if extra else "")
