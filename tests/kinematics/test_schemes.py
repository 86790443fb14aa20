"""Actuation schemes (schemes.py): masks, mirrors, Table 2's numbering, parsing that names the fault."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.schemes import Scheme, SchemeError, SchemeTable, all_schemes, parse_mask

SCHEMES = all_schemes()
TABLE = SchemeTable(load_table2())
schemes = st.sampled_from(SCHEMES)


def test_there_are_210_schemes_in_order():
    assert len(SCHEMES) == 210 == len(set(SCHEMES)) and sorted(SCHEMES) == SCHEMES


@given(scheme=schemes)
def test_mask_parse_round_trip_and_mirror(scheme):
    assert parse_mask(scheme.mask) == scheme and str(scheme) == scheme.mask
    assert scheme.mirror().mirror() == scheme
    assert sorted(scheme.actuated + scheme.dependent) == list(range(10))
    assert scheme.joint_numbers == [j + 1 for j in scheme.actuated]
    assert scheme.self_symmetric == (scheme.mask[:5] == scheme.mask[6:])
    assert scheme.cooperative == ("1" in scheme.mask[:5] and "1" in scheme.mask[6:])


@given(scheme=schemes)
def test_table2_numbers_a_scheme_and_its_mirror_alike(scheme):
    number = TABLE.number(scheme)
    assert 1 <= number <= 110 and TABLE.number(scheme.mirror()) == number
    assert TABLE.parse(str(number)) in {scheme, scheme.mirror()}


def test_table2_lists_110_distinct_classes():
    distinct = TABLE.distinct()
    assert len(distinct) == 110 and TABLE.parse("4") == distinct[3] == parse_mask("11100-00100")


def test_parse_by_joint_names(config):
    names = config.joint_names
    assert TABLE.parse(f"{names[5]}, {names[0]},{names[2]},{names[9]}", names) == Scheme((0, 2, 5, 9))


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("", "empty scheme"),
        ("1110-000001", "5\\+5 bits"),
        ("11100-00000", "actuates 3 joints, not 4"),
        ("0", "not in Table 2"),
        ("²", "5\\+5 bits"),  # not a number, though str.isdigit says so
        ("a,b", "no joint names known"),
    ],
)
def test_bad_text_is_refused_naming_the_fault(text, fragment):
    with pytest.raises(SchemeError, match=fragment):
        TABLE.parse(text)


def test_bad_joint_names_are_refused(config):
    names = config.joint_names
    for text, fragment in [
        (f"nope,{names[0]}", "unknown joint names"),
        (f"{names[0]},{names[0]},{names[1]},{names[2]}", "duplicated"),
        (f"{names[0]},{names[1]}", "2 joint names given"),
    ]:
        with pytest.raises(SchemeError, match=fragment):
            TABLE.parse(text, names)


@pytest.mark.parametrize("joints", [(0, 1, 2), (0, 0, 1, 2), (2, 1, 0, 3), (0, 1, 2, 10)])
def test_a_scheme_is_4_distinct_joints_in_order(joints):
    with pytest.raises(SchemeError, match="4 distinct joints"):
        Scheme(joints)


def test_a_wrong_table_is_refused():
    rows = load_table2()
    with pytest.raises(SchemeError, match="must cover the 210 schemes"):
        SchemeTable(rows[:-1])
    number, mask, symmetric = rows[0]
    with pytest.raises(SchemeError, match="self_symmetric"):
        SchemeTable([(number, mask, not symmetric), *rows[1:]])
    with pytest.raises(SchemeError, match="already numbered"):
        SchemeTable([*rows, (111, mask, symmetric)])
