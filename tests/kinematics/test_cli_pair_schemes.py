"""``nao-coop schemes --robot R`` (cli/pair_schemes.py): the JSON contract (one object per set,
``actuated`` by name, ``admissible``, ``reason`` when not), the sets of more motors, the
formats, and what it refuses."""

from __future__ import annotations

import csv
import io
import json
import math

import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.main import main

from .robots import pair

run = runner(main)


def test_the_json_contract(capsys):
    code, out, err = run(capsys, "schemes", "--robot", "so101_pair", "--format", "json", "--samples", "10")
    assert code == 0 and err == ""
    records = json.loads(out)
    names = set(pair("so101_pair").joint_names)
    assert len(records) == math.comb(10, 4)
    for record in records:
        assert set(record["actuated"]) <= names and len(record["actuated"]) == 4
        assert isinstance(record["admissible"], bool)
        assert ("reason" in record) == (not record["admissible"])
    assert [r["actuated"] for r in records if not r["admissible"]] == [
        ["left_shoulder_pan", "left_wrist_roll", "right_shoulder_pan", "right_wrist_roll"]
    ]


def test_sets_of_more_motors_contain_an_admissible_scheme(capsys):
    code, out, _ = run(capsys, "schemes", "--robot", "so101_pair", "--actuated", "5", "--format", "json")
    records = json.loads(out)
    assert code == 0 and len(records) == math.comb(10, 5)
    for record in records:
        assert record["admissible"] == (record["minimal_admissible"] > 0)


def test_the_table_and_the_csv(capsys):
    code, out, _ = run(capsys, "--robot", "ur5_pair", "schemes", "--samples", "10")
    assert code == 0
    assert "ur5_pair: 12 joints (6 + 6), mobility 6 (J_c of rank 6); 924 schemes: 923 admissible" in out
    code, out, _ = run(capsys, "schemes", "--robot", "so101_pair", "--format", "csv", "--samples", "10")
    rows = list(csv.DictReader(io.StringIO(out)))
    assert code == 0 and len(rows) == 210 and rows[0]["actuated"].count(" ") == 3


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--robot", "so101_pair", "--actuated", "3"], "--actuated 3: so101_pair has mobility 4 and 10 joints"),
        (["--robot", "talos", "--distinct"], "--distinct: talos's arms are not each other's image"),
        (["--robot", "so101_pair", "--distinct", "--actuated", "5"], "--distinct lists schemes of m motors"),
        (["--robot", "no_such"], "no such robot description"),
        (["--robot", "so101_pair", "--urdf", "x.urdf"], "name two robots: give one"),
    ],
)
def test_what_it_refuses(capsys, argv, fragment):
    code, out, err = run(capsys, "schemes", *argv)
    assert code == 2 and out == "" and fragment in err and err.count("\n") == 1, err


def test_another_command_refuses_another_robot_in_one_line(capsys):
    from nao_coop_dynamics.cli.main import main as nao_coop  # every kinematics command takes any robot now

    code, out, err = runner(nao_coop)(capsys, "--robot", "baxter", "hold")  # demo takes any robot too
    assert code == 2 and out == "" and "runs the paper's NAO model (nao_t14) only so far" in err


def test_the_paper_model_is_the_default_and_unchanged(capsys):
    code, out, _ = run(capsys, "schemes", "--robot", "nao_t14", "--format", "json", "--samples", "20")
    assert code == 0 and sum(r["admissible"] for r in json.loads(out)) == 139
