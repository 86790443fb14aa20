"""Joint-space goals (a JointTrajectory's last point): checked whole before any planning. Pure."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.schemes import Scheme


class GoalError(ValueError):
    """A goal that cannot be taken; the message lists every problem."""


@dataclass(frozen=True)
class Goal:
    q_nao: np.ndarray  # (10,) NAO angles; joints not given are 0
    given: frozenset[int]  # the joints the goal gives (0-based)
    duration: float  # s


def parse_goal(
    names: Sequence[str],
    positions: Sequence[float],
    duration: float,
    joint_names: Sequence[str],
    scheme: Scheme,
    max_duration: float,
) -> Goal:
    """The goal of a trajectory's last point, checked against the active scheme.

    Args:
        names: the trajectory's joint names.
        positions: the last point's positions (NAO angles), one per name.
        duration: the last point's time from start, s.
        joint_names: the robot's joint names, in joint order.
        scheme: the active scheme: the goal must give each of its actuated joints.
        max_duration: the longest goal accepted, s (a goal is planned whole on arrival).

    Returns:
        The goal.

    Raises:
        GoalError: naming every problem found.
    """
    names = list(names)
    problems = []
    if len(set(names)) != len(names):
        problems.append("duplicated joint names")
    if len(positions) != len(names):
        problems.append(f"{len(positions)} positions for {len(names)} joint names")
    missing = [joint_names[j] for j in scheme.actuated if joint_names[j] not in names]
    if missing:
        problems.append(f"the actuated joints {missing} of {scheme} are missing")
    unknown = [n for n in names if n not in joint_names]
    if unknown:
        problems.append(f"unknown joint names {unknown}")
    if not duration > 0:
        problems.append("time_from_start of the last point must be positive")
    elif duration > max_duration:
        problems.append(f"time_from_start {duration:g} s exceeds max_goal_duration {max_duration:g} s")
    if not problems and not np.all(np.isfinite(positions)):
        problems.append("positions not finite")
    if problems:
        raise GoalError("; ".join(problems))
    q_nao = np.zeros(len(joint_names))
    for name, value in zip(names, positions):
        q_nao[list(joint_names).index(name)] = value
    return Goal(q_nao=q_nao, given=frozenset(list(joint_names).index(n) for n in names), duration=float(duration))
