"""``motor_health`` and /diagnostics as the fault and thermal cores take them, and back."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray

from nao_coop_dynamics.runtime.fault_response import HealthReport
from nao_coop_dynamics.runtime.motor_temperatures import parse_temperatures
from nao_coop_kinematics.ros.stamps import stamp_seconds, to_stamp
from nao_coop_msgs.msg import MotorHealth


def health_fields(msg: MotorHealth) -> tuple:
    """Returns: (stamp [s], source, names, states, peak torques, temperatures), the arguments of
    ``MotorHealthRecord.report`` and of the cores that forward to it."""
    return stamp_seconds(msg.stamp), msg.source, msg.name, list(msg.state), msg.peak_torque, msg.temperature


def health_message(report: HealthReport) -> MotorHealth:
    """Returns: the message of a report the fault detector made."""
    msg = MotorHealth(stamp=to_stamp(report.stamp), source=report.source, name=list(report.name))
    msg.state, msg.peak_torque = list(report.state), list(report.peak_torque)
    return msg


def diagnostics_temperatures(msg: DiagnosticArray, status_name: str, joint_names: Sequence[str]) -> list[np.ndarray]:
    """Returns: the temperatures in each status of ``status_name`` (the controller's) that holds
    them all, in joint order (runtime/motor_temperatures.py writes them)."""
    found = []
    for status in (s for s in msg.status if s.name == status_name):
        temperature = parse_temperatures(joint_names, {kv.key: kv.value for kv in status.values})
        if temperature is not None:
            found.append(temperature)
    return found
