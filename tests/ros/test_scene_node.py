"""The scene node on the graph: robot_description for late joiners, markers from the inputs."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, STREAM
from nao_coop_kinematics.schemes import parse_mask
from nao_coop_kinematics.viz.scene import ACTUATED, JOINTS, PASSIVE
from nao_coop_msgs.msg import ActuationScheme

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]


def test_scene_node_publishes_description_and_markers(suite, config):
    suite.start("nao_coop_kinematics", "scene", "publish_robot_description:=true")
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
        return any(
            m.markers[0].header.stamp.sec == 42
            and any(k.ns == JOINTS for k in m.markers)
            and any(mask in k.text for k in m.markers)
            for m in scenes
        )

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


def test_a_recorded_bag_holds_the_scene_and_the_description(suite, config, tmp_path):
    """The scene node on a replayed run, the recorder recording its two topics: the bag reads
    back with the project's reader, the scenes show the replayed joint_states."""
    from nao_coop_dynamics.bags.reader import read_messages, verify

    from .harness import REPO

    bag = tmp_path / "with_scene"
    suite.start(
        "nao_coop_dynamics",
        "recorder",
        f"output:={bag}",
        # actuation_scheme too: the replay waits for its two subscribers on each topic it plays
        "topics:=['nao_coop/scene', 'robot_description', 'joint_states', 'actuation_scheme']",
        params_file=False,
    )
    suite.start("nao_coop_kinematics", "scene", "publish_robot_description:=true")
    suite.wait_for_nodes("recorder", "scene", timeout=60)
    scenes = suite.record(MarkerArray, "nao_coop/scene")
    suite.wait_for(lambda: suite.probe.count_subscribers("joint_states") >= 2, 30, "the subscribers of joint_states")
    replay = suite.start(
        "nao_coop_dynamics",
        "replay",
        "rate:=1.0",
        "topics:=['/joint_states', '/actuation_scheme']",
        "wait_for_subscribers:=2",
        params_file=False,
        extra=(str(REPO / "bags" / "sample_lockstep"),),
    )
    assert replay.wait(timeout=120) == 0, suite.log("replay")
    suite.wait_for(lambda: len(scenes) > 5, 30, "scenes")
    assert suite.stop("scene") == 0
    assert suite.stop("recorder") == 0
    contents = verify(bag)
    assert contents.counts["/robot_description"] == 1 and contents.counts["/nao_coop/scene"] > 5
    states, checked = {}, 0
    for topic, _, msg in read_messages(bag, {"/joint_states", "/nao_coop/scene"}):
        if topic == "/joint_states":
            states[(msg.header.stamp.sec, msg.header.stamp.nanosec)] = msg
        elif (msg.markers[0].header.stamp.sec, msg.markers[0].header.stamp.nanosec) in states:
            stamp = msg.markers[0].header.stamp
            state = states[(stamp.sec, stamp.nanosec)]
            frames = forward_kinematics(config.mdh, config.from_nao(np.array(state.position)))
            joints = sorted((k for k in msg.markers if k.ns == JOINTS), key=lambda k: k.id)
            got = np.array([[k.pose.position.x, k.pose.position.y, k.pose.position.z] for k in joints])
            assert np.allclose(got, [f[:3, 3] for f in frames], atol=1e-9)
            checked += 1
    assert checked > 5


def test_the_kinematics_node_publishes_the_description_and_a_parameter_turns_it_off(suite, config):
    suite.start("nao_coop_kinematics", "kinematics")
    suite.wait_for_nodes("kinematics", timeout=60)
    descriptions: list = []
    suite.probe.create_subscription(String, "robot_description", descriptions.append, LATCHED_IN)
    suite.wait_for(lambda: descriptions, 30, "robot_description from the kinematics node")
    model = pin.buildModelFromXML(descriptions[0].data)
    assert model.existFrame("object") and sorted(model.names[1:]) == sorted(config.joint_names)
    suite.stop("kinematics")
    gone = ("robot_description", "kinematics/joint_trajectory")  # the first node's endpoints, out of the graph
    suite.wait_for(
        lambda: not suite.probe.count_publishers(gone[0]) and not suite.probe.count_subscribers(gone[1]), 30, "its exit"
    )
    suite.start("nao_coop_kinematics", "kinematics", "publish_robot_description:=false", label="quiet")
    # its joint_trajectory subscription is created after the description's publisher would be, and
    # a participant announces its endpoints in order: once the probe sees it, it would see that one
    suite.wait_for(
        lambda: suite.probe.count_subscribers("kinematics/joint_trajectory") > 0, 60, "the kinematics node's endpoints"
    )
    assert suite.probe.count_publishers("robot_description") == 0


def test_a_described_pair_s_scene_shows_its_meshes_in_the_scheme_s_colours(suite):
    """robot:=so101_pair: robot_description is the pair's URDF, the markers sit in its base link,
    its meshes keep their package:// URIs and lie where Pinocchio puts their links, the joints
    are coloured by the announced scheme, and NAO's joint_states are dropped with a line."""
    from nao_coop_kinematics.runtime.suite_robot import load_described_robot
    from nao_coop_kinematics.viz.scene import LINKS

    robot = load_described_robot("so101_pair")
    p = robot.pair
    suite.start(
        "nao_coop_kinematics", "scene", "robot:=so101_pair", "publish_robot_description:=true", params_file=False
    )
    suite.wait_for_nodes("scene", timeout=60)
    descriptions: list = []
    suite.probe.create_subscription(String, "robot_description", descriptions.append, LATCHED_IN)
    scenes = suite.record(MarkerArray, "nao_coop/scene")
    suite.wait_for(lambda: descriptions, 30, "robot_description")
    assert sorted(pin.buildModelFromXML(descriptions[0].data).names[1:]) == sorted(p.joint_names)

    scheme = robot.joint_set((0, 1, 2, 5, 6, 7))
    suite.probe.create_publisher(ActuationScheme, "actuation_scheme", LATCHED).publish(
        ActuationScheme(mask=scheme.mask, sequence=1)
    )
    joints_pub = suite.probe.create_publisher(JointState, "joint_states", STREAM)
    q = p.q_initial + 0.05
    state = JointState(name=list(p.joint_names), position=q.tolist(), velocity=[0.0] * p.n)
    state.header.stamp.sec = 42
    nao = JointState(name=[f"nao_{j}" for j in range(10)], position=[0.0] * 10, velocity=[0.0] * 10)

    def showing_the_state():
        joints_pub.publish(state)
        return any(
            m.markers[0].header.stamp.sec == 42 and any(scheme.mask in k.text for k in m.markers) for m in scenes
        )

    suite.wait_for(showing_the_state, 30, "markers of the published state")
    latest = [m for m in scenes if any(scheme.mask in k.text for k in m.markers)][-1]
    assert {k.header.frame_id for k in latest.markers} == {p.reduced.base}
    meshes = [k for k in latest.markers if k.ns == LINKS]
    assert meshes and all(k.type == k.MESH_RESOURCE and k.mesh_resource.startswith("package://") for k in meshes)
    data = p.model.createData()
    pin.forwardKinematics(p.model, data, p.to_pinocchio(q))
    for k in sorted((k for k in latest.markers if k.ns == JOINTS), key=lambda k: k.id):
        position = np.array([k.pose.position.x, k.pose.position.y, k.pose.position.z])
        assert np.allclose(position, data.oMi[p.model.getJointId(p.joint_names[k.id])].translation, atol=1e-9)
        expected = ACTUATED if k.id in scheme.joints else PASSIVE
        assert np.allclose([k.color.r, k.color.g, k.color.b], expected[:3], atol=1e-6)
    # the scene takes the newest joint_states when it publishes: NAO's alone from now on
    suite.wait_for(
        lambda: joints_pub.publish(nao) or "unknown joint names ['nao_0'" in suite.log("scene"), 30, "a line"
    )
    assert "Traceback" not in suite.log("scene")
