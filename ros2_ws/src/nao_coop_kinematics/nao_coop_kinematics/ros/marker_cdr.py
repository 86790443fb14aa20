"""The scene's visualization_msgs/MarkerArray written straight into its CDR bytes.

Building the Python messages and serializing them costs the scene node about 1.9 ms a publish
(22 markers: 0.95 ms of message objects, 0.97 ms of rclpy serialization); writing the bytes from
the scene's markers costs a tenth of that (bench: ``python bench/bench_scene.py``). The bytes
deserialize to :func:`scene_markers.marker_array`'s message (tests/ros/test_marker_cdr.py).

The layout (XCDR1, little endian, as rmw_fastrtps writes it, ``joint_state_cdr``'s conventions):
a 4-byte encapsulation header, then the fields in their .msg order, each aligned to its size
(doubles to 8) counted from the end of that header; a string is a uint32 length counting its
terminating NUL, then the bytes; a sequence a uint32 count, then its elements.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

from nao_coop_kinematics.viz.scene import FRAME_ID, Marker

CDR_LE = b"\x00\x01\x00\x00"  # the encapsulation: plain CDR, little endian, no options
KIND_CODES = {
    "CUBE": 1,
    "SPHERE": 2,
    "CYLINDER": 3,
    "LINE_STRIP": 4,
    "LINE_LIST": 5,
    "TEXT_VIEW_FACING": 9,
    "MESH_RESOURCE": 10,
}
ADD = 0
U32 = struct.Struct("<I")
STAMP = struct.Struct("<iI")
IDS = struct.Struct("<iii")  # id, type, action
# pose (position, orientation), scale, color, lifetime (forever), frame_locked: no padding inside
BODY = struct.Struct("<10d4fiI?")
ZEROS = [bytes(k) for k in range(8)]


def _string(text: str) -> bytes:
    """A string field, from a 4-aligned offset: a ROS string is a C string, it ends at its first
    NUL (as rclpy's serialization has it)."""
    encoded = text.split("\x00", 1)[0].encode() + b"\x00"
    return U32.pack(len(encoded)) + encoded


def _phased(*fields: bytes) -> list[bytes]:
    """Fields that are all strings or uint32 (4-aligned), written from each offset modulo 4."""
    out = []
    for phase in range(4):
        body = bytearray(phase)
        for field in fields:
            body += ZEROS[-len(body) % 4] + field
        out.append(bytes(body[phase:]))
    return out


EMPTY, NONE = _string(""), U32.pack(0)
# texture_resource, texture (header stamp, frame_id, format, data), uv_coordinates
BEFORE_TEXT = _phased(EMPTY, STAMP.pack(0, 0), EMPTY, EMPTY, NONE, NONE)
AFTER_TEXT = [chunk + b"\x00" for chunk in _phased(EMPTY, EMPTY, NONE)]  # mesh_resource, mesh_file; the bool
# after a mesh_resource: mesh_file (filename, data), mesh_use_embedded_materials false (drawn in
# the marker's colour: the scheme's)
AFTER_MESH = [chunk + b"\x00" for chunk in _phased(EMPTY, NONE)]


def _marker(body: bytearray, marker: Marker, stamp: bytes, frame: bytes) -> None:
    body += ZEROS[-len(body) % 4]
    body += stamp
    body += frame  # 4-aligned after the stamp
    body += ZEROS[-len(body) % 4]
    body += _string(marker.namespace)
    body += ZEROS[-len(body) % 4]
    body += IDS.pack(int(marker.id), KIND_CODES[marker.kind], ADD)
    body += ZEROS[-len(body) % 8]
    body += BODY.pack(
        *marker.position.tolist(), *marker.orientation.tolist(), *marker.scale.tolist(), *marker.colour, 0, 0, False
    )
    body += ZEROS[-len(body) % 4]
    points = marker.points
    body += U32.pack(len(points))
    if len(points):
        body += ZEROS[-len(body) % 8]
        body += np.ascontiguousarray(points, dtype="<f8").tobytes()
    body += ZEROS[-len(body) % 4]
    body += U32.pack(len(marker.colours))
    if marker.colours:
        body += np.asarray(marker.colours, dtype="<f4").tobytes()
    body += BEFORE_TEXT[len(body) % 4]
    body += ZEROS[-len(body) % 4]
    body += _string(marker.text)
    if not marker.mesh_resource:
        body += AFTER_TEXT[len(body) % 4]
        return
    body += ZEROS[-len(body) % 4]
    body += _string(marker.mesh_resource)
    body += AFTER_MESH[len(body) % 4]


def marker_array_cdr(markers: Sequence[Marker], sec: int, nanosec: int, frame_id: str = FRAME_ID) -> bytes:
    """The serialized MarkerArray of the scene's markers (action ADD).

    Args:
        markers: the scene's markers (:meth:`viz.scene.Scene.markers`, :meth:`viz.pair_scene.PairScene.markers`).
        sec, nanosec: every marker's header stamp.
        frame_id: their frame (NAO's ``torso``; a described pair's base link).

    Returns:
        The bytes a publisher of visualization_msgs/MarkerArray sends.
    """
    body = bytearray(U32.pack(len(markers)))
    stamp, frame = STAMP.pack(sec, nanosec), _string(frame_id)
    for marker in markers:
        _marker(body, marker, stamp, frame)
    return CDR_LE + bytes(body)
