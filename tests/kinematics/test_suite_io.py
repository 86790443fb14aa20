"""The run's grasp and object (model/suite_io.py), and ``nao-coop urdf`` from a params file."""

from __future__ import annotations

import argparse

import numpy as np
import pinocchio as pin
import pytest
import yaml

from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.suite_io import SuiteObject

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]


def test_the_object_is_a_box_on_the_right_hand(config):
    suite = SuiteObject(np.array(GRASP), 0.2, np.array([0.1, 0.05, 0.05]), "4")
    box = suite.box(config, build_model(config))
    assert box.mass == 0.2 and np.allclose(box.sides, suite.sides)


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
