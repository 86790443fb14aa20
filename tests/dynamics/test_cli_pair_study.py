"""``nao-coop study --robot R`` (cli/pair_study.py): the files, the mode and eta's variant named
in every output, and the options that are the paper model's refused in one line."""

from __future__ import annotations

import csv
import json

import pytest
from cli_runner import runner

from nao_coop_dynamics.cli.main import main

run = runner(main)


def test_a_shared_study_writes_its_files_and_names_its_mode(capsys, tmp_path):
    argv = ["--robot", "so101_pair", "study", "--trajectories", "2", "--samples", "20", "--workers", "1"]
    code, out, err = run(capsys, *argv, "--out", str(tmp_path))
    assert code == 0, err
    assert "mode per-scheme (auto: 418 per-scheme paths, at most 100000)" in out
    code, out, err = run(capsys, *argv, "--mode", "shared", "--out", str(tmp_path))
    assert code == 0, err
    assert "mode shared (requested), eta paper: integral of tau^T tau dt (eq. 48)" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["mode"] == "shared" and summary["eta_variant"].startswith("paper")
    assert summary["schemes"] == 209 and summary["rows"] == 2 * 209 and len(summary["best"]) == 5
    rows = list(csv.DictReader(open(tmp_path / "power_loss.csv")))
    assert len(rows) == 418 and set(rows[0]) == {"trajectory", "scheme", "status", "eta", "peak_ratio"}
    schemes = list(csv.DictReader(open(tmp_path / "schemes.csv")))
    assert len(schemes) == 209 and schemes[0]["actuated"].count("_") >= 4
    medians = [float(s["median_eta"]) for s in schemes if s["ok"] != "0"]
    assert medians == sorted(medians)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["study", "--mode", "shared"], "--mode shared: the modes are for described robots"),
        (["study", "--eta", "joule"], "--eta joule: for described robots so far"),
        (["--robot", "so101_pair", "study", "--schemes", "paper64"], "--schemes paper64 is Table 2's, NAO's only"),
        (["--robot", "so101_pair", "study", "--squeeze", "2"], "--squeeze goes with sets of more than m = 4 motors"),
        (["--robot", "so101_pair", "study", "--scheduler", "x"], "--scheduler: expected tcp://HOST:PORT"),
    ],
)
def test_what_a_described_robots_study_refuses(capsys, tmp_path, argv, message):
    code, out, err = run(capsys, *argv, "--out", str(tmp_path))
    assert code != 0 and message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err


def test_the_joule_variant_is_named_in_every_output(capsys, tmp_path):
    argv = ["--robot", "so101_pair", "study", "--trajectories", "1", "--samples", "15", "--workers", "1"]
    code, out, err = run(capsys, *argv, "--eta", "joule", "--mode", "shared", "--out", str(tmp_path))
    assert code == 0, err
    assert "eta joule (relative)" in out
    assert json.loads((tmp_path / "summary.json").read_text())["eta_variant"].startswith("joule (relative)")
