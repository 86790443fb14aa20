"""A described robot's node watching its robot around it (runtime/description_guard.py): each
``robot_description`` received is checked against the robot it loaded (another robot's is
refused in one line), and its description's files are looked at every ``PERIOD`` on the steady
clock (a change under the running node is said once). NAO's nodes watch nothing here."""

from __future__ import annotations

from rclpy.clock import Clock, ClockType
from std_msgs.msg import String

from nao_coop_kinematics.ros.qos import LATCHED_IN
from nao_coop_kinematics.ros.scene_markers import DESCRIPTION_TOPIC
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.description_guard import DescriptionGuard

PERIOD = 2.0  # [s] between two looks at the files: a cheap read of two small files


def watch_description(node, robot, log: ThrottledLog) -> DescriptionGuard | None:
    """Start watching for ``node`` (None for NAO's robot, which has no description file)."""
    from nao_coop_kinematics.runtime.suite_robot import NaoRobot

    if isinstance(robot, NaoRobot):
        return None
    guard = DescriptionGuard(robot)
    node.create_subscription(String, DESCRIPTION_TOPIC, lambda msg: log.emit(guard.received(msg.data)), LATCHED_IN)

    def look() -> None:
        if (line := guard.files_changed()) is not None:
            log.emit(line)

    node.create_timer(PERIOD, look, clock=Clock(clock_type=ClockType.STEADY_TIME))
    return guard
