"""realtime_priority (ros/realtime.py): nothing asked at 0; otherwise one line saying what was
granted or refused. Run in a subprocess: a granted SCHED_FIFO must not stay with pytest."""

from __future__ import annotations

import subprocess
import sys


def request(priority: int) -> str:
    code = f"from nao_coop_kinematics.ros.realtime import request_realtime; print(request_realtime({priority}))"
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()


def test_zero_asks_for_nothing():
    assert request(0) == ""


def test_a_priority_is_granted_or_refused_in_one_line():
    line = request(1)
    assert line.startswith("realtime_priority 1: ") and "\n" not in line
    assert ("SCHED_FIFO priority 1 for its" in line) != ("refused SCHED_FIFO" in line)
    assert ("memory locked" in line) != ("refused to lock memory" in line)
    assert ("running on at normal priority" in line) == ("refused" in line)


def test_a_refusal_names_the_reason_and_the_node_runs_on():
    line = request(100)  # above SCHED_FIFO's range: refused whatever the privileges
    assert "the OS refused SCHED_FIFO priority 100 (Invalid argument)" in line
    assert line.endswith("running on at normal priority")
