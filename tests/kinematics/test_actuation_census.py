"""The census per number of motors (actuation_census.py): verdicts, the free motion named, the totals.

That the K = 4 census agrees with the scheme census, and that a K-set is admissible exactly when it
contains an admissible scheme, is in tests/kinematics/test_actuation.py.
"""

from __future__ import annotations

import pytest

from nao_coop_kinematics.actuation import free_motion, motion_basis, parse_actuated
from nao_coop_kinematics.analysis.actuation_census import (
    ADMISSIBLE_SIGMA,
    actuated_census,
    actuated_records,
    actuated_totals,
    describe_free,
)
from nao_coop_kinematics.analysis.census import sample_closed_configurations


@pytest.fixture(scope="module")
def samples(config, model):
    return sample_closed_configurations(model, config.lower_mdh, config.upper_mdh, 5, 1)


def test_all_ten_motors_are_admissible_and_the_margin_is_the_best_seen(samples):
    (verdict,) = actuated_census(samples, 10)
    assert verdict.admissible and verdict.reason is None and verdict.samples == 5
    assert verdict.max_min_sigma > ADMISSIBLE_SIGMA
    fewer = actuated_census(samples[:1], 10)[0]
    assert fewer.max_min_sigma <= verdict.max_min_sigma  # more samples: a margin at least as large


def test_the_free_motion_of_an_inadmissible_set_is_named_with_the_joints_it_moves(samples):
    verdicts = {v.actuated.mask: v for v in actuated_census(samples, 5)}
    # neither base joint actuated: the object turns about the line through both shoulders
    verdict = verdicts["01111-01000"]
    assert not verdict.admissible and verdict.max_min_sigma <= ADMISSIBLE_SIGMA
    assert verdict.reason.startswith("free rotation about A1A2") and "joints 1, 6 move" in verdict.reason


def test_describe_free_is_empty_without_a_free_motion(samples):
    chain, q = samples[0]
    basis = motion_basis(chain.constraint_jacobian(q))
    free = free_motion(basis, parse_actuated("11100-00100").actuated)
    assert free.shape[1] == 0 and describe_free(chain, q, free) == ""
    free = free_motion(basis, parse_actuated("01111-01000").actuated)
    assert describe_free(chain, q, free) == describe_free(chain, q, -2.0 * free)  # the axis, not the speed


def test_records_and_totals(samples):
    verdicts = actuated_census(samples, 9)
    records = actuated_records(verdicts, minimal_admissible=set())
    assert [r["mask"] for r in records] == [v.actuated.mask for v in verdicts]
    assert all(r["k"] == 9 and len(r["actuated"]) == 9 and r["minimal_admissible"] == 0 for r in records)
    totals = actuated_totals(records)
    assert totals["sets"] == 10 and totals["admissible"] + totals["inadmissible"] == 10
    assert totals["mirror_classes"] == 5  # no 9-set is its own mirror
    assert sum(totals["reasons"].values()) == totals["inadmissible"]


def test_totals_count_reasons_and_classes():
    records = [
        {"mirror_class": 1, "admissible": True, "reason": None},
        {"mirror_class": 1, "admissible": True, "reason": None},
        {"mirror_class": 2, "admissible": False, "reason": "free rotation"},
        {"mirror_class": 3, "admissible": False, "reason": "free rotation"},
    ]
    assert actuated_totals(records) == {
        "sets": 4,
        "mirror_classes": 3,
        "admissible": 2,
        "admissible_classes": 1,
        "inadmissible": 2,
        "reasons": {"free rotation": 2},
    }
