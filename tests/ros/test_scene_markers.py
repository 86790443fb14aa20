"""The scene on ROS (ros/scene_markers.py): each scene marker as a visualization_msgs/Marker
field for field, and SceneTracker: the latest of each input, a message it cannot use named
(and the scene kept as it was)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from nao_coop_kinematics.ros.scene_markers import INPUT_TOPICS, KINDS, SceneTracker, marker_array, marker_message
from nao_coop_kinematics.runtime.params_file import load_suite_object
from nao_coop_kinematics.viz.scene import FRAME_ID, JOINTS, Marker, Scene
from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, KinematicsStatus


@pytest.fixture(scope="module")
def scene(config, model):
    return Scene(config, model, load_suite_object().box(config, model))


@pytest.fixture
def tracker(scene, config):
    return SceneTracker(scene, config, margin=0.02)


def joint_state(config, q_nao, sec=7):
    msg = JointState(name=list(config.joint_names), position=list(q_nao), velocity=[0.0] * 10)
    msg.header.stamp.sec = sec
    return msg


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_a_marker_is_the_message_field_for_field(kind):
    marker = Marker(
        kind=kind,
        id=3,
        namespace="ns",
        position=np.array([0.1, -0.2, 0.3]),
        orientation=np.array([0.0, 0.0, math.sin(0.25), math.cos(0.25)]),
        scale=np.array([0.01, 0.02, 0.03]),
        colour=(0.1, 0.2, 0.3, 0.4),
        points=np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]),
        colours=((1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 0.5)),
        text="no. 41",
    )
    stamp = Time(sec=5, nanosec=10)
    msg = deserialize_message(serialize_message(marker_array([marker], stamp)), MarkerArray).markers[0]
    assert (msg.header.frame_id, msg.header.stamp, msg.ns, msg.id) == (FRAME_ID, stamp, "ns", 3)
    assert msg.type == KINDS[kind] and msg.action == msg.ADD and msg.text == "no. 41"
    pose = msg.pose
    assert [pose.position.x, pose.position.y, pose.position.z] == [0.1, -0.2, 0.3]
    assert [pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w] == pytest.approx(
        list(marker.orientation)
    )
    assert [msg.scale.x, msg.scale.y, msg.scale.z] == [0.01, 0.02, 0.03]
    assert [msg.color.r, msg.color.g, msg.color.b, msg.color.a] == pytest.approx([0.1, 0.2, 0.3, 0.4])
    assert [[p.x, p.y, p.z] for p in msg.points] == [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]
    assert [(c.r, c.g, c.a) for c in msg.colors] == [(1.0, 0.0, 1.0), (0.0, 1.0, 0.5)]


def test_the_scene_s_markers_all_convert(tracker, config):
    grasp = load_suite_object().grasp_nao
    assert tracker.update("joint_states", joint_state(config, grasp)) is None
    markers = tracker.markers()
    array = marker_array(markers, tracker.stamp)
    assert len(array.markers) == len(markers) > 10 and all(m.header.stamp.sec == 7 for m in array.markers)
    assert {m.type for m in array.markers} <= set(KINDS.values())
    assert all(marker_message(m, tracker.stamp).ns == m.namespace for m in markers)


def test_every_input_updates_the_scene_and_marks_it_changed(tracker, config):
    grasp = np.array(load_suite_object().grasp_nao)
    assert set(INPUT_TOPICS) == {"joint_states", "actuation_scheme", "controller/status", "kinematics/status"}
    assert tracker.update("joint_states", joint_state(config, grasp + 0.01, sec=9)) is None
    assert tracker.changed and tracker.stamp.sec == 9
    assert np.allclose(config.to_nao(tracker.inputs.q), grasp + 0.01)
    tracker.markers()
    assert not tracker.changed
    assert tracker.update("actuation_scheme", ActuationScheme(mask="10100-10001", paper_number=41)) is None
    assert tracker.inputs.scheme.mask == "10100-10001" and tracker.inputs.paper_number == 41 and tracker.changed
    assert tracker.update("actuation_scheme", ActuationScheme(mask="10100-10001", paper_number=0)) is None
    assert tracker.inputs.paper_number is None  # no Table 2 number given: none shown
    status = ControllerStatus(eta=1.5, tracking_error=2e-3, saturated=True, saturated_joints=["LWristYaw"])
    assert tracker.update("controller/status", status) is None
    assert (tracker.inputs.eta, tracker.inputs.tracking_error, tracker.inputs.saturated_joints) == (
        1.5,
        2e-3,
        ("LWristYaw",),
    )
    stale = ControllerStatus(eta=0.0, tracking_error=9.0, stale_input=True, saturated_joints=["LWristYaw"])
    assert tracker.update("controller/status", stale) is None
    # a stale controller has no tracking error to show, and a zero eta is "not yet"
    assert (tracker.inputs.eta, tracker.inputs.tracking_error, tracker.inputs.saturated_joints) == (None, None, ())
    kinematics = KinematicsStatus(min_singular_value=0.004, nearest_singularity="serial")
    assert tracker.update("kinematics/status", kinematics) is None
    assert (tracker.inputs.sigma, tracker.inputs.nearest_singularity) == (0.004, "serial")
    joints = [m for m in tracker.markers() if m.namespace == JOINTS]
    assert len(joints) == 10


@pytest.mark.parametrize(
    "topic, message, reason",
    [
        ("tf", JointState(), "tf: not an input of the scene"),
        ("joint_states", JointState(name=["RShoulderPitch"], position=[0.0], velocity=[0.0]), "joint_states: missing"),
        ("actuation_scheme", ActuationScheme(mask="1111-00000"), "actuation_scheme: mask '1111-00000' is not 5+5"),
        # the scene draws 4-motor schemes only: a redundant one is named, the last 4-motor one kept
        ("actuation_scheme", ActuationScheme(mask="10110-10001"), "actuation_scheme: mask '10110-10001' actuates 5"),
        ("controller/status", ControllerStatus(eta=math.nan), "controller/status: eta or tracking error not finite"),
        ("controller/status", ControllerStatus(tracking_error=math.inf), "controller/status: eta or tracking"),
        ("kinematics/status", KinematicsStatus(min_singular_value=math.nan), "kinematics/status: min_singular"),
    ],
)
def test_a_message_it_cannot_use_is_named_and_changes_nothing(tracker, config, topic, message, reason):
    grasp = load_suite_object().grasp_nao
    tracker.update("joint_states", joint_state(config, grasp))
    tracker.update("actuation_scheme", ActuationScheme(mask="11100-00100", paper_number=4))
    tracker.markers()
    before = (tracker.inputs.q.copy(), tracker.inputs.scheme, tracker.inputs.eta, tracker.inputs.sigma, tracker.stamp)
    problem = tracker.update(topic, message)
    assert problem is not None and problem.startswith(reason) and "\n" not in problem
    assert not tracker.changed
    after = (tracker.inputs.q, tracker.inputs.scheme, tracker.inputs.eta, tracker.inputs.sigma, tracker.stamp)
    assert np.array_equal(before[0], after[0]) and before[1:] == after[1:]
