"""``nao-coop analyze --robot R`` (cli/pair_analyze.py): the record, the words, the initial
configuration by default, and the paper model's options refused."""

from __future__ import annotations

import json

from cli_runner import runner

from nao_coop_kinematics.cli.main import main

run = runner(main)


def test_the_record_at_the_initial_configuration(capsys):
    code, out, err = run(capsys, "--robot", "so101_pair", "analyze", "--scheme", "00111-00010", "--format", "json")
    record = json.loads(out)
    assert code == 0 and "initial configuration" in err
    assert record["kind"] == "regular" and record["dof"] == record["mobility"] == 4
    assert record["actuated"] == ["left_elbow_flex", "left_wrist_flex", "left_wrist_roll", "right_wrist_flex"]
    assert record["closure_residual"] < 1e-12 and 0.0 < record["parallel_margin"] <= 1.0
    code, out, _ = run(capsys, "--robot", "so101_pair", "analyze", "--scheme", "00111-00010")
    assert code == 0 and out.startswith("regular: the 4 actuated joints (left_elbow_flex")


def test_an_inadmissible_scheme_names_its_free_motion(capsys):
    names = "left_shoulder_pan, left_wrist_roll, right_shoulder_pan, right_wrist_roll"  # the census's one
    code, out, _ = run(capsys, "--robot", "so101_pair", "analyze", "--scheme", names, "--format", "json")
    record = json.loads(out)
    assert code == 0 and record["mask"] == "10001-10001" and record["kind"] == "parallel singularity"
    assert record["free"] == "free translation along [0.0, 0.0, 1.0]" and record["parallel_margin"] < 1e-9


def test_a_configuration_off_the_loop_is_analysed_with_a_warning(capsys):
    q = ["0.1"] * 10
    code, out, err = run(capsys, "--robot", "so101_pair", "analyze", "--scheme", "00111-00010", "--q", *q)
    assert code == 0 and "from closing the loop of the description" in err and out


def test_bad_input_is_one_line(capsys):
    for argv, message in (
        (["--scheme", "00111-00010", "--q", "0", "0"], "--q needs 10 joint values, got 2"),
        (["--scheme", "00111-00010", "--angles", "nao"], "--angles is the paper model's"),
        (["--scheme", "00011-00010"], "needs at least m = 4"),
        (["--scheme", "1111"], "mask '1111' has 4 digits for 10 joints"),
        (["--scheme", "elbow"], "no joint 'elbow'"),
    ):
        code, out, err = run(capsys, "--robot", "so101_pair", "analyze", *argv)
        assert code == 2 and out == "" and message in err and "Traceback" not in err
    code, out, err = run(capsys, "analyze", "--scheme", "4")  # the paper model has no initial configuration
    assert code == 2 and "--q: the 10 joint angles are required" in err
