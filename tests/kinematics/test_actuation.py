"""Actuated sets of 4-10 joints, the admissible-motion basis, and the per-K census."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.actuation import (
    ActuatedSet,
    actuated_sigma,
    all_actuated_sets,
    contained_admissible,
    free_motion,
    mirror_classes,
    motion_basis,
    motor_count,
    parse_actuated,
    parse_joint_set,
    regular_minimal,
    table_number,
)
from nao_coop_kinematics.analysis.actuation_census import actuated_census, actuated_records, actuated_totals
from nao_coop_kinematics.analysis.census import census, sample_closed_configurations
from nao_coop_kinematics.closure.closure import ClosedChain, dependent_sigma
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import Scheme, SchemeError, SchemeTable, all_schemes

SAMPLES = 30


@pytest.fixture(scope="module")
def samples(config, model):
    return sample_closed_configurations(model, config.lower_mdh, config.upper_mdh, SAMPLES, 0)


@pytest.fixture(scope="module")
def minimal_verdicts(samples):
    return {v.scheme: v for v in census(samples, all_schemes())}


def test_the_k4_census_agrees_with_the_scheme_census_on_all_210(samples, minimal_verdicts):
    verdicts = actuated_census(samples, 4)
    assert len(verdicts) == 210
    for verdict in verdicts:
        old = minimal_verdicts[verdict.actuated.as_scheme()]
        assert verdict.admissible == old.admissible, verdict.actuated
        if not old.admissible:  # the same free motion named, and the joints it moves
            assert verdict.reason.startswith(old.reason), (verdict.reason, old.reason)


@pytest.mark.parametrize("k", range(5, 11))
def test_a_k_set_is_admissible_exactly_when_it_contains_an_admissible_scheme(samples, minimal_verdicts, k):
    admissible = {s for s, v in minimal_verdicts.items() if v.admissible}
    verdicts = actuated_census(samples, k)
    assert len(verdicts) == math.comb(10, k)
    records = actuated_records(verdicts, admissible)
    for verdict, record in zip(verdicts, records):
        assert verdict.admissible == (record["minimal_admissible"] > 0), verdict.actuated
        assert (verdict.reason is None) == verdict.admissible
    totals = actuated_totals(records)
    assert totals["admissible"] + totals["inadmissible"] == math.comb(10, k)
    # a set and its mirror share the verdict (the two arms are mirror images)
    by_mask = {r["mask"]: r for r in records}
    assert all(by_mask[r["mirror_mask"]]["admissible"] == r["admissible"] for r in records)


def test_mirror_classes_pair_each_set_with_its_mirror():
    for k in range(4, 11):
        sets = all_actuated_sets(k)
        classes = mirror_classes(sets)
        assert all(classes[s] == classes[s.mirror()] for s in sets)
        symmetric = sum(s.self_symmetric for s in sets)
        assert len(set(classes.values())) == (len(sets) + symmetric) // 2
    assert len(set(mirror_classes(all_actuated_sets(4)).values())) == 110  # Table 2's rows


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_basis_spans_the_admissible_motions(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, q, None))
    constraint = chain.constraint_jacobian(q)
    basis = motion_basis(constraint)
    assert basis.shape == (10, 4)
    np.testing.assert_allclose(constraint @ basis, 0.0, atol=1e-12)
    np.testing.assert_allclose(basis.T @ basis, np.eye(4), atol=1e-12)
    # the margin does not depend on the basis; for k = 4 it vanishes with J_s,dep's
    mixed = basis @ np.linalg.qr(rng.normal(size=(4, 4)))[0]
    scheme = Scheme(tuple(sorted(rng.choice(10, 4, replace=False).tolist())))
    assert actuated_sigma(mixed, scheme.actuated) == pytest.approx(actuated_sigma(basis, scheme.actuated), abs=1e-12)
    assert (actuated_sigma(basis, scheme.actuated) < 1e-9) == (dependent_sigma(constraint, scheme.dependent) < 1e-9)
    # a free motion leaves the actuated joints still and is admissible
    free = free_motion(basis, (1, 2, 3, 4, 6))  # neither 1 nor 6: the rotation about A1A2
    assert free.shape[1] == 1
    np.testing.assert_allclose(free[[1, 2, 3, 4, 6], 0], 0.0, atol=1e-9)
    np.testing.assert_allclose(constraint @ free, 0.0, atol=1e-12)


def test_parse_and_properties(config):
    s = parse_actuated("11100-10100")
    assert s.k == 5 and s.joints == (0, 1, 2, 5, 7) and s.mask == "11100-10100"
    assert s.mirror().mask == "10100-11100" and s.cooperative and not s.self_symmetric
    assert len(s.minimal_schemes()) == 5 and all(set(m.actuated) <= set(s.actuated) for m in s.minimal_schemes())
    names = [j.name for j in config.nao_joints]
    assert parse_actuated(",".join(names[j] for j in (7, 0, 1, 2, 5)), names) == s
    assert ActuatedSet.of(Scheme((0, 1, 2, 3))).as_scheme() == Scheme((0, 1, 2, 3))
    assert parse_actuated("11111-11111").k == 10


@pytest.mark.parametrize(
    "text, fragment",
    [("11100-00000", "actuates 3 joints"), ("1110-001000", r"5\+5 bits"), ("", "empty"), ("a,b", r"5\+5 bits")],
)
def test_bad_sets(text, fragment):
    with pytest.raises(SchemeError, match=fragment):
        parse_actuated(text)


def test_bad_names_and_sizes(config):
    names = [j.name for j in config.nao_joints]
    with pytest.raises(SchemeError, match="unknown joint names"):
        parse_actuated("nope," + names[0], names)
    with pytest.raises(SchemeError, match="4 to 10"):
        all_actuated_sets(3)
    with pytest.raises(SchemeError, match="4 to 10 distinct"):
        ActuatedSet((0, 0, 1, 2, 3))


def test_schemes_command_per_k(capsys):
    from nao_coop_kinematics.cli.main import main

    assert main(["schemes", "--actuated", "6", "--samples", "10", "--format", "json"]) == 0
    records = json.loads(capsys.readouterr().out)
    assert len(records) == math.comb(10, 6) and all(r["k"] == 6 for r in records)
    assert {r["mirror_class"] for r in records} == set(range(1, len({r["mirror_class"] for r in records}) + 1))
    assert main(["schemes", "--actuated", "5", "--samples", "10"]) == 0
    assert "252 sets of 5 motors in 126 mirror classes" in capsys.readouterr().out
    for argv, fragment in [
        (["--actuated", "3"], "--actuated: 3 is outside [4, 10]"),
        (["--actuated", "5", "--distinct"], "--distinct"),
    ]:
        assert main(["schemes", *argv]) == 2
        err = capsys.readouterr().err
        assert fragment in err and len(err.strip().splitlines()) == 1


TABLE = SchemeTable(load_table2())
joint_sets = st.lists(st.integers(0, 9), min_size=4, max_size=10, unique=True).map(lambda js: tuple(sorted(js)))


@settings(max_examples=200, deadline=None)
@given(joints=joint_sets, spaces=st.sampled_from(["", " ", "  "]), shuffle=st.randoms())
def test_set_scheme_text_of_4_to_10_joints_round_trips(config, joints, spaces, shuffle):
    """A mask and the joint names (any order, spaces around) name the same set: a Scheme for 4
    joints, an ActuatedSet for 5 to 10, whose mask gives it back."""
    bits = "".join("1" if j in joints else "0" for j in range(10))
    mask = f"{bits[:5]}-{bits[5:]}"
    from_mask = parse_joint_set(TABLE, spaces + mask + spaces, config.joint_names)
    names = [config.joint_names[j] for j in joints]
    shuffle.shuffle(names)
    from_names = parse_joint_set(TABLE, (spaces + "," + spaces).join(names), config.joint_names)
    assert from_mask == from_names and from_mask.joints == joints and from_mask.mask == mask
    assert motor_count(from_mask) == len(joints)
    assert isinstance(from_mask, Scheme) == (len(joints) == 4)
    assert table_number(TABLE, from_mask) == (TABLE.number(from_mask) if len(joints) == 4 else 0)
    assert parse_joint_set(TABLE, from_mask.mask) == from_mask  # what actuation_scheme carries


@settings(max_examples=100, deadline=None)
@given(joints=st.lists(st.integers(0, 9), min_size=0, max_size=3, unique=True), duplicate=st.integers(0, 3))
def test_set_scheme_text_of_too_few_or_repeated_joints_is_refused(config, joints, duplicate):
    bits = "".join("1" if j in joints else "0" for j in range(10))
    with pytest.raises(SchemeError, match="not 4 to 10|not 4"):
        parse_joint_set(TABLE, f"{bits[:5]}-{bits[5:]}", config.joint_names)
    names = [config.joint_names[j] for j in range(4)] + [config.joint_names[duplicate]]
    with pytest.raises(SchemeError, match="duplicated"):
        parse_joint_set(TABLE, ",".join(names), config.joint_names)


def test_set_scheme_numbers_are_table_2s_and_bad_text_says_why(config):
    assert parse_joint_set(TABLE, "41") == TABLE.parse("41")
    for text, fragment in [("111", "not in Table 2"), ("1111-00000", r"not 5\+5 bits"), ("", "empty")]:
        with pytest.raises(SchemeError, match=fragment):
            parse_joint_set(TABLE, text, config.joint_names)
    with pytest.raises(SchemeError, match="unknown joint names"):
        parse_joint_set(TABLE, "RShoulderPitch,Bogus,LElbowYaw,LWristYaw,LElbowRoll", config.joint_names)


def test_a_redundant_sets_stand_in_is_its_most_regular_admissible_scheme(config, model, minimal_verdicts):
    admissible = {s for s, v in minimal_verdicts.items() if v.admissible}
    q = config.from_nao(np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]))
    constraint = ClosedChain(with_grasp(model, q, None)).constraint_jacobian(q)
    sigma = lambda m: dependent_sigma(constraint, m.dependent)  # noqa: E731
    for k in (5, 6, 10):
        for s in all_actuated_sets(k)[::7]:
            members = contained_admissible(s, admissible)
            if not members:
                with pytest.raises(SchemeError, match="inadmissible"):
                    regular_minimal(s, admissible, sigma)
                continue
            chosen = regular_minimal(s, admissible, sigma)
            assert chosen in members and set(chosen.joints) <= set(s.joints)
            assert sigma(chosen) == max(sigma(m) for m in members)
    scheme = TABLE.parse("41")
    assert regular_minimal(scheme, admissible, sigma) is scheme
