"""A robot described for the method: ``config/robots/<name>.yaml`` (docs/robots.md), checked whole.

A description names where the two arms come from and what the URDF cannot say:

- ``source``: either one URDF holding both arms (``urdf``, ``base``, ``tips: [first, second]``)
  or one arm's URDF used twice (``arm_urdf``, ``tip``, ``bases``: each copy's pose
  ``[x, y, z, roll, pitch, yaw]`` in a common frame; the copies' names are prefixed ``left_``
  for the first base and ``right_`` for the second). A path is relative to the description's
  file, or ``example-robot-data:<path>`` inside that wheel's ``robots/`` directory, or
  ``generated:nao_t14`` (the paper's model as URDF); a ``.xacro`` file is expanded with the
  ``xacro`` package.
- ``held``: joints off the two chains held at a value [rad or m]; any other joint off the
  chains is held at 0.
- ``grasp``: the object's frame in the first tip's frame; the second tip's grasp, ``initial``
  (where it is at the initial configuration) or its pose in the object's frame.
- ``object``: mass [kg], centre of mass [m] in the object's frame, inertia about the centre of
  mass [kg m^2] (``[ixx, ixy, ixz, iyy, iyz, izz]``).
- ``motors``: per joint (or ``default``) the peak and nominal torques [N m], and where known
  the stall torque, no-load speed and gear ratio of the Joule-weighted eta.
- ``joints``: per joint, what the URDF lacks or gets wrong: limits, effort, velocity, damping,
  friction, armature.
- ``initial`` (joint -> angle [rad]), ``length_scale`` [m] (the rank tests' characteristic
  length) and ``study`` (the study's draws for this robot).

Pure: :func:`parse_description` checks a mapping; :func:`load_description` reads the file.
Every mistake is one :class:`ConfigError` naming the file and the key.
"""

from __future__ import annotations

import math
import os
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from nao_coop_kinematics.model.config_reader import ConfigError, ConfigReader

ROBOTS_DIR = "robots"  # under the config directory
EXAMPLE_ROBOT_DATA = "example-robot-data:"
GENERATED_NAO = "generated:nao_t14"  # `nao-coop urdf` of config/nao_t14.yaml, the arms only
FIRST_PREFIX, SECOND_PREFIX = "left_", "right_"  # the two copies' names (issue: first base is left_)
JOINT_KEYS = ("lower", "upper", "effort", "velocity", "damping", "friction", "armature")
MOTOR_KEYS = ("peak_torque", "nominal_torque", "stall_torque", "no_load_speed", "gear_ratio")


@dataclass(frozen=True)
class TreeSource:
    """One URDF holding both arms."""

    urdf: pathlib.Path
    base: str
    tips: tuple[str, str]  # (first, second)


@dataclass(frozen=True)
class CopiesSource:
    """One arm's URDF used twice, each copy at its base pose [x y z roll pitch yaw] (m, rad)."""

    arm_urdf: pathlib.Path
    tip: str
    bases: tuple[np.ndarray, np.ndarray]


@dataclass(frozen=True)
class ObjectSpec:
    """The held object, in its own frame: mass [kg], centre of mass [m], inertia about it [kg m^2]."""

    mass: float
    com: np.ndarray  # (3,)
    inertia: np.ndarray  # (3, 3)


@dataclass(frozen=True)
class GraspSpec:
    """The object's pose in the first tip's frame; the second tip's in the object's (None: as at
    the initial configuration). Poses are [x y z roll pitch yaw] (m, rad)."""

    object_in_first: np.ndarray
    second_in_object: np.ndarray | None


@dataclass(frozen=True)
class MotorSpec:
    """A joint's motor [N m, rad/s]: peak and nominal torques; stall torque, no-load speed and gear
    ratio where known (the Joule weight w = no_load_speed / (stall_torque gear_ratio^2))."""

    peak_torque: float
    nominal_torque: float
    stall_torque: float | None = None
    no_load_speed: float | None = None
    gear_ratio: float | None = None

    @property
    def joule_weight(self) -> float | None:
        if self.stall_torque is None or self.no_load_speed is None or self.gear_ratio is None:
            return None
        return self.no_load_speed / (self.stall_torque * self.gear_ratio**2)


@dataclass(frozen=True)
class StudyDraws:
    """The study's random draws for this robot: object mass [kg] and size [m] ranges, the time
    of a trajectory [s], the spread of its end [rad], eta's band edges [N^2 m^2 s]."""

    object_mass: tuple[float, float]
    object_size: tuple[float, float]
    t_final: float
    end_spread: float
    eta_bands: tuple[float, ...]


@dataclass(frozen=True)
class RobotDescription:
    """A checked description (module docstring). Joint names are the reduced URDF's."""

    name: str
    path: pathlib.Path | None
    source: TreeSource | CopiesSource
    held: Mapping[str, float]
    grasp: GraspSpec
    object: ObjectSpec
    motors: Mapping[str, MotorSpec]  # joint -> motor; "default" for the others
    joints: Mapping[str, Mapping[str, float]]  # joint -> overrides (JOINT_KEYS)
    initial: Mapping[str, float]
    length_scale: float
    study: StudyDraws | None
    licence: str = ""
    placeholders: tuple[str, ...] = field(default=())  # which values are assumed, in words

    def motor(self, joint: str) -> MotorSpec | None:
        """The joint's motor: its own entry, else the ``default``, else None."""
        return self.motors.get(joint) or self.motors.get("default")


def example_robot_data_dir() -> pathlib.Path:
    """The ``robots/`` directory of the example-robot-data wheel (it has no Python module:
    found through its distribution's files)."""
    import importlib.metadata

    try:
        distribution = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        raise ConfigError("example-robot-data is not installed (pip install example-robot-data==6.0.0)") from None
    return pathlib.Path(distribution.locate_file("cmeel.prefix/share/example-robot-data/robots"))


def resolve_path(text: str, relative_to: pathlib.Path | None) -> pathlib.Path:
    """A description's file name: ``example-robot-data:<path>``, absolute, or relative to the
    description's directory (the working directory without one); ``generated:nao_t14`` is kept
    as it is (the URDF of the paper's model, made when read: urdf_reduction.read_urdf_text)."""
    if text == GENERATED_NAO:
        return pathlib.Path(text)
    if text.startswith(EXAMPLE_ROBOT_DATA):
        return example_robot_data_dir() / text[len(EXAMPLE_ROBOT_DATA) :]
    path = pathlib.Path(os.path.expanduser(text))
    if not path.is_absolute() and relative_to is not None:
        path = relative_to / path
    return path


def _pose(reader: ConfigReader, value: Any, where: str) -> np.ndarray:
    return reader.vector(value, 6, where)


def _names(reader: ConfigReader, value: Any, count: int, where: str) -> tuple[str, ...]:
    if not isinstance(value, list) or len(value) != count or not all(isinstance(v, str) and v for v in value):
        raise reader.fail(where, f"expected a list of {count} link names, got {value!r}")
    return tuple(value)


def _text(reader: ConfigReader, block: Mapping, key: str, where: str) -> str:
    value = reader.get(block, key, where)
    if not isinstance(value, str) or not value:
        raise reader.fail(f"{where}.{key}" if where else key, f"expected a name, got {value!r}")
    return value


def _source(reader: ConfigReader, block: Any, directory: pathlib.Path | None) -> TreeSource | CopiesSource:
    if not isinstance(block, Mapping):
        raise reader.fail("source", "expected a mapping with urdf, base, tips or arm_urdf, tip, bases")
    kinds = [k for k in ("urdf", "arm_urdf") if k in block]
    if len(kinds) != 1:
        raise reader.fail("source", "give exactly one of urdf (both arms) or arm_urdf (one arm used twice)")
    expected = {"urdf": {"urdf", "base", "tips"}, "arm_urdf": {"arm_urdf", "tip", "bases"}}[kinds[0]]
    if unknown := sorted(set(block) - expected):
        raise reader.fail(f"source.{unknown[0]}", f"unknown key (with {kinds[0]}: {', '.join(sorted(expected))})")
    path = resolve_path(_text(reader, block, kinds[0], "source"), directory)
    if kinds[0] == "urdf":
        tips = _names(reader, reader.get(block, "tips", "source"), 2, "source.tips")
        if tips[0] == tips[1]:
            raise reader.fail("source.tips", f"the two tips are one link, {tips[0]!r}")
        return TreeSource(path, _text(reader, block, "base", "source"), (tips[0], tips[1]))
    bases = reader.get(block, "bases", "source")
    if not isinstance(bases, list) or len(bases) != 2:
        raise reader.fail("source.bases", f"expected two poses [x, y, z, roll, pitch, yaw], got {bases!r}")
    poses = (_pose(reader, bases[0], "source.bases[0]"), _pose(reader, bases[1], "source.bases[1]"))
    return CopiesSource(path, _text(reader, block, "tip", "source"), poses)


def _values(reader: ConfigReader, block: Any, where: str) -> dict[str, float]:
    if block is None:
        return {}
    if not isinstance(block, Mapping):
        raise reader.fail(where, "expected a mapping of joint name to value")
    return {str(k): reader.number(v, f"{where}.{k}") for k, v in block.items()}


def _object(reader: ConfigReader, block: Any) -> ObjectSpec:
    mass = reader.number(reader.get(block, "mass", "object"), "object.mass")
    if not mass > 0.0:
        raise reader.fail("object.mass", f"must be positive, got {mass}")
    com = reader.vector(reader.get(block, "com", "object"), 3, "object.com")
    xx, xy, xz, yy, yz, zz = reader.vector(reader.get(block, "inertia", "object"), 6, "object.inertia")
    inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    if np.linalg.eigvalsh(inertia).min() <= 0.0:
        raise reader.fail("object.inertia", "not positive definite")
    return ObjectSpec(mass, com, inertia)


def _grasp(reader: ConfigReader, block: Any) -> GraspSpec:
    pose = _pose(reader, reader.get(block, "object", "grasp"), "grasp.object")
    second = block.get("second", "initial")
    if second == "initial":
        return GraspSpec(pose, None)
    return GraspSpec(pose, _pose(reader, second, "grasp.second"))


def _motors(reader: ConfigReader, block: Any) -> dict[str, MotorSpec]:
    if block is None:
        return {}
    if not isinstance(block, Mapping):
        raise reader.fail("motors", "expected a mapping of joint name (or default) to its motor")
    motors = {}
    for joint, entry in block.items():
        where = f"motors.{joint}"
        if not isinstance(entry, Mapping):
            raise reader.fail(where, "expected a mapping with peak_torque and nominal_torque")
        if unknown := sorted(set(entry) - set(MOTOR_KEYS)):
            raise reader.fail(f"{where}.{unknown[0]}", f"unknown key (known: {', '.join(MOTOR_KEYS)})")
        values = {k: reader.number(v, f"{where}.{k}") for k, v in entry.items()}
        for key, value in values.items():
            if not value > 0.0:
                raise reader.fail(f"{where}.{key}", f"must be positive, got {value}")
        for key in ("peak_torque", "nominal_torque"):
            if key not in values:
                raise reader.fail(f"{where}.{key}", "missing key")
        if values["nominal_torque"] > values["peak_torque"]:
            raise reader.fail(f"{where}.nominal_torque", "above the peak torque")
        motors[str(joint)] = MotorSpec(**values)
    return motors


def _joints(reader: ConfigReader, block: Any) -> dict[str, dict[str, float]]:
    if block is None:
        return {}
    if not isinstance(block, Mapping):
        raise reader.fail("joints", "expected a mapping of joint name to its overrides")
    out = {}
    for joint, entry in block.items():
        where = f"joints.{joint}"
        if not isinstance(entry, Mapping):
            raise reader.fail(where, f"expected a mapping of {', '.join(JOINT_KEYS)}")
        if unknown := sorted(set(entry) - set(JOINT_KEYS)):
            raise reader.fail(f"{where}.{unknown[0]}", f"unknown key (known: {', '.join(JOINT_KEYS)})")
        values = {k: reader.number(v, f"{where}.{k}") for k, v in entry.items()}
        if "lower" in values and "upper" in values and not values["lower"] < values["upper"]:
            raise reader.fail(f"{where}.upper", f"not above lower ({values['lower']} .. {values['upper']})")
        for key in ("effort", "velocity"):
            if key in values and not values[key] > 0.0:
                raise reader.fail(f"{where}.{key}", f"must be positive, got {values[key]}")
        for key in ("damping", "friction", "armature"):
            if key in values and values[key] < 0.0:
                raise reader.fail(f"{where}.{key}", f"must not be negative, got {values[key]}")
        out[str(joint)] = values
    return out


def _range(reader: ConfigReader, block: Mapping, key: str) -> tuple[float, float]:
    low, high = reader.vector(reader.get(block, key, "study"), 2, f"study.{key}")
    if not 0.0 < low <= high:
        raise reader.fail(f"study.{key}", f"expected 0 < low <= high, got [{low}, {high}]")
    return float(low), float(high)


def _study(reader: ConfigReader, block: Any) -> StudyDraws | None:
    if block is None:
        return None
    if not isinstance(block, Mapping):
        raise reader.fail("study", "expected a mapping")
    t_final = reader.number(reader.get(block, "t_final", "study"), "study.t_final")
    spread = reader.number(reader.get(block, "end_spread", "study"), "study.end_spread")
    bands = reader.get(block, "eta_bands", "study")
    if not isinstance(bands, list) or len(bands) < 1:
        raise reader.fail("study.eta_bands", f"expected a list of increasing band edges, got {bands!r}")
    edges = tuple(reader.number(v, f"study.eta_bands[{i}]") for i, v in enumerate(bands))
    if any(b <= a for a, b in zip(edges, edges[1:])) or edges[0] <= 0.0:
        raise reader.fail("study.eta_bands", f"not positive and increasing: {list(edges)}")
    if not t_final > 0.0 or not spread > 0.0:
        raise reader.fail("study", f"t_final and end_spread must be positive, got {t_final}, {spread}")
    return StudyDraws(
        _range(reader, block, "object_mass"), _range(reader, block, "object_size"), t_final, spread, edges
    )


KNOWN_KEYS = (
    "name",
    "description",
    "licence",
    "placeholders",
    "source",
    "held",
    "grasp",
    "object",
    "motors",
    "joints",
    "initial",
    "length_scale",
    "study",
)


def parse_description(data: Any, source: str, directory: pathlib.Path | None = None) -> RobotDescription:
    """A description's mapping, checked.

    Args:
        data: the YAML's mapping.
        source: where it came from, for the messages (its file name).
        directory: what relative file names are relative to (the file's directory).

    Returns:
        The description; the URDF is not read here (model/urdf_reduction.py reads it).

    Raises:
        ConfigError: one line naming ``source``, the key and what is wrong.
    """
    reader = ConfigReader(source)
    if not isinstance(data, Mapping):
        raise reader.fail("<top>", f"expected a mapping, got {type(data).__name__}")
    if unknown := sorted(set(data) - set(KNOWN_KEYS)):
        raise reader.fail(unknown[0], f"unknown key (known: {', '.join(KNOWN_KEYS)})")
    name = _text(reader, data, "name", "")
    length_scale = reader.number(data.get("length_scale", 0.1), "length_scale")
    if not length_scale > 0.0:
        raise reader.fail("length_scale", f"must be positive, got {length_scale}")
    placeholders = data.get("placeholders", [])
    if not isinstance(placeholders, list) or not all(isinstance(p, str) for p in placeholders):
        raise reader.fail("placeholders", "expected a list of sentences")
    return RobotDescription(
        name=name,
        path=pathlib.Path(source) if directory is not None else None,
        source=_source(reader, reader.get(data, "source", ""), directory),
        held=_values(reader, data.get("held"), "held"),
        grasp=_grasp(reader, reader.get(data, "grasp", "")),
        object=_object(reader, reader.get(data, "object", "")),
        motors=_motors(reader, data.get("motors")),
        joints=_joints(reader, data.get("joints")),
        initial=_values(reader, data.get("initial"), "initial"),
        length_scale=float(length_scale),
        study=_study(reader, data.get("study")),
        licence=str(data.get("licence", "")),
        placeholders=tuple(placeholders),
    )


def description_file(name_or_path: str, config_directory: pathlib.Path) -> pathlib.Path:
    """``NAME`` (a shipped description, ``config/robots/NAME.yaml``) or a file's path."""
    if name_or_path.endswith((".yaml", ".yml")) or os.sep in name_or_path:
        return pathlib.Path(name_or_path)
    return config_directory / ROBOTS_DIR / f"{name_or_path}.yaml"


def load_description(name_or_path: str, config_directory: pathlib.Path | None = None) -> RobotDescription:
    """A shipped description by name, or a description file, read and checked.

    Raises:
        ConfigError: the file is missing, not YAML, or wrong (one line).
    """
    from nao_coop_kinematics.model.config_io import config_dir, read_yaml

    directory = config_directory if config_directory is not None else config_dir()
    path = description_file(name_or_path, directory)
    if not path.is_file():
        shipped = sorted(p.stem for p in (directory / ROBOTS_DIR).glob("*.yaml"))
        raise ConfigError(f"{path}: no such robot description (shipped: {', '.join(shipped) or 'none'})")
    return parse_description(read_yaml(path), str(path), path.parent)


def pose_matrix(pose: np.ndarray) -> np.ndarray:
    """[x y z roll pitch yaw] as a 4x4 homogeneous transform (URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    x, y, z, roll, pitch, yaw = (float(v) for v in pose)
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    out = np.eye(4)
    out[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    out[:3, 3] = (x, y, z)
    return out
