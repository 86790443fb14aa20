"""Writing the study's results (study_io.py): CSV round trip, JSON without NaN, the two figures."""

from __future__ import annotations

import csv
import json
import math

import numpy as np

from nao_coop_dynamics.study.study_io import figure14, figure15, write_csv, write_json


def test_csv_rows_round_trip_with_the_first_row_s_columns(tmp_path):
    rows = [{"mask": "11100-00100", "eta": 0.25}, {"mask": "10100-10001", "eta": 1.5}]
    write_csv(tmp_path / "rows.csv", rows)
    with open(tmp_path / "rows.csv", newline="") as stream:
        back = list(csv.DictReader(stream))
    assert back == [{"mask": r["mask"], "eta": str(r["eta"])} for r in rows]
    write_csv(tmp_path / "empty.csv", [])
    assert (tmp_path / "empty.csv").read_text() == ""


def test_json_has_no_nan_or_infinity_and_no_numpy_types(tmp_path):
    data = {"a": math.nan, "b": [math.inf, -math.inf, 1.0], "c": {"d": np.float64(2.5), "e": np.int64(3)}, "f": (1, 2)}
    write_json(tmp_path / "summary.json", data)
    text = (tmp_path / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text) == {"a": None, "b": ["inf", "-inf", 1.0], "c": {"d": 2.5, "e": 3}, "f": [1, 2]}


def test_the_figures_are_written(tmp_path):
    bands = [
        {"paper_number": n, "mask": m, "run_mask": r, "0-0.1": 3, "0.1-1": 2, "failed": 1}
        for n, m, r in [(4, "11100-00100", "11100-00100"), (2, "11000-00011", "00011-11000")]
    ]
    figure14(bands, ["0-0.1", "0.1-1"], tmp_path / "fig14.png", "Fig. 14")
    violations = [{**b, "peak": 1, "nominal": 2} for b in bands]
    figure15(violations, tmp_path / "fig15.png", "Fig. 15")
    for name in ("fig14.png", "fig15.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
