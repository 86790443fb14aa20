"""ros/parameters.py: a declared parameter reads what was last accepted, whether set from the
API or refused by its check; arrays come back as new lists."""

from __future__ import annotations

import pytest
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter

from nao_coop_kinematics.ros.parameters import Parameters


@pytest.fixture
def parameters():
    rclpy.init()
    try:
        node = Node("parameters_probe")
        yield node, Parameters(node)
    finally:
        rclpy.try_shutdown()


def test_a_change_is_read_at_once_and_a_refused_one_never(parameters):
    node, p = parameters
    assert p.declare("kp", 400.0, "gain [1/s^2]", 0.0, 1e4) == 400.0
    assert node.set_parameters([Parameter("kp", value=100.0)])[0].successful
    assert p.get("kp") == 100.0
    result = node.set_parameters([Parameter("kp", value=-5.0)])[0]
    assert not result.successful and "range" in result.reason
    assert p.get("kp") == 100.0 == node.get_parameter("kp").value


def test_an_array_comes_back_as_a_new_list(parameters):
    node, p = parameters
    p.declare("offsets", [0.1, 0.2], "offsets [rad]", -1.0, 1.0, length=2)
    first = p.get("offsets")
    first.append(9.0)
    assert p.get("offsets") == [0.1, 0.2]
    assert node.set_parameters([Parameter("offsets", value=[0.3, 0.4])])[0].successful
    assert p.get("offsets") == [0.3, 0.4]


def test_strings_and_booleans_follow_their_changes(parameters):
    node, p = parameters
    p.declare("mode", "none", "a mode", choices=("none", "squeeze"))
    p.declare("auto", False, "a switch")
    node.set_parameters([Parameter("mode", value="squeeze"), Parameter("auto", value=True)])
    assert p.get("mode") == "squeeze" and p.get("auto") is True
