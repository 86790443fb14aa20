"""The paper's findings checked against study results: each verdict follows its data."""

from __future__ import annotations

import copy
import pathlib

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.report.report_io import load_paper_findings, load_results
from nao_coop_dynamics.study import findings as f
from nao_coop_dynamics.study.study import band_labels

RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "study" / "results"
PAPER = load_paper_findings()
LABELS = band_labels((0.5, 2.0, 10.0, 100.0))


def _results():
    return load_results(RESULTS, PAPER)


def _row(rows, number):
    return next(r for r in rows if r["paper_number"] == number and r["mask"] == r["run_mask"])


def test_every_finding_has_a_known_verdict():
    r = _results()
    found = f.findings(r.bands, r.violations, r.summary["mirror_pairs"], LABELS, 300, PAPER)
    assert len(found) == 8
    assert all(x.verdict in f.VERDICTS and x.claim and x.paper and x.ours for x in found)


def test_pair_60_61_verdict_flips_when_the_two_schemes_swap():
    r = _results()
    bands = copy.deepcopy(r.bands)
    good, bad = _row(bands, 60), _row(bands, 61)
    good.update({LABELS[0]: 10, LABELS[-1]: 0})
    bad.update({LABELS[0]: 0, LABELS[-1]: 10})
    assert f.pair_60_61(bands, LABELS, 300, PAPER).verdict == "reproduced"
    for label in LABELS:
        good[label], bad[label] = bad[label], good[label]
    assert f.pair_60_61(bands, LABELS, 300, PAPER).verdict == "opposite"


def test_missing_scheme_is_not_run():
    r = _results()
    bands = [b for b in r.bands if b["paper_number"] != 60]
    assert f.pair_60_61(bands, LABELS, 300, PAPER).verdict == "not run"
    assert f.scheme_1_bands([b for b in r.bands if b["paper_number"] != 1], LABELS, 300, PAPER).verdict == "not run"


def test_avoid_joints_follows_the_peak_counts():
    r = _results()
    violations = copy.deepcopy(r.violations)
    for v in violations:
        heavy = any(j in f.parse_mask(v["run_mask"]).joint_numbers for j in PAPER["avoid_joints"])
        v["peak"] = v["evaluated"] if heavy else 0
    assert f.avoid_joints(violations, PAPER).verdict == "reproduced"
    for v in violations:
        v["peak"] = v["evaluated"] - v["peak"]
    assert f.avoid_joints(violations, PAPER).verdict == "opposite"


def test_mirrors_need_the_all_run_and_count_differing_pairs():
    assert f.mirrors([], PAPER).verdict == "not run"
    pairs = [
        {"differs": False, "median_ratio": 1.0},
        {"differs": False, "median_ratio": 0.9},
        {"differs": True, "median_ratio": 3.0},
    ]
    assert f.mirrors(pairs[:2], PAPER).verdict == "reproduced"
    found = f.mirrors(pairs, PAPER)
    assert found.verdict == "partly" and "1 of 3" in found.ours


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 50), min_size=5, max_size=5))
def test_scheme_1_verdict_is_the_comparison_of_the_most_frequent_band(counts):
    row = {
        "paper_number": 1,
        "mask": "11110-00000",
        "run_mask": "11110-00000",
        "failed": 0,
        **dict(zip(LABELS, counts)),
    }
    verdict = f.scheme_1_bands([row], LABELS, sum(counts), PAPER).verdict
    distance = abs(int(np.argmax(counts)) - int(np.argmax(PAPER["scheme_1"]["bands"])))
    assert verdict == {0: "reproduced", 1: "partly"}.get(distance, "differs")


def test_base_joints_groups_partition_the_schemes():
    r = _results()
    found = f.base_joints(r.bands, LABELS, PAPER)
    n_good = sum(all(j in f.parse_mask(b["run_mask"]).joint_numbers for j in PAPER["base_joints"]) for b in r.bands)
    assert found.ours.startswith(f"{n_good} schemes with both") and f"other {len(r.bands) - n_good}" in found.ours
