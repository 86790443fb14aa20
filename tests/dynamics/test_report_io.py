"""Reading a study's results and the paper's findings (report_io.py): numbers as numbers, named refusals."""

from __future__ import annotations

import json
import math
import pathlib
import shutil

import pytest

from nao_coop_dynamics.report.report_io import (
    RESULT_FILES,
    ResultsError,
    load_paper_findings,
    load_results,
    read_csv,
    write_report,
)
from nao_coop_kinematics.model.robot_config import ConfigError

RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "study" / "results"


@pytest.fixture(scope="module")
def paper():
    return load_paper_findings()


def test_the_committed_results_load_typed(paper):
    results = load_results(RESULTS, paper)
    assert results.source == str(RESULTS) and "settings" in results.summary
    row = results.bands[0]
    assert isinstance(row["paper_number"], int) and isinstance(row["mask"], str) and "-" in row["mask"]
    assert isinstance(row["median_eta"], float) or math.isnan(row["median_eta"])


def test_cells_are_numbers_except_the_text_columns(tmp_path):
    (tmp_path / "t.csv").write_text("mask,status,n,x,y,z\n00011-11000,ok,3,0.5,,nan\n")
    (row,) = read_csv(tmp_path / "t.csv")
    assert row["mask"] == "00011-11000" and row["status"] == "ok" and row["n"] == 3 and row["x"] == 0.5
    assert math.isnan(row["y"]) and math.isnan(row["z"])


def copy_results(tmp_path):
    target = tmp_path / "results"
    target.mkdir()
    for name in RESULT_FILES:
        shutil.copy(RESULTS / name, target / name)
    return target


@pytest.mark.parametrize(
    "damage, fragment",
    [
        (lambda d: shutil.rmtree(d), "not a directory"),
        (lambda d: (d / "bands.csv").unlink(), "missing bands.csv"),
        (lambda d: (d / "summary.json").write_text("{"), "summary.json: cannot read"),
        (lambda d: (d / "summary.json").write_text(json.dumps({"x": 1})), "no settings"),
        (lambda d: (d / "bands.csv").write_text("a,b\n1,2\n"), "bands.csv: expected the columns"),
    ],
)
def test_a_damaged_directory_is_refused_naming_the_file(tmp_path, paper, damage, fragment):
    directory = copy_results(tmp_path)
    load_results(directory, paper)  # the copy itself loads
    damage(directory)
    with pytest.raises(ResultsError, match=fragment) as error:
        load_results(directory, paper)
    assert "\n" not in str(error.value)


def test_findings_need_their_keys(tmp_path):
    assert {"trajectories", "recommended"} <= set(load_paper_findings())
    (tmp_path / "paper.yaml").write_text("trajectories: 300\n")
    with pytest.raises(ConfigError, match="expected the keys"):
        load_paper_findings(tmp_path / "paper.yaml")


def test_write_report(tmp_path):
    write_report(tmp_path / "r.html", "<p>é</p>")
    assert (tmp_path / "r.html").read_text(encoding="utf-8") == "<p>é</p>"
    with pytest.raises(ResultsError, match="cannot write"):
        write_report(tmp_path / "no" / "r.html", "x")
