"""Rotor inertia (armature) and joint losses in nao_t14.yaml: derived values, and bad values refused
with one line naming the file and the key."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest
import yaml

from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.robot_config import ConfigError


def expect_error(tmp_path: pathlib.Path, data, *fragments):
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as caught:
        load_robot_config(path)
    message = str(caught.value)
    assert str(path) in message and "\n" not in message
    for fragment in fragments:
        assert fragment in message, message


def test_armature_is_rotor_inertia_times_reduction_squared(config, robot_yaml_text):
    raw = yaml.safe_load(robot_yaml_text)["motors"]["joints"]
    for j in range(10):
        row = raw[j % 5]
        assert config.armature[j] == pytest.approx(row["rotor_inertia"] * row["reduction"] ** 2, rel=1e-12)
    # the reflected rotor inertia dominates the links' own inertia about their axes
    assert config.armature[:4].min() > 1e-3


def test_losses_mirror_the_right_arm(config):
    assert config.damping.shape == (10,) and config.friction_loss.shape == (10,)
    assert np.array_equal(config.damping[:5], config.damping[5:])
    assert np.array_equal(config.friction_loss[:5], config.friction_loss[5:])
    assert np.all(config.friction_loss < config.peak_torque)


def test_unit_conversion_of_the_rotor_inertia(tmp_path, robot_yaml_text, config):
    data = yaml.safe_load(robot_yaml_text)
    data["motors"]["units"]["rotor_inertia"] = "g mm^2"
    for row in data["motors"]["joints"]:
        row["rotor_inertia"] = 100.0  # 100 g mm^2 = 1e-7 kg m^2
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    assert np.allclose(load_robot_config(path).armature, config.armature, rtol=1e-12)


def test_negative_damping_and_friction(tmp_path, robot_yaml_text):
    data = yaml.safe_load(robot_yaml_text)
    data["joint_losses"]["joints"][2]["damping"] = -0.1
    expect_error(tmp_path, data, "joint_losses.joints[2].damping", "zero or positive")
    data = yaml.safe_load(robot_yaml_text)
    data["joint_losses"]["joints"][4]["friction_loss"] = "a lot"
    expect_error(tmp_path, data, "joint_losses.joints[4].friction_loss", "expected a number")


def test_negative_rotor_inertia_and_wrong_units(tmp_path, robot_yaml_text):
    data = yaml.safe_load(robot_yaml_text)
    data["motors"]["joints"][1]["rotor_inertia"] = -1e-7
    expect_error(tmp_path, data, "motors.joints[1].rotor_inertia", "must be positive")
    data = yaml.safe_load(robot_yaml_text)
    data["joint_losses"]["units"]["damping"] = "Nm"
    expect_error(tmp_path, data, "joint_losses.units.damping", "torque, not rotational_damping")
    data = yaml.safe_load(robot_yaml_text)
    del data["motors"]["units"]["rotor_inertia"]
    expect_error(tmp_path, data, "motors.units.rotor_inertia", "missing key")


def test_missing_block_and_rows(tmp_path, robot_yaml_text):
    data = yaml.safe_load(robot_yaml_text)
    del data["joint_losses"]
    expect_error(tmp_path, data, "joint_losses", "missing key")
    data = yaml.safe_load(robot_yaml_text)
    data["joint_losses"]["joints"].pop()
    expect_error(tmp_path, data, "joint_losses.joints", "5 entries")
    data = yaml.safe_load(robot_yaml_text)
    data["joint_losses"]["left_arm_mirrors_right"] = False
    expect_error(tmp_path, data, "joint_losses.left_arm_mirrors_right", "only true")
