"""The loader refuses a bad config with an error naming the key and the file."""

from __future__ import annotations

import pathlib

import pytest
import yaml

from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.robot_config import ConfigError


def write(tmp_path: pathlib.Path, data) -> pathlib.Path:
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def good(robot_yaml_text):
    return yaml.safe_load(robot_yaml_text)


def expect_error(tmp_path, data, *fragments):
    path = write(tmp_path, data)
    with pytest.raises(ConfigError) as caught:
        load_robot_config(path)
    message = str(caught.value)
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message, message


def test_the_shipped_config_loads(config):
    assert len(config.mdh) == 10 and len(config.motors) == 10
    assert config.inertia_source == "nao_urdf"
    assert config.mdh[0].b == pytest.approx(0.100)  # b1, a named value


def test_missing_key(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    del data["mdh"]["joints"][2]["d"]
    expect_error(tmp_path, data, "mdh.joints[2].d", "missing key")


def test_missing_top_level_block(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    del data["motors"]
    expect_error(tmp_path, data, "motors", "missing key")


def test_wrong_shape(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    data["nao_description"]["links"][0]["com"] = [0.0, 0.1]
    expect_error(tmp_path, data, "nao_description.links[0].com", "3 numbers")
    data = good(robot_yaml_text)
    data["mdh"]["joints"].pop()
    expect_error(tmp_path, data, "mdh.joints", "10 entries")


def test_negative_mass(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    data["nao_description"]["links"][3]["mass"] = -0.07
    expect_error(tmp_path, data, "nao_description.links[3].mass", "positive")


def test_non_positive_definite_inertia(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    data["paper_table5"]["columns"][1]["inertia"][1] = 1e6  # XY larger than XX, YY
    expect_error(tmp_path, data, "paper_table5.columns[1].inertia", "positive definite")


def test_unknown_unit(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    data["motors"]["units"]["stall_torque"] = "oz in"
    expect_error(tmp_path, data, "motors.units.stall_torque", "unknown unit")
    data["motors"]["units"]["stall_torque"] = "mm"
    expect_error(tmp_path, data, "motors.units.stall_torque", "length, not torque")


def test_unknown_option(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    data["inertia_source"] = "cad"
    expect_error(tmp_path, data, "inertia_source", "unknown option")


def test_bad_number_and_unknown_named_value(tmp_path, robot_yaml_text):
    data = good(robot_yaml_text)
    data["mdh"]["joints"][0]["b"] = "b2"
    expect_error(tmp_path, data, "mdh.joints[0].b", "named value")


def test_not_a_mapping_and_not_yaml(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("- just\n- a list\n")
    with pytest.raises(ConfigError, match="expected a mapping"):
        load_robot_config(path)
    path.write_text("mdh: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_robot_config(path)
    with pytest.raises(ConfigError, match="cannot read"):
        load_robot_config(tmp_path / "absent.yaml")


def test_table2_copy_has_the_110_schemes():
    table = load_table2()
    assert [number for number, _, _ in table] == list(range(1, 111))
    assert sum(symmetric for _, _, symmetric in table) == 10


def test_table2_bad_file(tmp_path):
    path = tmp_path / "t2.csv"
    path.write_text("paper_number,mask\n1,11110-00000\n")
    with pytest.raises(ConfigError, match="line 2"):
        load_table2(path)
