"""ros/marker_cdr.py: the scene's MarkerArray written straight into CDR is the message that
scene_markers.marker_array builds, for any markers (kinds, ids, points, per-vertex colours,
texts in any script, mesh URIs) in any frame, and the suite's own scenes (NAO's, a described pair's)."""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Time
from hypothesis import given
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from visualization_msgs.msg import MarkerArray

from nao_coop_kinematics.model.object_box import grasped_box
from nao_coop_kinematics.ros.marker_cdr import KIND_CODES, marker_array_cdr
from nao_coop_kinematics.ros.scene_markers import KINDS, marker_array
from nao_coop_kinematics.schemes import parse_mask
from nao_coop_kinematics.viz.scene import Marker, Scene, SceneInputs

finite = st.floats(-1e3, 1e3, allow_nan=False, width=64)
unit = st.floats(0.0, 1.0, width=32)
vectors = st.lists(finite, min_size=3, max_size=3).map(np.array)
colours = st.tuples(unit, unit, unit, unit)


@st.composite
def markers(draw):
    n_points = draw(st.integers(0, 6))
    return Marker(
        kind=draw(st.sampled_from(sorted(KIND_CODES))),
        id=draw(st.integers(-(2**31), 2**31 - 1)),
        namespace=draw(st.text(max_size=12)),
        position=draw(vectors),
        orientation=draw(st.lists(finite, min_size=4, max_size=4).map(np.array)),
        scale=draw(vectors),
        colour=draw(colours),
        points=np.array(
            draw(st.lists(st.lists(finite, min_size=3, max_size=3), min_size=n_points, max_size=n_points))
        ).reshape(-1, 3),
        colours=tuple(draw(st.lists(colours, max_size=4))),
        text=draw(st.text(max_size=40)),
        mesh_resource=draw(st.one_of(st.just(""), st.text(max_size=30))),
    )


def test_the_kind_codes_are_the_message_s():
    assert KIND_CODES == KINDS


@given(
    st.lists(markers(), max_size=5),
    st.integers(0, 2**31 - 1),
    st.integers(0, 999_999_999),
    st.one_of(st.just("torso"), st.text(max_size=20)),
)
def test_the_bytes_are_the_message_marker_array_builds(scene, sec, nanosec, frame_id):
    # what a subscriber gets from rclpy's serialization of the message (a string ends at a NUL)
    reference = serialize_message(marker_array(scene, Time(sec=sec, nanosec=nanosec), frame_id))
    data = marker_array_cdr(scene, sec, nanosec, frame_id)
    assert deserialize_message(data, MarkerArray) == deserialize_message(reference, MarkerArray)
    assert len(data) == len(reference)  # the same layout, padding and all


def test_the_suite_s_scene(config, model):
    grasp = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])
    box = grasped_box(model, config.from_nao(grasp), [0.1, 0.05, 0.05], 0.2)
    inputs = SceneInputs(q=config.from_nao(grasp), scheme=parse_mask("11100-00100"), eta=1.5, sigma=0.2)
    scene = Scene(config, model, box).markers(inputs)
    data = marker_array_cdr(scene, 12, 34)
    # as a subscriber gets rclpy's serialization (the colours rounded to float32 on the way)
    expected = deserialize_message(serialize_message(marker_array(scene, Time(sec=12, nanosec=34))), MarkerArray)
    assert deserialize_message(data, MarkerArray) == expected
    assert len(scene) > 10


def test_a_described_pair_s_scene():
    """Baxter's scene: meshes with their package:// URIs, boxes and cylinders, in its base frame."""
    from nao_coop_kinematics.runtime.suite_robot import load_described_robot
    from nao_coop_kinematics.viz.pair_scene import PairScene

    robot = load_described_robot("baxter")
    scene = PairScene(robot.pair)
    inputs = SceneInputs(q=robot.pair.q_initial, scheme=robot.joint_set(range(robot.m)), eta=1.0, sigma=0.1)
    markers_ = scene.markers(inputs)
    data = marker_array_cdr(markers_, 5, 6, scene.frame_id)
    got = deserialize_message(data, MarkerArray)
    expected = serialize_message(marker_array(markers_, Time(sec=5, nanosec=6), scene.frame_id))
    assert got == deserialize_message(expected, MarkerArray)
    meshes = [m for m in got.markers if m.type == m.MESH_RESOURCE]
    assert meshes and all(m.mesh_resource.startswith("package://") for m in meshes)
    assert {m.header.frame_id for m in got.markers} == {"torso"}
