"""The scene node on the graph: robot_description for late joiners, markers from the inputs."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from nao_coop_kinematics.mdh import forward_kinematics
from nao_coop_kinematics.ros_common import LATCHED, LATCHED_IN, STREAM
from nao_coop_kinematics.scene import ACTUATED, JOINTS, PASSIVE
from nao_coop_kinematics.schemes import parse_mask
from nao_coop_msgs.msg import ActuationScheme

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]


def test_scene_node_publishes_description_and_markers(suite, config):
    suite.start("nao_coop_kinematics", "scene")
    suite.wait_for_nodes("scene", timeout=60)
    # a late joiner (after the node published it) still gets the description: transient local
    descriptions: list = []
    suite.probe.create_subscription(String, "robot_description", descriptions.append, LATCHED_IN)
    scenes = suite.record(MarkerArray, "nao_coop/scene")
    suite.wait_for(lambda: descriptions, 30, "robot_description")
    urdf_model = pin.buildModelFromXML(descriptions[0].data)
    assert urdf_model.existFrame("object") and sorted(urdf_model.names[1:]) == sorted(config.joint_names)

    scheme_pub = suite.probe.create_publisher(ActuationScheme, "actuation_scheme", LATCHED)
    joints_pub = suite.probe.create_publisher(JointState, "joint_states", STREAM)
    mask = "10100-10001"
    scheme_pub.publish(ActuationScheme(mask=mask, paper_number=7, sequence=1))
    q_nao = np.array(GRASP_NAO) + 0.05
    state = JointState(name=config.joint_names, position=q_nao.tolist(), velocity=[0.0] * 10)
    state.header.stamp.sec = 42

    def showing_the_state():
        joints_pub.publish(state)
        return any(m.markers[0].header.stamp.sec == 42 and any(k.ns == JOINTS for k in m.markers)
                   and any(mask in k.text for k in m.markers) for m in scenes)

    suite.wait_for(showing_the_state, 30, "markers of the published state")
    latest = [m for m in scenes if any(mask in k.text for k in m.markers) and m.markers[0].header.stamp.sec == 42][-1]
    frames = forward_kinematics(config.mdh, config.from_nao(q_nao))
    joints = sorted((k for k in latest.markers if k.ns == JOINTS), key=lambda k: k.id)
    scheme = parse_mask(mask)
    for marker, frame in zip(joints, frames):
        position = np.array([marker.pose.position.x, marker.pose.position.y, marker.pose.position.z])
        assert np.allclose(position, frame[:3, 3], atol=1e-9)
        expected = ACTUATED if marker.id in scheme.actuated else PASSIVE
        assert np.allclose([marker.color.r, marker.color.g, marker.color.b], expected[:3], atol=1e-6)
    assert all(k.header.frame_id == "torso" for k in latest.markers)
