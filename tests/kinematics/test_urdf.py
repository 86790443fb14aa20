"""The generated URDF against the model: forward kinematics, ranges, masses, the box."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.object_box import grasped_box
from nao_coop_kinematics.model.urdf import BASE_LINK, OBJECT_LINK, robot_urdf

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]
SIDES = [0.1, 0.05, 0.04]
MASS = 0.2


@pytest.fixture(scope="module")
def described(config, model):
    q_grasp = config.from_nao(np.array(GRASP_NAO))
    box = grasped_box(model, q_grasp, SIDES, MASS)
    text = robot_urdf(config, box)
    return text, pin.buildModelFromXML(text), box


def urdf_configuration(config, urdf_model: pin.Model, q_mdh: np.ndarray) -> np.ndarray:
    """The URDF model's q (NAO angles, in its own joint order) for MDH angles q_mdh."""
    q_nao = config.to_nao(q_mdh)
    q = np.zeros(urdf_model.nq)
    for name, value in zip(config.joint_names, q_nao):
        q[urdf_model.joints[urdf_model.getJointId(name)].idx_q] = value
    return q


def test_forward_kinematics_matches_the_model(config, model, described):
    """Every NAO link frame of the URDF sits where the MDH model puts it, at random angles
    inside NAO's ranges (and a little outside: the formula has no range)."""
    _, urdf_model, _ = described
    urdf_data, data = urdf_model.createData(), model.createData()
    rng = np.random.default_rng(14)
    lower, upper = config.lower_mdh - 0.3, config.upper_mdh + 0.3
    for _ in range(50):
        q = rng.uniform(lower, upper)
        pin.framesForwardKinematics(model, data, q)
        pin.framesForwardKinematics(urdf_model, urdf_data, urdf_configuration(config, urdf_model, q))
        for link in config.nao_links:
            expected = data.oMf[model.getFrameId(f"nao_{link.name}")]
            got = urdf_data.oMf[urdf_model.getFrameId(link.name)]
            assert np.allclose(got.homogeneous, expected.homogeneous, atol=1e-9), link.name


def test_object_rides_on_the_right_hand(config, model, described):
    """The box link is at the box pose on frame 5 (centre midway between the hands at the
    grasp, the dynamics' convention), whatever the angles."""
    from nao_coop_dynamics.model.objects import box_object

    _, urdf_model, box = described
    q_grasp = config.from_nao(np.array(GRASP_NAO))
    assert np.allclose(box.in_frame_5[:3, 3], box_object(model, q_grasp, MASS, np.array(SIDES)).com, atol=1e-12)
    urdf_data, data = urdf_model.createData(), model.createData()
    for q in (q_grasp, q_grasp + 0.2, q_grasp - np.linspace(0.1, 0.5, 10)):
        pin.framesForwardKinematics(model, data, q)
        pin.framesForwardKinematics(urdf_model, urdf_data, urdf_configuration(config, urdf_model, q))
        expected = data.oMf[model.getFrameId("mdh_5")].homogeneous @ box.in_frame_5
        got = urdf_data.oMf[urdf_model.getFrameId(OBJECT_LINK)].homogeneous
        assert np.allclose(got, expected, atol=1e-9)
    # at the grasp the box centre is midway between the hands
    pin.forwardKinematics(model, data, q_grasp)
    pin.framesForwardKinematics(urdf_model, urdf_data, urdf_configuration(config, urdf_model, q_grasp))
    midway = 0.5 * (data.oMi[5].translation + data.oMi[10].translation)
    assert np.allclose(urdf_data.oMf[urdf_model.getFrameId(OBJECT_LINK)].translation, midway, atol=1e-9)


def test_names_ranges_limits_and_masses(config, described):
    _, urdf_model, _ = described
    assert sorted(urdf_model.names[1:]) == sorted(config.joint_names)
    for joint, motor in zip(config.nao_joints, config.motors):
        idx = urdf_model.joints[urdf_model.getJointId(joint.name)].idx_q
        assert urdf_model.lowerPositionLimit[idx] == pytest.approx(joint.lower)
        assert urdf_model.upperPositionLimit[idx] == pytest.approx(joint.upper)
        assert urdf_model.effortLimit[idx] == pytest.approx(motor.peak_torque_joint)
        assert urdf_model.velocityLimit[idx] == pytest.approx(motor.speed_limit_joint)
    links = sum(link.mass for link in config.nao_links)
    assert pin.computeTotalMass(urdf_model) == pytest.approx(links + MASS)


def test_inertias_match_the_model(config, described):
    """The arms' inertias (no object) are the model's, seen in NAO's link frames (nao_urdf source)."""
    if config.inertia_source != "nao_urdf":
        pytest.skip("the URDF carries NAO's inertial data; the config uses another source")
    text = robot_urdf(config, None)
    urdf_model = pin.buildModelFromXML(text)
    model = build_model(config)
    urdf_data, data = urdf_model.createData(), model.createData()
    q = np.random.default_rng(3).uniform(config.lower_mdh, config.upper_mdh)
    pin.forwardKinematics(model, data, q)
    pin.forwardKinematics(urdf_model, urdf_data, urdf_configuration(config, urdf_model, q))
    for j, name in enumerate(config.joint_names, start=1):
        expected = data.oMi[j].act(model.inertias[j])
        jid = urdf_model.getJointId(name)
        got = urdf_data.oMi[jid].act(urdf_model.inertias[jid])
        assert np.allclose(got.matrix(), expected.matrix(), atol=1e-12), name


def test_only_simple_shapes_and_one_tree(config, described):
    text, _, _ = described
    root = ET.fromstring(text)
    shapes = {child.tag for geometry in root.iter("geometry") for child in geometry}
    assert shapes <= {"box", "cylinder", "sphere"} and "box" in shapes
    children = [joint.find("child").get("link") for joint in root.iter("joint")]
    links = [link.get("name") for link in root.iter("link")]
    assert len(set(children)) == len(children) and set(links) - set(children) == {BASE_LINK}
    assert OBJECT_LINK not in {link.get("name") for link in ET.fromstring(robot_urdf(config, None)).iter("link")}


def test_bad_sides_are_refused(config, model):
    with pytest.raises(ValueError, match="sides"):
        grasped_box(model, np.zeros(10), [0.1, -0.2, 0.1], 0.2)
