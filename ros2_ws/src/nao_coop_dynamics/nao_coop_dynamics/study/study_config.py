"""The study's distributions and defaults (``config/study.yaml``), validated.

:func:`parse_study_config` is pure; :func:`load_study_config` reads the file through
``nao_coop_kinematics.model.config_io``.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_kinematics.model.config_io import config_dir, read_yaml
from nao_coop_kinematics.model.robot_config import ConfigError

STUDY_FILE = "study.yaml"


@dataclass(frozen=True)
class StudyConfig:
    source: str
    mass_range: tuple[float, float]
    side_range: tuple[float, float]
    t_final: float
    samples: int
    end_spread: float
    branch_jump: float
    near_singular_sigma: float
    bands: tuple[float, ...]
    friction: PassiveFriction

    def with_overrides(self, **overrides: Any) -> StudyConfig:
        return replace(self, **{k: v for k, v in overrides.items() if v is not None})


def _fail(source: str, key: str, problem: str) -> ConfigError:
    return ConfigError(f"{source}: {key}: {problem}")


def _get(data: Any, key: str, where: str, source: str) -> Any:
    if not isinstance(data, Mapping):
        raise _fail(source, where or "<top>", "expected a mapping")
    if key not in data:
        raise _fail(source, f"{where}.{key}" if where else key, "missing key")
    return data[key]


def _positive(value: Any, key: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise _fail(source, key, f"expected a positive number, got {value!r}")
    return float(value)


def _non_negative(value: Any, key: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
        raise _fail(source, key, f"expected a number >= 0, got {value!r}")
    return float(value)


def _range(value: Any, key: str, source: str) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise _fail(source, key, f"expected [low, high], got {value!r}")
    low, high = (_positive(v, key, source) for v in value)
    if not low <= high:
        raise _fail(source, key, f"low {low} exceeds high {high}")
    return low, high


def parse_study_config(data: Any, source: str) -> StudyConfig:
    if _get(data, "schema_version", "", source) != 1:
        raise _fail(source, "schema_version", "unsupported (this code reads 1)")
    obj = _get(data, "object", "", source)
    trajectory = _get(data, "trajectory", "", source)
    samples = _get(trajectory, "samples", "trajectory", source)
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 3:
        raise _fail(source, "trajectory.samples", f"expected an integer >= 3, got {samples!r}")
    bands = _get(data, "bands", "", source)
    if (
        not isinstance(bands, list)
        or not bands
        or any(isinstance(b, bool) or not isinstance(b, (int, float)) for b in bands)
        or sorted(bands) != bands
        or len(set(bands)) != len(bands)
    ):
        raise _fail(source, "bands", f"expected increasing numbers, got {bands!r}")
    friction = _get(data, "passive_friction", "", source)
    return StudyConfig(
        source=source,
        mass_range=_range(_get(obj, "mass", "object", source), "object.mass", source),
        side_range=_range(_get(obj, "box_sides", "object", source), "object.box_sides", source),
        t_final=_positive(_get(trajectory, "t_final", "trajectory", source), "trajectory.t_final", source),
        samples=samples,
        end_spread=_positive(_get(trajectory, "end_spread", "trajectory", source), "trajectory.end_spread", source),
        branch_jump=_positive(_get(trajectory, "branch_jump", "trajectory", source), "trajectory.branch_jump", source),
        near_singular_sigma=_positive(_get(data, "near_singular_sigma", "", source), "near_singular_sigma", source),
        bands=tuple(float(b) for b in bands),
        friction=PassiveFriction(
            viscous=_non_negative(
                _get(friction, "viscous", "passive_friction", source), "passive_friction.viscous", source
            ),
            coulomb=_non_negative(
                _get(friction, "coulomb", "passive_friction", source), "passive_friction.coulomb", source
            ),
        ),
    )


def load_study_config(path: str | os.PathLike | None = None) -> StudyConfig:
    file = pathlib.Path(path) if path is not None else config_dir() / STUDY_FILE
    return parse_study_config(read_yaml(file), str(file))
