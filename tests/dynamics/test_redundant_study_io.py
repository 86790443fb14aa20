"""The redundant study's rows read back and its figure (redundant_study_io.py)."""

from __future__ import annotations

import math

from nao_coop_dynamics.study.redundant_study_io import figure_redundant, read_rows
from nao_coop_dynamics.study.study_io import write_csv

ROWS = [
    {
        "trajectory": 0,
        "minimal_mask": "11100-00100",
        "mask": "",
        "added": "",
        "status": "ok",
        "eta": 0.5,
        "eta_minimal": 0.5,
        "over_peak": False,
    },
    {
        "trajectory": 0,
        "minimal_mask": "11100-00100",
        "mask": "11110-00100",
        "added": "4",
        "status": "ok",
        "eta": 0.25,
        "eta_minimal": 0.5,
        "over_peak": True,
    },
    {
        "trajectory": 1,
        "minimal_mask": "11100-00100",
        "mask": "11110-00100",
        "added": "4",
        "status": "closure_failure",
        "eta": math.nan,
        "eta_minimal": 0.5,
        "over_peak": False,
    },
]


def test_rows_read_back_typed(tmp_path):
    write_csv(tmp_path / "rows.csv", ROWS)
    back = read_rows(tmp_path / "rows.csv")
    assert [r["trajectory"] for r in back] == [0, 0, 1] and isinstance(back[0]["trajectory"], int)
    assert back[1]["over_peak"] is True and back[0]["over_peak"] is False
    assert back[1]["eta"] == 0.25 and math.isnan(back[2]["eta"])
    assert back[0]["mask"] == "" and back[1]["added"] == "4" and back[2]["status"] == "closure_failure"


def test_the_figure_is_written_even_with_a_group_without_ratios(tmp_path):
    summary = {"by_added": {"4": {"minimal_over_peak": 1, "fixed": 1}, "9": {"minimal_over_peak": 0, "fixed": 0}}}
    figure_redundant(ROWS, summary, tmp_path / "redundant.png", "k motors")
    assert (tmp_path / "redundant.png").read_bytes()[:4] == b"\x89PNG"
