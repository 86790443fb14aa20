"""``nao-coop bag scene`` (cli/bag_scene.py): its options checked before any work, the new bag
verified and summed up in one line; every bad input one line, exit 2."""

from __future__ import annotations

import argparse
import pathlib

import pytest

from nao_coop_dynamics.bags.reader import verify
from nao_coop_dynamics.cli import bag_scene as bag_scene_command
from nao_coop_dynamics.cli.main import main
from nao_coop_kinematics.cli.support import UsageError

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


def args(tmp_path, **values):
    defaults = {"bag": str(SAMPLE), "out": str(tmp_path / "new"), "params_file": None, "rate": 30.0}
    return argparse.Namespace(**{**defaults, **values})


def test_the_options_it_adds():
    parser = argparse.ArgumentParser()
    bag_scene_command.add_arguments(parser)
    assert vars(parser.parse_args([])) == {"out": None, "rate": 30.0}
    assert vars(parser.parse_args(["--out", "x", "--rate", "5"])) == {"out": "x", "rate": 5.0}


def test_bag_scene_command_bad_input(tmp_path, capsys):
    with pytest.raises(UsageError, match="--out"):
        bag_scene_command.run(args(tmp_path, out=None))
    with pytest.raises(UsageError, match="no such directory"):
        bag_scene_command.run(args(tmp_path, bag=str(tmp_path / "absent")))
    for rate in (0.0, -1.0, 1000.5, float("nan")):
        with pytest.raises(UsageError, match=r"--rate must be in \(0, 1000\] Hz"):
            bag_scene_command.run(args(tmp_path, rate=rate))
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("")
    with pytest.raises(UsageError, match="not empty"):
        bag_scene_command.run(args(tmp_path, out=str(tmp_path / "full")))
    assert not (tmp_path / "new").exists()  # refused before anything was written


def test_bag_scene_through_the_command_line(tmp_path, capsys):
    out = tmp_path / "sample_scene"
    assert main(["bag", "scene", str(SAMPLE), "--out", str(out), "--rate", "10"]) == 0
    contents = verify(out)
    assert contents.counts["/nao_coop/scene"] > 5 and contents.counts["/robot_description"] == 1
    (line,) = capsys.readouterr().out.splitlines()
    copied = sum(verify(SAMPLE, decode=False).counts.values())
    assert line == (
        f"{out}: {copied} messages copied from {SAMPLE}, {contents.counts['/nao_coop/scene']} scenes on "
        f"/nao_coop/scene and the URDF on /robot_description; {contents.messages} messages read back"
    )
    assert main(["bag", "scene", str(SAMPLE)]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["bag-scene", str(SAMPLE), "--out", str(tmp_path / "x")]) == 2  # no stand-alone command
