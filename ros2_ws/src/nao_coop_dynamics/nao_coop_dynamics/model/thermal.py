"""The first-order thermal model of each motor: C dT/dt = P - (T - T_ambient) / R_th. Pure.

Under a power P held constant the temperature relaxes exponentially towards the steady
temperature T_ss = T_ambient + R_th P with the time constant tau = R_th C:

    T(t) = T_ss + (T(0) - T_ss) exp(-t / tau),

so a step over any duration is exact (no integration error), and the time a motor takes to
reach a temperature has a closed form. Arrays are per motor; a power may carry leading axes
(several schemes at once), which broadcast against the per-motor parameters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.model.robot_config import fixed_array

ABSOLUTE_ZERO = -273.15  # deg C


@dataclass(frozen=True)
class ThermalModel:
    """The parameters of n motors, each a first-order model.

    Attributes:
        r_th: thermal resistance winding to ambient [K/W], (n,).
        heat_capacity: heat capacity C [J/K], (n,).
        t_ambient: ambient temperature [deg C], (n,).
        t_max: the winding's limit [deg C], (n,).
    """

    r_th: np.ndarray
    heat_capacity: np.ndarray
    t_ambient: np.ndarray
    t_max: np.ndarray

    def __post_init__(self) -> None:
        arrays = {name: np.array(getattr(self, name), dtype=float) for name in self.__dataclass_fields__}
        shapes = {a.shape for a in arrays.values()}
        if len(shapes) != 1 or len(next(iter(shapes))) != 1:
            raise ValueError(f"thermal parameters must be 1-D arrays of one length, got shapes {sorted(shapes)}")
        for name, values in arrays.items():
            if not np.all(np.isfinite(values)):
                raise ValueError(f"{name} must be finite, got {values}")
        for name in ("r_th", "heat_capacity"):
            if np.any(arrays[name] <= 0.0):
                raise ValueError(f"{name} must be positive, got {arrays[name]}")
        if np.any(arrays["t_ambient"] <= ABSOLUTE_ZERO) or np.any(arrays["t_max"] <= arrays["t_ambient"]):
            raise ValueError(f"need {ABSOLUTE_ZERO} < t_ambient < t_max, got {arrays['t_ambient']}, {arrays['t_max']}")
        for name, values in arrays.items():
            object.__setattr__(self, name, fixed_array(values))

    @property
    def motors(self) -> int:
        return self.r_th.shape[0]

    @property
    def time_constant(self) -> np.ndarray:
        """tau = R_th C [s], per motor."""
        return self.r_th * self.heat_capacity


@dataclass(frozen=True)
class ThermalState:
    """The motors' temperatures [deg C] at time ``t`` [s]."""

    t: float
    temperature: np.ndarray

    def __post_init__(self) -> None:
        temperature = np.array(self.temperature, dtype=float)
        if temperature.ndim != 1 or not np.all(np.isfinite(temperature)) or not math.isfinite(self.t):
            raise ValueError(f"a thermal state needs a finite time and temperatures, got {self.t}, {temperature}")
        object.__setattr__(self, "t", float(self.t))
        object.__setattr__(self, "temperature", fixed_array(temperature))


def ambient_state(model: ThermalModel, t: float = 0.0) -> ThermalState:
    """Every motor at its ambient temperature (a cold start) at time ``t`` [s]."""
    return ThermalState(t, model.t_ambient)


def _power(model: ThermalModel, power: np.ndarray) -> np.ndarray:
    power = np.asarray(power, dtype=float)
    if power.ndim == 0 or power.shape[-1] != model.motors:
        raise ValueError(f"power must end with {model.motors} motors, got shape {power.shape}")
    if not np.all(np.isfinite(power)) or np.any(power < 0.0):
        raise ValueError(f"power must be finite and >= 0 W (Joule heat), got {power}")
    return power


def steady_temperature(model: ThermalModel, power: np.ndarray) -> np.ndarray:
    """T_ss = T_ambient + R_th P: where each motor settles under a constant power.

    Args:
        model: the motors.
        power: heat per motor [W], (..., n).

    Returns:
        The steady temperatures [deg C], the shape of ``power``.
    """
    return model.t_ambient + model.r_th * _power(model, power)


def advance(model: ThermalModel, state: ThermalState, power: np.ndarray, now: float) -> ThermalState:
    """The state at ``now`` [s] under ``power`` [W] (n,), held constant since ``state.t``: exact.

    Raises:
        ValueError: ``now`` before ``state.t``, or a power that is not heat.
    """
    dt = float(now) - state.t
    if not dt >= 0.0:
        raise ValueError(f"time went back: {now} before the state's {state.t} s")
    steady = steady_temperature(model, power)
    if steady.shape != state.temperature.shape:
        raise ValueError(f"one power per motor: expected shape {state.temperature.shape}, got {steady.shape}")
    decay = np.exp(-dt / model.time_constant)
    return ThermalState(float(now), steady + (state.temperature - steady) * decay)


def time_to_reach(model: ThermalModel, temperature: np.ndarray, power: np.ndarray, level: np.ndarray) -> np.ndarray:
    """How long each motor takes, from ``temperature`` under a constant ``power``, to be at ``level``.

    Args:
        model: the motors.
        temperature: now [deg C], (n,).
        power: heat [W], (..., n).
        level: the temperature to reach [deg C], a number or (n,).

    Returns:
        Seconds, the shape of ``power``: 0 for a motor at or above ``level`` already, inf for one
        that never gets there (its steady temperature is at or below ``level``),
        ``tau ln((T_ss - T) / (T_ss - level))`` otherwise.
    """
    steady = steady_temperature(model, power)
    temperature, level = np.asarray(temperature, dtype=float), np.asarray(level, dtype=float)
    reached = temperature >= level
    heading = ~reached & (steady > level)
    with np.errstate(divide="ignore", invalid="ignore"):  # the entries not heading are not taken
        times = model.time_constant * np.log((steady - temperature) / (steady - level))
    return np.where(reached, 0.0, np.where(heading, times, np.inf)) + np.zeros(steady.shape)


def time_to_limit(model: ThermalModel, temperature: np.ndarray, power: np.ndarray) -> np.ndarray:
    """:func:`time_to_reach` of each motor's limit ``t_max`` [s]: 0 at or over it, inf never."""
    return time_to_reach(model, temperature, power, model.t_max)
