"""The census as the nodes use it (runtime/admissible_schemes.py)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.actuation import parse_actuated
from nao_coop_kinematics.analysis.census import SchemeVerdict
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.schemes import SchemeTable, all_schemes, parse_mask

TABLE = SchemeTable(load_table2())
SCHEMES = all_schemes()


def verdicts(admissible) -> dict:
    """Synthetic verdicts: ``admissible`` (a set of schemes) admissible, the others not, with a reason."""
    return {
        s: SchemeVerdict(s, s in admissible, None if s in admissible else f"{s} moves freely", 1.0, 1.0, 1)
        for s in SCHEMES
    }


# the right arm's joint 1 actuated, and anything on the left: admissible in these tests
SOME = {s for s in SCHEMES if s.joints[0] == 0}
CENSUS = AdmissibleSchemes(verdicts(SOME))


def test_the_sets_drawn_from_the_verdicts():
    assert CENSUS.admissible == SOME
    assert CENSUS.cooperative == sorted(s for s in SOME if s.cooperative) and CENSUS.cooperative


def test_the_rows_answer_list_schemes():
    rows = CENSUS.rows(TABLE, TABLE.distinct(), admissible_only=False)
    assert [r.mask for r in rows] == [s.mask for s in TABLE.distinct()]  # Table 2's order, all 110
    scheme = parse_mask(rows[0].mask)
    assert rows[0] == (
        scheme.mask,
        TABLE.number(scheme),
        scheme.mirror().mask,
        scheme.self_symmetric,
        scheme in SOME,
        "" if scheme in SOME else f"{scheme} moves freely",
        scheme.cooperative,
    )
    only = CENSUS.rows(TABLE, SCHEMES, admissible_only=True)
    assert {r.mask for r in only} == {s.mask for s in SOME} and all(r.admissible and not r.reason for r in only)


@given(st.sets(st.sampled_from(SCHEMES)), st.booleans())
def test_admissible_only_leaves_out_exactly_the_inadmissible(admissible, distinct):
    census = AdmissibleSchemes(verdicts(admissible))
    schemes = TABLE.distinct() if distinct else SCHEMES
    rows = census.rows(TABLE, schemes, admissible_only=True)
    assert [r.mask for r in rows] == [s.mask for s in schemes if s in admissible]
    assert len(census.rows(TABLE, schemes, admissible_only=False)) == len(schemes)


@pytest.mark.parametrize(
    "mask, expected, warned",
    [
        ("10110-00100", "10110-00100", False),  # a 4-joint scheme stands for itself
        # the contained admissible scheme with the largest sigma (here: the most joints 7 to 10),
        # the first of a tie
        ("10011-00110", "10010-00110", False),
        # no admissible scheme inside (joint 1 not actuated): the most regular one all the same, warned
        ("01011-00110", "01010-00110", True),
    ],
)
def test_a_redundant_set_stands_in_as_its_most_regular_admissible_scheme(mask, expected, warned):
    joint_set = parse_mask(mask) if mask.count("1") == 4 else parse_actuated(mask)
    scheme, warning = CENSUS.stand_in(joint_set, lambda s: sum(j >= 6 for j in s.joints))
    assert scheme.mask == expected
    assert (warning is not None) == warned
    if warned:
        assert warning.kind == "actuation_scheme/inadmissible" and warning.severity == "warn"
        assert warning.text == f"{joint_set} is inadmissible: the passive joints are not valid"
