"""sensor_msgs/JointState straight from and into its CDR bytes (little endian), on the control
path. :class:`JointStateWriter` writes the driver's joint_states into a buffer laid out once by
rclpy (the names fixed; the stamp and the three arrays in place), so that the publish sends
bytes and no Python message is converted. :class:`JointStateLayout` is a checked fast parse for
a raw subscription: the stamp, positions and velocities straight from the bytes
when the message has the usual shape (the known names in their order, as many positions and
velocities, all finite); None otherwise, and the caller deserializes it the normal way (which
also says what is wrong with it). It saves rclpy's deserialization into a Python message.

The layout (XCDR1, as rmw_fastrtps writes it): a 4-byte encapsulation header, then the
header (int32 sec, uint32 nanosec, frame_id string), the name sequence, then the position,
velocity and effort sequences (uint32 count, 8-byte aligned doubles). Strings are a uint32
length counting the terminating NUL, then the bytes; alignment is counted from the end of the
encapsulation header. The padding bytes are not necessarily zero: only the names' own bytes
are compared.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

CDR_LE = b"\x00\x01"  # the encapsulation: plain CDR, little endian
HEADER = struct.Struct("<iII")  # sec, nanosec, frame_id's length
STAMP = struct.Struct("<iI")  # builtin_interfaces/Time
COUNT = struct.Struct("<I")
BODY = 4  # bytes of the encapsulation header before the aligned body
HEADER_STAMP = slice(BODY, BODY + STAMP.size)  # a JointState's header.stamp in its bytes


class JointStateLayout:
    """The fast parse for messages naming ``names`` in this order.

    Args:
        names: the joint names every usual message carries, in order.
    """

    def __init__(self, names: Sequence[str]):
        self.count = len(names)
        self.names: list[tuple[int, bytes]] = [(0, COUNT.pack(len(names)))]  # (offset in the name block, bytes)
        offset = 4
        for name in names:
            offset += -offset % 4
            encoded = name.encode() + b"\x00"
            self.names.append((offset, COUNT.pack(len(encoded)) + encoded))
            offset += 4 + len(encoded)
        self.names_length = offset
        # the name block as one integer, and a mask of the names' own bytes: one comparison
        # whatever the sender left in the padding (a loop over the names cost 3 us for Baxter)
        block, used = bytearray(offset), bytearray(offset)
        for at, expected in self.names:
            block[at : at + len(expected)] = expected
            used[at : at + len(expected)] = b"\xff" * len(expected)
        self.block, self.used = int.from_bytes(block, "little"), int.from_bytes(used, "little")
        self.offsets: dict[int, tuple[int, ...]] = {}  # by frame_id's length: place()

    def parse(self, data: bytes) -> tuple[int, int, np.ndarray, np.ndarray] | None:
        """(sec, nanosec, position, velocity) of a serialized JointState, or None when it is
        not the usual shape (the caller then deserializes it)."""
        if len(data) < BODY + HEADER.size or data[:2] != CDR_LE:
            return None
        sec, nanosec, frame = HEADER.unpack_from(data, BODY)
        if (at := self.offsets.get(frame)) is None:
            at = self.place(frame)
            if len(self.offsets) < 8:  # a few frame_ids at most: a flood of odd ones grows nothing
                self.offsets[frame] = at
        names, position_count, positions, velocity_count, velocities, end = at
        if len(data) < end:
            return None
        if int.from_bytes(data[names : names + self.names_length], "little") & self.used != self.block:
            return None
        count = self.count
        if COUNT.unpack_from(data, position_count)[0] != count or COUNT.unpack_from(data, velocity_count)[0] != count:
            return None
        position = np.frombuffer(data, "<f8", count, positions)
        velocity = np.frombuffer(data, "<f8", count, velocities)
        # a NaN or an infinity in either array makes a product, so the dot product, non-finite
        # (inf * 0 is NaN); an overflow of finite values does too, and the caller's normal path
        # then judges them: one numpy call instead of two isfinite().all()
        if not math.isfinite(np.dot(position, velocity)):
            return None
        return sec, nanosec, position, velocity

    def place(self, frame: int) -> tuple[int, ...]:
        """Where the name block, the position count and doubles and the velocity count and
        doubles start in the bytes of a usual message whose frame_id takes ``frame`` bytes,
        and the length it needs at least: the same for every such message, so computed once
        per frame length (the parse then does no alignment arithmetic)."""
        o = HEADER.size + frame
        o += -o % 4
        places = [BODY + o]
        o += self.names_length
        for _ in range(2):  # position, velocity: a count, then the 8-byte aligned doubles
            o += -o % 4
            places.append(BODY + o)
            o += 4
            o += -o % 8
            places.append(BODY + o)
            o += 8 * self.count
        return (*places, BODY + o)


class JointStateWriter:
    """The CDR bytes of a JointState naming ``names`` with as many positions, velocities and
    efforts, for :meth:`Publisher.publish` (which sends bytes as they are).

    Args:
        names: the joint names, in order.
        frame_id: the header's frame.
    """

    def __init__(self, names: Sequence[str], frame_id: str = ""):
        n = len(names)
        zeros = [0.0] * n
        # rclpy lays the message out once: the names, the counts and the padding are its own
        template = JointState(header=Header(frame_id=frame_id), name=list(names), position=zeros, velocity=zeros)
        template.effort = zeros
        self.buffer = bytearray(serialize_message(template))
        parsed = JointStateLayout(names).parse(self.buffer)  # its arrays are views into the buffer
        if parsed is None:
            raise ValueError("unexpected JointState layout")
        # the effort is the last field
        self.arrays = [parsed[2], parsed[3], np.frombuffer(self.buffer, "<f8", n, len(self.buffer) - 8 * n)]
        self.count = n
        # the layout checked once, by rclpy itself: distinct values read back in their places
        probe = [np.arange(n) + 10 * k for k in range(1, 4)]
        read = deserialize_message(self.write(7, 9, *probe), JointState)
        if [list(read.position), list(read.velocity), list(read.effort)] != [list(p.astype(float)) for p in probe]:
            raise ValueError("unexpected JointState layout")

    def write(self, sec: int, nanosec: int, position, velocity, effort) -> bytes:
        """The message's bytes.

        Args:
            sec, nanosec: the header's stamp.
            position, velocity, effort: len(names) values each.

        Returns:
            What rclpy deserializes into that JointState.
        """
        for array in (position, velocity, effort):
            if len(array) != self.count:  # numpy would broadcast one value into every joint
                raise ValueError(f"JointStateWriter: {len(array)} values for {self.count} joints")
        STAMP.pack_into(self.buffer, BODY, sec, nanosec)
        self.arrays[0][:] = position
        self.arrays[1][:] = velocity
        self.arrays[2][:] = effort
        return bytes(self.buffer)
