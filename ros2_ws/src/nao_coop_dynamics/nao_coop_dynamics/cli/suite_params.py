"""The controller's parameters that ``nao-coop bag recompute`` needs, from a ROS 2 parameters
file (``config/suite.yaml`` by default), checked as the nodes declare them: type, length,
finite, range. A file that is not a parameters file, or a bad value, is a :class:`UsageError`
naming the file and the parameter.
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from nao_coop_kinematics.cli.support import UsageError, one_line


@dataclass(frozen=True)
class Spec:
    """One parameter as the node declares it: its default (which fixes its type) and range."""

    default: Any
    low: float | None = None
    high: float | None = None
    length: int | None = None


# as declared by the controller (nodes/controller.py) and the shared grasp (ros/parameters.py)
CONTROLLER_PARAMETERS: dict[str, Spec] = {
    "grasp_nao": Spec([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0], -3.2, 3.2, length=10),
    "object_mass": Spec(0.2, 0.0, 5.0),
    "object_sides": Spec([0.1, 0.05, 0.05], 0.0, 1.0, length=3),
    "initial_scheme": Spec("11100-00100"),
    "kp": Spec(400.0, 0.0, 1e5),
    "kd": Spec(40.0, 0.0, 1e4),
    "reference_tolerance": Spec(0.006, 0.0, 1.0),
    "model_armature": Spec(True),
}
# the sections a parameters file may give the controller's values in, the shared one first
SECTIONS = ("/**", "/**/controller", "/controller", "controller")


def _number(value: Any, name: str, spec: Spec, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UsageError(f"{source}: {name}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise UsageError(f"{source}: {name}: {value!r} is not finite")
    if spec.low is not None and spec.high is not None and not spec.low <= value <= spec.high:
        raise UsageError(f"{source}: {name}: {value:g} is outside [{spec.low:g}, {spec.high:g}]")
    return float(value)


def check_parameter(name: str, value: Any, source: str) -> Any:
    """One controller parameter, checked against :data:`CONTROLLER_PARAMETERS`.

    Args:
        name: the parameter's name.
        value: its value as YAML gave it.
        source: the file, for the message.

    Returns:
        The value: a float, a list of floats or a string.
    """
    spec = CONTROLLER_PARAMETERS[name]
    if isinstance(spec.default, bool):
        if not isinstance(value, bool):
            raise UsageError(f"{source}: {name}: expected true or false, got {value!r}")
        return value
    if isinstance(spec.default, str):
        if not isinstance(value, str):
            raise UsageError(f'{source}: {name}: expected a string (quote it: "{value}"), got {value!r}')
        return value
    if isinstance(spec.default, list):
        if not isinstance(value, list):
            raise UsageError(f"{source}: {name}: expected a list of {spec.length} numbers, got {value!r}")
        if len(value) != spec.length:
            raise UsageError(f"{source}: {name}: expected {spec.length} values, got {len(value)}")
        return [_number(v, name, spec, source) for v in value]
    return _number(value, name, spec, source)


def parse_suite_parameters(data: Any, source: str) -> dict[str, Any]:
    """The controller's parameters from a parsed parameters file, defaults filled in.

    Args:
        data: the file's YAML.
        source: the file, for the messages.

    Returns:
        Every name of :data:`CONTROLLER_PARAMETERS` with its checked value; a later section
        (the controller's own) overrides the shared ``/**`` one, as ROS applies them.
    """
    if not isinstance(data, Mapping):
        raise UsageError(f"{source}: not a ROS 2 parameters file (expected a mapping of node names)")
    found = [key for key in SECTIONS if key in data]
    if not found:
        raise UsageError(f"{source}: not a ROS 2 parameters file for the suite (no section {', '.join(SECTIONS)})")
    values: dict[str, Any] = {name: spec.default for name, spec in CONTROLLER_PARAMETERS.items()}
    for key in found:
        section = data[key]
        parameters = section.get("ros__parameters") if isinstance(section, Mapping) else None
        if not isinstance(parameters, Mapping):
            raise UsageError(f"{source}: {key}: expected a mapping with ros__parameters")
        for name, value in parameters.items():
            if name in CONTROLLER_PARAMETERS:
                values[name] = check_parameter(name, value, source)
    return values


def read_suite_parameters(path: str | pathlib.Path) -> dict[str, Any]:
    """:func:`parse_suite_parameters` of a file (YAML)."""
    import yaml

    file = pathlib.Path(path)
    try:
        text = file.read_text()
    except OSError as error:
        raise UsageError(f"cannot read {file}: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise UsageError(f"{file}: not a text file (a ROS 2 parameters YAML)") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise UsageError(f"{file}: not valid YAML: {one_line(error)}") from None
    return parse_suite_parameters(data, str(file))
