"""``nao-coop study --actuated K`` (cli/redundant_study.py): its options checked and handed to
the study, the rows, summary and figure written, two lines of answers; the computation replaced
here (tests/dynamics/test_redundant_study.py runs it)."""

from __future__ import annotations

import argparse
import csv
import json

import numpy as np
import pytest

from nao_coop_dynamics.cli import redundant_study
from nao_coop_dynamics.cli.main import main
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.schemes import parse_mask

from .test_redundant_study import study_row as row

ROWS = [
    row(0, "10100-10001", "", 2.0, np.nan, True, False),
    row(0, "10100-10001", "10110-10001", 2.0, 1.0, True, False),
    row(1, "10100-10001", "", 1.0, np.nan, True, False),
    row(1, "10100-10001", "10110-10001", 1.0, 0.9, True, True),
]


@pytest.fixture
def study(monkeypatch):
    """The study's settings as it was called with; it answers ROWS."""
    seen: dict = {}

    def run(config, study_config, settings, progress=False, on_plan=None, store=None):
        seen["settings"] = settings
        if on_plan is not None:
            on_plan(1, "requested")
        if seen.get("unreachable"):
            raise OSError("Timed out trying to connect to tcp://127.0.0.1:9")
        return [parse_mask("10100-10001")], ROWS

    monkeypatch.setattr(redundant_study, "run_redundant_study", run)
    return seen


def test_the_files_and_the_lines(study, tmp_path, capsys):
    assert (
        main(
            ["study", "--actuated", "5", "--trajectories", "2", "--seed", "7", "--workers", "1", "--out", str(tmp_path)]
        )
        == 0
    )
    settings = study["settings"]
    assert (settings.actuated, settings.trajectories, settings.seed, settings.workers) == (5, 2, 7, 1)
    assert settings.squeeze == 2.0 and settings.scheduler is None  # the default squeeze target
    with open(tmp_path / "rows.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert [(r["trajectory"], r["mask"]) for r in rows] == [(str(r["trajectory"]), r["mask"]) for r in ROWS]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["minimal_schemes"] == 1 and summary["settings"]["actuated"] == 5 and summary["wall_time_s"] >= 0
    # trajectory 1's set is over the peak: only trajectory 0's best ratio, 1.0 / 2.0
    assert summary["best_vs_best"]["n"] == 1 and summary["best_vs_best"]["median"] == pytest.approx(0.5)
    assert (tmp_path / "fig_redundant_k5.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("study --actuated 5: 2 trajectories, 1 4-motor schemes, 2 (path, set) pairs in ")
    assert lines[0].endswith("s (1 worker)")
    assert lines[1].endswith(
        "median 0.5 (quartiles 0.5-0.5); peak-torque violations: 1 of 2 pairs served within the peak"
    )
    assert lines[2] == f"wrote {tmp_path}/rows.csv, summary.json, fig_redundant_k5.png"


def test_a_squeeze_of_zero_is_none(study, tmp_path, capsys):
    assert main(["study", "--actuated", "6", "--squeeze", "0", "--trajectories", "1", "--out", str(tmp_path)]) == 0
    assert study["settings"].squeeze == 0.0 and study["settings"].workers is None  # chosen by the size of the job


def test_an_unreachable_scheduler_is_one_line(study, tmp_path, capsys):
    study["unreachable"] = True
    argv = [
        "study",
        "--actuated",
        "5",
        "--trajectories",
        "1",
        "--scheduler",
        "tcp://127.0.0.1:9",
        "--out",
        str(tmp_path),
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err == "nao-coop: --scheduler tcp://127.0.0.1:9: Timed out trying to connect to tcp://127.0.0.1:9\n"


@pytest.mark.parametrize(
    "values, fragment",
    [
        ({"actuated": 11}, "--actuated must be 4 to 10, got 11"),
        ({"squeeze": -1.0}, "--squeeze must be a force >= 0 N, got -1.0"),
        ({"squeeze": float("nan")}, "--squeeze must be a force >= 0 N, got nan"),
        ({"schemes": "all"}, "--schemes is for the 4-motor study"),
    ],
)
def test_bad_options_are_a_usage_error_before_any_work(study, tmp_path, values, fragment):
    args = argparse.Namespace(
        **{"actuated": 5, "squeeze": None, "schemes": "admissible", "out": str(tmp_path), "trajectories": 1} | values
    )
    with pytest.raises(UsageError, match=fragment.replace("(", r"\(")):
        redundant_study.run_redundant_command(args, None, None)
    assert study == {} and list(tmp_path.iterdir()) == []
