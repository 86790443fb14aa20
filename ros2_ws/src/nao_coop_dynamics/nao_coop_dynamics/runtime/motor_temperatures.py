"""The motors' temperatures estimated at run time, and how /diagnostics carries them. Pure.

The controller calls :meth:`MotorTemperatures.update` each cycle with the torque it commands:
each motor follows its first-order model (model/thermal.py) under the Joule heat of that torque
(model/motor_heat.py, P_j = c_j tau_j^2, not eta), held until the next cycle (the driver holds a
command for its step), so the step is exact. The cycle's cost is five in-place numpy operations
on (joints,) arrays: the decay of a step is cached for the usual cycle time.

The estimate goes on /diagnostics as the controller's status's key/values, one per joint
(:func:`temperature_key`, deg C): WARN from ``warning_margin`` below a motor's limit, ERROR at the
limit (:func:`thermal_status`). The scheme manager reads them back (:func:`parse_temperatures`):
the controller's estimate is the only one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from enum import IntEnum
from typing import NamedTuple

import numpy as np

from nao_coop_dynamics.model.motor_heat import heat_coefficients
from nao_coop_dynamics.model.thermal import ThermalModel
from nao_coop_dynamics.model.thermal_config import load_thermal_config
from nao_coop_kinematics.model.robot_config import RobotConfig


class Level(IntEnum):
    """A status's level: diagnostic_msgs/DiagnosticStatus's OK, WARN and ERROR."""

    OK = 0
    WARN = 1
    ERROR = 2


class ThermalStatus(NamedTuple):
    """The temperatures' part of a node's status: its level, its message ("" when OK) and key/values."""

    level: Level
    message: str
    values: tuple[tuple[str, str], ...]


def temperature_key(name: str) -> str:
    """The /diagnostics key of joint ``name``'s estimated motor temperature [deg C]."""
    return f"temperature {name} [C]"


class MotorTemperatures:
    """Every motor's estimated temperature, from a cold start (the ambient temperature).

    Args:
        model: the joints' motors (n,).
        coefficients: each motor's heat per squared joint torque (motor_heat.heat_coefficients), (n,).
        hold: the longest a command is taken to act [s]: past it (no cycle came: stale input, no
            torque commanded) the motors cool. The controller's stale time.
    """

    def __init__(self, model: ThermalModel, coefficients: np.ndarray, hold: float):
        if len(coefficients) != model.motors:
            raise ValueError(f"{len(coefficients)} heat coefficients for {model.motors} motors")
        if not hold > 0.0:
            raise ValueError(f"hold must be positive, got {hold}")
        self.model, self.hold = model, float(hold)
        self.heat = np.array(coefficients, dtype=float)
        self.temperature = np.array(model.t_ambient, dtype=float)  # [deg C], updated in place
        self.t: float | None = None  # the last update's time [s]; None before the first
        self.tau_squared = np.zeros(model.motors)  # the command held since t, squared
        self._dt = math.nan  # the cached step's length, and its terms (:meth:`_coefficients`)
        self._decay = self._ambient = self._gain = np.zeros(model.motors)

    def _coefficients(self, dt: float) -> None:
        """T' = decay T + (1 - decay) (T_ambient + R_th c tau^2) over ``dt``: the cached terms."""
        decay = np.exp(-dt / self.model.time_constant)
        self._dt, self._decay = dt, decay
        self._ambient = (1.0 - decay) * self.model.t_ambient
        self._gain = (1.0 - decay) * self.model.r_th * self.heat

    def _advance(self, dt: float, tau_squared: np.ndarray) -> None:
        if dt != self._dt:
            self._coefficients(dt)
        temperature = self.temperature
        temperature *= self._decay
        temperature += self._ambient
        temperature += self._gain * tau_squared

    def update(self, t: float, tau: np.ndarray) -> np.ndarray:
        """The temperatures at ``t`` [s] under the command held since the last update, then ``tau``
        [N m] (n,) held from ``t`` on; a command older than ``hold`` acts for ``hold`` only.

        Returns:
            The temperatures [deg C] (n,): this object's array, updated in place.
        """
        last = self.t
        if last is not None:
            dt = t - last
            if dt > self.hold:  # no command for a while: the motors cooled meanwhile
                self._advance(self.hold, self.tau_squared)
                self._advance(dt - self.hold, 0.0)
            elif dt > 0.0:  # not when time goes back (a restarted driver): the motors keep their heat
                self._advance(dt, self.tau_squared)
        self.t = t
        np.multiply(tau, tau, out=self.tau_squared)
        return self.temperature

    def status(self, names: Sequence[str], warning_margin: float) -> ThermalStatus:
        """:func:`thermal_status` of the temperatures now, against the motors' limits."""
        return thermal_status(names, self.temperature, self.model.t_max, warning_margin)

    @classmethod
    def of_suite(cls, config: RobotConfig, thermal_file: str, hold: float) -> MotorTemperatures:
        """The controller's estimate: the robot's motors, the thermal file (the shipped one when
        empty), ``hold`` its stale time [s]."""
        thermal = load_thermal_config(thermal_file or None).joint_model()
        return cls(thermal, heat_coefficients(config.motors), hold)


def thermal_status(
    names: Sequence[str], temperature: np.ndarray, t_max: np.ndarray, warning_margin: float
) -> ThermalStatus:
    """The temperatures' part of the controller's status on /diagnostics.

    Args:
        names: the joints' names (n,).
        temperature: their motors' temperatures [deg C] (n,).
        t_max: each motor's limit [deg C] (n,).
        warning_margin: WARN from this far below a limit [K].

    Returns:
        ERROR when a motor is at or over its limit, WARN when one is within ``warning_margin`` of
        it, naming the hottest such motor; one key/value per joint, in deg C to 0.01.
    """
    values = tuple((temperature_key(n), f"{v:.2f}") for n, v in zip(names, temperature))
    over = np.asarray(temperature) - np.asarray(t_max)
    j = int(np.argmax(over))
    hottest = f"{names[j]}'s motor at {temperature[j]:.1f} C"
    if over[j] >= 0.0:
        return ThermalStatus(Level.ERROR, f"{hottest}, at its limit {t_max[j]:g} C", values)
    if over[j] >= -warning_margin:
        return ThermalStatus(Level.WARN, f"{hottest}, {-over[j]:.1f} K below its limit {t_max[j]:g} C", values)
    return ThermalStatus(Level.OK, "", values)


def parse_temperatures(names: Sequence[str], values: Mapping[str, str]) -> np.ndarray | None:
    """The temperatures [deg C] (n,) a status's key/values carry (:func:`thermal_status`), or None
    when one is missing or not a finite number."""
    try:
        temperature = np.array([float(values[temperature_key(n)]) for n in names])
    except (KeyError, ValueError):
        return None
    return temperature if np.all(np.isfinite(temperature)) else None
