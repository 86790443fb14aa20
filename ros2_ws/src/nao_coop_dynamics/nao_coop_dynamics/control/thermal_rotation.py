"""Rotating the actuation schemes during a long hold so that no motor reaches its limit. Pure.

The candidates are the admissible schemes that can hold the object, each with the heat it puts
into every motor for this hold (:mod:`nao_coop_dynamics.model.motor_heat` of its CLIDM torques:
constant while the arms are still). Given the motors' temperatures at ``now`` (estimated by
:mod:`nao_coop_dynamics.model.thermal` or measured), :meth:`SchemeRotation.decide` says which
scheme to hold with and why:

- The rotation is asked every ``period`` seconds (the caller's rate). The scheme in use is
  *due* when a motor it heats would reach ``t_max - margin`` before the next look (a motor
  above that level but cooling under the scheme does not make it due).
- A scheme may be entered only if it keeps every motor below ``t_max - margin - hysteresis``
  for at least ``min_dwell`` and past the next look, judged from now by the closed-form time to
  reach that level: the two levels are the hysteresis. A scheme is not left before
  ``min_dwell`` unless it would reach a limit before the dwell ends and the next look; together
  they keep the rotation from chattering.
- Of the schemes that may be entered, the one that keeps its motors below that level longest
  is taken; ties go to the lowest hottest steady temperature, then the least heat in total.
- When none may be entered, a scheme that holds at least ``min_dwell`` longer before a limit
  relieves the motor; otherwise the scheme stays until its motor is at the limit, where the
  scheme that reaches a limit last is taken (or none is left: the hold is over).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from nao_coop_dynamics.model.thermal import ThermalModel, steady_temperature, time_to_reach


class Reason(StrEnum):
    """Why a decision keeps or changes the scheme."""

    START = "start"  # the scheme the hold begins with
    HOLD = "hold"  # not due: no motor of it reaches the switch level before the next look
    DWELL = "dwell"  # due, but entered less than min_dwell ago, and no limit before the dwell ends
    ROTATE = "rotate"  # due: switched to a scheme that may be entered
    RELIEF = "relief"  # due, none may be entered: switched to one that holds longer before a limit
    NO_COOLER = "no_cooler"  # due, and no other scheme does better: stays until the limit
    LIMIT = "limit"  # a motor of it at its limit: switched to the scheme that reaches a limit last
    EXHAUSTED = "exhausted"  # every scheme has a motor at its limit: the hold cannot go on


@dataclass(frozen=True)
class RotationSettings:
    """The automatic mode's levels and its dwell.

    Attributes:
        margin: K below ``t_max`` where a scheme becomes due.
        hysteresis: K further down: a scheme is entered only if it keeps its motors below that.
        min_dwell: s: the least time a scheme is held before the next rotation.
        period: s between two decisions (the caller's rate): what "before the next look" means.
    """

    margin: float = 5.0
    hysteresis: float = 5.0
    min_dwell: float = 10.0
    period: float = 1.0

    def __post_init__(self) -> None:
        for name in ("margin", "hysteresis", "min_dwell", "period"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value}")
        if self.period == 0.0:
            raise ValueError("period must be positive (the time between two decisions)")


@dataclass(frozen=True)
class RotationState:
    """The candidate in use (its index) and when it was entered [s]."""

    scheme: int
    since: float


@dataclass(frozen=True)
class RotationDecision:
    """The state after a decision, whether it switched, why, and when the scheme in use is due.

    Attributes:
        state: the candidate to hold with from now, and since when.
        switched: whether that is another candidate than before.
        reason: why.
        due_in: s until a motor of the scheme in use reaches the switch level (inf: never).
    """

    state: RotationState
    switched: bool
    reason: Reason
    due_in: float


class SchemeRotation:
    """The rotation of one hold: the motors' model and each candidate's heat per motor.

    Args:
        model: the motors' thermal model (n motors).
        power: each candidate's heat per motor for this hold [W], (candidates, n).
        settings: the levels, the dwell and the period.
    """

    def __init__(self, model: ThermalModel, power: np.ndarray, settings: RotationSettings | None = None):
        power = np.asarray(power, dtype=float)
        if power.ndim != 2 or power.shape[0] == 0:
            raise ValueError(f"power must be (candidates, motors) with at least one candidate, got {power.shape}")
        self.model = model
        self.settings = settings or RotationSettings()
        self.steady = steady_temperature(model, power)  # (candidates, n); checks the power
        self.power = power
        self.peak_steady = self.steady.max(axis=1)
        self.total_power = power.sum(axis=1)
        self.due_level = model.t_max - self.settings.margin
        self.enter_level = self.due_level - self.settings.hysteresis

    @property
    def candidates(self) -> int:
        return self.power.shape[0]

    def hold_times(self, temperature: np.ndarray, level: np.ndarray) -> np.ndarray:
        """Per candidate: how long from ``temperature`` before a motor is at ``level`` and heading up.

        Args:
            temperature: the motors now [deg C], (n,).
            level: per motor [deg C], (n,).

        Returns:
            Seconds per candidate (inf: never). A motor at or above ``level`` counts 0 if the
            candidate keeps it there (steady temperature at or above ``level``), never if the
            candidate cools it back below.
        """
        temperature = np.asarray(temperature, dtype=float)
        if temperature.shape != (self.model.motors,) or not np.all(np.isfinite(temperature)):
            raise ValueError(f"temperature must be {self.model.motors} finite values, got {temperature}")
        level = np.broadcast_to(np.asarray(level, dtype=float), temperature.shape)
        times = time_to_reach(self.model, temperature, self.power, level)
        times[(temperature >= level) & (self.steady < level)] = np.inf  # over it, but cooled back below
        return times.min(axis=1)

    def _best(self, times: np.ndarray, allowed: np.ndarray) -> int | None:
        """The allowed candidate with the longest time; ties: lowest hottest steady temperature, least heat."""
        indices = np.flatnonzero(allowed)
        if indices.size == 0:
            return None
        return int(min(indices, key=lambda c: (-times[c], self.peak_steady[c], self.total_power[c], c)))

    def start(self, now: float, temperature: np.ndarray, scheme: int | None = None) -> RotationDecision:
        """The hold's first decision: ``scheme`` if given, else the candidate that stays below the
        entry level longest (as a rotation would choose it).

        Args:
            now: s.
            temperature: the motors [deg C], (n,).
            scheme: the candidate to begin with (the suite's scheme), or None to choose.
        """
        if scheme is None:
            scheme = self._best(self.hold_times(temperature, self.enter_level), np.ones(self.candidates, bool))
        elif not 0 <= scheme < self.candidates:
            raise ValueError(f"no candidate {scheme} (there are {self.candidates})")
        due_in = float(self.hold_times(temperature, self.due_level)[scheme])
        return RotationDecision(RotationState(int(scheme), float(now)), False, Reason.START, due_in)

    def decide(self, now: float, state: RotationState, temperature: np.ndarray) -> RotationDecision:
        """The scheme to hold with from ``now``, at the motors' ``temperature`` [deg C] (n,)."""
        current = state.scheme
        if not 0 <= current < self.candidates:
            raise ValueError(f"no candidate {current} (there are {self.candidates})")
        if now < state.since:
            raise ValueError(f"time went back: {now} before the scheme was entered at {state.since} s")
        to_limit = self.hold_times(temperature, self.model.t_max)
        due = self.hold_times(temperature, self.due_level)
        everyone = np.ones(self.candidates, bool)
        others = everyone.copy()
        others[current] = False

        def switch(to: int, reason: Reason) -> RotationDecision:
            return RotationDecision(RotationState(to, float(now)), True, reason, float(due[to]))

        def stay(reason: Reason) -> RotationDecision:
            return RotationDecision(state, False, reason, float(due[current]))

        if to_limit[current] == 0.0:
            best = self._best(to_limit, everyone)
            return stay(Reason.EXHAUSTED) if to_limit[best] == 0.0 else switch(best, Reason.LIMIT)
        period = self.settings.period
        if due[current] > period:
            return stay(Reason.HOLD)
        dwell_left = state.since + self.settings.min_dwell - now
        if dwell_left > 0.0 and to_limit[current] > dwell_left + period:
            return stay(Reason.DWELL)
        enter = self.hold_times(temperature, self.enter_level)
        may_enter = others & (enter > period) & (enter >= self.settings.min_dwell)
        chosen = self._best(enter, may_enter)
        if chosen is not None:
            return switch(chosen, Reason.ROTATE)
        longer = (to_limit > to_limit[current]) & (to_limit >= to_limit[current] + self.settings.min_dwell)
        relieving = others & longer
        chosen = self._best(to_limit, relieving)
        if chosen is not None:
            return switch(chosen, Reason.RELIEF)
        return stay(Reason.NO_COOLER)
