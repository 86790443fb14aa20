"""runtime/parameter_schema.py: a schema's entries resolved for a robot, each value checked as
the node checks it, the frozen values, and the generate_parameter_library form."""

from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.runtime.parameter_schema import (
    SHARED_SCHEMA,
    VALIDATORS,
    ParameterSpec,
    Robot,
    SchemaError,
    changed_nao_only,
    described_quantities,
    load_schema,
    parse_schema,
    robot_quantities,
    suite_quantities,
)
from nao_coop_kinematics.schemes import SchemeTable

NAO = Robot({"n_joints": 10, "arm_joints": 5, "dof": 4})
SEVEN = Robot({"n_joints": 14, "arm_joints": 7, "dof": 8})
SHARED = {
    "grasp": {
        "type": "double_array",
        "default_value": {"fill": 0.5, "size": "n_joints"},
        "validation": {"fixed_size<>": ["n_joints"], "element_bounds<>": [-3.2, 3.2]},
    },
    "period": {"type": "double", "default_value": 0.0, "read_only": True, "validation": {"bounds<>": [0.0, 0.0]}},
}


def schema(entries: dict, shared: dict | None = SHARED):
    return parse_schema({"node": entries}, "node.yaml", shared)


def test_the_robot_quantities_of_nao(config):
    robot = robot_quantities(config, SchemeTable(load_table2()))
    assert robot.quantities == {"n_joints": 10, "arm_joints": 5, "dof": 4}
    assert robot.check_scheme("4") is None and "Table 2" in robot.check_scheme("999")
    assert robot_quantities(config).check_scheme is None


def test_a_described_robot_resolves_its_own_sizes_checks_and_defaults():
    import importlib.util

    from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_described_robot

    package = importlib.util.find_spec("nao_coop_dynamics").submodule_search_locations[0]
    driver = pathlib.Path(package) / "nodes" / "sim_driver.yaml"
    baxter = load_described_robot("baxter")
    robot = suite_quantities(baxter)
    assert robot.quantities == {"n_joints": 14, "arm_joints": 7, "dof": 8}
    assert robot.defaults["initial_scheme"] == default_scheme(baxter)
    assert robot.check_scheme(robot.defaults["initial_scheme"]) is None
    assert "Table 2's numbers are NAO's" in robot.check_scheme("4")
    resolved = load_schema(driver).resolve(robot)
    assert resolved["initial_scheme"].default == default_scheme(baxter)  # the robot's, over the schema's
    assert resolved["grasp_nao"].size == 14 and resolved["robot"].default == ""
    values = resolved.values({"object_mass": 0.7})
    assert changed_nao_only(resolved, values) == ["object_mass"]
    assert changed_nao_only(resolved, resolved.defaults()) == []
    only = load_schema(driver).resolve_one("robot")
    assert only.type == "string" and only.read_only
    with pytest.raises(SchemaError, match="has no parameter 'nope'"):
        load_schema(driver).resolve_one("nope")
    assert described_quantities(baxter, "x").defaults["initial_scheme"] == "x"
    offsets = np.array(robot.defaults["demo_offsets"])  # along its first closed motion, 0.15 rad at most
    assert offsets.shape == (8,) and np.abs(offsets).max() <= 0.15 + 1e-12


def test_sizes_bounds_and_defaults_follow_the_robot():
    entries = {
        "max_motors": {"type": "int", "default_value": "dof", "validation": {"bounds<>": ["dof", "n_joints"]}},
        "__include": ["grasp", {"period": {"default_value": 0.05, "validation": {"bounds<>": [0.0, 0.1]}}}],
    }
    for robot in (NAO, SEVEN):
        resolved = schema(entries).resolve(robot)
        n, dof = robot.quantities["n_joints"], robot.quantities["dof"]
        motors = resolved["max_motors"]
        assert (motors.low, motors.high, motors.default) == (dof, n, dof)
        assert resolved["grasp"].size == n and resolved["grasp"].default == [0.5] * n
        assert resolved.names == ("max_motors", "grasp", "period")
    assert schema(entries).resolve(NAO)["period"].high == 0.1  # the node's override
    assert SHARED["period"]["validation"]["bounds<>"] == [0.0, 0.0]  # the shared entry untouched
    assert "n_joints = 10 values" in schema(entries).resolve(NAO)["grasp"].constraints


# event -> outcome: a wrong schema is one line naming the file and the parameter
@pytest.mark.parametrize(
    "entries, fragment",
    [
        ({"x": {"type": "float", "default_value": 1.0}}, "node.yaml: node.x: type 'float'"),
        ({"x": {"type": "double", "default_value": 1}}, "node.x: default_value: x: expected a double"),
        ({"x": {"type": "double"}}, "node.x: no default_value"),
        ({"x": {"type": "int", "default_value": 1, "validation": {"bounds<>": [0, "n_links"]}}}, "'n_links'"),
        ({"x": {"type": "int", "default_value": 9, "validation": {"bounds<>": [0, 5]}}}, "x: 9 is outside [0, 5]"),
        ({"x": {"type": "int", "default_value": 1, "validation": {"size_gt<>": [0]}}}, "validation"),
        ({"x": {"type": "int", "default_value": 1, "unit": "s"}}, "unknown field unit"),
        ({"__include": ["nope"]}, "'nope' is not a shared parameter"),
        ({"__include": [{"grasp": {"type": "int"}}]}, "type of a shared parameter is fixed"),
        ({"grasp": {"type": "bool", "default_value": True}, "__include": ["grasp"]}, "grasp declared twice"),
        ({"x": 3}, "node.x: expected a mapping"),
    ],
)
def test_a_wrong_schema_is_named(entries, fragment):
    with pytest.raises(SchemaError) as error:
        schema(entries).resolve(NAO)
    assert fragment in str(error.value) and "\n" not in str(error.value)


def test_a_file_without_one_root_is_refused():
    with pytest.raises(SchemaError, match="one root key"):
        parse_schema({"a": {}, "b": {}}, "two.yaml")


DOUBLE = ParameterSpec("kp", "double", 1.0, low=0.0, high=10.0)
GRASP = ParameterSpec("grasp", "double_array", [0.0] * 3, low=-1.0, high=1.0, size=3)
MODE = ParameterSpec("mode", "string", "a", choices=("a", "b"))
FLAG = ParameterSpec("flag", "bool", True)
COUNT = ParameterSpec("n", "int", 1, low=1, high=4)


# event -> outcome: a value from a YAML file, checked as ROS types it, then as the node checks it
@pytest.mark.parametrize(
    "spec, value, problem",
    [
        (DOUBLE, 2.0, None),
        (DOUBLE, 2, "kp: expected a double (write 2.0: ROS refuses an integer here), got 2"),
        (DOUBLE, True, "kp: expected a number, got True"),
        (DOUBLE, "fast", "kp: expected a number, got 'fast'"),
        (DOUBLE, -1.0, "kp: -1 is outside [0, 10]"),
        (DOUBLE, math.nan, "kp: nan is not finite"),
        (GRASP, [0.1, 0.2, 0.3], None),
        (GRASP, [0.1, 0.2], "grasp: expected 3 values, got 2"),
        (GRASP, [0.1, "a", 0.3], "grasp: expected a number, got 'a'"),
        (GRASP, [0.1, 2.0, 0.3], "grasp: 2 is outside [-1, 1]"),
        (GRASP, 0.1, "grasp: expected a list of numbers, got 0.1"),
        (MODE, "b", None),
        (MODE, "c", "mode: 'c' is not one of a, b"),
        (MODE, 4, 'mode: expected a string (quote it: "4"), got 4'),
        (FLAG, "yes", "flag: expected true or false, got 'yes'"),
        (COUNT, 4, None),
        (COUNT, 2.0, "n: expected an integer, got 2.0"),
        (COUNT, 5, "n: 5 is outside [1, 4]"),
    ],
)
def test_a_value_is_checked(spec, value, problem):
    assert spec.check_typed(value) == problem


@given(value=st.floats(allow_nan=True, allow_infinity=True))
def test_a_double_is_accepted_exactly_within_its_bounds(value):
    accepted = DOUBLE.check(value) is None
    assert accepted == (math.isfinite(value) and 0.0 <= value <= 10.0)


@given(values=st.lists(st.floats(-2.0, 2.0), min_size=0, max_size=5))
def test_an_array_is_accepted_exactly_at_its_size_and_within_its_element_bounds(values):
    accepted = GRASP.check_typed(values) is None
    assert accepted == (len(values) == 3 and all(-1.0 <= v <= 1.0 for v in values))


def test_the_scheme_validator_asks_the_robot():
    robot = Robot({"n_joints": 10}, lambda text: None if text == "4" else f"{text} is no scheme")
    entries = {"s": {"type": "string", "default_value": "4", "validation": {"nao_coop::actuation_scheme": []}}}
    spec = schema(entries).resolve(robot)["s"]
    assert spec.check("4") is None and spec.check("x") == "s: x is no scheme"
    assert schema(entries).resolve(Robot({}))["s"].check("x") is None  # no table: unchecked


def test_the_values_are_typed_frozen_and_in_order():
    resolved = schema({"__include": ["grasp", "period"], "flag": {"type": "bool", "default_value": False}}).resolve(NAO)
    values = resolved.defaults()
    assert type(values).__name__ == "NodeParameters"
    assert [f.name for f in dataclasses.fields(values)] == ["grasp", "period", "flag"]
    assert dataclasses.fields(values)[0].type == tuple[float, ...] and values.grasp == (0.5,) * 10
    with pytest.raises(dataclasses.FrozenInstanceError):
        values.flag = True
    assert resolved.values({"flag": True, "grasp": [1.0] * 10}).grasp == (1.0,) * 10


def test_a_default_given_by_the_node():
    entries = {"topics": {"type": "string_array", "description": "topics"}}
    spec = schema(entries).resolve(None, {"topics": ("a", "b")})["topics"]
    assert spec.default == ["a", "b"] and spec.default_from_node


def test_the_generated_yaml_is_plain_generate_parameter_library():
    entries = {
        "__include": ["grasp"],
        "mode": {"type": "string", "default_value": "a", "validation": {"one_of<>": [["a", "b"]]}},
    }
    out = schema(entries).resolve(NAO).generate_parameter_library()
    assert list(out) == ["node"] and "__include" not in out["node"]
    assert out["node"]["grasp"]["validation"] == {"fixed_size<>": [10], "element_bounds<>": [-3.2, 3.2]}
    assert out["node"]["grasp"]["default_value"] == [0.5] * 10
    assert out["node"]["mode"]["validation"] == {"one_of<>": [["a", "b"]]}
    for entry in out["node"].values():
        assert set(entry.get("validation", {})) <= set(VALIDATORS)


def test_the_shared_schema_loads_and_resolves_for_nao():
    shared = load_schema(SHARED_SCHEMA).resolve(NAO)
    assert shared["grasp_nao"].size == 10 and shared["initial_scheme"].scheme
    assert all(spec.description for spec in shared.parameters)
