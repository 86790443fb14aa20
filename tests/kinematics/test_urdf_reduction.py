"""model/urdf_reduction.py: the chains base to tip, the held joints folded, the links above the
base dropped with gravity re-expressed, continuous joints made revolute, and each input it
cannot take refused in one line."""

from __future__ import annotations

import dataclasses
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_reader import ConfigError
from nao_coop_kinematics.model.robot_description import TreeSource, parse_description
from nao_coop_kinematics.model.urdf_reduction import PAIR_BASE, WIDE_LIMIT, reduce_description

from .robots import description

OBJECT = {"mass": 1.0, "com": [0, 0, 0], "inertia": [0.01, 0, 0, 0.01, 0, 0.01]}


def joint_types(urdf: str) -> dict[str, str]:
    return {j.get("name"): j.get("type") for j in ET.fromstring(urdf).iter("joint")}


def test_two_copies_are_prefixed_on_one_base_and_the_grippers_held():
    reduced = reduce_description(description("so101_pair"))
    names = ("shoulder_pan", "shoulder_lift", "elbow_flex", "wrist_flex", "wrist_roll")
    assert reduced.first == tuple("left_" + n for n in names)
    assert reduced.second == tuple("right_" + n for n in names)
    assert reduced.base == PAIR_BASE and reduced.tips == ("left_gripper_frame_link", "right_gripper_frame_link")
    types = joint_types(reduced.urdf)
    assert types["left_gripper"] == types["right_gripper"] == "fixed" and types["left_mount"] == "fixed"
    assert reduced.held == {"left_gripper": 0.0, "right_gripper": 0.0}


def test_shared_joints_held_move_the_base_to_where_the_arms_branch():
    reduced = reduce_description(description("g1"))
    assert reduced.base == "torso_link" and len(reduced.first) == len(reduced.second) == 7
    links = {link.get("name") for link in ET.fromstring(reduced.urdf).iter("link")}
    assert "pelvis" not in links and "left_knee_link" not in links  # above the base: dropped
    assert reduced.first[0] == "right_shoulder_pitch_joint" and reduced.second[0] == "left_shoulder_pitch_joint"


@settings(max_examples=10)
@given(pitch=st.floats(-0.5, 0.5), yaw=st.floats(-0.5, 0.5))
def test_a_held_waist_tilts_gravity_in_the_base_frame(pitch, yaw):
    d = description("g1")
    held = {**d.held, "waist_pitch_joint": pitch, "waist_yaw_joint": yaw}
    reduced = reduce_description(dataclasses.replace(d, held=held))
    full = pin.buildModelFromUrdf(str(d.source.urdf))
    data = full.createData()
    q = pin.neutral(full)
    for name, value in held.items():
        q[full.joints[full.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(full, data, q)
    rotation = data.oMf[full.getFrameId("torso_link")].rotation  # world to torso, pelvis at rest
    np.testing.assert_allclose(reduced.gravity, rotation.T @ np.array([0, 0, -9.81]), atol=1e-12)


def test_the_reduced_model_is_the_full_one_at_the_held_values():
    """Forward kinematics of a tip, reduced model against the full URDF with the joints held."""
    d = description("talos")
    reduced = reduce_description(d)
    small, full = pin.buildModelFromXML(reduced.urdf), pin.buildModelFromUrdf(str(d.source.urdf))
    rng = np.random.default_rng(1)
    q_small, q_full = pin.neutral(small), pin.neutral(full)
    for name in reduced.joints:
        value = rng.uniform(-1, 1)
        q_small[small.joints[small.getJointId(name)].idx_q] = value
        q_full[full.joints[full.getJointId(name)].idx_q] = value
    poses = []
    for model, q in ((small, q_small), (full, q_full)):
        data = model.createData()
        pin.framesForwardKinematics(model, data, q)
        base, tip = data.oMf[model.getFrameId(reduced.base)], data.oMf[model.getFrameId(reduced.tips[0])]
        poses.append((base.inverse() * tip).homogeneous)
    np.testing.assert_allclose(poses[0], poses[1], atol=1e-12)


TINY = """<robot name="tiny">
  <link name="base"/><link name="a1"/><link name="a2"/><link name="b1"/><link name="b2"/>
  <joint name="ja1" type="{kind}"><parent link="base"/><child link="a1"/><axis xyz="0 0 1"/>{limit}</joint>
  <joint name="ja2" type="revolute"><parent link="a1"/><child link="a2"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jb1" type="revolute"><parent link="base"/><child link="b1"/><origin xyz="0 0.3 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jb2" type="revolute"><parent link="b1"/><child link="b2"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""
LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def tiny(tmp_path: pathlib.Path, kind: str = "revolute", tips=("a2", "b2"), base="base", text=None, **extra):
    path = tmp_path / "tiny.urdf"
    path.write_text(text if text is not None else TINY.format(kind=kind, limit="" if kind == "continuous" else LIMIT))
    data = {"name": "tiny", "source": {"urdf": str(path), "base": base, "tips": list(tips)}}
    data.update(grasp={"object": [0, 0, 0, 0, 0, 0]}, object=OBJECT, **extra)
    return parse_description(data, "tiny.yaml", tmp_path)


def test_a_continuous_joint_becomes_revolute_with_wide_limits(tmp_path):
    reduced = reduce_description(tiny(tmp_path, "continuous"))
    model = pin.buildModelFromXML(reduced.urdf)
    assert model.nq == model.nv == 4
    joint = model.joints[model.getJointId("ja1")]
    assert model.lowerPositionLimit[joint.idx_q] == -WIDE_LIMIT and model.upperPositionLimit[joint.idx_q] == WIDE_LIMIT


def test_the_overrides_reach_the_limits(tmp_path):
    d = tiny(tmp_path, joints={"ja2": {"lower": -0.5, "upper": 0.25, "effort": 7, "damping": 0.1, "armature": 0.01}})
    reduced = reduce_description(d)
    model = pin.buildModelFromXML(reduced.urdf)
    joint = model.joints[model.getJointId("ja2")]
    assert (model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]) == (-0.5, 0.25)
    assert model.effortLimit[joint.idx_v] == 7 and model.damping[joint.idx_v] == 0.1
    assert reduced.armature["ja2"] == 0.01 and reduced.armature["ja1"] == 0.0


@pytest.mark.parametrize(
    "change, fragment",
    [
        (dict(kind="prismatic"), "joint 'ja1' of the first chain is prismatic"),
        (dict(tips=("a2", "nowhere")), "no link 'nowhere' (the second tip)"),
        (dict(base="nowhere"), "no link 'nowhere' (the base)"),
        (dict(base="a1"), "the second tip 'b2' is not below the base 'a1'"),
        (dict(tips=("a1", "b2")), "the first chain has 1 movable joints"),
        (dict(text="<robot><link"), "not a URDF"),
        (dict(text="<robo/>"), "not a URDF: the root element is <robo>"),
        (dict(held={"nope": 0.0}), "held.nope: no such joint"),
        (dict(held={"ja2": 0.0}), "held.ja2: joint of the first chain"),
        (dict(joints={"nope": {"lower": 0.0}}), "joints.nope: not a joint of either chain"),
    ],
)
def test_what_it_cannot_take_is_one_line(tmp_path, change, fragment):
    with pytest.raises(ConfigError) as raised:
        reduce_description(tiny(tmp_path, **change))
    assert fragment in str(raised.value) and "\n" not in str(raised.value), str(raised.value)


def test_chains_sharing_joints_not_held_are_refused():
    d = description("talos")
    with pytest.raises(ConfigError, match="the chains share joints torso_1_joint, torso_2_joint .*hold them"):
        reduce_description(dataclasses.replace(d, held={}))


def test_a_xacro_file_is_expanded(tmp_path):
    text = TINY.format(kind="revolute", limit=LIMIT).replace('<robot name="tiny">', "")
    macro = (
        '<robot name="tiny" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:property name="reach" value="0.1"/>' + text.replace('xyz="0.1 0 0"', 'xyz="${reach} 0 0"')
    )
    path = tmp_path / "tiny.urdf.xacro"
    path.write_text(macro)
    d = tiny(tmp_path)
    d = dataclasses.replace(d, source=TreeSource(path, "base", ("a2", "b2")))
    reduced = reduce_description(d)
    assert reduced.first == ("ja1", "ja2") and "${reach}" not in reduced.urdf
