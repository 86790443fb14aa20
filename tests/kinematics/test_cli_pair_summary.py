"""``nao-coop summary --robot R`` (cli/pair_summary.py): the chains, the joints in order with their
limits, the held joints, gravity, the mobility; the same in JSON."""

from __future__ import annotations

import json

import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.main import main

from .robots import pair

run = runner(main)


@pytest.mark.parametrize("name, m", [("so101_pair", 4), ("g1", 8)])
def test_the_summary_in_json(capsys, name, m):
    code, out, _ = run(capsys, "summary", "--robot", name, "--format", "json")
    record = json.loads(out)
    p = pair(name)
    assert code == 0 and record["mobility"] == m and record["rank_J_c"] == 6
    assert [j["name"] for j in record["joints"]] == list(p.joint_names)
    assert [j["arm"] for j in record["joints"]].count("first") == p.n_first
    assert all(j["lower"] < j["upper"] for j in record["joints"]) and record["arms_mass"] > 0


def test_the_summary_as_text_names_the_held_joints_and_the_assumptions(capsys):
    code, out, _ = run(capsys, "summary", "--robot", "so101_pair")
    assert code == 0 and out.startswith("so101_pair: base pair_base, tips left_gripper_frame_link (first)")
    assert "held: left_gripper = 0, right_gripper = 0" in out and "assumed: the URDF's effort" in out
