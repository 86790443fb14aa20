"""Reading the config files: ``nao_t14.yaml`` and ``table2_schemes.csv``.

The only module of the core that touches files. Where the config lives:
``$NAO_COOP_CONFIG`` if set, else the ``config/`` installed with the package
(``share/nao_coop_kinematics/config``), else the repository's ``config/``.
"""

from __future__ import annotations

import csv
import os
import pathlib

import yaml

from nao_coop_kinematics.model.robot_config import ConfigError, RobotConfig, parse_robot_config

ROBOT_FILE = "nao_t14.yaml"
TABLE2_FILE = "table2_schemes.csv"


def config_dir() -> pathlib.Path:
    """The directory holding the project's config files."""
    env = os.environ.get("NAO_COOP_CONFIG")
    if env:
        return pathlib.Path(env)
    here = pathlib.Path(__file__).resolve()
    for parent in here.parents:
        # installed: <prefix>/lib/pythonX.Y/site-packages/nao_coop_kinematics/model/config_io.py
        installed = parent / "share" / "nao_coop_kinematics" / "config"
        if (installed / ROBOT_FILE).is_file():
            return installed
        # source tree: <repo>/ros2_ws/src/nao_coop_kinematics/nao_coop_kinematics/config_io.py
        if (parent / "config" / ROBOT_FILE).is_file():
            return parent / "config"
    raise ConfigError(f"cannot find {ROBOT_FILE}: set NAO_COOP_CONFIG to the config directory")


def read_yaml(path: pathlib.Path) -> object:
    try:
        text = path.read_text()
    except OSError as error:
        raise ConfigError(f"{path}: cannot read: {error.strerror or error}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {error}") from None


def load_robot_config(path: str | os.PathLike | None = None, inertia_source: str | None = None) -> RobotConfig:
    """Load and validate the robot description (default: ``config/nao_t14.yaml``)."""
    file = pathlib.Path(path) if path is not None else config_dir() / ROBOT_FILE
    return parse_robot_config(read_yaml(file), source=str(file), inertia_source=inertia_source)


def load_table2(path: str | os.PathLike | None = None) -> list[tuple[int, str, bool]]:
    """Table 2 of the paper: (number, mask, self_symmetric) in the paper's order."""
    file = pathlib.Path(path) if path is not None else config_dir() / TABLE2_FILE
    try:
        with open(file, newline="") as stream:
            rows = list(csv.DictReader(stream))
    except OSError as error:
        raise ConfigError(f"{file}: cannot read: {error.strerror or error}") from None
    table = []
    for line, row in enumerate(rows, start=2):
        try:
            number = int(row["paper_number"])
            mask = row["mask"].strip()
            symmetric = {"yes": True, "no": False}[row["self_symmetric"].strip()]
        except (KeyError, ValueError, AttributeError, TypeError) as error:
            raise ConfigError(f"{file}: line {line}: expected paper_number,mask,self_symmetric ({error!r})") from None
        table.append((number, mask, symmetric))
    return table
