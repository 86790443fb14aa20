"""Reading a study's results directory and the paper's findings, writing the report page."""

from __future__ import annotations

import csv
import json
import math
import os
import pathlib

from nao_coop_dynamics.report.report import StudyResults
from nao_coop_kinematics.model.config_io import config_dir, read_yaml
from nao_coop_kinematics.model.robot_config import ConfigError

PAPER_FILE = "paper_study.yaml"
RESULT_FILES = ("summary.json", "bands.csv", "torque_violations.csv")
_TEXT_COLUMNS = {"mask", "run_mask", "status", "reason"}


class ResultsError(ValueError):
    """A results directory that cannot be read: the message names the file and what is wrong."""


def _value(text: str):
    """A CSV cell as int or float where it is a number ('nan', 'inf' included)."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text) if text != "" else math.nan
    except ValueError:
        return text


def read_csv(path: pathlib.Path) -> list[dict]:
    try:
        with open(path, newline="") as stream:
            rows = list(csv.DictReader(stream))
    except OSError as error:
        raise ResultsError(f"{path}: cannot read: {error.strerror or error}") from None
    return [{k: (v if k in _TEXT_COLUMNS else _value(v)) for k, v in row.items()} for row in rows]


def load_paper_findings(path: str | os.PathLike | None = None) -> dict:
    """The paper's findings (default: ``config/paper_study.yaml``)."""
    file = pathlib.Path(path) if path is not None else config_dir() / PAPER_FILE
    data = read_yaml(file)
    required = ("trajectories", "scheme_1", "base_joints", "pair_60_61", "pair_11_12", "avoid_joints", "recommended")
    if not isinstance(data, dict) or any(key not in data for key in required):
        raise ConfigError(f"{file}: expected the keys {', '.join(required)}")
    return data


def load_results(directory: str | os.PathLike, paper: dict) -> StudyResults:
    """The files ``nao-coop study --out DIRECTORY`` wrote.

    Args:
        directory: the results directory.
        paper: the paper's findings (:func:`load_paper_findings`).

    Returns:
        The results, numbers as numbers.
    """
    root = pathlib.Path(directory)
    if not root.is_dir():
        raise ResultsError(f"{root}: not a directory (give the --out directory of nao-coop study)")
    missing = [name for name in RESULT_FILES if not (root / name).is_file()]
    if missing:
        raise ResultsError(f"{root}: missing {', '.join(missing)} (not a nao-coop study results directory?)")
    try:
        summary = json.loads((root / "summary.json").read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise ResultsError(f"{root / 'summary.json'}: cannot read: {error}") from None
    bands, violations = read_csv(root / "bands.csv"), read_csv(root / "torque_violations.csv")
    for name, rows, keys in (
        ("bands.csv", bands, ("paper_number", "mask", "run_mask", "failed", "median_eta")),
        ("torque_violations.csv", violations, ("paper_number", "run_mask", "evaluated", "peak")),
    ):
        if not rows or any(key not in rows[0] for key in keys):
            raise ResultsError(f"{root / name}: expected the columns {', '.join(keys)}")
    if not isinstance(summary, dict) or "settings" not in summary:
        raise ResultsError(f"{root / 'summary.json'}: no settings (not written by nao-coop study?)")
    return StudyResults(summary=summary, bands=bands, violations=violations, paper=paper, source=str(root))


def write_report(path: str | os.PathLike, page: str) -> None:
    file = pathlib.Path(path)
    try:
        file.write_text(page, encoding="utf-8")
    except OSError as error:
        raise ResultsError(f"cannot write {file}: {error.strerror or error}") from None
