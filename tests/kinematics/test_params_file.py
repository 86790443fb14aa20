"""runtime/params_file.py: what a node takes from a ROS 2 params file, and a whole file
checked against the suite's schemas: one line naming the file, the section and the parameter."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest
import yaml

from nao_coop_kinematics.model.robot_config import ConfigError
from nao_coop_kinematics.runtime.parameter_schema import Robot, parse_schema
from nao_coop_kinematics.runtime.params_file import (
    check_params_file,
    load_suite_object,
    node_parameters,
    parse_suite_object,
    read_params_file,
    section_node,
    shared_schema,
)

ROBOT = Robot({"n_joints": 10})
CONTROLLER = parse_schema(
    {
        "controller": {
            "kp": {"type": "double", "default_value": 400.0, "validation": {"bounds<>": [0.0, 1.0e5]}},
            "object_mass": {"type": "double", "default_value": 0.2},
        }
    },
    "controller.yaml",
).resolve(ROBOT)
KINEMATICS = parse_schema(
    {
        "kinematics": {
            "lookahead": {"type": "int", "default_value": 10},
            "object_mass": {"type": "double", "default_value": 0.2},
        }
    },
    "kinematics.yaml",
).resolve(ROBOT)
SUITE = {"controller": CONTROLLER, "kinematics": KINEMATICS}


def test_a_node_section_overrides_the_shared_one():
    data = {
        "/**": {"ros__parameters": {"kp": 1.0, "object_mass": 0.3}},
        "/**/controller": {"ros__parameters": {"kp": 7.0}},
        "kinematics": {"ros__parameters": {"lookahead": 9}},
    }
    values = node_parameters(data, "p.yaml", CONTROLLER)
    assert (values.kp, values.object_mass) == (7.0, 0.3)
    assert node_parameters(data, "p.yaml", KINEMATICS).lookahead == 9
    assert node_parameters({"/controller": {"ros__parameters": {}}}, "p.yaml", CONTROLLER).kp == 400.0  # default
    assert [section_node(s) for s in ("/**", "/**/a", "/a", "a")] == [None, "a", "a", "a"]


# event -> outcome: each bad file is one line naming the file, the section and the parameter
@pytest.mark.parametrize(
    "data, fragment",
    [
        (["not", "a", "mapping"], "p.yaml: not a ROS 2 parameters file"),
        ({"schema_version": 1}, "p.yaml: not a ROS 2 parameters file for controller"),
        ({"/**": {"kp": 3.0}}, "p.yaml: /**: expected a mapping with ros__parameters"),
        ({"/**/controller": {"ros__parameters": [1, 2]}}, "/**/controller: expected a mapping with ros__parameters"),
        (
            {"/**/controller": {"ros__parameters": {"kp": -1.0}}},
            "p.yaml: /**/controller: kp: -1 is outside [0, 100000]",
        ),
        ({"/**": {"ros__parameters": {"kp": 400}}}, "p.yaml: /**: kp: expected a double"),
    ],
)
def test_a_bad_file_is_named(data, fragment):
    with pytest.raises(ConfigError) as error:
        node_parameters(data, "p.yaml", CONTROLLER)
    assert fragment in str(error.value) and "\n" not in str(error.value)


# event -> outcome: the whole file against every schema
@pytest.mark.parametrize(
    "data, fragment",
    [
        ({"/**": {"ros__parameters": {"lookahead": 3, "kp": 2.0}}}, None),
        ({"/**": {"ros__parameters": {"kd": 2.0}}}, "p.yaml: /**: kd: no node parameter of that name"),
        ({"/**/kinematics": {"ros__parameters": {"kp": 2.0}}}, "/**/kinematics: kp: no kinematics parameter"),
        ({"/**/planner": {"ros__parameters": {}}}, "/**/planner: no node of the suite is named planner"),
        ({"/**": {"ros__parameters": {"object_mass": "heavy"}}}, "/**: object_mass: expected a number"),
    ],
)
def test_a_whole_file_is_checked(data, fragment):
    if fragment is None:
        values = check_params_file(data, "p.yaml", SUITE)
        assert values["kinematics"].lookahead == 3 and values["controller"].kp == 2.0
        return
    with pytest.raises(ConfigError) as error:
        check_params_file(data, "p.yaml", SUITE)
    assert fragment in str(error.value)


def test_reading_a_file(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        read_params_file(tmp_path / "absent.yaml")
    (tmp_path / "bin.yaml").write_bytes(b"\x89PNG\xff\xfe")
    with pytest.raises(ConfigError, match="not a text file"):
        read_params_file(tmp_path / "bin.yaml")
    (tmp_path / "bad.yaml").write_text("a: [1,\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        read_params_file(tmp_path / "bad.yaml")


def test_the_committed_suite_object(config):
    """config/suite.yaml serves every robot: NAO's grasp and object are the shared schema's defaults."""
    suite = load_suite_object()
    file = pathlib.Path(config.source).parent / "suite.yaml"
    assert "/**" not in yaml.safe_load(file.read_text())
    defaults = shared_schema(config).defaults()
    assert np.allclose(suite.grasp_nao, defaults.grasp_nao) and suite.mass == defaults.object_mass == 0.2
    assert np.allclose(suite.sides, defaults.object_sides) and suite.initial_scheme == "11100-00100"
    assert np.array_equal(load_suite_object(file, config).grasp_nao, suite.grasp_nao)


@pytest.mark.parametrize(
    ("given", "key"),
    [
        ({"grasp_nao": [0.1] * 9}, "grasp_nao: expected 10 values"),
        ({"object_sides": "big"}, "object_sides: expected a list"),
        ({"object_mass": "heavy"}, "object_mass"),
        ({"object_mass": -1.0}, "object_mass: -1 is outside [0, 5]"),
        ({"object_sides": [0.1, float("nan"), 0.1]}, "object_sides: nan is not finite"),
    ],
)
def test_a_bad_suite_object_is_named(given, key):
    with pytest.raises(ConfigError) as error:
        parse_suite_object({"/**": {"ros__parameters": given}}, "x.yaml")
    assert key in str(error.value)
    assert parse_suite_object({"/**/controller": {"ros__parameters": {}}}, "x.yaml").mass == 0.2  # the default
