"""Forward kinematics of NAO's own description (its URDF), in plain numpy.

Used to relate the MDH frames to NAO's link frames (for the inertias and the angle
convention) and, in the tests, as the independent reference.
"""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.model.robot_config import ARM_JOINTS, NaoJoint


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """4x4 rotation about a unit axis through the origin (Rodrigues)."""
    x, y, z = axis
    c, s = np.cos(angle), np.sin(angle)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0.0]])
    out = np.eye(4)
    out[:3, :3] = np.eye(3) + s * k + (1 - c) * (k @ k)
    return out


def nao_forward_kinematics(joints: tuple[NaoJoint, ...], q_nao: np.ndarray) -> list[np.ndarray]:
    """torso_T_link for each of NAO's 10 arm links (each arm a serial chain from the torso).

    All origins of the arm joints have zero rpy in NAO's description, so a joint is a
    translation followed by a rotation about its axis.
    """
    frames: list[np.ndarray] = []
    for index, joint in enumerate(joints):
        parent = np.eye(4) if index % ARM_JOINTS == 0 else frames[index - 1]
        placement = np.eye(4)
        placement[:3, 3] = joint.origin
        frames.append(parent @ placement @ axis_rotation(joint.axis, float(q_nao[index])))
    return frames


def mdh_to_nao_links(mdh_frames: list[np.ndarray], nao_frames: list[np.ndarray]) -> list[np.ndarray]:
    """X_j = (0T_j MDH)^-1 (torso_T_link j, NAO), constant when the angle convention matches.

    Both lists of frames must be computed at the same physical configuration.
    """
    return [np.linalg.inv(mdh) @ nao for mdh, nao in zip(mdh_frames, nao_frames)]
