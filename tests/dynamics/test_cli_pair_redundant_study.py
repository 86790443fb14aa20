"""``nao-coop study --robot R --actuated K`` (cli/pair_redundant_study.py): the files and the
summary of the sets of more motors, and what it refuses in one line."""

from __future__ import annotations

import csv
import json

import pytest
from cli_runner import runner

from nao_coop_dynamics.cli.main import main

run = runner(main)


def test_a_study_of_more_motors_writes_its_files(capsys, tmp_path):
    argv = ["--robot", "so101_pair", "study", "--actuated", "5", "--trajectories", "2", "--samples", "20"]
    code, out, err = run(capsys, *argv, "--workers", "1", "--squeeze", "1.5", "--out", str(tmp_path))
    assert code == 0, err
    assert "study of so101_pair with 5 motors" in out and "x 252 sets x 20 samples" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["actuated"] == 5 and summary["sets"] == 252 and summary["squeeze_n"] == 1.5
    assert summary["mode"] == "shared" and summary["rows"] == 2 * 252
    rows = list(csv.DictReader(open(tmp_path / "rows.csv")))
    assert len(rows) == 504 and {"set", "best_scheme", "eta_free", "eta", "eta_squeeze", "squeeze_miss"} <= set(rows[0])
    sets = list(csv.DictReader(open(tmp_path / "sets.csv")))
    assert len(sets) == 252 and len(sets[0]["actuated"].split()) == 5


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--actuated", "3"], "so101_pair has m = 4: sets of more motors are 5 to 10"),
        (["--actuated", "11"], "so101_pair has m = 4: sets of more motors are 5 to 10"),
        (["--actuated", "5", "--mode", "per-scheme"], "runs on the shared motions"),
    ],
)
def test_what_it_refuses(capsys, tmp_path, argv, message):
    code, out, err = run(capsys, "--robot", "so101_pair", "study", *argv, "--out", str(tmp_path))
    assert code == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1
