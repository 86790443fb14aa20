"""Reading a described robot's study directory (report/pair_report_io.py): the files as the
study's own writers make them read back, told apart from NAO's, the histogram drawn again when
its PNG is gone, and every damaged or missing file one ResultsError naming it."""

from __future__ import annotations

import json
import math
import pathlib

import pytest

from nao_coop_dynamics.report.pair_report_io import PNG_SIGNATURE, is_pair_study, load_pair_results, read_schemes
from nao_coop_dynamics.report.report_io import ResultsError
from nao_coop_dynamics.study import study_io
from nao_coop_dynamics.study.pair_study import scheme_summary

NAO_RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "study" / "results"
EDGES = (1.0, 10.0)
MASKS = ("110-100", "101-010", "011-001", "100-110")


def write_study(root: pathlib.Path) -> list[dict]:
    """A small pair study's directory, written by the study's own writers (cli/pair_study.py)."""
    rows = [
        {"trajectory": t, "scheme": mask, "status": status, "eta": eta, "peak_ratio": 0.5}
        for t in range(3)
        for mask, status, eta in (
            (MASKS[0], "ok", 0.5 + t),
            (MASKS[1], "ok", 20.0 * (t + 1)),
            (MASKS[2], "closure_failure", math.nan),
            (MASKS[3], "ok" if t else "singular", 3.0 if t else math.nan),
        )
    ]
    schemes = scheme_summary(rows, EDGES)
    for entry in schemes:
        entry["actuated"] = " ".join(f"j{k}" for k, c in enumerate(entry["scheme"].replace("-", "")) if c == "1")
    root.mkdir(exist_ok=True)
    study_io.write_csv(root / "power_loss.csv", rows)
    study_io.write_csv(root / "schemes.csv", schemes)
    (root / "eta_distribution.png").write_bytes(PNG_SIGNATURE + b"picture")
    summary = {
        "robot": {"arm_urdf": "/x/arm.urdf", "tip": "tool", "bases": [[0] * 6, [1, 0, 0, 0, 0, 3.14]]},
        "name": "tiny_pair",
        "mode": "per-scheme",
        "mode_reason": "requested",
        "eta_variant": "paper: integral of tau^T tau dt (eq. 48)",
        "mobility": 3,
        "schemes": len(schemes),
        "trajectories": 3,
        "eta_bands": list(EDGES),
        "wall_time_s": 0.25,
        "workers": 1,
        "workers_why": "requested",
        "rows": len(rows),
        "not_ok": sum(r["status"] != "ok" for r in rows),
        "best": schemes[:5],
    }
    study_io.write_json(root / "summary.json", summary)
    return schemes


def test_the_files_read_back_as_the_study_wrote_them(tmp_path):
    schemes = write_study(tmp_path)
    results = load_pair_results(tmp_path)
    assert results.summary["name"] == "tiny_pair" and results.source == str(tmp_path)
    assert results.distribution_png == PNG_SIGNATURE + b"picture"
    assert [s["scheme"] for s in results.schemes] == [s["scheme"] for s in schemes]
    for read, written in zip(results.schemes, schemes):
        assert read["bands"] == written["bands"] and isinstance(read["ok"], int)
        assert read["actuated"] == written["actuated"]
        assert read["median_eta"] == written["median_eta"] or math.isnan(read["median_eta"]) == (written["ok"] == 0)
    assert math.isnan(results.schemes[-1]["median_eta"]) and results.schemes[-1]["ok"] == 0


def test_a_pair_study_is_told_from_nao_s(tmp_path):
    write_study(tmp_path / "pair")
    assert is_pair_study(tmp_path / "pair") and not is_pair_study(NAO_RESULTS)
    (tmp_path / "empty").mkdir()
    assert not is_pair_study(tmp_path / "empty") and not is_pair_study(tmp_path / "nowhere")
    (tmp_path / "pair" / "summary.json").write_text("{damaged")  # still a pair study by its files
    assert is_pair_study(tmp_path / "pair")


def test_a_missing_histogram_is_drawn_again(tmp_path):
    write_study(tmp_path)
    (tmp_path / "eta_distribution.png").unlink()
    picture = load_pair_results(tmp_path).distribution_png
    assert picture.startswith(PNG_SIGNATURE) and len(picture) > 1000
    assert not (tmp_path / "eta_distribution.png").exists()  # the report writes nothing into the results


def _replace(path: pathlib.Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def _summary(root: pathlib.Path, **changes) -> None:
    data = json.loads((root / "summary.json").read_text())
    for key, value in changes.items():
        if value is None:
            del data[key]
        else:
            data[key] = value
    (root / "summary.json").write_text(json.dumps(data))


DAMAGES = {
    "no_schemes": (lambda r: (r / "schemes.csv").unlink(), "missing schemes.csv"),
    "no_summary": (lambda r: (r / "summary.json").unlink(), "missing summary.json"),
    "summary_not_json": (lambda r: (r / "summary.json").write_text("{"), "summary.json: not JSON"),
    "summary_a_list": (lambda r: (r / "summary.json").write_text("[]"), "summary.json: expected an object"),
    "summary_key": (lambda r: _summary(r, mode_reason=None), "summary.json: missing the keys mode_reason"),
    "bad_bands": (lambda r: _summary(r, eta_bands=[10, 1]), "summary.json: eta_bands must be increasing"),
    "bad_count": (lambda r: _summary(r, trajectories="3"), "summary.json: trajectories must be a whole number"),
    "column": (lambda r: _replace(r / "schemes.csv", ",ok,", ",okay,"), "schemes.csv: missing the columns ok"),
    "cell": (lambda r: _replace(r / "schemes.csv", ",3,", ",three,"), "schemes.csv line 2: trajectories 'three'"),
    "band_list": (lambda r: _replace(r / "schemes.csv", '"[', '"{'), "schemes.csv line 2: bands"),
    "band_length": (lambda r: _summary(r, eta_bands=[1.0, 10.0, 100.0]), "has 3 counts, summary.json's eta_bands"),
    "band_sum": (lambda r: _replace(r / "schemes.csv", '"[1, 2, 0]"', '"[1, 1, 0]"'), "they must agree"),
    "short_row": (lambda r: _replace(r / "schemes.csv", ",j0 j1 j3", ""), "schemes.csv line 2: expected 7 cells"),
    "nan_ok": (lambda r: _replace(r / "schemes.csv", ",0,nan,", ",0,1.5,"), "median_eta is nan exactly when ok is 0"),
    "rows": (lambda r: _summary(r, schemes=5), "schemes.csv: 4 schemes, summary.json says 5"),
    "not_png": (lambda r: (r / "eta_distribution.png").write_text("text"), "eta_distribution.png: not a PNG"),
    "not_utf8": (lambda r: (r / "schemes.csv").write_bytes(b"\xff\xfe\x00"), "schemes.csv: not a CSV table"),
    "not_dir": (lambda r: None, "not a directory"),
}


@pytest.mark.parametrize("damage", sorted(DAMAGES))
def test_each_damage_is_one_error_naming_the_file(tmp_path, damage):
    write_study(tmp_path / "study")
    spoil, message = DAMAGES[damage]
    spoil(tmp_path / "study")
    target = tmp_path / ("nowhere" if damage == "not_dir" else "study")
    with pytest.raises(ResultsError) as caught:
        load_pair_results(target)
    text = str(caught.value)
    assert message in text and "\n" not in text, text


def test_read_schemes_takes_the_band_count(tmp_path):
    write_study(tmp_path)
    assert [len(s["bands"]) for s in read_schemes(tmp_path / "schemes.csv", 3)] == [3] * 4
    with pytest.raises(ResultsError, match="has 3 counts"):
        read_schemes(tmp_path / "schemes.csv", 4)


def test_a_study_of_more_motors_is_named_not_reported(tmp_path):
    (tmp_path / "sets.csv").write_text("set\n")
    (tmp_path / "summary.json").write_text("{}")
    with pytest.raises(ResultsError, match="a study of sets of more motors"):
        load_pair_results(tmp_path)
