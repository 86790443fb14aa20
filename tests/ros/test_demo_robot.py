"""``nao-coop demo --robot R`` on two SO-101s and on Baxter, in lock-step: every node runs the
described robot, the demo moves along its first closed motion, switches live to the scheme next
easiest to hold, tracks within issue 25's 5 mrad, and the bag, the summary and the plot name
the URDF's joints; the bag holds the scene of the robot's own meshes; bad robot options are
refused in one line before anything starts."""

from __future__ import annotations

import json

import pytest

from nao_coop_dynamics.bags.reader import read_messages
from nao_coop_dynamics.cli.demo import robot_switch
from nao_coop_kinematics.runtime.suite_robot import load_described_robot
from ros.demo_runner import demo


@pytest.mark.parametrize(("name", "engine"), [("so101_pair", "exact"), ("baxter", "mujoco")])
def test_the_demo_runs_a_described_robot(tmp_path, name, engine):
    result = demo(tmp_path, "--robot", name, "--lockstep", "--engine", engine)
    assert result.returncode == 0, result.stdout + result.stderr
    run = tmp_path / "run"
    summary = json.loads((run / "summary.json").read_text())
    target = robot_switch(name)
    assert summary["robot"] == name and summary["switch"]["ok"] and summary["switch"]["to"] == target
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    assert summary["run"]["tracking_error_rms"] < 5e-3 and summary["run"]["answered_share"] > 0.99
    assert summary["run"]["closure_residual_max"] < 1e-9
    assert [item["mask"] for item in summary["run"]["switches"]] == [target]
    robot = load_described_robot(name)
    messages = list(read_messages(run / "bag"))
    states = [m for topic, _, m in messages if topic.endswith("joint_states") and "passive" not in topic]
    assert states and list(states[-1].name) == list(robot.joint_names)
    # the scene node drew the robot itself: its URDF's meshes, in its base link
    scenes = [m for topic, _, m in messages if topic.endswith("nao_coop/scene")]
    assert scenes and {k.header.frame_id for k in scenes[-1].markers} == {robot.pair.reduced.base}
    assert any(k.mesh_resource.startswith("package://") for k in scenes[-1].markers)
    assert (run / "plot.png").stat().st_size > 10_000
    assert f"switch to {target} at 2.5" in result.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--robot", "so101_pair", "--motor-fault", "shoulder_pan:1.0"), "--motor-fault: the controller detects"),
        (("--robot", "no_such_robot"), "--robot no_such_robot"),
    ],
)
def test_bad_robot_options_are_refused_in_one_line(tmp_path, args, message):
    result = demo(tmp_path, *args)
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "run").exists()
