"""realtime_priority and niceness (ros/realtime.py): nothing asked at 0; otherwise one line saying
what was granted, kept or refused; a niceness never raises the priority a node was started with.
Run in a subprocess: a granted SCHED_FIFO or nice value must not stay with pytest."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.ros.realtime import niceness_to_set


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


def nice(niceness: int, started_at: int | None = None) -> tuple[str, list[int]]:
    """request_niceness in a subprocess (the niceness must not stay with pytest): its line, and
    the nice value of every thread of that process afterwards (a DDS-like extra thread too).
    ``started_at``: the child is started under ``nice -n`` that much."""
    code = (
        "import os, threading\n"
        "from nao_coop_kinematics.ros.realtime import request_niceness\n"
        "threading.Thread(target=threading.Event().wait, daemon=True).start()  # alive until exit\n"
        f"print(request_niceness({niceness}))\n"
        "print(*[os.getpriority(os.PRIO_PROCESS, int(t)) for t in os.listdir('/proc/self/task')])\n"
    )
    prefix = [] if started_at is None else ["nice", "-n", str(started_at)]
    out = subprocess.run([*prefix, sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    line, values = out.splitlines()
    return line, [int(v) for v in values.split()]


# (inherited nice value, niceness parameter) -> the nice value set (None: the inherited one stays)
NICENESS_CASES = [
    (0, 0, None),  # 0 asks for nothing
    (5, 0, None),
    (0, 10, 10),  # a lower priority: taken
    (-5, 10, 10),  # started at a higher priority (by root): lowered to the parameter
    (9, 10, 10),
    (10, 10, None),  # already there
    (15, 10, None),  # started lower: never raised back (root could, the OS would not stop it)
    (19, 10, None),  # the newcomer's `nice -n 19`
    (18, 19, 19),
    (19, 19, None),
]


@pytest.mark.parametrize(("inherited", "asked", "expected"), NICENESS_CASES)
def test_niceness_only_ever_lowers_the_priority(inherited, asked, expected):
    assert niceness_to_set(inherited, asked) == expected


@given(st.integers(-20, 19), st.integers(0, 19))
def test_the_nice_value_never_goes_below_the_inherited_one(inherited, asked):
    target = niceness_to_set(inherited, asked)
    assert target is None or (target == asked and target > inherited)
    assert max(inherited, asked if asked > 0 else inherited) == (inherited if target is None else target)


def test_zero_niceness_changes_nothing():
    line, values = nice(0)
    assert line == "" and values == [os.getpriority(os.PRIO_PROCESS, 0)] * len(values)


def test_a_niceness_is_taken_by_every_thread():
    if os.getpriority(os.PRIO_PROCESS, 0) >= 10:
        pytest.skip("pytest itself runs at nice 10 or above: the parameter is not taken (next test)")
    line, values = nice(10)
    assert line.startswith("niceness 10 for its ") and len(values) >= 2
    assert values == [10] * len(values)


def test_a_process_started_niced_keeps_its_niceness():
    """Under ``nice -n 15`` (below it for pytest already at 15-19), niceness 10 is not taken."""
    started = max(15, os.getpriority(os.PRIO_PROCESS, 0))
    line, values = nice(10, started_at=15)
    assert line == f"niceness 10 not taken: started at nice {started}, kept", line
    assert len(values) >= 2 and values == [started] * len(values)


def nice_of(pid: int) -> list[int]:
    """The nice value of every thread of a process (proc(5): field 19 of each task's stat)."""
    values = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/stat") as stat:
            values.append(int(stat.read().rsplit(")", 1)[1].split()[16]))
    return values


@pytest.mark.parametrize("simulated", [False, True], ids=["real_time", "simulated_time"])
def test_a_node_takes_its_niceness_in_real_time_only(tmp_path, simulated):
    """config/suite.yaml gives the scene node niceness 10; on simulated time (a lock-step run
    waits for every node) it is not taken, and the log says so."""
    if os.getpriority(os.PRIO_PROCESS, 0) > 0:
        pytest.skip("pytest itself runs niced")
    from .harness import Suite

    suite = Suite(tmp_path)
    try:
        process = suite.start("nao_coop_kinematics", "scene", *(["use_sim_time:=true"] if simulated else []))
        suite.wait_for(lambda: "running on the events executor" in suite.log("scene"), 60, "the scene node's start")
        suite.wait_for(lambda: "niceness 10" in suite.log("scene"), 10, "its niceness line")
        values = nice_of(process.pid)
        if simulated:
            assert "niceness 10 not taken: on simulated time" in suite.log("scene") and set(values) == {0}
        else:
            assert set(values) == {10}, values
    finally:
        suite.close()
