"""nodes/controller_setup.py: the controller's parts per robot. NAO's: the compiled kernel on
the suite's model, redundant actuation, the fault loop and the heat model, Table 2's follower;
a described pair's: its own law at its peaks, a follower of its masks, no fault loop or heat
model (said in one line), and NAO's knobs set away from their defaults refused."""

from __future__ import annotations

import pathlib

import pytest

from nao_coop_dynamics.control.pair_cycle import PairCycle
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.nodes import controller
from nao_coop_dynamics.nodes.controller_setup import controller_parts
from nao_coop_dynamics.runtime.fault_loop import NoFaultLoop
from nao_coop_kinematics.runtime.parameter_schema import NAO_ONLY, changed_nao_only, load_schema, suite_quantities
from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_suite_robot

SCHEMA = pathlib.Path(controller.__file__).with_suffix(".yaml")


class Stub:
    """The node's Parameters as controller_parts uses them: values by name, the NAO-only refusal."""

    def __init__(self, resolved, values):
        self.resolved, self.values, self.refused = resolved, values, []

    def get(self, name):
        return getattr(self.values, name)

    def refuse_nao_only(self, values, robot_name):
        if changed := changed_nao_only(self.resolved, values):
            raise ValueError(f"parameter {changed[0]}: NAO's")
        self.refused.append(robot_name)


def parts(name: str, **overrides):
    robot = load_suite_robot(name)
    resolved = load_schema(SCHEMA).resolve(suite_quantities(robot))
    values = resolved.values(overrides)
    lines: list[str] = []
    stub = Stub(resolved, values)
    return robot, controller_parts(robot, values, stub, lines.append), lines, stub


def test_nao_runs_the_kernel_with_faults_and_heat():
    robot, got, lines, _ = parts("")
    assert isinstance(got.kernel, Kernel) and got.law is None and got.table is robot.table
    assert got.redundant is not None and got.temperatures is not None and not isinstance(got.faults, NoFaultLoop)
    assert got.config is robot.config and got.follower.joint_set == robot.table.parse("4") and not lines


def test_a_described_pair_runs_its_own_law_without_faults_or_heat():
    robot, got, lines, stub = parts("so101_pair")
    assert isinstance(got.law, PairCycle) and got.kernel is None and got.table is None
    assert isinstance(got.faults, NoFaultLoop) and got.temperatures is None and got.friction is None
    assert got.config is robot and got.follower.joint_set == robot.parse(default_scheme(robot))
    assert lines == [f"controller: so101_pair ({robot.fingerprint}): no fault detection or heat model yet"]
    assert stub.refused == ["so101_pair"] and "object_mass" in NAO_ONLY


def test_a_described_pair_refuses_nao_knobs():
    with pytest.raises(ValueError, match="parameter object_mass: NAO's"):
        parts("so101_pair", object_mass=0.7)
