"""Table 3 of the paper (numeric status at singularity), reproduced.

Each row names a singularity condition of Section 6 and a scheme; its configuration is
built from one seeded generic configuration by imposing the condition, and the object
is the one that configuration defines (the grasp is taken there), so it is closed.
Joint ranges do not apply (theta_4 = 0 is outside NAO's elbow range).

Where the printed condition and the geometry disagree, the geometry is used:
the S-joint centre is on the axis of joint 1 at theta_2 = atan2(-d_3, r_3) (0.1419 rad,
or that minus pi), not at the printed atan(-r_3/d_3) (1.4289 rad); likewise for theta_7
with d_8. The two constraint rows differ in the paper only by the sign inside the
printed atan; they are realised on the two geometric branches of theta_2.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.analysis.singularities import s_joint_on_base_axis_angle
from nao_coop_kinematics.model.robot_config import RobotConfig

SEED = 2014


@dataclass(frozen=True)
class Table3Row:
    name: str
    condition: str
    paper_number: int
    paper_mask: str
    paper_rank_J_act: int
    paper_rank_G_p: int
    paper_Jp_NGp: str
    impose: Callable[[np.ndarray, RobotConfig], None]


def _nothing(q: np.ndarray, config: RobotConfig) -> None:
    del q, config


def _elbow_straight(q, config):
    del config
    q[3] = 0.0


def _left_s_on_axis_6(q, config):
    q[6] = s_joint_on_base_axis_angle(config.mdh[7].d, config.mdh[7].r)


def _base_joints_equal(q, config):
    del config
    q[5] = q[0]


def base_equal_elbow_yaw(sign: float):
    """theta1 = theta6 and theta3 = sign pi/2 (Actuation Singularity 2; the row uses +)."""

    def impose(q, config):
        del config
        q[5] = q[0]
        q[2] = sign * np.pi / 2

    return impose


def _both_s_on_base_axis(branch_right):
    def impose(q, config):
        q[1] = s_joint_on_base_axis_angle(config.mdh[2].d, config.mdh[2].r) + branch_right
        q[6] = s_joint_on_base_axis_angle(config.mdh[7].d, config.mdh[7].r)

    return impose


# The paper's columns, as printed (Table 3).
ROWS: tuple[Table3Row, ...] = (
    Table3Row("Benchmark", "generic configuration", 4, "11100-00100", 4, 5, "{}", _nothing),
    Table3Row("Inadmissible Scheme 1", "generic configuration", 23, "11000-11000", 4, 4, "!=0", _nothing),
    Table3Row("Inadmissible Scheme 2", "generic configuration", 83, "01100-01100", 4, 4, "!=0", _nothing),
    Table3Row("Serial Singularity 1", "theta4 = 0", 12, "11010-10000", 4, 4, "=0", _elbow_straight),
    Table3Row("Serial Singularity 1", "theta4 = 0", 13, "11011-00000", 3, 5, "{}", _elbow_straight),
    Table3Row(
        "Serial Singularity 2",
        "theta7 = atan(r3/d3) [geometry: atan2(-d8, r8)]",
        11,
        "11010-01000",
        4,
        4,
        "=0",
        _left_s_on_axis_6,
    ),
    Table3Row(
        "Serial Singularity 2",
        "theta7 = atan(r3/d3) [geometry: atan2(-d8, r8)]",
        12,
        "11010-10000",
        3,
        5,
        "{}",
        _left_s_on_axis_6,
    ),
    Table3Row("Actuation Singularity 1", "theta1 = theta6", 5, "11100-01000", 4, 4, "!=0", _base_joints_equal),
    Table3Row(
        "Actuation Singularity 2",
        "theta1 = theta6, theta3 = +pi/2",
        7,
        "11101-00000",
        4,
        5,
        "!=0",
        base_equal_elbow_yaw(+1),
    ),
    Table3Row(
        "Constraint Singularity",
        "theta2 = atan(r3/d3), theta7 = atan(r3/d3) [geometry: theta2 = atan2(-d3, r3) - pi, theta7 = atan2(-d8, r8)]",
        5,
        "11100-01000",
        3,
        4,
        "=0",
        _both_s_on_base_axis(-np.pi),
    ),
    Table3Row(
        "Constraint Singularity",
        "theta2 = atan(-r3/d3), theta7 = atan(r3/d3) [geometry: theta2 = atan2(-d3, r3), theta7 = atan2(-d8, r8)]",
        4,
        "11100-00100",
        3,
        4,
        "!=0",
        _both_s_on_base_axis(0.0),
    ),
)


def row_configuration(row: Table3Row, config: RobotConfig) -> np.ndarray:
    """The row's configuration: the seeded generic one with the row's condition imposed."""
    q = np.random.default_rng(SEED).uniform(config.lower_mdh, config.upper_mdh)
    row.impose(q, config)
    return q
