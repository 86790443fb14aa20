"""Reading ``config/mujoco.yaml`` (the one file I/O of the MuJoCo plant)."""

from __future__ import annotations

import os
import pathlib

from nao_coop_dynamics.sim.mujoco.mujoco_config import MujocoSettings, parse_mujoco_settings
from nao_coop_kinematics.model.config_io import config_dir, read_yaml

MUJOCO_FILE = "mujoco.yaml"


def load_mujoco_settings(path: str | os.PathLike | None = None) -> MujocoSettings:
    """Load and validate the MuJoCo settings (default: ``config/mujoco.yaml``)."""
    file = pathlib.Path(path) if path is not None else config_dir() / MUJOCO_FILE
    return parse_mujoco_settings(read_yaml(file), source=str(file))
