"""model/arm_pair.py: the description's joint order mapped to Pinocchio's, the loop closed at
the initial configuration, the object's inertia on the first tip, and the bad inputs refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.model.arm_pair import build_arm_pair
from nao_coop_kinematics.model.config_reader import ConfigError

from .robots import SHIPPED, description, pair

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


@pytest.mark.parametrize("name", ROBOTS)
def test_the_order_maps_to_pinocchios_and_back(name):
    p = pair(name)
    assert p.model.nq == p.model.nv == p.n and sorted(p.q_index) == list(range(p.n))
    q = np.linspace(-1, 1, p.n)
    assert np.array_equal(p.from_pinocchio(p.to_pinocchio(q)), q)
    for j, joint in enumerate(p.joint_names):
        assert p.q_index[j] == p.model.joints[p.model.getJointId(joint)].idx_q
    assert np.all(p.lower < p.upper) and np.all(p.lower <= p.q_initial) and np.all(p.q_initial <= p.upper)


@pytest.mark.parametrize("name", ROBOTS)
def test_the_loop_is_closed_at_the_initial_configuration(name):
    p = pair(name)
    data = p.model.createData()
    pin.framesForwardKinematics(p.model, data, p.to_pinocchio(p.q_initial))
    gap = pin.log6(data.oMf[p.grasp_frame].actInv(data.oMf[p.tip_frames[1]])).vector
    assert np.linalg.norm(gap) < 1e-12


@settings(max_examples=20)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_with_grasp_closes_the_loop_at_any_configuration(name, seed):
    p = pair(name)
    q = np.random.default_rng(seed).uniform(p.lower, p.upper)
    model = p.with_grasp(q)
    data = model.createData()
    pin.framesForwardKinematics(model, data, p.to_pinocchio(q))
    assert data.oMf[p.grasp_frame].isApprox(data.oMf[p.tip_frames[1]], 1e-12)


def test_the_object_rides_on_the_first_tip():
    p, d = pair("so101_pair"), description("so101_pair")
    bare = pin.buildModelFromXML(p.reduced.urdf)
    joint = p.model.frames[p.tip_frames[0]].parentJoint
    added = p.model.inertias[joint].mass - bare.inertias[joint].mass
    assert added == pytest.approx(d.object.mass, abs=1e-12)
    assert p.model.gravity.linear.tolist() == [0.0, 0.0, -9.81]


@pytest.mark.parametrize(
    "initial, fragment",
    [
        ({"nope": 0.0}, "initial.nope: not a joint of either chain"),
        ({"left_shoulder_pan": 0.0}, "initial: no angle for left_shoulder_lift"),
    ],
)
def test_a_bad_initial_configuration_is_one_line(initial, fragment):
    d = dataclasses.replace(description("so101_pair"), initial=initial)
    with pytest.raises(ConfigError, match=fragment):
        build_arm_pair(d)


def test_an_initial_angle_outside_its_limits_is_refused():
    d = description("so101_pair")
    initial = {**d.initial, "left_elbow_flex": 3.0}
    with pytest.raises(ConfigError, match=r"initial.left_elbow_flex: 3.0 outside its limits"):
        build_arm_pair(dataclasses.replace(d, initial=initial))


@pytest.mark.parametrize(
    "motors, fragment",
    [
        (
            {"default": None, "elbow": {"peak_torque": 1, "nominal_torque": 1}},
            "motors.elbow: not a joint of either chain",
        ),
        ({"left_shoulder_pan": {"peak_torque": 1, "nominal_torque": 1}}, "motors: no motor for left_shoulder_lift"),
    ],
)
def test_a_motor_table_that_does_not_match_the_joints_is_refused(motors, fragment):
    from nao_coop_kinematics.model.robot_description import MotorSpec

    table = {k: MotorSpec(**v) for k, v in motors.items() if v is not None}
    with pytest.raises(ConfigError, match=fragment):
        build_arm_pair(dataclasses.replace(description("so101_pair"), motors=table))
