"""The core's closed-chain arrays (MDH) as the suite's messages (NAO's names and convention)."""

from __future__ import annotations

import numpy as np
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.ros.stamps import to_duration, to_stamp
from nao_coop_msgs.msg import ClosedChainState


def reference_msg(
    config: RobotConfig,
    t: float,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    actuated: list[bool],
    sequence: int,
    residual: float,
    sigma: float,
) -> ClosedChainState:
    """One reference sample for time ``t``."""
    return ClosedChainState(
        stamp=to_stamp(t),
        name=list(config.joint_names),
        position=config.to_nao(q).tolist(),
        velocity=config.rate_to_nao(qd).tolist(),
        acceleration=config.rate_to_nao(qdd).tolist(),
        actuated=actuated,
        scheme_sequence=sequence,
        closure_residual=float(residual),
        min_singular_value=float(sigma),
    )


def plan_msg(config: RobotConfig, times: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> JointTrajectory:
    """The plan ahead as a JointTrajectory stamped at its first time (the others relative to it)."""
    msg = JointTrajectory()
    msg.header.stamp = to_stamp(float(times[0]))
    msg.joint_names = list(config.joint_names)
    for t, qk, qdk, qddk in zip(times, q, qd, qdd):
        msg.points.append(
            JointTrajectoryPoint(
                positions=config.to_nao(qk).tolist(),
                velocities=config.rate_to_nao(qdk).tolist(),
                accelerations=config.rate_to_nao(qddk).tolist(),
                time_from_start=to_duration(float(t - times[0])),
            )
        )
    return msg
