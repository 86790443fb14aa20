"""Joint states by name: NAO's names and angles on ROS topics, MDH angles in the core.

Messages are matched by name, never by position alone. Pure: takes the message's fields as
sequences, returns arrays or raises :class:`JointStateError` naming what was wrong.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from nao_coop_kinematics.model.robot_config import RobotConfig


class JointStateError(ValueError):
    """A joint state that cannot be used; ``kind`` groups the reasons for throttled logs."""

    def __init__(self, kind: str, message: str):
        super().__init__(message)
        self.kind = kind


def order_by_name(
    names: Sequence[str], values: Sequence[float], known: Sequence[str], what: str, allow_empty: bool = False
) -> np.ndarray | None:
    """``values`` reordered to ``known`` by ``names``; None when empty and allowed."""
    if len(values) == 0 and allow_empty:
        return None
    if len(values) != len(names):
        raise JointStateError("wrong_length", f"{what}: {len(values)} values for {len(names)} names")
    if list(names) == list(known):
        # the usual message: the known names in their order (none duplicated, unknown or missing)
        out = np.array(values, dtype=float)
    else:
        out = np.array([float(values[i]) for i in name_order(names, known)])
    if not np.isfinite(out).all():
        bad = [name for name, v in zip(known, out) if not math.isfinite(v)]
        raise JointStateError("not_finite", f"{what} not finite for {bad}")
    return out


def name_order(names: Sequence[str], known: Sequence[str]) -> list[int]:
    """Where each of ``known`` is in ``names``; raises :class:`JointStateError` for duplicated,
    unknown or missing names."""
    if len(set(names)) != len(names):
        duplicated = sorted({n for n in names if list(names).count(n) > 1})
        raise JointStateError("duplicated_names", f"duplicated joint names {duplicated}")
    unknown = [n for n in names if n not in known]
    if unknown:
        raise JointStateError("unknown_names", f"unknown joint names {unknown}")
    missing = [n for n in known if n not in names]
    if missing:
        raise JointStateError("missing_names", f"missing joint names {missing}")
    index = {name: i for i, name in enumerate(names)}
    return [index[name] for name in known]


def measured_state(
    config: RobotConfig, names: Sequence[str], position: Sequence[float], velocity: Sequence[float]
) -> tuple[np.ndarray, np.ndarray]:
    """(q, qd) in MDH angles from a JointState's fields (NAO's names and convention)."""
    known = config.joint_names
    q_nao = order_by_name(names, position, known, "position")
    qd_nao = order_by_name(names, velocity, known, "velocity")
    return config.from_nao(q_nao), config.rate_from_nao(qd_nao)
