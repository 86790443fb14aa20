"""The ``ActuationScheme`` message of a joint set: one builder for every node that announces one."""

from __future__ import annotations

from collections.abc import Sequence

from builtin_interfaces.msg import Time

from nao_coop_kinematics.actuation import table_number
from nao_coop_kinematics.schemes import JointSet, SchemeTable
from nao_coop_msgs.msg import ActuationScheme


def scheme_message(
    joint_names: Sequence[str],
    table: SchemeTable | None,
    joint_set: JointSet,
    sequence: int = 0,
    stamp: Time | None = None,
) -> ActuationScheme:
    """Args: the robot's joint names, its scheme table (None for a described robot), the set,
    its switch sequence, the stamp.

    Returns: the message, with the actuated joints by name and Table 2's number (0 for a set
    the table does not hold: a redundant one, or any described robot's, whose paper_number is 0)."""
    msg = ActuationScheme(mask=joint_set.mask, actuated_joint_names=[joint_names[j] for j in joint_set.actuated])
    msg.paper_number, msg.sequence = table_number(table, joint_set), sequence
    if stamp is not None:
        msg.stamp = stamp
    return msg
