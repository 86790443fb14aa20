"""``nao-coop solve --robot R`` (cli/pair_solve.py): the branches as JSON and as a table, none
found (exit 1), and bad input in one line."""

from __future__ import annotations

import json

import numpy as np
from cli_runner import runner

from nao_coop_kinematics.cli.main import main
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial

from .robots import pair

run = runner(main)
SCHEME = ["--scheme", "00111-00010"]


def test_the_branches_close_the_loop(capsys):
    code, out, _ = run(
        capsys, "--robot", "so101_pair", "solve", *SCHEME, "--actuated", "0.35", "0.4", "0.2", "0.3", "--format", "json"
    )
    record = json.loads(out)
    assert code == 0 and record["actuated"][0] == "left_elbow_flex" and record["branches"]
    closure = PairClosure(closed_initial(pair("so101_pair")))
    for branch in record["branches"]:
        assert np.linalg.norm(closure.error(np.array(branch["q"]))) < 1e-10
        assert np.allclose(np.array(branch["q"])[[2, 3, 4, 8]], [0.35, 0.4, 0.2, 0.3])
    code, out, _ = run(capsys, "--robot", "so101_pair", "solve", *SCHEME, "--actuated", "0.35", "0.4", "0.2", "0.3")
    assert (
        code == 0
        and "closure branch" in out
        and any(line.startswith("left_elbow_flex") and "*" in line for line in out.splitlines())
    )


def test_out_of_reach_is_exit_1(capsys):
    code, _, err = run(capsys, "--robot", "so101_pair", "solve", *SCHEME, "--actuated", "1.6", "-1.6", "2.5", "1.6")
    assert code == 1 and "no closure branch found" in err and "outside its limits" not in err


def test_bad_input_is_one_line(capsys):
    for argv, message in (
        (["--actuated", "0.1", "0.2"], "--actuated needs 4 joint values, got 2"),
        (["--actuated", "0", "0", "0", "0", "--grasp", "0"], "--grasp and --angles are the paper model's"),
        (["--actuated", "0", "0", "0", "0", "--starts", "3"], "--starts must be at least 32"),
    ):
        code, out, err = run(capsys, "--robot", "so101_pair", "solve", *SCHEME, *argv)
        assert code == 2 and out == "" and message in err and "Traceback" not in err


def test_not_m_actuated_joints_is_one_line(capsys):
    for mask, count in (("11111-11111", 10), ("11100-11000", 5), ("11000-01000", 3)):
        values = ["0"] * count
        code, out, err = run(capsys, "--robot", "so101_pair", "solve", "--scheme", mask, "--actuated", *values)
        assert code == 2 and out == "" and f"actuates {count} joints: solve takes exactly m = 4" in err
        assert "Traceback" not in err and "internal error" not in err
