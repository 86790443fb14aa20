"""cli/robot_options.py: a quick look at a URDF in both forms, with the initial configuration it
picked said on stderr; its mistakes one line each."""

from __future__ import annotations

import json

import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.main import main
from nao_coop_kinematics.model.robot_description import example_robot_data_dir

from .robots import description

run = runner(main)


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


def test_a_config_file_reaches_the_nodes_through_their_config_directory(tmp_path, monkeypatch):
    import argparse
    import os

    from nao_coop_kinematics.cli.robot_options import nodes_config
    from nao_coop_kinematics.model.config_io import config_dir, load_robot_config

    text = (
        (config_dir() / "nao_t14.yaml").read_text().replace("inertia_source: nao_urdf", "inertia_source: paper_literal")
    )
    mine = tmp_path / "mine.yaml"
    mine.write_text(text)
    before = os.environ.get("NAO_COOP_CONFIG")
    with nodes_config(argparse.Namespace(config=str(mine), inertia_source=None)):
        assert os.environ["NAO_COOP_CONFIG"] != before
        assert load_robot_config().inertia_source == "paper_literal"  # what a node started now reads
        assert (config_dir() / "table2_schemes.csv").is_file()  # the rest of the config beside it
    assert os.environ.get("NAO_COOP_CONFIG") == before
    with nodes_config(argparse.Namespace(config=None, inertia_source="paper_literal")):
        assert load_robot_config().inertia_source == "paper_literal"
    assert load_robot_config().inertia_source == "nao_urdf"


def test_the_demo_runs_the_named_config_and_a_bad_one_is_one_line(tmp_path, monkeypatch, capsys):
    from nao_coop_dynamics.cli import demo
    from nao_coop_dynamics.cli.main import main as dynamics_main
    from nao_coop_kinematics.model.config_io import load_robot_config

    seen = []
    monkeypatch.setattr(demo, "main", lambda **kwargs: seen.append(load_robot_config().inertia_source) or 0)
    assert dynamics_main(["--inertia-source", "paper_literal", "demo"]) == 0 and seen == ["paper_literal"]
    bad = tmp_path / "bad.yaml"
    bad.write_text("gravity: [0, 0]\n")
    assert dynamics_main(["--config", str(bad), "demo"]) == 2 and seen == ["paper_literal"]
    assert capsys.readouterr().err.count("\n") == 1


@pytest.mark.parametrize("extra", [["--config", "config/nao_t14.yaml"], ["--inertia-source", "paper_literal"]])
def test_the_paper_models_options_with_a_described_robot_are_refused(capsys, extra):
    code, out, err = run(capsys, *extra, "schemes", "--robot", "so101_pair")
    assert code == 2 and out == "" and "are the paper model's; --robot so101_pair is a description" in err
