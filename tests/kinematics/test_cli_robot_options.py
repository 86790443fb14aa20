"""cli/robot_options.py: a quick look at a URDF in both forms, with the initial configuration it
picked said on stderr; its mistakes one line each."""

from __future__ import annotations

import json

import pytest

from nao_coop_kinematics.cli.main import main
from nao_coop_kinematics.model.robot_description import example_robot_data_dir

from .robots import description


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_a_quick_look_at_one_arm_used_twice(capsys):
    urdf = str(example_robot_data_dir() / "ur_description/urdf/ur5_robot.urdf")
    argv = ["schemes", "--arm-urdf", urdf, "--tip", "tool0", "--bases", "0 0 0 0 0 0", "1 0 0 0 0 3.14159"]
    code, out, err = run(capsys, *argv, "--format", "json", "--samples", "10")
    assert code == 0 and "initial configuration picked: left_shoulder_pan_joint" in err
    records = json.loads(out)
    assert len(records) == 924 and records[0]["actuated"][0] == "left_shoulder_pan_joint"


def test_a_quick_look_at_one_urdf_with_both_arms(capsys):
    d = description("baxter")
    argv = ["schemes", "--urdf", str(d.source.urdf), "--base", "torso", "--tips", "right_gripper", "left_gripper"]
    code, out, err = run(capsys, *argv, "--samples", "5")
    assert code == 0 and "baxter: 14 joints (7 + 7), mobility 8" in out and "picked" in err


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--urdf", "x.urdf"], "needs --base LINK and --tips"),
        (["--arm-urdf", "x.urdf", "--tip", "t"], "needs --tip LINK and --bases"),
        (["--arm-urdf", "x.urdf", "--tip", "t", "--bases", "0 0 0", "0 0 0 0 0 0"], "the first pose has 3 numbers"),
        (["--arm-urdf", "x.urdf", "--tip", "t", "--bases", "a b c d e f", "0 0 0 0 0 0"], "is not numbers"),
        (["--urdf", "/no/such.urdf", "--base", "b", "--tips", "t1", "t2"], "no such URDF file"),
    ],
)
def test_a_quick_look_mistake_is_one_line(capsys, argv, fragment):
    code, out, err = run(capsys, "schemes", *argv)
    assert code == 2 and out == "" and fragment in err and err.count("\n") == 1, err
