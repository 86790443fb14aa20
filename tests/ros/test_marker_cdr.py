"""ros/marker_cdr.py: the scene's MarkerArray written straight into CDR is the message that
scene_markers.marker_array builds, for any markers (kinds, ids, points, per-vertex colours,
texts in any script) and the suite's own scene."""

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
    )


def test_the_kind_codes_are_the_message_s():
    assert KIND_CODES == KINDS


@given(st.lists(markers(), max_size=5), st.integers(0, 2**31 - 1), st.integers(0, 999_999_999))
def test_the_bytes_are_the_message_marker_array_builds(scene, sec, nanosec):
    # what a subscriber gets from rclpy's serialization of the message (a string ends at a NUL)
    reference = serialize_message(marker_array(scene, Time(sec=sec, nanosec=nanosec)))
    data = marker_array_cdr(scene, sec, nanosec)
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
