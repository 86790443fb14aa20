"""Reading config/mujoco.yaml (mujoco_io.py): the shipped file, another path, a named refusal."""

from __future__ import annotations

import pytest

from nao_coop_dynamics.sim.mujoco.mujoco_config import parse_mujoco_settings
from nao_coop_dynamics.sim.mujoco.mujoco_io import MUJOCO_FILE, load_mujoco_settings
from nao_coop_kinematics.model.config_io import config_dir, read_yaml
from nao_coop_kinematics.model.robot_config import ConfigError


def test_the_default_is_the_shipped_file():
    file = config_dir() / MUJOCO_FILE
    assert load_mujoco_settings() == parse_mujoco_settings(read_yaml(file), source=str(file))
    assert load_mujoco_settings(file) == load_mujoco_settings()


def test_a_bad_file_is_refused_naming_it(tmp_path):
    bad = tmp_path / "mujoco.yaml"
    bad.write_text("schema_version: 1\n")
    with pytest.raises(ConfigError, match=str(bad)):
        load_mujoco_settings(bad)
