"""Joint angles outside NAO's ranges: one warning line per joint."""
from __future__ import annotations

import numpy as np

# Conversions between MDH and NAO angles round off: a value this close to a bound is on it.
TOLERANCE = 1e-9  # rad


def out_of_range(names: list[str], values: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                 joints: list[int] | None = None, what: str = "") -> list[str]:
    """A line for each joint whose value lies outside its range.

    Args:
        names: NAO's joint names (10).
        values: NAO's joint angles [rad] (10).
        lower: the lower ends of NAO's ranges [rad] (10).
        upper: the upper ends [rad] (10).
        joints: the 0-based joints to check (default: all).
        what: where the angles come from, e.g. ``"--q"`` (named in each line when given).

    Returns:
        The warnings, in joint order; empty when every checked angle is within its range.
    """
    values, lower, upper = (np.asarray(a, dtype=float) for a in (values, lower, upper))
    checked = range(len(values)) if joints is None else joints
    prefix = f"{what}: " if what else ""
    return [f"warning: {prefix}{names[j]} (joint {j + 1}) = {values[j]:.4f} rad is outside NAO's range "
            f"[{lower[j]:.4f}, {upper[j]:.4f}] rad" for j in checked
            if not lower[j] - TOLERANCE <= values[j] <= upper[j] + TOLERANCE]


def config_warnings(config, q_mdh: np.ndarray, joints: list[int] | None = None, what: str = "") -> list[str]:
    """:func:`out_of_range` for MDH angles, against the ranges of a ``RobotConfig``.

    Args:
        config: the robot (NAO's joint names, ranges and angle convention).
        q_mdh: 10 MDH angles [rad].
        joints: the 0-based joints to check (default: all).
        what: where the angles come from.

    Returns:
        The warnings, values and ranges in NAO's angles.
    """
    lower = np.array([joint.lower for joint in config.nao_joints])
    upper = np.array([joint.upper for joint in config.nao_joints])
    return out_of_range(config.joint_names, config.to_nao(q_mdh), lower, upper, joints, what)
