"""The suite's shared parameters (grasp, object) read from a params file, and ``nao-coop urdf``."""

from __future__ import annotations

import argparse
import pathlib

import numpy as np
import pinocchio as pin
import pytest
import yaml

from nao_coop_kinematics.model.robot_config import ConfigError
from nao_coop_kinematics.model.suite_io import load_suite_object, parse_suite_object


def test_the_committed_suite_file(config):
    suite = load_suite_object()
    shared = yaml.safe_load((pathlib.Path(config.source).parent / "suite.yaml").read_text())
    params = shared["/**"]["ros__parameters"]
    assert np.allclose(suite.grasp_nao, params["grasp_nao"]) and suite.mass == params["object_mass"]
    assert np.allclose(suite.sides, params["object_sides"]) and suite.initial_scheme == params["initial_scheme"]


@pytest.mark.parametrize(
    ("params", "key"),
    [
        ({"grasp_nao": [0.1] * 9}, "grasp_nao"),
        ({"object_sides": "big"}, "object_sides"),
        ({"object_mass": "heavy"}, "object_mass"),
        ({"object_mass": -1.0}, "non-negative"),
        ({"object_sides": [0.1, float("nan"), 0.1]}, "object_sides"),
    ],
)
def test_bad_parameters_are_named(params, key):
    with pytest.raises(ConfigError, match=key):
        parse_suite_object({"/**": {"ros__parameters": params}}, "x.yaml")
    with pytest.raises(ConfigError, match="params file"):
        parse_suite_object(["not", "a", "mapping"], "x.yaml")


def test_urdf_command_writes_the_run_object(tmp_path, config, capsys):
    from nao_coop_kinematics.cli import urdf as urdf_command
    from nao_coop_kinematics.cli.support import UsageError

    params = tmp_path / "p.yaml"
    params.write_text(
        yaml.safe_dump({"/**": {"ros__parameters": {"object_mass": 0.5, "object_sides": [0.2, 0.1, 0.1]}}})
    )
    out = tmp_path / "nao.urdf"
    assert urdf_command.run(argparse.Namespace(params_file=str(params), out=str(out))) == 0
    model = pin.buildModelFromXML(out.read_text())
    links = sum(link.mass for link in config.nao_links)
    assert pin.computeTotalMass(model) == pytest.approx(links + 0.5)
    with pytest.raises(UsageError, match="cannot write"):
        urdf_command.run(argparse.Namespace(params_file=str(params), out=str(tmp_path / "no" / "x.urdf")))
    capsys.readouterr()
    assert urdf_command.run(argparse.Namespace(params_file=None, out=None)) == 0
    assert capsys.readouterr().out.startswith("<?xml")


def test_a_node_section_overrides_the_shared_one(tmp_path):
    from nao_coop_kinematics.model.suite_io import read_suite_parameters

    params = tmp_path / "p.yaml"
    params.write_text(
        yaml.safe_dump(
            {
                "/**": {"ros__parameters": {"kp": 1.0, "object_mass": 0.3}},
                "/**/controller": {"ros__parameters": {"kp": 7.0}},
                "kinematics": {"ros__parameters": {"kp": 9.0}},
            }
        )
    )
    assert read_suite_parameters(params) == {"kp": 1.0, "object_mass": 0.3}
    assert read_suite_parameters(params, "controller") == {"kp": 7.0, "object_mass": 0.3}
    assert read_suite_parameters(params, "kinematics")["kp"] == 9.0
    assert read_suite_parameters(params, "sim_driver")["kp"] == 1.0  # no section of its own
    params.write_text(yaml.safe_dump({"/**/controller": {"ros__parameters": [1, 2]}}))
    with pytest.raises(ConfigError, match="/\\*\\*/controller.ros__parameters"):
        read_suite_parameters(params, "controller")
    with pytest.raises(ConfigError, match="cannot read"):
        read_suite_parameters(tmp_path / "absent.yaml")
