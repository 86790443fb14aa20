"""cli/suite_params.py: the suite's schemas, config/suite.yaml checked against them, the docs'
tables current, and the choices the schemas list equal to the code's."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import pytest
import yaml

from nao_coop_dynamics.cli.suite_params import (
    SUITE_SCHEMAS,
    check_suite_file,
    controller_parameters,
    suite_schemas,
    suite_tables,
)
from nao_coop_dynamics.control.redundant_control import TARGET_MODES
from nao_coop_dynamics.control.switching import STRICT
from nao_coop_dynamics.model.suite import load_suite
from nao_coop_dynamics.sim.plant import ENGINES
from nao_coop_kinematics.model.robot_config import ConfigError
from nao_coop_kinematics.runtime.parameter_docs import replace_tables
from nao_coop_kinematics.runtime.parameter_schema import VALIDATORS

REPO = pathlib.Path(__file__).resolve().parents[2]
GPL_FIELDS = ("type", "default_value", "description", "read_only", "validation")


@pytest.fixture(scope="module")
def suite():
    return load_suite()


def test_every_node_has_its_schema_beside_it():
    for node, path in SUITE_SCHEMAS.items():
        assert path.is_file() and path.with_suffix(".py").is_file(), node


def test_the_suite_file_is_valid_against_every_schema(suite):
    values = check_suite_file(REPO / "config" / "suite.yaml", *suite)
    assert set(values) == set(SUITE_SCHEMAS)
    # NAO's own values are the nodes' defaults: the file, for any robot, does not give them
    assert values["controller"].initial_scheme == "11100-00100" and values["scheme_manager"].max_motors == 4
    assert values["replay"].loop is False  # no section: the defaults
    assert values["kinematics"].niceness == 10 and values["sim_driver"].engine == "exact"


# event -> outcome: what the whole-file check refuses, one line naming the file, section, parameter
@pytest.mark.parametrize(
    "text, fragment",
    [
        ("/**/controller:\n  ros__parameters:\n    kq: 1.0\n", "/**/controller: kq: no controller parameter"),
        ("/**/planner:\n  ros__parameters:\n    rate: 1.0\n", "no node of the suite is named planner"),
        ("/**:\n  ros__parameters:\n    initial_scheme: '999'\n", "/**: initial_scheme: scheme number 999"),
        ("/**/scheme_manager:\n  ros__parameters:\n    max_motors: 11\n", "max_motors: 11 is outside [4, 10]"),
        ("/**/sim_driver:\n  ros__parameters:\n    rate: 100\n", "/**/sim_driver: rate: expected a double"),
    ],
)
def test_a_bad_suite_file_is_named(tmp_path, suite, text, fragment):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as error:
        check_suite_file(path, *suite)
    assert fragment in str(error.value) and str(path) in str(error.value)


def test_the_controller_values_of_a_file(tmp_path, suite):
    path = tmp_path / "p.yaml"
    path.write_text("/**:\n  ros__parameters:\n    kp: 1.0\n/controller:\n  ros__parameters:\n    kp: 2.0\n")
    assert controller_parameters(path, *suite).kp == 2.0
    assert controller_parameters(None, *suite).kd == 40.0  # config/suite.yaml


def test_the_docs_tables_are_current(suite):
    text = (REPO / "docs" / "nodes.md").read_text()
    assert replace_tables(text, suite_tables(suite[0])) == text, "run python tools/generate_parameters.py"


def test_the_generator_writes_plain_generate_parameter_library(tmp_path):
    result = subprocess.run(
        [sys.executable, str(REPO / "tools" / "generate_parameters.py"), "--gpl", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    for node in SUITE_SCHEMAS:
        data = yaml.safe_load((tmp_path / f"{node}.yaml").read_text())
        assert list(data) == [node]
        for name, entry in data[node].items():
            assert not name.startswith("__") and set(entry) <= {
                "type",
                "default_value",
                "description",
                "read_only",
                "validation",
            }
            assert set(entry.get("validation", {})) <= set(VALIDATORS)


def test_the_schemas_choices_are_the_codes(suite):
    from nao_coop_kinematics.ros.executors import EXECUTORS

    schemas = suite_schemas(suite[0])
    assert schemas["controller"]["internal_target"].choices == TARGET_MODES
    assert schemas["sim_driver"]["engine"].choices == ENGINES
    assert schemas["scheme_manager"]["default_strictness"].default == STRICT
    for schema in schemas.values():
        if "executor" in schema.names:
            assert schema["executor"].choices == EXECUTORS
