"""The fast parse of a serialized JointState (ros/joint_state_cdr.py) against rclpy's own
deserialization: the same stamp and values for the usual shape whatever the frame_id (its
length moves the alignment), None for any other shape (the caller deserializes those); the
writer against rclpy: bytes it deserializes into the same message, as long as its own, whatever
the frame_id and the values (rclpy leaves padding bytes as it finds them: not compared); the
places of the arrays kept for a few frame_id lengths only."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from nao_coop_dynamics.ros.joint_state_cdr import JointStateLayout, JointStateWriter

NAMES = ["RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"]
NAMES += ["L" + n[1:] for n in NAMES]
LAYOUT = JointStateLayout(NAMES)
finite = st.floats(-1e3, 1e3, allow_nan=False)
values = st.lists(finite, min_size=10, max_size=10)


def message(frame: str, sec: int, nanosec: int, names, position, velocity, effort) -> bytes:
    msg = JointState(name=list(names), position=list(position), velocity=list(velocity), effort=list(effort))
    msg.header.frame_id, msg.header.stamp.sec, msg.header.stamp.nanosec = frame, sec, nanosec
    return serialize_message(msg)


@settings(max_examples=300, deadline=None)
@given(
    frame=st.text(alphabet="abcdefgh_/", max_size=11),
    sec=st.integers(-(2**31), 2**31 - 1),
    nanosec=st.integers(0, 999_999_999),
    position=values,
    velocity=values,
    effort=st.one_of(st.just([]), values),
)
def test_the_usual_message_parses_as_rclpy_deserializes_it(frame, sec, nanosec, position, velocity, effort):
    data = message(frame, sec, nanosec, NAMES, position, velocity, effort)
    parsed = LAYOUT.parse(data)
    reference = deserialize_message(data, JointState)
    assert parsed is not None
    assert (parsed[0], parsed[1]) == (reference.header.stamp.sec, reference.header.stamp.nanosec)
    np.testing.assert_array_equal(parsed[2], np.array(reference.position))
    np.testing.assert_array_equal(parsed[3], np.array(reference.velocity))


@settings(max_examples=300, deadline=None)
@given(
    frame=st.text(alphabet="abc", max_size=5),
    change=st.sampled_from(["swap", "rename", "short_position", "no_velocity", "nan", "inf_velocity", "fewer"]),
    position=values,
    velocity=values,
)
def test_any_other_shape_is_left_to_the_normal_deserialization(frame, change, position, velocity):
    names = list(NAMES)
    if change == "swap":
        names[0], names[1] = names[1], names[0]
    elif change == "rename":
        names[3] = names[3][:-1] + "x"
    elif change == "short_position":
        position = position[:9]
    elif change == "no_velocity":
        velocity = []
    elif change == "nan":
        position[4] = float("nan")
    elif change == "inf_velocity":
        velocity[7] = float("inf")
    elif change == "fewer":
        names, position, velocity = names[:9], position[:9], velocity[:9]
    assert LAYOUT.parse(message(frame, 1, 2, names, position, velocity, [])) is None


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_a_non_finite_value_in_either_array_is_left_to_the_normal_deserialization(bad):
    """Against the other array's zeros too (the check is one dot product: inf * 0 is NaN)."""
    for array in ("position", "velocity"):
        for j in (0, 9):
            values = {"position": [0.0] * 10, "velocity": [0.0] * 10}
            values[array][j] = bad
            assert LAYOUT.parse(message("", 1, 2, NAMES, values["position"], values["velocity"], [])) is None
    huge = [1e300] * 10  # finite, the products overflow: the normal path judges them
    assert LAYOUT.parse(message("", 1, 2, NAMES, huge, huge, [])) is None


def test_truncated_or_foreign_bytes_are_left_to_the_normal_deserialization():
    data = message("", 1, 2, NAMES, [0.0] * 10, [0.0] * 10, [])
    assert LAYOUT.parse(data) is not None
    for cut in (0, 3, 10, 100, len(data) - 90, len(data) - 1 - 80):
        assert LAYOUT.parse(data[:cut]) is None
    assert LAYOUT.parse(b"\x01\x00" + data[2:]) is None  # big endian


@settings(max_examples=100, deadline=None)
@given(frame=st.text(alphabet="abcdefgh_/", max_size=11), fill=st.integers(1, 255))
def test_padding_that_is_not_zero_between_the_names_still_parses(frame, fill):
    """A sender may leave padding as it finds it: only the names' own bytes are compared."""
    data = bytearray(message(frame, 1, 2, NAMES, [0.5] * 10, [0.25] * 10, []))
    o = 12 + len(frame) + 1  # the header: the stamp, frame_id's length, its bytes
    start = 4 + o + (-o % 4)  # the name block, after the encapsulation
    used = bytearray(LAYOUT.names_length)
    for at, expected in LAYOUT.names:
        used[at : at + len(expected)] = b"\x01" * len(expected)
    padding = [start + i for i, u in enumerate(used) if not u]
    assert padding  # ten names of odd lengths leave some
    for i in padding:
        data[i] = fill
    parsed = LAYOUT.parse(bytes(data))
    assert parsed is not None and parsed[:2] == (1, 2) and parsed[2][0] == 0.5 and parsed[3][0] == 0.25
    data[start + LAYOUT.names[1][0] + 5] ^= 0x20  # a letter of the first name changed: not the usual shape
    assert LAYOUT.parse(bytes(data)) is None


@settings(max_examples=200, deadline=None)
@given(
    frame=st.text(alphabet="abcdefgh_/", max_size=11),
    stamps=st.lists(st.tuples(st.integers(-(2**31), 2**31 - 1), st.integers(0, 2**32 - 1)), min_size=1, max_size=3),
    arrays=st.lists(st.tuples(values, values, values), min_size=3, max_size=3),
)
def test_the_writer_gives_the_message_at_every_call(frame, stamps, arrays):
    writer = JointStateWriter(NAMES, frame)
    for (sec, nanosec), (position, velocity, effort) in zip(stamps, arrays):  # the buffer is reused
        written = writer.write(sec, nanosec, np.array(position), np.array(velocity), np.array(effort))
        expected = message(frame, sec, nanosec, NAMES, position, velocity, effort)
        assert deserialize_message(written, JointState) == deserialize_message(expected, JointState)
        assert len(written) == len(expected)
        parsed = LAYOUT.parse(written)  # the controller's fast parse reads what the driver writes
        assert parsed is not None and parsed[:2] == (sec, nanosec)
        np.testing.assert_array_equal(parsed[2], position)
        np.testing.assert_array_equal(parsed[3], velocity)


def test_the_places_are_kept_for_a_few_frame_lengths_and_computed_for_the_rest():
    layout, position = JointStateLayout(NAMES), np.linspace(-1.0, 1.0, 10)
    for length in range(20):  # each frame_id length moves the alignment differently
        data = message("f" * length, 7, 9, NAMES, position, -position, [])
        sec, nanosec, q, qd = layout.parse(data)
        assert (sec, nanosec) == (7, 9) and np.array_equal(q, position) and np.array_equal(qd, -position)
    assert len(layout.offsets) == 8  # a flood of odd frame_ids grows nothing past that
