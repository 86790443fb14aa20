"""Motor faults a plant injects: a motor that stops producing torque, or saturates at a lower
peak, from a time on. Pure (no ROS): applied to the motors' torque before the plant integrates it.

A fault is plant-only (the controller is not told; :class:`~nao_coop_dynamics.sim.plant.PlantMismatch`
carries it), so that a detector has something to find. A fault at ``t`` applies to every step
that starts at ``t`` or later: the torque is held over a step, as on the robot.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

# plant time is a sum of steps: a fault at t = k dt applies at the k-th step whatever the rounding
TIME_TOLERANCE = 1e-9


@dataclass(frozen=True)
class MotorFault:
    """Joint ``joint``'s motor produces at most ``peak`` [N m] from plant time ``t`` [s] on.

    Args:
        joint: the 0-based joint.
        t: when the fault starts [s of plant time].
        peak: the torque it can still produce [N m]; 0 is a motor that stops producing torque.
    """

    joint: int
    t: float
    peak: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.joint, int | np.integer) or self.joint < 0:
            raise ValueError(f"a motor fault's joint must be a 0-based index, got {self.joint!r}")
        if not math.isfinite(self.t):
            raise ValueError(f"a motor fault's time must be finite, got {self.t}")
        if not (math.isfinite(self.peak) and self.peak >= 0.0):
            raise ValueError(f"a motor fault's peak torque must be finite and at least 0, got {self.peak}")

    @property
    def cut(self) -> bool:
        """The motor produces no torque at all."""
        return self.peak == 0.0

    def active(self, t: float) -> bool:
        return t >= self.t - TIME_TOLERANCE


def motor_cut(joint: int, t: float) -> MotorFault:
    """Joint ``joint``'s motor stops producing torque at ``t``."""
    return MotorFault(joint, t, 0.0)


def motor_weak(joint: int, t: float, peak: float) -> MotorFault:
    """Joint ``joint``'s motor saturates at ``peak`` [N m] from ``t`` on."""
    return MotorFault(joint, t, peak)


def apply_faults(tau: np.ndarray, faults: Sequence[MotorFault], t: float) -> np.ndarray:
    """The torque the motors produce at ``t`` when asked for ``tau``.

    Args:
        tau: the motors' torques (one per joint), before the faults.
        faults: the plant's faults (several on one joint: the lowest active peak holds).
        t: the plant time at the start of the step [s].

    Returns:
        A copy of ``tau``, each faulty motor's torque clamped at its peak (0 for a cut motor).
    """
    out = np.array(tau, dtype=float, copy=True)
    for fault in faults:
        if fault.active(t):
            out[fault.joint] = np.clip(out[fault.joint], -fault.peak, fault.peak)
    return out


def parse_motor_fault(text: str, joint_names: Sequence[str]) -> MotorFault:
    """One ``JOINT:T`` (the motor cut at T s of plant time) or ``JOINT:T:PEAK`` (saturating at PEAK N m
    from T), JOINT a joint name or its 1-based index: the sim driver's ``motor_faults``.

    Raises:
        ValueError: one line naming what is wrong.
    """
    parts = text.strip().split(":")
    if len(parts) not in (2, 3):
        raise ValueError(f"motor fault {text!r}: expected JOINT:T or JOINT:T:PEAK")
    joint = parts[0].strip()
    # ASCII digits only: "²".isdigit() is True and int("²") raises
    number = re.fullmatch(r"[0-9]+", joint) is not None
    index = int(joint) - 1 if number else joint_names.index(joint) if joint in joint_names else -1
    if not 0 <= index < len(joint_names):
        raise ValueError(
            f"motor fault {text!r}: unknown joint {joint!r} (a name, {', '.join(joint_names)}, or 1-{len(joint_names)})"
        )
    try:
        if not all(v.isascii() for v in parts[1:]):  # float() reads other scripts' digits too ("١")
            raise ValueError
        values = [float(v) for v in parts[1:]]
    except ValueError:
        raise ValueError(f"motor fault {text!r}: T and PEAK must be numbers (seconds, N m)") from None
    if not (math.isfinite(values[0]) and values[0] >= 0.0):
        raise ValueError(f"motor fault {text!r}: the time must be at least 0 s, got {parts[1]}")
    try:
        return MotorFault(index, values[0], values[1] if len(values) == 2 else 0.0)
    except ValueError as error:
        raise ValueError(f"motor fault {text!r}: {error}") from None


def parse_motor_faults(texts: Sequence[str], joint_names: Sequence[str]) -> tuple[MotorFault, ...]:
    """Every fault of the sim driver's ``motor_faults`` (:func:`parse_motor_fault`); empty strings skipped."""
    return tuple(parse_motor_fault(t, joint_names) for t in texts if t.strip())
