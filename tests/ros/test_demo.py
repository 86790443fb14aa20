"""``nao-coop demo`` (make demo): timed by simulated time, and stopped at once by a node that exits."""

from __future__ import annotations

import json

import pytest

from ros.demo_runner import demo
from ros.real_time import assert_kept, assert_tracked, overload_lines, summary_shortfalls


def test_lockstep_demo_switches_and_stops_on_simulated_time(tmp_path):
    result = demo(tmp_path, "--lockstep")
    assert result.returncode == 0, result.stdout + result.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    # the switch is requested once 2.5 s of simulated time have passed, at the first state after
    # (lock-step runs faster than real time: the demo's probe sees the simulated clock a few steps late)
    assert summary["switch"]["ok"] and 2.5 <= summary["switch"]["requested_at_s"] < 2.5 + 0.15
    # the run covers the whole demo trajectory (4 moves of 1.5 s, config/suite.yaml) and 1.5 s at rest
    assert summary["simulated_s"] >= 7.5 and summary["run"]["duration_s"] >= 7.0
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    assert "switch to 10100-10001 at 2.5" in result.stdout and "lock-step" in result.stdout


def test_a_node_that_exits_stops_the_demo_with_its_log(tmp_path):
    # the controller refuses a gain out of its declared range and exits at start-up
    result = demo(tmp_path, "--separate", extra_params="/**/controller:\n  ros__parameters:\n    kp: -5.0\n")
    assert result.returncode == 1
    assert "demo stopped: the controller node exited (code 2)" in result.stderr, result.stderr
    assert "kp" in result.stderr and "timed out" not in result.stderr and "Traceback" not in result.stderr


def test_the_composed_demo_runs_the_driver_and_the_controller_in_one_process(tmp_path):
    result = demo(tmp_path, "--engine", "exact", "--no-scene")  # composed by default
    path = tmp_path / "run" / "summary.json"
    assert path.exists(), result.stdout + result.stderr
    summary = json.loads(path.read_text())
    assert summary["composed"]
    assert set(summary["exit_codes"]) == {"recorder", "scheme_manager", "kinematics", "control_loop"}
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    run = summary["run"]
    logs = [path.read_text() for path in (tmp_path / "run" / "logs").glob("*.log")]
    shortfalls = summary_shortfalls(run, 100.0) + overload_lines(logs)
    # the live switch is checked against the measured pose: arms left off the reference by a
    # late loop can need more than the peak torque, and the demo then refuses it (and exits 1)
    switched = summary["switch"]["ok"]
    assert result.returncode == (0 if switched else 1), result.stdout + result.stderr
    assert_kept(switched, f"the live switch refused ({summary['switch'].get('message', '')})", shortfalls)
    assert_tracked(run["tracking_error_rms"], 5e-3, shortfalls)
    log = (tmp_path / "run" / "logs" / "control_loop.log").read_text()
    assert "running on the events executor with sim_driver composed" in log
    # in real time each state and each command is handed over in-process, and answered once: a DDS
    # copy taken as a second state would be dropped as out of order, or answered twice
    assert "joint_states and commands handed over in-process, then published" in log
    assert "joint_states dropped" not in log and "command dropped" not in log
    assert run["commands"] <= run["joint_states"]
    if not shortfalls:  # a loop that kept real time answered every state
        assert run["commands"] > 500 and run["answered_share"] > 0.99, run
    assert "sim_driver: command round trip p50" in log


@pytest.mark.parametrize("node, bad", [("controller", "kp: -5.0"), ("sim_driver", "stale_damping: -1.0")])
def test_a_bad_parameter_of_either_composed_node_stops_the_demo_with_one_line(tmp_path, node, bad):
    # the driver is built second: the controller built before it is closed and destroyed first
    result = demo(tmp_path, extra_params=f"/**/{node}:\n  ros__parameters:\n    {bad}\n")
    assert result.returncode == 1
    assert "demo stopped: the control_loop node exited (code 2)" in result.stderr, result.stderr
    assert f"error: {node}: parameter {bad.split(':')[0]}" in result.stderr and "Traceback" not in result.stderr
