"""What a node dropped and published, on /diagnostics and at shutdown."""

from __future__ import annotations

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.impl.implementation_singleton import rclpy_implementation
from rclpy.node import Node

from nao_coop_kinematics.ros.throttled_log import ThrottledLog

RCLError = rclpy_implementation.RCLError


class CountedPublisher:
    """A publisher that counts what it sent: the soak compares the counts with the bag."""

    def __init__(self, publisher):
        self.publisher, self.count = publisher, 0

    def publish(self, msg) -> None:
        # counted first: a signal between the two must not hide a message that was sent (a
        # failed publish raises anyway)
        self.count += 1
        try:
            self.publisher.publish(msg)
        except RCLError:
            if rclpy.ok():
                raise
            # SIGINT shut the context down while a callback ran (the EventsExecutor would log
            # it as FATAL with a traceback): the message was not sent, the node is stopping
            self.count -= 1

    def __getattr__(self, name: str):
        return getattr(self.publisher, name)


class Health:
    """What a node has dropped (by kind, from its ThrottledLog) and published (by topic), on
    ``/diagnostics`` (diagnostic_msgs/DiagnosticArray) every ``period`` of steady time, and
    printed at shutdown. A robotics lab's monitors (rqt_runtime_monitor, aggregators) read it."""

    def __init__(self, node: Node, log: ThrottledLog, period: float = 1.0):
        self.node, self.log = node, log
        self.publishers: dict[str, CountedPublisher] = {}
        self.error: str | None = None  # a fault the node cannot make good (a lost motor): level ERROR
        self.diagnostics_pub = node.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.timer = node.create_timer(period, self.publish, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def publisher(self, msg_type, topic: str, qos) -> CountedPublisher:
        """A counted publisher of the node."""
        counted = CountedPublisher(self.node.create_publisher(msg_type, topic, qos))
        self.publishers[counted.topic_name] = counted
        return counted

    def values(self) -> dict[str, int]:
        """The counts: ``dropped topic/kind``, ``warned kind`` (events), ``published topic``."""
        out = {f"{'dropped' if '/' in kind else 'warned'} {kind}": n for kind, n in sorted(self.log.counts.items())}
        out.update({f"published {topic}": p.count for topic, p in sorted(self.publishers.items())})
        return out

    def publish(self) -> None:
        dropped = sum(n for kind, n in self.log.counts.items() if "/" in kind)
        level = DiagnosticStatus.ERROR if self.error else DiagnosticStatus.WARN if dropped else DiagnosticStatus.OK
        status = DiagnosticStatus(
            level=level,
            name=self.node.get_fully_qualified_name(),
            hardware_id="nao_t14",
            message=self.error or (f"{dropped} inputs dropped" if dropped else "ok"),
            values=[KeyValue(key=k, value=str(v)) for k, v in self.values().items()],
        )
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.node.get_clock().now().to_msg()
        self.diagnostics_pub.publish(array)

    def report(self) -> str:
        """The counts in one line."""
        return "; ".join(f"{k} {v}" for k, v in self.values().items())
