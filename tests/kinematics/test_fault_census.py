"""Which motor losses a scheme set survives (analysis/fault_census.py): invariants, a brute-force
recount over the census, NAO's mirror symmetry, bad input."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.actuation import ActuatedSet, contained_admissible
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.analysis.fault_census import (
    FaultCensusError,
    LossSurvival,
    contains_admissible_table,
    fault_census,
    fault_records,
    format_faults,
)
from nao_coop_kinematics.model.robot_config import ARM_JOINTS, N_JOINTS
from nao_coop_kinematics.schemes import N_ACTUATED, Scheme


@pytest.fixture(scope="module")
def verdicts(config, model):
    """The census' verdicts of the 210 schemes (30 samples give the same verdicts as 100)."""
    return admissibility(model, config.lower_mdh, config.upper_mdh, samples=30, seed=0)


@pytest.fixture(scope="module")
def admissible(verdicts) -> list[Scheme]:
    return sorted(s for s, v in verdicts.items() if v.admissible)


@pytest.fixture(scope="module")
def nao(admissible):
    return fault_census([s.joints for s in admissible], N_JOINTS, N_ACTUATED)


@st.composite
def families(draw):
    """A robot of n joints, m per scheme, and any family of admissible m-joint schemes."""
    n = draw(st.integers(1, 8))
    m = draw(st.integers(1, n))
    combos = list(itertools.combinations(range(n), m))
    return n, m, draw(st.lists(st.sampled_from(combos), unique=True, max_size=len(combos)))


def recount(schemes: list[tuple[int, ...]], n: int, m: int, lost: tuple[int, ...]) -> tuple[int, int]:
    """By the definition: schemes actuating none of ``lost``; sets of more than m joints whose
    joints outside ``lost`` contain an admissible scheme."""
    gone = set(lost)
    left = sum(not gone & set(s) for s in schemes)
    redundant = sum(
        any(set(s) <= set(r) - gone for s in schemes)
        for k in range(m + 1, n + 1)
        for r in itertools.combinations(range(n), k)
    )
    return left, redundant


# ---------------------------------------------------------------- any robot
@given(families())
def test_counts_match_a_recount_by_the_definition(family):
    n, m, schemes = family
    census = fault_census(schemes, n, m)
    for loss in (census.intact, *census.losses):
        assert (loss.admissible, loss.redundant_sets) == recount(schemes, n, m, loss.lost), loss
    assert census.intact.admissible == len(schemes)
    assert [loss.lost for loss in census.losses] == [
        lost for count in (1, 2) for lost in itertools.combinations(range(n), count)
    ]


@given(families())
def test_a_loss_never_leaves_more_and_a_pair_no_more_than_either_joint(family):
    n, m, schemes = family
    census = fault_census(schemes, n, m)
    single = {loss.lost[0]: loss for loss in census.of_size(1)}
    for loss in single.values():
        assert loss.admissible <= census.intact.admissible
        assert loss.redundant_sets <= census.intact.redundant_sets
    for pair in census.of_size(2):
        for j in pair.lost:
            assert pair.admissible <= single[j].admissible
            assert pair.redundant_sets <= single[j].redundant_sets


@given(families())
def test_a_joint_no_admissible_scheme_actuates_changes_nothing(family):
    n, m, schemes = family
    census = fault_census(schemes, n, m)
    unused = set(range(n)) - {j for s in schemes for j in s}
    for loss in census.of_size(1):
        if loss.lost[0] in unused:
            assert (loss.admissible, loss.redundant_sets) == (census.intact.admissible, census.intact.redundant_sets)


def test_the_subset_table_marks_exactly_the_supersets():
    table = contains_admissible_table([0b0011, 0b1100], 4)
    assert [mask for mask in range(16) if table[mask]] == [0b0011, 0b0111, 0b1011, 0b1100, 0b1101, 0b1110, 0b1111]
    assert not contains_admissible_table([], 3).any()


def test_one_scheme_and_nothing_else():
    # 3 joints, schemes of 2: only {0, 1} admissible; the one larger set {0, 1, 2} needs both
    census = fault_census([(1, 0)], 3, 2, max_lost=1)
    assert census.intact == LossSurvival((), 1, 1)
    assert census.losses == (LossSurvival((0,), 0, 0), LossSurvival((1,), 0, 0), LossSurvival((2,), 1, 1))


@pytest.mark.parametrize(
    "args, fragment",
    [
        (([(0, 1, 2)], 10, 4), "4 distinct joints of 0-9, got (0, 1, 2)"),
        (([(0, 0, 1, 2)], 10, 4), "distinct joints"),
        (([(0, 1, 2, 10)], 10, 4), "got (0, 1, 2, 10)"),
        (([], 0, 1), "number of joints must be 1 to"),
        (([], 30, 4), "number of joints must be 1 to"),
        (([], 5, 6), "1 to 5 joints, got m = 6"),
        (([], 5, 2, -1), "lost together cannot be negative"),
    ],
)
def test_bad_input_is_one_line_naming_it(args, fragment):
    with pytest.raises(FaultCensusError) as error:
        fault_census(*args)
    assert fragment in str(error.value) and "\n" not in str(error.value)


def test_the_names_must_be_the_robots():
    census = fault_census([(0, 1)], 3, 2)
    with pytest.raises(FaultCensusError, match="2 joint names for 3 joints"):
        fault_records(census, ["a", "b"])
    with pytest.raises(FaultCensusError, match="2 joint names for 3 joints"):
        format_faults(census, ["a", "b"])


# ---------------------------------------------------------------- NAO
def test_nao_counts_match_a_recount_over_the_census_records(nao, verdicts, admissible):
    for loss in nao.losses:
        gone = set(loss.lost)
        assert loss.admissible == sum(v.admissible and not gone & set(s.joints) for s, v in verdicts.items())
    # the redundant sets by the project's own rule (a set is admissible when it contains an admissible scheme)
    for loss in (nao.intact, *nao.of_size(1)):
        kept = [j for j in range(N_JOINTS) if j not in loss.lost]
        count = sum(
            bool(contained_admissible(ActuatedSet(tuple(j for j in r if j in kept)), admissible))
            for k in range(N_ACTUATED + 1, N_JOINTS + 1)
            for r in itertools.combinations(range(N_JOINTS), k)
            if len(set(r) & set(kept)) >= N_ACTUATED
        )
        assert loss.redundant_sets == count, loss


def test_nao_figures(nao):
    # docs/kinematics.md's census per K: 196 + 182 + 112 + 44 + 10 + 1 admissible sets of 5 to 10 motors
    assert (nao.intact.admissible, nao.intact.redundant_sets) == (139, 545)
    # without both base joints (1 and 6) the object turns freely about A1A2 (Section 4, case 2): nothing survives
    (both_bases,) = [p for p in nao.of_size(2) if p.lost == (0, ARM_JOINTS)]
    assert (both_bases.admissible, both_bases.redundant_sets) == (0, 0)
    assert all(p.admissible > 0 and p.redundant_sets > 0 for p in nao.of_size(2) if p is not both_bases)


def test_nao_mirror_joints_leave_the_same(nao):
    def mirror(lost: tuple[int, ...]) -> tuple[int, ...]:
        return tuple(sorted((j + ARM_JOINTS) % N_JOINTS for j in lost))

    by_lost = {loss.lost: loss for loss in nao.losses}
    for lost, loss in by_lost.items():
        other = by_lost[mirror(lost)]
        assert (loss.admissible, loss.redundant_sets) == (other.admissible, other.redundant_sets), lost


def test_records_name_the_joints(nao, config):
    records = fault_records(nao, config.joint_names)
    assert len(records) == N_JOINTS + N_JOINTS * (N_JOINTS - 1) // 2
    assert records[0] == {"lost": [config.joint_names[0]], "admissible": 56, "redundant_sets": 382}
    assert all(set(r) == {"lost", "admissible", "redundant_sets"} for r in records)


def test_the_text_lists_every_single_loss_and_the_worst_pair(nao, config):
    text = format_faults(nao, config.joint_names)
    rows = [line for line in text.splitlines() if line.startswith("| ") and line[2].isdigit()]
    assert len(rows) == N_JOINTS and rows[0] == f"| 1 {config.joint_names[0]} | 56 | 382 |"
    assert "45 lost pairs: schemes left min 0, median 54, max 55" in text
    assert f"Worst pair, 0 schemes left: 1 {config.joint_names[0]} + 6 {config.joint_names[5]}" in text
