"""The motors' thermal parameters (``config/thermal/nao_t14.yaml``), validated.

:func:`parse_thermal_config` is pure: it turns the mapping read from the file into a
:class:`ThermalConfig` or raises ``ConfigError`` naming the file and the key, one line per
mistake, as the robot config does. :func:`load_thermal_config` reads the file through
``nao_coop_kinematics.model.config_io``. The motors' electrical data (stall torque, no-load
speed, reduction) are not here: they are Table 4's, in the robot config.
"""

from __future__ import annotations

import math
import os
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from nao_coop_dynamics.model.thermal import ABSOLUTE_ZERO, ThermalModel
from nao_coop_kinematics.model.config_io import ROBOT_FILE, config_dir, read_yaml
from nao_coop_kinematics.model.robot_config import ARM_JOINTS, N_JOINTS, ConfigError

# beside the robot file's name: the thermal data of the robot of that name
THERMAL_FILE = pathlib.Path("thermal") / ROBOT_FILE
TOP_KEYS = ("schema_version", "provenance", "assumed", "motors")
VALUES = ("r_th", "heat_capacity", "time_constant", "t_max", "t_ambient")
ROW_KEYS = ("motor", *VALUES)


@dataclass(frozen=True)
class MotorThermal:
    """One motor's first-order thermal model (Table 4's motor index ``motor``, 1-based)."""

    motor: int
    r_th: float  # K/W, winding to ambient
    heat_capacity: float  # J/K
    t_max: float  # deg C, the winding's limit
    t_ambient: float  # deg C

    @property
    def time_constant(self) -> float:
        """tau = R_th C [s]."""
        return self.r_th * self.heat_capacity


@dataclass(frozen=True)
class ThermalConfig:
    """The file's motors, in Table 4's order (motor k at index k-1), and where the values come from."""

    source: str  # the file
    provenance: str
    assumed: tuple[str, ...]  # which values are assumptions, not the robot's data
    motors: tuple[MotorThermal, ...]

    def joint_model(self) -> ThermalModel:
        """The thermal model of the 10 joints' motors: joint j's motor is :func:`motor_of_joint`."""
        rows = [self.motors[motor_of_joint(j) - 1] for j in range(1, N_JOINTS + 1)]
        return ThermalModel(
            r_th=[m.r_th for m in rows],
            heat_capacity=[m.heat_capacity for m in rows],
            t_ambient=[m.t_ambient for m in rows],
            t_max=[m.t_max for m in rows],
        )


def motor_of_joint(j: int) -> int:
    """Table 4's motor index (1..5) of joint ``j`` (1..10): the left arm's joint 5+k uses motor k."""
    if not 1 <= j <= N_JOINTS:
        raise ValueError(f"joint {j} is not one of 1..{N_JOINTS}")
    return (j - 1) % ARM_JOINTS + 1


def _fail(source: str, key: str, problem: str) -> ConfigError:
    return ConfigError(f"{source}: {key}: {problem}")


def _mapping(source: str, value: Any, where: str, known: tuple[str, ...]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _fail(source, where, f"expected a mapping, got {type(value).__name__}")
    for key in value:
        if key not in known:
            name = str(key) if where == "<top>" else f"{where}.{key}"
            raise _fail(source, name, f"unknown key (known: {', '.join(known)})")
    return value


def _get(source: str, mapping: Mapping[str, Any], key: str, where: str) -> Any:
    if key not in mapping:
        raise _fail(source, f"{where}.{key}" if where else key, "missing key")
    return mapping[key]


def _number(source: str, value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(source, where, f"expected a number, got {value!r}")
    if not math.isfinite(value):
        raise _fail(source, where, f"expected a finite number, got {value!r}")
    return float(value)


def _positive(source: str, value: Any, where: str) -> float:
    number = _number(source, value, where)
    if number <= 0.0:
        raise _fail(source, where, f"must be positive, got {number:g}")
    return number


def _motor_row(source: str, row: Any, where: str) -> MotorThermal:
    row = _mapping(source, row, where, ROW_KEYS)
    index = _get(source, row, "motor", where)
    if isinstance(index, bool) or not isinstance(index, int) or not 1 <= index <= ARM_JOINTS:
        raise _fail(source, f"{where}.motor", f"expected a motor index 1..{ARM_JOINTS} (Table 4), got {index!r}")
    r_th = _positive(source, _get(source, row, "r_th", where), f"{where}.r_th")
    given = [key for key in ("heat_capacity", "time_constant") if key in row]
    if len(given) != 1:
        problem = "not both: give one" if given else "missing key: give one"
        raise _fail(source, where, f"{problem} of heat_capacity [J/K] and time_constant [s]")
    value = _positive(source, row[given[0]], f"{where}.{given[0]}")
    heat_capacity = value if given[0] == "heat_capacity" else value / r_th
    t_ambient = _number(source, _get(source, row, "t_ambient", where), f"{where}.t_ambient")
    if t_ambient <= ABSOLUTE_ZERO:
        raise _fail(source, f"{where}.t_ambient", f"below absolute zero: {t_ambient:g} deg C")
    t_max = _number(source, _get(source, row, "t_max", where), f"{where}.t_max")
    if t_max <= t_ambient:
        raise _fail(source, f"{where}.t_max", f"must exceed t_ambient ({t_max:g} <= {t_ambient:g} deg C)")
    return MotorThermal(index, r_th, heat_capacity, t_max, t_ambient)


def parse_thermal_config(data: Any, source: str) -> ThermalConfig:
    """Validate the mapping of ``config/thermal/<robot>.yaml``.

    Args:
        data: the mapping read from the file.
        source: the file's name, for the error messages.

    Returns:
        The motors' parameters; raises ``ConfigError`` naming ``source`` and the key otherwise.
    """
    top = _mapping(source, data, "<top>", TOP_KEYS)
    version = _get(source, top, "schema_version", "")
    if version != 1 or isinstance(version, bool):
        raise _fail(source, "schema_version", f"unsupported version {version!r} (this code reads 1)")
    provenance = _get(source, top, "provenance", "")
    if not isinstance(provenance, str) or not provenance.strip():
        raise _fail(source, "provenance", "expected a sentence saying where the values come from")
    assumed = _get(source, top, "assumed", "")
    if not isinstance(assumed, list) or any(not isinstance(a, str) or a not in VALUES for a in assumed):
        raise _fail(source, "assumed", f"expected a list of values (of {', '.join(VALUES)}), got {assumed!r}")
    rows = _get(source, top, "motors", "")
    if not isinstance(rows, list):
        raise _fail(source, "motors", f"expected a list of {ARM_JOINTS} motors, got {type(rows).__name__}")
    motors: dict[int, MotorThermal] = {}
    for i, row in enumerate(rows):
        motor = _motor_row(source, row, f"motors[{i}]")
        if motor.motor in motors:
            raise _fail(source, f"motors[{i}].motor", f"motor {motor.motor} given twice")
        motors[motor.motor] = motor
    missing = [k for k in range(1, ARM_JOINTS + 1) if k not in motors]
    if missing:
        which = f"motor {missing[0]}" if len(missing) == 1 else f"motors {', '.join(map(str, missing))}"
        raise _fail(source, "motors", f"{which} missing (Table 4 has motors 1-{ARM_JOINTS})")
    return ThermalConfig(
        source=source,
        provenance=provenance.strip(),
        assumed=tuple(assumed),
        motors=tuple(motors[k] for k in range(1, ARM_JOINTS + 1)),
    )


def load_thermal_config(path: str | os.PathLike | None = None) -> ThermalConfig:
    """Load and validate the motors' thermal parameters (default: ``config/thermal/nao_t14.yaml``)."""
    file = pathlib.Path(path) if path is not None else config_dir() / THERMAL_FILE
    return parse_thermal_config(read_yaml(file), source=str(file))
