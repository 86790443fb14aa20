"""Running nodes (ros/runner.py), in this process: spin until SIGINT or SIGTERM and close,
several nodes composed on the first one's executor, and a bad parameter or ROS argument as one
line and exit code 2 with the nodes built before it closed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading

import pytest
import rclpy
from rclpy.node import Node

from nao_coop_kinematics.ros.runner import run_node, run_nodes

from .harness import wait_for

# A child process runs the nodes (a signal stops the whole process: rclpy's handlers, installed
# once per process, are the runner's to take down). Its nodes print what the runner does to them.
CHILD = """
import sys
import rclpy
from rclpy.node import Node
from nao_coop_kinematics.ros.runner import run_nodes


class Probe(Node):
    def __init__(self, name, executor=None, close_error=None, busy=0.0):
        super().__init__(name)
        self.close_error, self.busy = close_error, busy
        if executor is not None:
            self.declare_parameter("executor", executor)
        self.health = Report(name)
        self.ticks = 0
        self.create_timer(0.01, self.tick)

    def tick(self):
        self.ticks += 1
        if self.ticks == 3:
            print("spinning", self.get_name(), flush=True)
        if self.busy:  # a long callback, in Python bytecode (a plant step): where a signal lands
            import time
            end = time.perf_counter() + self.busy
            while time.perf_counter() < end:
                pass

    def close(self):
        print("close", self.get_name(), flush=True)
        if self.close_error:
            raise RuntimeError(self.close_error)
        if self.get_name() == "runner_abandons":  # a worker thread that did not end in time
            import atexit, threading, time
            threading.Thread(target=time.sleep, args=(60,), daemon=True).start()
            atexit.register(lambda: print("finalized", flush=True))  # not reached: os._exit
            self.abandoned_threads = True


class Report:
    def __init__(self, name):
        self.name = name

    def report(self):
        return "published " + self.name + " 0"


def wire(nodes):
    print("wired", *(n.get_name() for n in nodes), "ticks", sum(n.ticks for n in nodes), flush=True)


scenario = sys.argv[1]
if scenario == "one":
    factories = [("", lambda: Probe("runner_one"))]
elif scenario == "composed":
    factories = [("first", lambda: Probe("runner_first")), ("second", lambda: Probe("runner_second", "events"))]
elif scenario == "busy":
    factories = [("", lambda: Probe("runner_busy", "events", busy=0.05))]
elif scenario == "abandons":
    factories = [("", lambda: Probe("runner_abandons"))]
else:
    factories = [("a", lambda: Probe("runner_a")), ("b", lambda: Probe("runner_b", close_error="the bag is gone"))]
sys.exit(run_nodes(factories, args=[], wire=wire))
"""


def run_child(scenario: str, sig=signal.SIGINT) -> tuple[int, str]:
    """The child's exit code and its output, stopped by ``sig`` once a node's timer ticks."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, scenario], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env
    )
    lines: list[str] = []
    try:
        reader = threading.Thread(target=lambda: lines.extend(child.stdout), daemon=True)
        reader.start()
        wait_for(lambda: any(line.startswith("spinning") for line in lines), 60, "the nodes spinning")
        child.send_signal(sig)
        code = child.wait(timeout=30)
        reader.join(timeout=10)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    return code, "".join(lines)


@pytest.fixture(autouse=True)
def shut_down():
    yield
    rclpy.try_shutdown()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["sigint", "sigterm"])
def test_a_node_spins_until_a_signal_then_closes_and_reports(sig):
    code, out = run_child("one", sig)
    assert code == 0, out
    lines = out.splitlines()
    assert "close runner_one" in lines and "runner_one: published runner_one 0" in lines
    assert lines.index("close runner_one") < lines.index("runner_one: published runner_one 0")
    assert "running on the single_threaded executor" in out and "Traceback" not in out


@pytest.mark.parametrize("attempt", range(3))
def test_a_sigint_during_a_long_callback_ends_it_quietly(attempt):
    """Ctrl-C while a callback runs (a 50 ms one, nearly always under way): rclpy's handler stops
    the spin, and no KeyboardInterrupt cuts the callback (the EventsExecutor logged that FATAL,
    with a traceback)."""
    code, out = run_child("busy")
    assert code == 0, out
    assert "Traceback" not in out and "FATAL" not in out and "close runner_busy" in out, out


def test_composed_nodes_are_wired_spun_by_the_first_s_executor_and_closed_last_first():
    code, out = run_child("composed")
    assert code == 0, out
    lines = out.splitlines()
    assert "wired runner_first runner_second ticks 0" in lines  # wired once both are built, before the spin
    assert lines.index("close runner_second") < lines.index("close runner_first")
    assert "running on the single_threaded executor with runner_second composed" in out
    assert "runner_second asks for the events executor: composed, it runs on runner_first's (single_threaded)" in out


def test_a_node_that_fails_to_close_is_one_line_and_the_others_still_close():
    code, out = run_child("close_fails")
    assert code == 0, out
    lines = out.splitlines()
    assert "runner_b: could not close cleanly: RuntimeError: the bag is gone" in lines
    assert lines.index("close runner_b") < lines.index("close runner_a") and "Traceback" not in out


def test_a_node_with_a_thread_still_in_its_work_ends_the_process_after_the_clean_up():
    """Not by finalizing the interpreter under the thread (an abort in compiled code): os._exit,
    after every close, the report and the shutdown, with exit code 0."""
    code, out = run_child("abandons")
    assert code == 0, out
    assert "close runner_abandons" in out and "runner_abandons: published runner_abandons 0" in out
    assert "finalized" not in out and "Traceback" not in out


class Probe(Node):
    """A node that records its close."""

    def __init__(self, name, events):
        super().__init__(name)
        self.events = events

    def close(self):
        self.events.append(f"close {self.get_name()}")


@pytest.mark.parametrize("several", [False, True], ids=["one node", "composed"])
def test_a_bad_parameter_is_one_line_exit_2_and_the_nodes_built_before_are_closed(capfd, several):
    events: list[str] = []

    def bad():
        raise ValueError("parameter kp: -5.0 is outside (0, 1e4]")

    factories = [("first", lambda: Probe("runner_built", events))] if several else []
    factories.append(("second", bad))
    assert run_nodes(factories, args=[]) == 2
    out, _ = capfd.readouterr()
    assert out == f"error: {'second: ' if several else ''}parameter kp: -5.0 is outside (0, 1e4]\n"
    assert events == (["close runner_built"] if several else []) and not rclpy.ok()


def test_a_bad_ros_argument_is_one_line_without_rcl_s_source_locations(capfd, tmp_path):
    missing = tmp_path / "absent.yaml"
    assert run_node(lambda: pytest.fail("no node is built"), args=["--ros-args", "--params-file", str(missing)]) == 2
    out, _ = capfd.readouterr()
    assert out.startswith("error: bad ROS arguments: ") and out.count("\n") == 1
    assert ", at /" not in out and not rclpy.ok()


def test_sigint_while_a_node_is_being_built_is_a_clean_exit():
    events: list[str] = []

    def interrupted():
        raise KeyboardInterrupt

    assert run_nodes([("first", lambda: Probe("runner_early", events)), ("second", interrupted)], args=[]) == 0
    assert events == ["close runner_early"] and not rclpy.ok()
