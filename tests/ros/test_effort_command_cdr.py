"""The controller's command written into its CDR bytes (ros/effort_command_cdr.py): what rclpy
deserializes into the same message, as long as rclpy's own bytes (which leave the padding
bytes as they find them: only the message is compared), at every call on the reused buffer."""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Time
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message

from nao_coop_dynamics.ros.effort_command_cdr import EffortCommandWriter
from nao_coop_msgs.msg import EffortCommand

NAMES = ["RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"]
NAMES += ["L" + n[1:] for n in NAMES]
stamps = st.builds(Time, sec=st.integers(-(2**31), 2**31 - 1), nanosec=st.integers(0, 2**32 - 1))
torques = st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=10, max_size=10)


@settings(max_examples=300, deadline=None)
@given(
    commands=st.lists(st.tuples(stamps, stamps, st.integers(0, 2**32 - 1), torques), min_size=1, max_size=3),
    names=st.sampled_from([NAMES, NAMES[:4], ["a"], ["abc", "de"]]),
)
def test_the_writer_gives_the_message(commands, names):
    writer = EffortCommandWriter(names)
    for stamp, joint_states_stamp, sequence, effort in commands:
        effort = effort[: len(names)]
        written = writer.write(stamp, joint_states_stamp, sequence, np.array(effort))
        expected = EffortCommand(
            stamp=stamp, joint_states_stamp=joint_states_stamp, scheme_sequence=sequence, name=names, effort=effort
        )
        assert deserialize_message(written, EffortCommand) == expected
        assert len(written) == len(serialize_message(expected))
