"""tools/compare_study.py: the issue's criteria on two power_loss.csv tables."""

from __future__ import annotations

import csv
import importlib.util
import pathlib

import pytest

TOOL = pathlib.Path(__file__).resolve().parents[2] / "tools" / "compare_study.py"
spec = importlib.util.spec_from_file_location("compare_study", TOOL)
compare_study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare_study)

FIELDS = [
    "trajectory",
    "mask",
    "run_mask",
    "status",
    "near_singular",
    "out_of_range",
    "eta",
    "min_sigma",
    "peak_exceeded",
    "nominal_exceeded",
    "speed_exceeded",
]


def table(path: pathlib.Path, rows: list[dict]) -> pathlib.Path:
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    return path


def row(trajectory, eta, sigma, status="ok", out_of_range="False"):
    return {
        "trajectory": trajectory,
        "mask": "10100-10001",
        "run_mask": "10100-10001",
        "status": status,
        "near_singular": str(sigma < 1e-3),
        "out_of_range": out_of_range,
        "eta": eta,
        "min_sigma": sigma,
        "peak_exceeded": "False",
        "nominal_exceeded": "False",
        "speed_exceeded": "False",
    }


@pytest.mark.parametrize("relative, expected", [(5e-10, 0), (5e-9, 1)])
def test_regular_rows_are_held_to_the_tolerance(tmp_path, relative, expected):
    base = [row(i, 1.0 + i, 0.1) for i in range(1000)]
    new = [dict(r) for r in base]
    new[3]["eta"] = 4.0 * (1 + relative)
    a, b = table(tmp_path / "a.csv", base), table(tmp_path / "b.csv", new)
    assert compare_study.main([str(a), str(b)]) == expected


def test_near_singular_and_flipped_rows_are_counted_against_the_share(tmp_path):
    base = [row(i, 1.0, 0.1) for i in range(999)] + [row(999, 5.0, 1e-5)]
    new = [dict(r) for r in base]
    new[999]["eta"] = 5.001  # near-singular: listed, not a failure by itself
    a, b = table(tmp_path / "a.csv", base), table(tmp_path / "b.csv", new)
    assert compare_study.main([str(a), str(b)]) == 0  # 0.1 % < 0.2 %
    new[0]["out_of_range"] = "True"
    new[1]["status"], new[1]["eta"] = "branch_jump", ""
    b = table(tmp_path / "b.csv", new)
    assert compare_study.main([str(a), str(b)]) == 1  # 0.3 %


def test_unreadable_input_is_exit_2(tmp_path, capsys):
    assert compare_study.main([str(tmp_path / "missing"), str(tmp_path / "missing")]) == 2
    assert "cannot read" in capsys.readouterr().err
