"""The nao-coop CLI: outputs and bad input (exit code 2, one line naming the problem)."""

from __future__ import annotations

import json
import pathlib
import shutil
import subprocess

import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.main import main

Q = ["0.1", "0.5", "0.2", "0.8", "0", "0.1", "2.5", "-0.2", "-0.8", "0"]


run = runner(main)


def test_schemes_json_fields_and_totals(capsys):
    code, out, _ = run(capsys, "schemes", "--format", "json", "--samples", "20")
    assert code == 0
    records = json.loads(out)
    assert len(records) == 210
    first = records[0]
    assert set(first) >= {
        "mask",
        "actuated",
        "paper_number",
        "mirror_mask",
        "self_symmetric",
        "admissible",
        "reason",
        "cooperative",
        "min_sigma",
    }
    assert sum(r["admissible"] for r in records) == 139
    by_mask = {r["mask"]: r for r in records}
    assert by_mask["10100-10001"]["paper_number"] == 41 and by_mask["10100-10001"]["actuated"] == [1, 3, 6, 10]
    assert by_mask["11000-11000"]["reason"] == "free rotation about B1B2"


def test_schemes_distinct_in_table2_order(capsys):
    code, out, _ = run(capsys, "schemes", "--distinct", "--format", "csv", "--samples", "20")
    assert code == 0
    lines = out.strip().splitlines()
    assert len(lines) == 111 and lines[1].startswith("11110-00000,1 2 3 4,1,")
    code, out, _ = run(capsys, "schemes", "--distinct", "--samples", "20")
    assert "71 admissible, 39 inadmissible" in out and "67 admissible and cooperative" in out


def test_analyze_json(capsys):
    code, out, _ = run(capsys, "analyze", "--scheme", "41", "--q", *Q, "--format", "json")
    assert code == 0
    record = json.loads(out)
    assert record["mask"] == "10100-10001" and record["dof"] == 4 and record["rank_J_act"] == 4


def test_singularities_json(capsys):
    code, out, _ = run(capsys, "singularities", "--format", "json")
    rows = json.loads(out)
    assert code == 0 and len(rows) == 11
    assert set(rows[0]) >= {"name", "condition", "paper_number", "mask", "q", "rank_J_act", "rank_G_p", "Jp_NGp"}
    assert sum(r["agrees_with_paper"] for r in rows) == 10


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["analyze", "--scheme", "1111-00000", "--q", *Q], "not 5+5 bits"),
        (["analyze", "--scheme", "11111-00000", "--q", *Q], "actuates 5 joints"),
        (["analyze", "--scheme", "111", "--q", *Q], "not in Table 2"),
        (["analyze", "--scheme", "41", "--q", "1", "2"], "10 joint values"),
        (["analyze", "--scheme", "41", "--q", *Q[:9], "x"], "must be numbers"),
        (["analyze", "--scheme", "41", "--q", *Q, "--grasp", *(["0"] * 10)], "does not close the loop"),
        (["analyze", "--scheme", "RShoulderPitch,Nope,LElbowYaw,LWristYaw", "--q", *Q], "unknown joint names"),
        (["analyze", "--q", *Q], "required"),
        (["schemes", "--samples", "0"], "outside [1, 100000]"),
    ],
)
def test_bad_input_is_exit_code_2_with_one_line(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert fragment in err and len(err.strip().splitlines()) == 1 and out == ""


def test_installed_console_script_runs():
    exe = shutil.which("nao-coop")
    assert exe, "nao-coop not on PATH: source setup.bash"
    result = subprocess.run([exe, "analyze", "--scheme", "9", "--q", "1"], capture_output=True, text=True)
    assert result.returncode == 2 and "10 joint values" in result.stderr


def test_schemes_faults_json_is_one_object_per_lost_joint_and_pair(capsys, config):
    code, out, _ = run(capsys, "schemes", "--faults", "--format", "json", "--samples", "20")
    assert code == 0
    records = json.loads(out)
    names = config.joint_names
    singles = [[name] for name in names]
    pairs = [[names[a], names[b]] for a in range(len(names)) for b in range(a + 1, len(names))]
    assert [r["lost"] for r in records] == singles + pairs
    assert all(set(r) == {"lost", "admissible", "redundant_sets"} for r in records)
    assert all(type(r["admissible"]) is int and type(r["redundant_sets"]) is int for r in records)
    assert records[0] == {"lost": ["RShoulderPitch"], "admissible": 56, "redundant_sets": 382}
    by_lost = {tuple(r["lost"]): r for r in records}
    assert by_lost[("RShoulderPitch", "LShoulderPitch")]["admissible"] == 0


def test_schemes_faults_csv_and_bad_combinations(capsys):
    code, out, _ = run(capsys, "schemes", "--faults", "--format", "csv", "--samples", "3")
    lines = out.strip().splitlines()
    assert code == 0 and lines[0] == "lost,admissible,redundant_sets" and len(lines) == 1 + 10 + 45
    assert lines[-1] == "LElbowRoll LWristYaw,54,506"
    for extra in (["--distinct"], ["--actuated", "5"]):
        code, out, err = run(capsys, "schemes", "--faults", "--samples", "3", *extra)
        assert code == 2 and out == "" and "leave out --actuated and --distinct" in err
        assert len(err.strip().splitlines()) == 1


def test_the_docs_fault_table_is_the_commands_output(capsys):
    text = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "kinematics.md").read_text()
    begin, end = "<!-- fault-census -->\n", "<!-- /fault-census -->"
    assert text.count(begin) == 1 and text.count(end) == 1, "docs/kinematics.md: the fault-census markers"
    documented = text[text.index(begin) + len(begin) : text.index(end)]
    code, out, _ = run(capsys, "schemes", "--faults")  # the command the docs name, its defaults
    assert code == 0 and documented == out, "docs/kinematics.md: regenerate with nao-coop schemes --faults"
