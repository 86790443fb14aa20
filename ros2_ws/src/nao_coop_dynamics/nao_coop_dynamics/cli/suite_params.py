"""The suite's parameter schemas (one YAML beside each node) and a params file read against them.

``nao-coop bag recompute`` takes the controller's values from the file a run used
(:func:`controller_parameters`), checked as the controller declares them; a test checks
``config/suite.yaml`` against every schema (:func:`check_suite_file`). A file that is not a
params file, or a bad value, is one line naming the file, the section and the parameter.
"""

from __future__ import annotations

import os
import pathlib
from typing import Any

from nao_coop_kinematics.model.config_io import config_dir
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.model.suite_io import SUITE_FILE
from nao_coop_kinematics.runtime.parameter_docs import parameter_table
from nao_coop_kinematics.runtime.parameter_schema import SHARED_SCHEMA, ResolvedSchema, load_schema, robot_quantities
from nao_coop_kinematics.runtime.params_file import check_params_file, node_parameters, read_params_file
from nao_coop_kinematics.schemes import SchemeTable

KINEMATICS_NODES = SHARED_SCHEMA.parent
DYNAMICS_NODES = pathlib.Path(__file__).resolve().parents[1] / "nodes"
# node -> its schema; control_loop composes controller and sim_driver and declares none of its own
SUITE_SCHEMAS = {
    "kinematics": KINEMATICS_NODES / "kinematics.yaml",
    "scene": KINEMATICS_NODES / "scene.yaml",
    "controller": DYNAMICS_NODES / "controller.yaml",
    "scheme_manager": DYNAMICS_NODES / "scheme_manager.yaml",
    "sim_driver": DYNAMICS_NODES / "sim_driver.yaml",
    "recorder": DYNAMICS_NODES / "recorder.yaml",
    "replay": DYNAMICS_NODES / "replay.yaml",
}
# the defaults a node's code gives (its schema has none): any value of the right type checks a file
NODE_DEFAULTS: dict[str, dict[str, Any]] = {"recorder": {"topics": []}}


def suite_schemas(config: RobotConfig, table: SchemeTable | None = None) -> dict[str, ResolvedSchema]:
    """Every node's schema, resolved for a robot (and its Table 2, to check schemes)."""
    robot = robot_quantities(config, table)
    return {node: load_schema(path).resolve(robot, NODE_DEFAULTS.get(node)) for node, path in SUITE_SCHEMAS.items()}


def params_path(path: str | os.PathLike | None) -> pathlib.Path:
    """A params file given on the command line, or ``config/suite.yaml``."""
    return pathlib.Path(path) if path else config_dir() / SUITE_FILE


def controller_parameters(path: str | os.PathLike | None, config: RobotConfig, table: SchemeTable) -> Any:
    """The controller's values from a params file (None: ``config/suite.yaml``), defaults filled in.

    Returns:
        The controller's frozen values; a problem is a ConfigError naming the file, section and parameter.
    """
    file = params_path(path)
    schema = load_schema(SUITE_SCHEMAS["controller"]).resolve(robot_quantities(config, table))
    return node_parameters(read_params_file(file), str(file), schema)


def check_suite_file(path: str | os.PathLike | None, config: RobotConfig, table: SchemeTable) -> dict[str, Any]:
    """A whole params file against every node's schema (every section a node, every key
    declared, every value valid).

    Returns:
        Node -> the values it takes from the file.
    """
    file = params_path(path)
    return check_params_file(read_params_file(file), str(file), suite_schemas(config, table))


def suite_tables(config: RobotConfig) -> dict[str, str]:
    """Each node's parameter table for docs/nodes.md (its values for ``config``'s robot)."""
    shared = set(load_schema(SHARED_SCHEMA).resolve(robot_quantities(config)).names)
    return {node: parameter_table(schema, shared) for node, schema in suite_schemas(config).items()}
