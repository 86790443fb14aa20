"""Reading a suite params file (``config/suite.yaml``: the shared section ``/**`` and one a node).

The grasp and the object are node parameters, not robot data: the URDF, the scene and the
bag tools read them from the params file a run used (:func:`load_suite_object`), and
``nao-coop bag recompute`` the controller's gains (:func:`read_suite_parameters`). The only
I/O here is reading that file.
"""

from __future__ import annotations

import os
import pathlib
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.config_io import config_dir, read_yaml
from nao_coop_kinematics.model.object_box import ObjectBox, grasped_box
from nao_coop_kinematics.model.robot_config import N_JOINTS, ConfigError, RobotConfig

SUITE_FILE = "suite.yaml"


@dataclass(frozen=True)
class SuiteObject:
    """The grasp and the object of a run: NAO angles [rad], mass [kg], sides [m], scheme at start."""

    grasp_nao: np.ndarray
    mass: float
    sides: np.ndarray
    initial_scheme: str

    def box(self, config: RobotConfig, model: pin.Model) -> ObjectBox:
        """The object as a box on the right hand (:func:`object_box.grasped_box`)."""
        return grasped_box(model, config.from_nao(self.grasp_nao), self.sides, self.mass)


def suite_parameters(data: object, source: str, node: str | None = None) -> dict:
    """The node parameters of a params-file mapping: the shared ``/**`` ones, and, for ``node``,
    its own section (``/**/node`` or ``node``) over them.

    Args:
        data: the parsed YAML of a ROS 2 params file.
        source: the file's name, for the messages.
        node: a node's name, or None for the shared parameters alone.

    Returns:
        The ``ros__parameters`` mapping; a section that is not a mapping is a :class:`ConfigError`.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a ROS 2 params file (a mapping)")
    sections = ["/**"] + ([f"/**/{node}" if f"/**/{node}" in data else node] if node else [])
    params: dict = {}
    for section in sections:
        entry = data.get(section) or {}
        values = entry.get("ros__parameters", {}) if isinstance(entry, dict) else None
        if not isinstance(values, dict):
            raise ConfigError(f"{source}: {section}.ros__parameters: expected a mapping")
        params.update(values)
    return params


def read_suite_parameters(path: str | os.PathLike | None = None, node: str | None = None) -> dict:
    """The parameters a run's nodes read from a params file (:func:`suite_parameters`).

    Args:
        path: the params file; None: ``config/suite.yaml``.
        node: a node's name (its section over the shared one), or None.

    Returns:
        The parameters; an unreadable or malformed file is a :class:`ConfigError` naming it.
    """
    file = pathlib.Path(path) if path is not None else config_dir() / SUITE_FILE
    return suite_parameters(read_yaml(file), str(file), node)


def parse_suite_object(data: object, source: str) -> SuiteObject:
    """The grasp and object of a params-file mapping; missing parameters take the nodes' defaults
    (those of ``ros.parameters.declare_grasp``), a wrong one is a :class:`ConfigError` naming it."""
    return suite_object(suite_parameters(data, source), source)


def suite_object(params: dict, source: str) -> SuiteObject:
    """The grasp and object of the shared parameters (:func:`suite_parameters`).

    Args:
        params: the ``/**`` parameters.
        source: the file's name, for the messages.

    Returns:
        The run's object; a wrong parameter is a :class:`ConfigError` naming it.
    """

    def numbers(key: str, default: list[float], length: int) -> np.ndarray:
        value = params.get(key, default)
        try:
            out = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError(
                f"{source}: /**.ros__parameters.{key}: expected {length} numbers, got {value!r}"
            ) from None
        if out.shape != (length,) or not np.all(np.isfinite(out)):
            raise ConfigError(f"{source}: /**.ros__parameters.{key}: expected {length} finite numbers, got {value!r}")
        return out

    grasp = numbers("grasp_nao", [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0], N_JOINTS)
    sides = numbers("object_sides", [0.1, 0.05, 0.05], 3)
    mass = params.get("object_mass", 0.2)
    if isinstance(mass, bool) or not isinstance(mass, (int, float)) or not np.isfinite(mass):
        raise ConfigError(f"{source}: /**.ros__parameters.object_mass: expected a number, got {mass!r}")
    if mass < 0 or np.any(sides < 0):
        raise ConfigError(f"{source}: /**.ros__parameters: object_mass and object_sides must be non-negative")
    return SuiteObject(
        grasp_nao=grasp, mass=float(mass), sides=sides, initial_scheme=str(params.get("initial_scheme", "4"))
    )


def load_suite_object(path: str | os.PathLike | None = None) -> SuiteObject:
    """The grasp and object of a params file (default: ``config/suite.yaml``)."""
    file = pathlib.Path(path) if path is not None else config_dir() / SUITE_FILE
    return suite_object(read_suite_parameters(file), str(file))
