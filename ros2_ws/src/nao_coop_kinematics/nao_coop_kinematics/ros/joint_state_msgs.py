"""Messages carrying joint states (JointState, ClosedChainState) to the core's arrays."""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.joint_states import JointStateError, measured_state, order_by_name


def measured_joint_states(
    config: RobotConfig, msg, log: ThrottledLog, topic: str = "joint_states"
) -> tuple[float, np.ndarray, np.ndarray] | None:
    """(stamp seconds, q, qd) in MDH angles from a JointState, or None, logged (throttled per
    kind of problem, ``topic/kind``) when it cannot be used."""
    try:
        q, qd = measured_state(config, msg.name, msg.position, msg.velocity)  # array.array: no copy to a list
    except JointStateError as error:
        log.warn(f"{topic}/{error.kind}", f"{topic} dropped: {error}")
        return None
    return stamp_seconds(msg.header.stamp), q, qd


def reference_state(
    config: RobotConfig, msg, log: ThrottledLog
) -> tuple[float, tuple[np.ndarray, np.ndarray, np.ndarray]] | None:
    """(stamp seconds, (q, qd, qdd) in MDH angles) from a ClosedChainState, or None, logged."""
    try:
        names, known = msg.name, config.joint_names
        q, qd, qdd = (
            order_by_name(names, values, known, f"reference {what}")
            for what, values in (
                ("position", msg.position),
                ("velocity", msg.velocity),
                ("acceleration", msg.acceleration),
            )
        )
    except JointStateError as error:
        log.warn(f"reference/{error.kind}", f"reference dropped: {error}")
        return None
    return stamp_seconds(msg.stamp), (config.from_nao(q), config.rate_from_nao(qd), config.rate_from_nao(qdd))


def plan_samples(
    config: RobotConfig, msg, log: ThrottledLog
) -> list[tuple[float, tuple[np.ndarray, np.ndarray, np.ndarray]]] | None:
    """[(time s, (q, qd, qdd) MDH)] of a JointTrajectory plan (times: header stamp + time from
    start), or None, logged, when a point cannot be used."""
    start = stamp_seconds(msg.header.stamp)
    names = list(msg.joint_names)
    samples = []
    try:
        for point in msg.points:
            q, qd, qdd = (
                order_by_name(names, list(values), config.joint_names, f"plan {what}")
                for what, values in (
                    ("positions", point.positions),
                    ("velocities", point.velocities),
                    ("accelerations", point.accelerations),
                )
            )
            samples.append(
                (
                    start + stamp_seconds(point.time_from_start),
                    (config.from_nao(q), config.rate_from_nao(qd), config.rate_from_nao(qdd)),
                )
            )
    except JointStateError as error:
        log.warn(f"kinematics/plan/{error.kind}", f"plan dropped: {error}")
        return None
    return samples
