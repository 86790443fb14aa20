"""nao_coop_msgs/EffortCommand written straight into its CDR bytes (little endian): the
controller's command at every cycle. rclpy lays the message out once with the joint names
(fixed); each cycle writes the two stamps, the scheme sequence and the torques in place, so
that the publish sends bytes and no Python message is converted.

The layout (XCDR1, as rmw_fastrtps writes it): a 4-byte encapsulation header, then ``stamp``
(int32 sec, uint32 nanosec), ``joint_states_stamp`` (the same), ``scheme_sequence`` (uint32),
the name sequence, and last the effort sequence (uint32 count, 8-byte aligned doubles).
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from types import SimpleNamespace

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message

from nao_coop_dynamics.ros.joint_state_cdr import BODY
from nao_coop_msgs.msg import EffortCommand

FIXED = struct.Struct("<iIiII")  # stamp, joint_states_stamp, scheme_sequence


class EffortCommandWriter:
    """The CDR bytes of an EffortCommand naming ``names``, for :meth:`Publisher.publish`.

    Args:
        names: the joint names, in order (one torque each).
    """

    def __init__(self, names: Sequence[str]):
        n = len(names)
        self.buffer = bytearray(serialize_message(EffortCommand(name=list(names), effort=[0.0] * n)))
        self.effort = np.frombuffer(self.buffer, "<f8", n, len(self.buffer) - 8 * n)  # the last field
        self.count = n
        # the layout checked once, by rclpy itself: distinct values read back in their places
        stamp, probe = SimpleNamespace(sec=3, nanosec=5), np.arange(n) + 1.0
        read = deserialize_message(self.write(stamp, stamp, 11, probe), EffortCommand)
        if list(read.effort) != list(probe) or (read.scheme_sequence, read.joint_states_stamp.nanosec) != (11, 5):
            raise ValueError("unexpected EffortCommand layout")

    def write(self, stamp, joint_states_stamp, scheme_sequence: int, effort) -> bytes:
        """The message's bytes.

        Args:
            stamp, joint_states_stamp: builtin_interfaces/Time (``sec``, ``nanosec``).
            scheme_sequence: the scheme's sequence.
            effort: len(names) torques [N m].

        Returns:
            What rclpy deserializes into that EffortCommand.
        """
        if len(effort) != self.count:  # numpy would broadcast one value into every joint
            raise ValueError(f"EffortCommandWriter: {len(effort)} torques for {self.count} joints")
        FIXED.pack_into(
            self.buffer,
            BODY,
            stamp.sec,
            stamp.nanosec,
            joint_states_stamp.sec,
            joint_states_stamp.nanosec,
            scheme_sequence,
        )
        self.effort[:] = effort
        return bytes(self.buffer)
