"""Reading a described robot's study directory (``nao-coop --robot R study --out DIR``) for
its report page: summary.json, schemes.csv and eta_distribution.png, each checked, so that a
missing file, a damaged table or a missing column is one :class:`ResultsError` naming the file."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import pathlib

from nao_coop_dynamics.model.eta_weights import eta_unit
from nao_coop_dynamics.report.pair_report import PairStudyResults, ranked
from nao_coop_dynamics.report.report_io import ResultsError

PAIR_FILES = ("summary.json", "schemes.csv")
DISTRIBUTION = "eta_distribution.png"
PAIR_KEYS = ("name", "robot", "mode")  # what tells a pair study's summary.json from NAO's
SUMMARY_KEYS = (
    *PAIR_KEYS,
    "mode_reason",
    "eta_variant",
    "trajectories",
    "schemes",
    "eta_bands",
    "wall_time_s",
)
SCHEME_COLUMNS = ("scheme", "trajectories", "ok", "median_eta", "above_peak_torque", "bands", "actuated")
_COUNTS = ("trajectories", "ok", "above_peak_torque")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _json(path: pathlib.Path):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise ResultsError(f"{path}: cannot read: {error.strerror or error}") from None
    except ValueError as error:  # not JSON, or not UTF-8
        raise ResultsError(f"{path}: not JSON: {error}") from None


def is_pair_study(directory: str | os.PathLike) -> bool:
    """Whether ``directory`` holds a described robot's study rather than NAO's.

    A summary.json with the pair study's keys says so; without one (damaged or missing), the
    files do: schemes.csv and no bands.csv, so that the pair study's reader names what is wrong.
    """
    root = pathlib.Path(directory)
    try:
        summary = json.loads((root / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        summary = None
    if isinstance(summary, dict) and all(key in summary for key in PAIR_KEYS):
        return True
    return (root / "schemes.csv").is_file() and not (root / "bands.csv").is_file()


def _check_summary(path: pathlib.Path, summary) -> dict:
    if not isinstance(summary, dict):
        raise ResultsError(f"{path}: expected an object with the keys {', '.join(SUMMARY_KEYS)}")
    missing = [key for key in SUMMARY_KEYS if key not in summary]
    if missing:
        raise ResultsError(f"{path}: missing the keys {', '.join(missing)} (not written by nao-coop --robot R study?)")
    for key in ("trajectories", "schemes"):
        if not isinstance(summary[key], int) or isinstance(summary[key], bool) or summary[key] < 0:
            raise ResultsError(f"{path}: {key} must be a whole number, got {summary[key]!r}")
    edges = summary["eta_bands"]
    if (
        not isinstance(edges, list)
        or not edges
        or not all(isinstance(e, (int, float)) and not isinstance(e, bool) for e in edges)
        or any(a >= b for a, b in zip(edges, edges[1:]))
    ):
        raise ResultsError(f"{path}: eta_bands must be increasing numbers, got {edges!r}")
    if not isinstance(summary["wall_time_s"], (int, float)):
        raise ResultsError(f"{path}: wall_time_s must be a number, got {summary['wall_time_s']!r}")
    return summary


def _cell(path: pathlib.Path, line: int, column: str, text: str, bands: int):
    """A schemes.csv cell as its type, or ResultsError naming the line and the column."""
    where = f"{path} line {line}: {column}"
    if column in ("scheme", "actuated"):
        return text
    try:
        if column == "median_eta":
            return float(text)
        if column != "bands":
            value = int(text)
            if value < 0:
                raise ValueError
            return value
        counts = json.loads(text)
        if not isinstance(counts, list) or not all(isinstance(c, int) and c >= 0 for c in counts):
            raise ValueError
    except ValueError:
        kind = "a list of counts" if column == "bands" else ("a number" if column == "median_eta" else "a count")
        raise ResultsError(f"{where} {text!r} is not {kind}") from None
    if len(counts) != bands:
        raise ResultsError(f"{where} has {len(counts)} counts, summary.json's eta_bands give {bands} bands")
    return counts


def read_schemes(path: str | os.PathLike, bands: int) -> list[dict]:
    """``schemes.csv``: a row per scheme, each cell as its type.

    Args:
        path: the file.
        bands: eta's bands (summary.json's eta_bands and one), the length of each ``bands`` cell.

    Returns:
        The rows in the file's order; ``median_eta`` NaN for a scheme never ok.

    Raises:
        ResultsError: the file unreadable, a column missing, a cell not of its type, or counts
            that do not add up (a damaged file); the message names the file and the line.
    """
    file = pathlib.Path(path)
    try:
        with open(file, newline="", encoding="utf-8") as stream:
            reader = csv.DictReader(stream)
            missing = [c for c in SCHEME_COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise ResultsError(f"{file}: missing the columns {', '.join(missing)}")
            rows = []
            for row in reader:
                line = reader.line_num
                if None in row or None in row.values():  # a row longer or shorter than the header
                    raise ResultsError(f"{file} line {line}: expected {len(reader.fieldnames)} cells")
                entry = {c: _cell(file, line, c, row[c], bands) for c in SCHEME_COLUMNS}
                # what scheme_summary writes always agrees: a row that does not is damaged
                if entry["ok"] > entry["trajectories"] or sum(entry["bands"]) != entry["ok"]:
                    raise ResultsError(
                        f"{file} line {line}: ok {entry['ok']} of {entry['trajectories']} trajectories, "
                        f"bands adding up to {sum(entry['bands'])}: they must agree"
                    )
                if math.isnan(entry["median_eta"]) != (entry["ok"] == 0):
                    raise ResultsError(f"{file} line {line}: median_eta is nan exactly when ok is 0")
                rows.append(entry)
    except OSError as error:
        raise ResultsError(f"{file}: cannot read: {error.strerror or error}") from None
    except (UnicodeDecodeError, csv.Error) as error:
        raise ResultsError(f"{file}: not a CSV table: {error}") from None
    return rows


def _distribution(root: pathlib.Path, summary: dict, schemes: list[dict]) -> bytes:
    """The study's histogram, or the same figure drawn again when its PNG is gone."""
    path = root / DISTRIBUTION
    if path.is_file():
        try:
            data = path.read_bytes()
        except OSError as error:
            raise ResultsError(f"{path}: cannot read: {error.strerror or error}") from None
        if not data.startswith(PNG_SIGNATURE):
            raise ResultsError(f"{path}: not a PNG image")
        return data
    from nao_coop_dynamics.study.pair_study_io import figure_distribution  # matplotlib: only when needed

    title = f"{summary['name']}: {summary['trajectories']} trajectories, {len(schemes)} schemes, mode {summary['mode']}"
    buffer = io.BytesIO()
    figure_distribution(ranked(schemes), buffer, title, eta_unit(str(summary["eta_variant"])))
    return buffer.getvalue()


def load_pair_results(directory: str | os.PathLike) -> PairStudyResults:
    """The files ``nao-coop --robot R study --out DIRECTORY`` wrote.

    Args:
        directory: the results directory.

    Returns:
        The results, numbers as numbers; eta_distribution.png drawn again from schemes.csv
        when it is missing.

    Raises:
        ResultsError: a missing file, a damaged one, or a missing key or column (one line).
    """
    root = pathlib.Path(directory)
    if not root.is_dir():
        raise ResultsError(f"{root}: not a directory (give the --out directory of nao-coop --robot R study)")
    missing = [name for name in PAIR_FILES if not (root / name).is_file()]
    if missing and (root / "sets.csv").is_file():  # study --actuated K: its summary is sets.csv
        raise ResultsError(
            f"{root}: a study of sets of more motors (study --actuated K): sets.csv and summary.json hold its "
            "results; the report page is for the study of the m-motor schemes"
        )
    if missing:
        raise ResultsError(f"{root}: missing {', '.join(missing)} (not a nao-coop --robot R study directory?)")
    summary = _check_summary(root / "summary.json", _json(root / "summary.json"))
    schemes = read_schemes(root / "schemes.csv", len(summary["eta_bands"]) + 1)
    if len(schemes) != summary["schemes"]:
        raise ResultsError(
            f"{root / 'schemes.csv'}: {len(schemes)} schemes, summary.json says {summary['schemes']} "
            "(a damaged file, or files of two studies?)"
        )
    return PairStudyResults(summary, schemes, _distribution(root, summary, schemes), str(root))
