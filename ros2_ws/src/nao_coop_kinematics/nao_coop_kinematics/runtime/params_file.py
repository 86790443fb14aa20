"""A ROS 2 params file (``config/suite.yaml``) checked against the nodes' schemas. Pure but
for reading the file.

A params file maps sections to ``ros__parameters``: ``/**`` for every node, then a node's own
(``/**/name``, ``/name`` or ``name``) over it, as ROS applies them. :func:`node_parameters` is
what one node gets from a file (its defaults, then the file's values, each checked as the node
checks it); :func:`check_params_file` checks a whole file against every node's schema (every
section a node, every key declared, every value valid). A problem is a :class:`ConfigError`
of one line naming the file, the section (the node) and the parameter.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Mapping
from typing import Any

import numpy as np
import yaml

from nao_coop_kinematics.model.config_io import config_dir, load_robot_config
from nao_coop_kinematics.model.robot_config import ConfigError, RobotConfig
from nao_coop_kinematics.model.suite_io import SUITE_FILE, SuiteObject
from nao_coop_kinematics.runtime.parameter_schema import SHARED_SCHEMA, ResolvedSchema, load_schema, robot_quantities

SHARED_SECTION = "/**"


def read_params_file(path: str | os.PathLike) -> Any:
    """The parsed YAML of a params file; unreadable, binary or malformed: a :class:`ConfigError`."""
    file = pathlib.Path(path)
    try:
        text = file.read_text()
    except OSError as error:
        raise ConfigError(f"{file}: cannot read: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{file}: not a text file (a ROS 2 parameters YAML)") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ConfigError(f"{file}: not valid YAML: {' '.join(str(error).split())}") from None


def section_node(section: str) -> str | None:
    """The node a section is for: ``/**/controller``, ``/controller``, ``controller`` ->
    ``controller``; ``/**`` -> None (every node)."""
    return None if section == SHARED_SECTION else section.removeprefix("/**/").removeprefix("/")


def sections(data: Any, source: str, wanted: list[str] | None = None) -> dict[str, Mapping[str, Any]]:
    """The ``ros__parameters`` of each section of a params file.

    Args:
        data: the file's YAML.
        source: the file's name, for the messages.
        wanted: only these sections (those present), in this order; None: every one.

    Returns:
        Section -> its parameters; a file that is not a params file is a :class:`ConfigError`.
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: not a ROS 2 parameters file (expected a mapping of node names)")
    out = {}
    for section in [key for key in wanted if key in data] if wanted is not None else list(data):
        entry = data[section]
        values = entry.get("ros__parameters") if isinstance(entry, Mapping) else None
        if not isinstance(values, Mapping):
            raise ConfigError(f"{source}: {section}: expected a mapping with ros__parameters")
        out[str(section)] = values
    return out


def node_parameters(data: Any, source: str, schema: ResolvedSchema, shared_only: bool = False) -> Any:
    """The values a node takes from a params file: its defaults, then ``/**``, then its own
    section (``/**/name``, ``/name``, ``name``), each value checked against its schema.

    Args:
        data: the file's YAML.
        source: the file's name, for the messages.
        schema: the node's schema, resolved for the robot.
        shared_only: take ``/**`` alone (and a file without it gives the defaults).

    Returns:
        The node's frozen values (``schema.values_type``); a file with none of the node's
        sections is not a params file for it (a :class:`ConfigError`).
    """
    node = schema.node
    wanted = [SHARED_SECTION] if shared_only else [SHARED_SECTION, f"/**/{node}", f"/{node}", node]
    if not shared_only and isinstance(data, Mapping) and not any(key in data for key in wanted):
        raise ConfigError(
            f"{source}: not a ROS 2 parameters file for {node} (no section {', '.join(wanted[:-1])} or {node})"
        )
    values: dict[str, Any] = {}
    for key, given in sections(data, source, wanted).items():
        for name, value in given.items():
            if name in schema.names:
                values[name] = _checked(schema, name, value, source, key)
    return schema.values(values)


def _checked(schema: ResolvedSchema, name: str, value: Any, source: str, section: str) -> Any:
    problem = schema[name].check_typed(value)
    if problem:
        raise ConfigError(f"{source}: {section}: {problem}")
    return value


def check_params_file(data: Any, source: str, schemas: Mapping[str, ResolvedSchema]) -> dict[str, Any]:
    """A whole params file against the suite's schemas.

    Args:
        data: the file's YAML.
        source: the file's name, for the messages.
        schemas: node name -> its resolved schema.

    Returns:
        Node name -> the values it takes from the file (a node the file has no section for:
        its defaults). A section for no node, a key no node of its section declares, or a bad
        value is a :class:`ConfigError`.
    """
    for section, values in sections(data, source).items():
        node = section_node(section)
        if node is not None and node not in schemas:
            raise ConfigError(f"{source}: {section}: no node of the suite is named {node} ({', '.join(schemas)})")
        takers = [schemas[node]] if node is not None else list(schemas.values())
        for name, value in values.items():
            declaring = [schema for schema in takers if name in schema.names]
            if not declaring:
                raise ConfigError(f"{source}: {section}: {name}: no {node or 'node'} parameter of that name")
            for schema in declaring:
                _checked(schema, name, value, source, section)
    present = set(data) if isinstance(data, Mapping) else set()

    def mentioned(node: str) -> bool:
        return bool(present & {SHARED_SECTION, f"/**/{node}", f"/{node}", node})

    return {
        node: node_parameters(data, source, schema, shared_only=not mentioned(node)) for node, schema in schemas.items()
    }


def shared_schema(config: RobotConfig | None = None) -> ResolvedSchema:
    """The shared parameters' schema (``nodes/shared.yaml``) for a robot (default: NAO's config)."""
    return load_schema(SHARED_SCHEMA).resolve(robot_quantities(config or load_robot_config()))


def parse_suite_object(data: Any, source: str, config: RobotConfig | None = None) -> SuiteObject:
    """The grasp and object of a params file's ``/**`` section; missing parameters take their
    schema defaults, a wrong one is a :class:`ConfigError` naming it."""
    values = node_parameters(data, source, shared_schema(config), shared_only=True)
    return SuiteObject(
        grasp_nao=np.array(values.grasp_nao, dtype=float),
        mass=float(values.object_mass),
        sides=np.array(values.object_sides, dtype=float),
        initial_scheme=values.initial_scheme,
    )


def load_suite_object(path: str | os.PathLike | None = None, config: RobotConfig | None = None) -> SuiteObject:
    """The grasp and object of a params file (default: ``config/suite.yaml``)."""
    file = pathlib.Path(path) if path is not None else config_dir() / SUITE_FILE
    return parse_suite_object(read_params_file(file), str(file), config)
