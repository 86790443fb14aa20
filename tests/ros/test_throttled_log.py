"""ThrottledLog (ros/throttled_log.py): one line per kind per period, the suppressed ones counted
and reported with the next line; every call counted."""

from __future__ import annotations

import pytest
import rclpy
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.node import Node

from nao_coop_kinematics.ros import throttled_log
from nao_coop_kinematics.ros.throttled_log import ThrottledLog


class Logger:
    def __init__(self):
        self.lines: list[tuple[str, str]] = []

    def warning(self, line: str) -> None:
        self.lines.append(("warning", line))

    def info(self, line: str) -> None:
        self.lines.append(("info", line))


class FakeNode:
    def __init__(self):
        self.logger = Logger()

    def get_logger(self) -> Logger:
        return self.logger


class Clock:
    def __init__(self, now: float = 0.0):
        self.now = now

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def clock(monkeypatch):
    c = Clock(1000.0)
    monkeypatch.setattr(throttled_log.time, "monotonic", c)
    return c


def test_one_line_a_period_and_the_suppressed_count_with_the_next(clock):
    node = FakeNode()
    log = ThrottledLog(node, period=2.0)
    log.warn("joint_states/not_finite", "dropped")
    for _ in range(3):
        clock.now += 0.5
        log.warn("joint_states/not_finite", "dropped")
    clock.now += 0.6  # 2.1 s after the first line
    log.warn("joint_states/not_finite", "dropped again")
    assert node.logger.lines == [
        ("warning", "[joint_states/not_finite] dropped"),
        ("warning", "[joint_states/not_finite] dropped again (3 more since the last report)"),
    ]
    assert log.counts == {"joint_states/not_finite": 5} and log.suppressed == {}


def test_kinds_are_throttled_apart_and_info_logs_at_info(clock):
    node = FakeNode()
    log = ThrottledLog(node)
    log.warn("a/x", "one")
    log.info("switch", "two")
    log.warn("a/y", "three")
    log.info("switch", "four")  # same kind, same instant: suppressed
    assert node.logger.lines == [("warning", "[a/x] one"), ("info", "[switch] two"), ("warning", "[a/y] three")]
    assert log.counts == {"a/x": 1, "switch": 2, "a/y": 1} and log.suppressed == {"switch": 1}


# a sequence of (kind, seconds since the previous call)
CALLS = st.lists(
    st.tuples(st.sampled_from(["a/x", "a/y", "event"]), st.floats(min_value=0.0, max_value=3.0)), max_size=60
)


@settings(deadline=None)
@given(calls=CALLS, period=st.floats(min_value=0.1, max_value=2.5))
def test_counting_over_random_times(calls, period):
    """Against a model: a kind logs when a period has passed since its last line; each line
    reports the calls suppressed since; lines + suppressed = calls, kind by kind."""
    clock = Clock(50.0)
    original = throttled_log.time.monotonic
    throttled_log.time.monotonic = clock
    try:
        node = FakeNode()
        log = ThrottledLog(node, period=period)
        last: dict[str, float] = {}
        pending: dict[str, int] = {}
        expected = []
        for kind, dt in calls:
            clock.now += dt
            if kind not in last or clock.now - last[kind] >= period:
                extra = pending.pop(kind, 0)
                expected.append(f"[{kind}] m" + (f" ({extra} more since the last report)" if extra else ""))
                last[kind] = clock.now
            else:
                pending[kind] = pending.get(kind, 0) + 1
            log.warn(kind, "m")
    finally:
        throttled_log.time.monotonic = original
    assert [line for _, line in node.logger.lines] == expected
    assert log.suppressed == pending
    for kind in {k for k, _ in calls}:
        told = [line for _, line in node.logger.lines if line.startswith(f"[{kind}]")]
        reported = sum(1 + int(line.split("(")[1].split()[0]) if "(" in line else 1 for line in told)
        assert reported + log.suppressed.get(kind, 0) == log.counts[kind] == sum(k == kind for k, _ in calls)


def test_a_real_node_takes_both_severities_for_one_kind():
    """rclpy refuses two severities from one call site: warn and info log from two."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = Node("throttled_log_probe", context=context)
        log = ThrottledLog(node, period=0.0)
        for _ in range(2):
            log.warn("kind", "a warning")
            log.info("kind", "an event")
        assert log.counts == {"kind": 4} and log.suppressed == {}
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
