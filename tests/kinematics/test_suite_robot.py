"""runtime/suite_robot.py: a described robot's masks round-trip for any set of m to N joints on
every shipped pair, a Table 2 number or too few joints are refused in one line, its messages
carry the URDF's angles as they are, its default scheme is admissible and holds the arms at rest
within the peaks; NAO's robot parses as the paper's Table 2 does."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics.robots import SHIPPED, description
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.arm_pair import build_arm_pair, peak_torques
from nao_coop_kinematics.model.robot_config import ConfigError
from nao_coop_kinematics.runtime.suite_robot import (
    DescribedRobot,
    NaoRobot,
    default_scheme,
    holding_schemes,
    load_described_robot,
    load_suite_robot,
)
from nao_coop_kinematics.schemes import SchemeError


@functools.cache
def robot(name: str) -> DescribedRobot:
    p = closed_initial(build_arm_pair(description(name)))
    return DescribedRobot(p, p.n - 6)  # every shipped pair: J_c of rank 6


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(SHIPPED), data=st.data())
def test_a_mask_round_trips_for_any_set_of_m_to_n_joints(name, data):
    r = robot(name)
    joints = data.draw(st.sets(st.integers(0, r.n - 1), min_size=r.m, max_size=r.n))
    joint_set = r.joint_set(joints)
    assert r.parse(joint_set.mask) == joint_set
    assert r.parse(joint_set.mask.replace("-", "")) == joint_set  # the dash is optional
    assert r.parse(",".join(r.joint_names[j] for j in joints)) == joint_set
    assert len(joint_set.mask) == r.n + 1 and joint_set.mask[r.n_first] == "-"
    assert sorted(joint_set.actuated + joint_set.dependent) == list(range(r.n))
    assert r.paper_number(joint_set) == 0


def test_a_number_or_too_few_joints_is_one_line():
    r = robot("so101_pair")
    with pytest.raises(SchemeError, match="Table 2's numbers are NAO's; so101_pair takes a mask of 5\\+5 digits"):
        r.parse("41")
    with pytest.raises(SchemeError, match="actuates 3 joints: so101_pair needs 4 at least"):
        r.parse("11100-00000")
    with pytest.raises(SchemeError, match="no joint 'elbow'"):
        r.parse("elbow,left_wrist_flex")
    with pytest.raises(SchemeError, match="has 9 digits for 10 joints"):  # a mask too short, not a number
        r.parse("010101010")


def test_the_messages_carry_the_urdf_angles_as_they_are():
    r = robot("baxter")
    q = np.linspace(-1, 1, r.n)
    for convert in (r.to_message, r.rate_to_message, r.rate_from_message):
        np.testing.assert_array_equal(convert(q), q)


@pytest.mark.parametrize("name", ["so101_pair", "baxter", "ur5_pair"])
def test_the_default_scheme_is_admissible_and_holds_within_the_peaks(name):
    r = load_described_robot(name)
    chosen = r.parse(default_scheme(r))
    assert chosen.joints in {v.actuated for v in pair_census(r.pair).admissible}
    assert r.m == len(chosen.joints) == r.n - 6
    import pinocchio as pin

    from nao_coop_kinematics.closure.pair_constraint import motion_basis

    p = r.pair
    data = p.model.createData()
    basis = motion_basis(p, data, p.q_initial, r.m)
    gravity = pin.computeGeneralizedGravity(p.model, data, p.to_pinocchio(p.q_initial))[p.v_index]
    tau = np.linalg.solve(basis[chosen.actuated].T, basis.T @ gravity)
    assert np.all(np.abs(tau) < peak_torques(p)[chosen.actuated])
    # the same static balance as the CLIDM's: N^T (g - tau on A) = 0
    full = np.zeros(r.n)
    full[chosen.actuated] = tau
    np.testing.assert_allclose(basis.T @ (gravity - full), 0.0, atol=1e-9)


def test_the_holding_schemes_are_admissible_and_ranked():
    r = load_described_robot("baxter")
    ranked = holding_schemes(r)
    admissible = {v.actuated for v in pair_census(r.pair).admissible}
    assert {s for s, _ in ranked} <= admissible and len(ranked) > 1000
    ratios = [ratio for _, ratio in ranked]
    assert ratios == sorted(ratios) and ratios[0] < 1.0 < ratios[-1]  # some cannot hold Baxter at all
    assert r.parse(default_scheme(r)).joints == ranked[0][0]


def test_nao_parses_as_table_2():
    nao = load_suite_robot("")
    assert isinstance(nao, NaoRobot) and nao.joint_names[0] and nao.m == 4
    assert isinstance(load_suite_robot("nao_t14"), NaoRobot)  # what the launch file passes by default
    assert nao.parse("41").mask == "10100-10001" and nao.parse("4").mask == "11100-00100"  # Table 2
    assert nao.paper_number(nao.parse("10100-10001")) == 41 == nao.paper_number(nao.parse("41"))
    assert nao.paper_number(nao.parse("11111-00000")) == 0  # a redundant set: no number
    names = ",".join(nao.joint_names[j] for j in (0, 2, 5, 9))
    with pytest.raises(SchemeError, match="is not 5\\+5 bits"):  # announcements: masks and numbers only
        nao.parse(names)
    with pytest.raises(SchemeError, match="not in Table 2"):
        nao.parse("999")


def test_a_robot_that_cannot_be_loaded_is_one_line():
    with pytest.raises(ConfigError, match="no such robot description"):
        load_suite_robot("no_such_robot")
    assert load_suite_robot(" so101_pair ").name == "so101_pair"
