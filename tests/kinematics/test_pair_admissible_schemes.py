"""runtime/pair_admissible_schemes.py: a described pair's census as the scheme manager uses it:
every C(N, m) scheme listed, distinct or not, without the arms' image (paper_number 0, no mirror
mask), one per image pair with it; the admissible and cooperative sets; the reason of an
inadmissible one."""

from __future__ import annotations

import math

import pytest

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.runtime.pair_admissible_schemes import PairAdmissibleSchemes
from nao_coop_kinematics.runtime.suite_robot import load_described_robot

ROBOT = load_described_robot("so101_pair")
CENSUS = pair_census(ROBOT.pair)
SCHEMES = PairAdmissibleSchemes(ROBOT, CENSUS)


def test_every_scheme_of_the_census_by_joint_set():
    assert len(SCHEMES.schemes) == math.comb(ROBOT.n, ROBOT.m) == len(CENSUS.verdicts)
    assert [s.joints for s in SCHEMES.schemes] == [v.actuated for v in CENSUS.verdicts]
    assert SCHEMES.admissible == {ROBOT.joint_set(v.actuated) for v in CENSUS.admissible}
    assert len(SCHEMES.admissible) == len(SCHEMES.schemes) - 1  # 10001-10001 alone lets the object rise


def test_the_cooperative_ones_actuate_both_arms():
    first = set(range(ROBOT.n_first))
    for scheme in SCHEMES.schemes:
        both = bool(first & set(scheme.joints)) and bool(set(scheme.joints) - first)
        assert SCHEMES.is_cooperative(scheme) == both
    assert SCHEMES.cooperative == sorted(s for s in SCHEMES.admissible if SCHEMES.is_cooperative(s))


def test_the_reason_of_an_inadmissible_scheme_names_its_free_motion():
    bad = ROBOT.parse("10001-10001")
    assert bad not in SCHEMES.admissible
    assert SCHEMES.reason(bad) == "free translation along [0.0, 0.0, 1.0]"
    assert SCHEMES.reason(ROBOT.parse("01010-01010")) == ""
    assert SCHEMES.reason(ROBOT.parse("11100-11000")) == ""  # five motors: no verdict of the census


@pytest.mark.parametrize("distinct", [True, False])
@pytest.mark.parametrize("admissible_only", [True, False])
def test_the_rows_answer_list_schemes(distinct, admissible_only):
    rows = SCHEMES.rows(None, SCHEMES.listed(None, distinct), admissible_only)
    expected = [s for s in SCHEMES.schemes if s in SCHEMES.admissible or not admissible_only]
    assert [r.mask for r in rows] == [s.mask for s in expected]
    assert all(r.paper_number == 0 and r.mirror_mask == "" and not r.self_symmetric for r in rows)
    by_mask = {r.mask: r for r in rows}
    if not admissible_only:
        bad = by_mask["10001-10001"]
        assert not bad.admissible and bad.reason.startswith("free translation")
    assert by_mask["10010-00110"].cooperative and not by_mask["11110-00000"].cooperative


def test_with_the_arms_image_distinct_lists_one_scheme_per_image_pair():
    from nao_coop_kinematics.analysis.pair_mirror import pair_mirror

    imaged = PairAdmissibleSchemes(ROBOT, CENSUS, pair_mirror(ROBOT.pair))
    distinct = imaged.listed(None, True)
    assert len(distinct) == 110 and len(imaged.listed(None, False)) == 210
    images = {imaged.images[s] for s in distinct}
    assert all(s in distinct or s in images for s in imaged.schemes)  # every scheme or its image
    assert SCHEMES.listed(None, True) == SCHEMES.schemes  # without the image: every one
