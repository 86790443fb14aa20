"""The motors' health as reported on ``/motor_health``: each report checked whole, then held. Pure (no ROS).

A report (nao_coop_msgs/MotorHealth's fields, plain values) names some joints, as
sensor_msgs/JointState does, each FAILED (no torque), WEAK (a lower peak torque), HOT (a
temperature) or OK; a joint it does not name keeps its last reported state, whoever reported
it. A report with anything wrong changes nothing and is answered with one line saying what.
What the controller reads from it: the failed joints and each motor's peak torque now.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from enum import IntEnum

import numpy as np

ABSOLUTE_ZERO = -273.15  # deg C


class MotorState(IntEnum):
    """A motor's state; the values are MotorHealth.msg's constants."""

    OK = 0
    FAILED = 1
    WEAK = 2
    HOT = 3


@dataclass(frozen=True)
class JointHealth:
    """One motor's last reported health.

    state: its state; peak: the torque it can produce now [N m] (0 when FAILED, the reported
    one when WEAK, its own otherwise); temperature: [deg C] when HOT, NaN otherwise; source and
    stamp: who reported it and when (empty and NaN before any report).
    """

    state: MotorState
    peak: float
    temperature: float = float("nan")
    source: str = ""
    stamp: float = float("nan")


@dataclass(frozen=True)
class HealthUpdate:
    """What a report did: the health after it (unchanged when refused), ``error`` (one line, or
    None when accepted) and the joints whose state it changed (0-based)."""

    health: MotorHealthRecord
    error: str | None = None
    changed: tuple[int, ...] = ()


@dataclass(frozen=True)
class MotorHealthRecord:
    """The motors' health: one :class:`JointHealth` per joint, in the robot's joint order.

    Args:
        names: the joints' names (NAO's), in the robot's order.
        own_peak: each motor's own peak torque [N m] (a WEAK report must not exceed it).
        joints: each joint's health.
        last_stamp: the stamp of the last accepted report [s], None before any.
    """

    names: tuple[str, ...]
    own_peak: tuple[float, ...]
    joints: tuple[JointHealth, ...]
    last_stamp: float | None = None

    @classmethod
    def nominal(cls, names: Sequence[str], own_peak: Sequence[float]) -> MotorHealthRecord:
        """Every motor OK at its own peak torque."""
        if len(names) != len(own_peak):
            raise ValueError(f"{len(names)} joint names for {len(own_peak)} peak torques")
        peaks = tuple(float(p) for p in own_peak)
        return cls(tuple(names), peaks, tuple(JointHealth(MotorState.OK, p) for p in peaks))

    @property
    def failed(self) -> frozenset[int]:
        """The joints whose motor produces no torque (0-based)."""
        return frozenset(j for j, h in enumerate(self.joints) if h.state == MotorState.FAILED)

    @property
    def peak_torque(self) -> np.ndarray:
        """Each motor's peak torque now [N m]: 0 when failed, the reported one when weak."""
        return np.array([h.peak for h in self.joints])

    @property
    def hot(self) -> dict[int, float]:
        """The hot joints (0-based) and their temperatures [deg C]."""
        return {j: h.temperature for j, h in enumerate(self.joints) if h.state == MotorState.HOT}

    def report(
        self,
        stamp: float,
        source: str,
        names: Sequence[str],
        states: Sequence[int],
        peak_torque: Sequence[float] = (),
        temperature: Sequence[float] = (),
    ) -> HealthUpdate:
        """A report checked whole; the health after it, or the reason it was refused.

        Args:
            stamp: when the health was observed [s].
            source: who reports it ("operator", "detector", ...).
            names: the joints it is about.
            states: one :class:`MotorState` value per name.
            peak_torque: empty, or one value per name: the WEAK joints' peak torques [N m].
            temperature: empty, or one value per name: the HOT joints' temperatures [deg C].

        Returns:
            The update: ``error`` None and the new health, or ``error`` and this health unchanged.
        """
        error = self.check(stamp, source, names, states, peak_torque, temperature)
        if error is not None:
            return HealthUpdate(self, f"motor_health from {source or '?'} refused: {error}")
        joints, changed = list(self.joints), []
        for i, (name, value) in enumerate(zip(names, states)):
            j = self.names.index(name)
            state = MotorState(value)
            peak = {MotorState.FAILED: 0.0, MotorState.WEAK: float(peak_torque[i]) if len(peak_torque) else 0.0}
            health = JointHealth(
                state,
                peak.get(state, self.own_peak[j]),
                float(temperature[i]) if state == MotorState.HOT else float("nan"),
                source,
                float(stamp),
            )
            if health.state != joints[j].state or health.peak != joints[j].peak:
                changed.append(j)
            joints[j] = health
        updated = replace(self, joints=tuple(joints), last_stamp=float(stamp))
        return HealthUpdate(updated, None, tuple(sorted(changed)))

    def check(
        self,
        stamp: float,
        source: str,
        names: Sequence[str],
        states: Sequence[int],
        peak_torque: Sequence[float],
        temperature: Sequence[float],
    ) -> str | None:
        """What is wrong with a report (one line), or None; see :meth:`report`."""
        names = list(names)  # a message's sequences may be arrays
        if not math.isfinite(stamp):
            return f"stamp {stamp} is not finite"
        if self.last_stamp is not None and stamp < self.last_stamp:
            return f"stamp {stamp:.3f} s is older than the last report's, {self.last_stamp:.3f} s"
        if not source.strip():
            return "no source (who reports it: operator, detector, ...)"
        if not names:
            return "no joint named"
        for what, values in (("state", states), ("peak_torque", peak_torque), ("temperature", temperature)):
            if len(values) != len(names) and not (what != "state" and len(values) == 0):
                allowed = f"{len(names)}" if what == "state" else f"0 or {len(names)}"
                return f"{len(values)} {what} values for {len(names)} names (expected {allowed})"
        unknown = [n for n in names if n not in self.names]
        if unknown:
            return f"unknown joint names {unknown} (known: {', '.join(self.names)})"
        valid = {int(s) for s in MotorState}
        bad = [(n, s) for n, s in zip(names, states) if s not in valid]
        if bad:
            return f"unknown states {bad} (OK 0, FAILED 1, WEAK 2, HOT 3)"
        for what, values in (("peak_torque", peak_torque), ("temperature", temperature)):
            nan = [n for n, v in zip(names, values) if math.isnan(v)]
            if nan:
                return f"{what} NaN for {nan}"
        negative = [n for n, v in zip(names, peak_torque) if v < 0.0]
        if negative:
            return f"negative peak_torque for {negative}"
        entries = [
            (n, int(s), peak_torque[i] if len(peak_torque) else None, temperature[i] if len(temperature) else None)
            for i, (n, s) in enumerate(zip(names, states))
        ]
        for name in dict.fromkeys(names):
            mine = {self.relevant(e) for e in entries if e[0] == name}
            if len(mine) > 1:
                said = ", ".join(sorted(MotorState(s).name for s in {e[1] for e in entries if e[0] == name}))
                return f"contradictory states for {name} in one report ({said})"
            if names.count(name) > 1:
                return f"{name} named {names.count(name)} times"
        return self.check_values(entries)

    def check_values(self, entries: list[tuple[str, int, float | None, float | None]]) -> str | None:
        """The WEAK joints' peaks and the HOT joints' temperatures, given and in range."""
        for name, state, peak, temperature in entries:
            if state == MotorState.WEAK:
                own = self.own_peak[self.names.index(name)]
                if peak is None:
                    return f"{name} is WEAK without a peak_torque"
                if not (math.isfinite(peak) and peak <= own):
                    return f"{name}: a WEAK peak torque must be at most its own, {own:g} N m, got {peak}"
            if state == MotorState.HOT:
                if temperature is None:
                    return f"{name} is HOT without a temperature"
                if not (math.isfinite(temperature) and temperature > ABSOLUTE_ZERO):
                    return f"{name}: temperature {temperature} deg C is not a temperature"
        return None

    @staticmethod
    def relevant(entry: tuple[str, int, float | None, float | None]) -> tuple:
        """What an entry says of its joint: its state and the value that state reads."""
        _, state, peak, temperature = entry
        value = peak if state == MotorState.WEAK else temperature if state == MotorState.HOT else None
        return state, value
