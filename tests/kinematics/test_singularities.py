"""Singularity conditions of Section 6 against the geometry, and Table 3 reproduced."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.singularities import analyze, s_joint_on_base_axis_angle, wrench_margin
from nao_coop_kinematics.analysis.table3 import ROWS, base_equal_elbow_yaw, row_configuration
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import SchemeTable, parse_mask

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def generic(config, seed):
    return np.random.default_rng(seed).uniform(config.lower_mdh, config.upper_mdh)


@settings(max_examples=30, deadline=None)
@given(seed=seeds, branch=st.sampled_from([0.0, -np.pi]))
def test_s_joint_centre_on_the_base_axis_at_the_geometric_angle(config, seed, branch):
    q = generic(config, seed)
    q[1] = s_joint_on_base_axis_angle(config.mdh[2].d, config.mdh[2].r) + branch
    q[6] = s_joint_on_base_axis_angle(config.mdh[7].d, config.mdh[7].r) + branch
    frames = forward_kinematics(config.mdh, q)
    for arm in (0, 5):
        a, axis, b = frames[arm][:3, 3], frames[arm][:3, 2], frames[arm + 3][:3, 3]
        assert np.linalg.norm(np.cross(b - a, axis)) < 1e-12


def test_the_printed_angle_does_not_put_the_s_joint_on_the_axis(config):
    """The paper's theta2 = atan(-r3/d3): B1 is then far from axis 1 (documented)."""
    q = generic(config, 0)
    q[1] = np.arctan(-config.mdh[2].r / config.mdh[2].d)
    frames = forward_kinematics(config.mdh, q)
    a, axis, b = frames[0][:3, 3], frames[0][:3, 2], frames[3][:3, 3]
    assert np.linalg.norm(np.cross(b - a, axis)) > 0.05


@settings(max_examples=30, deadline=None)
@given(seed=seeds)
def test_elbow_straight_is_a_serial_singularity_of_the_right_arm(config, model, seed):
    q = generic(config, seed)
    q[3] = 0.0
    status = analyze(ClosedChain(with_grasp(model, q, None)), q, parse_mask("11100-00100"))
    assert status.serial_singular_arms == ["right"]


@settings(max_examples=30, deadline=None)
@given(seed=seeds, sign=st.sampled_from([1.0, -1.0]))
def test_actuation_singularities_of_section_6(config, model, seed, sign):
    q = generic(config, seed)
    q[5] = q[0]
    chain = ClosedChain(with_grasp(model, q, None))
    # theta1 = theta6 with q2 and q7 actuated: singular for any two other actuators
    # (admissible schemes only: joint 1 or 6 among the actuated)
    for mask in ("11100-01000", "01100-11000", "11001-01000", "01000-11100", "11010-01000"):
        assert wrench_margin(chain, q, parse_mask(mask)) < 1e-9, mask
    base_equal_elbow_yaw(sign)(q, config)
    chain = ClosedChain(with_grasp(model, q, None))
    for mask in ("11101-00000", "10001-01001", "11001-10000"):
        assert wrench_margin(chain, q, parse_mask(mask)) < 1e-9, mask
    # and a regular scheme is not singular there
    assert wrench_margin(chain, q, parse_mask("10100-10001")) > 1e-6


def test_table3_rows_reproduce_the_paper_except_actuation_2(config, model):
    table = SchemeTable(load_table2())
    assert len(ROWS) == 11
    for row in ROWS:
        q = row_configuration(row, config)
        scheme = table.printed[row.paper_number]
        assert scheme.mask == row.paper_mask
        status = analyze(ClosedChain(with_grasp(model, q, None)), q, scheme)
        got = (status.rank_J_act, status.rank_G_p, status.Jp_NGp)
        if row.name == "Actuation Singularity 2":
            # printed rank(G_p) = 5 (no null space) with J_p N(G_p) != 0 contradicts itself
            assert got == (4, 4, "!=0")
        else:
            assert got == (row.paper_rank_J_act, row.paper_rank_G_p, row.paper_Jp_NGp), row.name


def test_detector_at_a_regular_configuration(config, model):
    q = generic(config, 7)
    status = analyze(ClosedChain(with_grasp(model, q, None)), q, parse_mask("10100-10001"))
    assert status.kind == "regular" and status.dof == 4 and status.Jp_NGp == "{}"
    assert status.rank_J_act == 4 and status.rank_G_p == 5 and status.motion_type == "1T3R"
    assert status.min_sigma_dep > 0 and np.isfinite(status.condition_dep)


def test_singular_scheme_reports_a_least_squares_J_act(config, model):
    q = generic(config, 8)
    status = analyze(ClosedChain(with_grasp(model, q, None)), q, parse_mask("01100-01100"))
    assert status.J_act_by_least_squares and status.min_sigma_dep < 1e-9


@pytest.mark.parametrize("mask", ["11100-00100", "10100-10001", "11000-10100"])
def test_mirror_configuration_gives_the_same_status_to_the_mirror_scheme(config, model, mask):
    """Reflecting the pose across the sagittal plane and mirroring the scheme changes nothing."""
    q = generic(config, 11)
    # NAO's angles of a mirrored pose: pitch the same, the other four negated
    q_nao = config.to_nao(q)
    mirrored_nao = np.concatenate([q_nao[5:], q_nao[:5]]) * np.array([1, -1, -1, -1, -1] * 2)
    q_mirror = config.from_nao(mirrored_nao)
    scheme = parse_mask(mask)
    a = analyze(ClosedChain(with_grasp(model, q, None)), q, scheme)
    b = analyze(ClosedChain(with_grasp(model, q_mirror, None)), q_mirror, scheme.mirror())
    # (singular values are not compared: the object frame is the left hand in both poses,
    # which are not mirror images of each other, and J_s's linear rows depend on that point)
    assert (a.rank_J_act, a.rank_G_p, a.motion_type, a.kind) == (b.rank_J_act, b.rank_G_p, b.motion_type, b.kind)
    assert a.rank_global_wrenches == b.rank_global_wrenches
