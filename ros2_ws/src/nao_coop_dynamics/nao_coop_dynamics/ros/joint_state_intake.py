"""The controller's joint_states as bytes, to a cycle: the usual message parsed straight from
them (joint_state_cdr.JointStateLayout, half the cost of rclpy's deserialization and the parse),
any other deserialized and taken the normal way, which logs what is wrong with it. A state
handed over in-process (nodes/in_process.py) is taken once: its DDS copy, with the same stamp,
is skipped."""

from __future__ import annotations

from collections import deque
from collections.abc import Callable

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from nao_coop_dynamics.ros.joint_state_cdr import HEADER_STAMP, JointStateLayout
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog

Cycle = Callable[[float, Time, np.ndarray, np.ndarray], None]  # (t [s], stamp, q, qd in MDH angles)


class JointStateIntake:
    """Args: the robot; the cycle each state is handed to; the node's log for a bad message; how
    many handed stamps are remembered (nodes/in_process.HANDED)."""

    def __init__(self, config: RobotConfig, cycle: Cycle, log: ThrottledLog, remembered: int):
        self.config, self.cycle, self.log = config, cycle, log
        self.layout, self.stamp = JointStateLayout(config.joint_names), Time()  # the stamp refilled each state
        self.handed: deque[bytes] = deque(maxlen=remembered)  # the stamps of the last few handed over

    def handed_over(self, data: bytes) -> None:
        """A state handed over in-process by a composed driver, before it publishes it."""
        self.handed.append(data[HEADER_STAMP])
        self.take(data)

    def delivered(self, data: bytes) -> None:
        """A state from DDS (a raw subscription): skipped if handed over already."""
        if data[HEADER_STAMP] not in self.handed:
            self.take(data)

    def take(self, data: bytes) -> None:
        if (fast := self.layout.parse(data)) is None:
            msg = deserialize_message(data, JointState)
            if (measured := measured_joint_states(self.config, msg, self.log)) is not None:
                self.cycle(measured[0], msg.header.stamp, *measured[1:])
            return
        sec, nanosec, position, velocity = fast
        self.stamp.sec, self.stamp.nanosec = sec, nanosec
        q, qd = self.config.from_nao(position), self.config.rate_from_nao(velocity)
        self.cycle(stamp_seconds(self.stamp), self.stamp, q, qd)
