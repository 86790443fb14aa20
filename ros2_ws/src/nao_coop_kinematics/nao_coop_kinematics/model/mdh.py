"""The Khalil-Kleinfinger MDH transform of eq. 1, in plain numpy.

Independent of Pinocchio on purpose: the tests compare the Pinocchio model against
this product of 4x4 matrices.
"""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.model.robot_config import MdhJoint


def rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans_x(length: float) -> np.ndarray:
    out = np.eye(4)
    out[0, 3] = length
    return out


def trans_z(length: float) -> np.ndarray:
    out = np.eye(4)
    out[2, 3] = length
    return out


def mdh_transform(row: MdhJoint, theta: float) -> np.ndarray:
    """a(j)T_j of eq. 1: rot_z(gamma) trans_z(b) rot_x(alpha) trans_x(d) rot_z(theta) trans_z(r)."""
    return rot_z(row.gamma) @ trans_z(row.b) @ rot_x(row.alpha) @ trans_x(row.d) @ rot_z(theta) @ trans_z(row.r)


def mdh_placement(row: MdhJoint) -> np.ndarray:
    """The constant part of eq. 1, theta = 0: the joint placement in its antecedent frame.

    rot_z(theta) and trans_z(r) commute, so a(j)T_j = placement(row) @ rot_z(theta).
    """
    return mdh_transform(row, 0.0)


def forward_kinematics(rows: tuple[MdhJoint, ...], q: np.ndarray) -> list[np.ndarray]:
    """0T_j for every joint j (index j-1), following the antecedents of Table 1."""
    frames: list[np.ndarray] = []
    for row in rows:
        parent = np.eye(4) if row.antecedent == 0 else frames[row.antecedent - 1]
        frames.append(parent @ mdh_transform(row, float(q[row.j - 1])))
    return frames
