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


def test_a_schema_declares_descriptors_ranges_and_frozen_values(parameters, tmp_path):
    from nao_coop_kinematics.runtime.parameter_schema import Robot, load_schema

    node, p = parameters
    (tmp_path / "probe.yaml").write_text(
        "probe:\n"
        "  gain: {type: double, default_value: 2.0, validation: {bounds<>: [0.0, 10.0]}}\n"
        "  weights: {type: double_array, default_value: {fill: 1.0, size: n_joints}, read_only: true,\n"
        "            validation: {fixed_size<>: [n_joints], element_bounds<>: [0.0, 5.0]}}\n"
        "  scheme: {type: string, default_value: '4', validation: {nao_coop::actuation_scheme: []}}\n"
    )
    robot = Robot({"n_joints": 3}, lambda text: None if text.isdigit() else f"{text!r} is not a number")
    values = p.declare_node(tmp_path / "probe.py", robot)
    assert values.weights == (1.0, 1.0, 1.0) and values.gain == 2.0
    described = node.describe_parameter("gain")
    assert described.floating_point_range[0].to_value == 10.0 and "in [0, 10]" in described.additional_constraints
    assert node.describe_parameter("weights").read_only
    assert load_schema(tmp_path / "probe.yaml").resolve(robot).names == ("gain", "weights", "scheme")
    # every change checked by the schema: the robot's scheme check, the range
    refused = node.set_parameters([Parameter("scheme", value="x")])[0]
    assert not refused.successful and refused.reason == "scheme: 'x' is not a number"
    assert not node.set_parameters([Parameter("gain", value=11.0)])[0].successful
    assert node.set_parameters([Parameter("gain", value=3.0)])[0].successful and p.get("gain") == 3.0
    assert values.gain == 2.0  # the values at start stay as they were


def test_a_bad_value_at_start_is_one_line(tmp_path):
    (tmp_path / "probe.yaml").write_text("probe:\n  n: {type: int, default_value: 1, validation: {bounds<>: [0, 2]}}\n")
    (tmp_path / "params.yaml").write_text("/**:\n  ros__parameters:\n    n: 5\n")
    rclpy.init(args=["--ros-args", "--params-file", str(tmp_path / "params.yaml")])
    try:
        node = Node("parameters_probe")
        with pytest.raises(ValueError, match="^parameter n: ") as error:
            Parameters(node).declare_node(tmp_path / "probe.py")
        assert "\n" not in str(error.value)
    finally:
        rclpy.try_shutdown()


def test_the_initial_scheme_follower_names_a_bad_scheme(parameters, config):
    from nao_coop_kinematics.model.config_io import load_table2
    from nao_coop_kinematics.ros.parameters import initial_scheme_follower
    from nao_coop_kinematics.schemes import SchemeTable

    _, p = parameters
    table = SchemeTable(load_table2())
    p.declare("initial_scheme", "41", "scheme at start", read_only=True)
    assert initial_scheme_follower(p, table, config.joint_names).scheme.mask == table.parse("41").mask
    other = Parameters(Node("parameters_probe_bad"))
    other.declare("initial_scheme", "0110-01100", "scheme at start", read_only=True)
    with pytest.raises(ValueError, match="^initial_scheme: "):
        initial_scheme_follower(other, table, config.joint_names)


def described_controller_parameters(*overrides: str):
    """The controller's parameters declared for ``robot:=so101_pair`` on a probe node."""
    import importlib.util

    from nao_coop_kinematics.runtime.parameter_schema import suite_quantities

    node_file = importlib.util.find_spec("nao_coop_dynamics.nodes.controller").origin
    rclpy.init(args=["--ros-args", "-p", "robot:=so101_pair", *(f for o in overrides for f in ("-p", o))])
    node = Node("controller_probe")
    p = Parameters(node)
    robot = p.declare_robot(node_file)
    values = p.declare_node(node_file, suite_quantities(robot))
    return node, p, robot, values


def test_a_described_robot_refuses_nao_only_parameters_at_start_and_live():
    try:
        node, p, robot, values = described_controller_parameters()
        assert values.robot == "so101_pair" and values.initial_scheme.count("1") == robot.m
        p.refuse_nao_only(values, robot.name)
        refused = node.set_parameters([Parameter("squeeze", value=5.0)])[0]
        assert not refused.successful and refused.reason.startswith("squeeze: NAO's; so101_pair takes it")
        assert node.set_parameters([Parameter("kp", value=100.0)])[0].successful  # its own are live
    finally:
        rclpy.try_shutdown()
    try:
        node, p, robot, values = described_controller_parameters("fault_detection:=false")
        with pytest.raises(ValueError, match="^parameter fault_detection: NAO's; so101_pair"):
            p.refuse_nao_only(values, robot.name)
    finally:
        rclpy.try_shutdown()
