"""The scripts of examples/ run as a user runs them, and say what they promise."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import pytest
from sensor_msgs.msg import JointState

REPO = pathlib.Path(__file__).resolve().parents[1]


def run_example(name: str, *args: str, env=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(REPO / "examples" / name), *args], capture_output=True, text=True, timeout=300, env=env
    )


@pytest.mark.parametrize(
    "name, expected",
    [
        ("closure_at_a_configuration.py", "status ok"),
        ("scheme_census.py", "210 schemes, "),
        ("clidm_of_a_trajectory.py", "no. 41 10100-10001: eta"),
    ],
)
def test_core_examples(name, expected):
    result = run_example(name)
    assert result.returncode == 0, result.stderr
    assert expected in result.stdout and "Traceback" not in result.stderr


def test_the_rclpy_client_switches_a_running_suite(suite):
    suite.record(JointState, "joint_states", 10)
    suite.lockstep("kinematics", "controller", "scheme_manager")
    suite.wait_for_nodes("scheme_manager", "controller", "kinematics", "sim_driver")
    # the domain given as make demo prints it, not in the environment
    env = {k: v for k, v in suite.env.items() if k != "ROS_DOMAIN_ID"}
    for _ in range(10):  # the manager answers "no joint_states yet" until its first one
        result = run_example("switch_scheme_client.py", "--domain", suite.env["ROS_DOMAIN_ID"], "41", env=env)
        if "no joint_states" not in result.stdout:
            break
    assert result.returncode == 0, result.stdout + result.stderr
    assert "ok: True" in result.stdout and "10100-10001" in result.stdout


def test_the_client_refuses_a_domain_out_of_range():
    result = run_example("switch_scheme_client.py", "--domain", "500", "41")
    assert result.returncode == 2 and "--domain must be a ROS domain, 0 to 232, got 500" in result.stderr
    assert "Traceback" not in result.stderr
