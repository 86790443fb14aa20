"""The typed robot description (robot_config.py): parsing into SI, derived limits, the angle convention."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml
from hypothesis import given

from nao_coop_kinematics.model.robot_config import ConfigError, Motor, fixed_array, parse_robot_config

from .strategies import configurations


@pytest.fixture(scope="module")
def data(robot_yaml_text):
    return yaml.safe_load(robot_yaml_text)


def parsed(data, edit):
    changed = copy.deepcopy(data)
    edit(changed)
    return parse_robot_config(changed, "robot.yaml")


@given(q=configurations)
def test_the_angle_convention_round_trips(config, q):
    np.testing.assert_allclose(config.from_nao(config.to_nao(q)), q, atol=1e-12)
    np.testing.assert_allclose(config.rate_from_nao(config.rate_to_nao(q)), q)
    assert set(config.nao_sign.tolist()) <= {-1.0, 1.0}


def test_the_mdh_ranges_are_nao_s_ranges(config):
    assert np.all(config.lower_mdh < config.upper_mdh)
    for j, joint in enumerate(config.nao_joints):
        ends = sorted(
            config.to_nao(np.where(np.arange(10) == j, bound, 0.0))[j]
            for bound in (config.lower_mdh[j], config.upper_mdh[j])
        )
        np.testing.assert_allclose(ends, [joint.lower, joint.upper], atol=1e-12)


def test_the_joint_side_limits_go_through_the_gear():
    motor = Motor(j=1, no_load_speed=100.0, stall_torque=0.1, nominal_torque=0.05, reduction=50.0, rotor_inertia=1e-7)
    assert motor.peak_torque_joint == pytest.approx(5.0) and motor.nominal_torque_joint == pytest.approx(2.5)
    assert motor.speed_limit_joint == pytest.approx(2.0) and motor.armature_joint == pytest.approx(2.5e-4)


def test_the_left_arm_mirrors_the_right(config):
    assert [m.j for m in config.motors] == list(range(1, 11))
    for right, left in zip(config.motors[:5], config.motors[5:]):
        assert (right.stall_torque, right.reduction) == (left.stall_torque, left.reduction)
    np.testing.assert_array_equal(config.damping[:5], config.damping[5:])
    assert len(config.joint_names) == len(set(config.joint_names)) == 10


def test_shared_arrays_are_read_only(config):
    with pytest.raises(ValueError):
        config.peak_torque[0] = 0.0
    assert not fixed_array([1, 2]).flags.writeable


def test_values_are_converted_to_si(data):
    def in_mm(d):
        d["mdh"]["units"]["length"] = "mm"
        for row in d["mdh"]["joints"]:
            for key in ("b", "d", "r"):
                value = d["named_values"].get(row[key], row[key])  # a named value is in the block's unit
                row[key] = value * 1000.0

    reference = parse_robot_config(data, "robot.yaml")
    for a, b in zip(parsed(data, in_mm).mdh, reference.mdh):
        assert (a.b, a.d, a.r) == pytest.approx((b.b, b.d, b.r), rel=1e-12)


@pytest.mark.parametrize("text, value", [("pi/2", math.pi / 2), ("-pi", -math.pi), ("2*pi/3", 2 * math.pi / 3)])
def test_multiples_of_pi(data, text, value):
    def edit(d):
        d["mdh"]["units"]["angle"] = "rad"
        d["mdh"]["joints"][0]["alpha"] = text

    assert parsed(data, edit).mdh[0].alpha == pytest.approx(value, rel=1e-15)


@pytest.mark.parametrize(
    "edit, fragment",
    [
        (lambda d: d.update(schema_version=2), "schema_version: unsupported version 2"),
        (lambda d: d.update(inertia_source="guess"), "inertia_source: unknown option 'guess'"),
        (lambda d: d["mdh"]["joints"][2].update(j=4), r"mdh.joints\[2\].j: expected 3"),
        (lambda d: d["mdh"]["joints"][2].update(antecedent=5), r"mdh.joints\[2\].antecedent: must be a joint before 3"),
        (lambda d: d["mdh"]["joints"][0].update(d="lots"), r"mdh.joints\[0\].d: expected a number"),
        (lambda d: d["mdh"]["joints"][0].update(d=True), r"mdh.joints\[0\].d: expected a number, got True"),
        (lambda d: d["motors"]["joints"][0].update(reduction=0), r"motors.joints\[0\].reduction: must be positive"),
        (lambda d: d["motors"].update(left_arm_mirrors_right=False), "only true is supported"),
        (lambda d: d["nao_description"]["joints"][0].update(axis=[0, 2, 0]), "must be a unit vector"),
        (lambda d: d["nao_description"]["joints"][0].update(nao_sign=2), "must be 1 or -1"),
        (lambda d: d["nao_description"]["joints"][1].update(name=d["nao_description"]["joints"][0]["name"]), "unique"),
        (lambda d: d["joint_losses"]["joints"][0].update(damping=-1.0), "must be zero or positive"),
        (lambda d: d["gravity"].pop(), "gravity: expected a list of 3 numbers"),
    ],
)
def test_a_bad_value_is_refused_naming_file_and_key(data, edit, fragment):
    with pytest.raises(ConfigError, match=fragment) as error:
        parsed(data, edit)
    assert str(error.value).startswith("robot.yaml: ") and "\n" not in str(error.value)


def test_the_override_of_the_inertia_source(data):
    assert parse_robot_config(data, "robot.yaml", inertia_source="paper_literal").inertia_source == "paper_literal"
