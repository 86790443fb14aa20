"""model/robot_description.py: every shipped description loads; each mistake is one line that
names the file and the key; paths resolve inside example-robot-data or beside the file."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_reader import ConfigError
from nao_coop_kinematics.model.robot_description import (
    GENERATED_NAO,
    CopiesSource,
    TreeSource,
    load_description,
    parse_description,
    pose_matrix,
)

from .robots import CONFIG, SHIPPED, description

GOOD = {
    "name": "pair",
    "source": {"arm_urdf": "arm.urdf", "tip": "hand", "bases": [[0, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0, "pi"]]},
    "grasp": {"object": [0, 0, 0.1, 0, 0, 0]},
    "object": {"mass": 1.0, "com": [0, 0, 0], "inertia": [0.01, 0, 0, 0.01, 0, 0.01]},
    "motors": {"default": {"peak_torque": 10, "nominal_torque": 3}},
}


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_description_loads(name):
    d = description(name)
    assert d.name == name and d.length_scale > 0 and d.object.mass > 0
    source = d.source.urdf if isinstance(d.source, TreeSource) else d.source.arm_urdf
    assert source.is_file() or str(source) == GENERATED_NAO, source


def test_the_two_copies_form_and_its_defaults(tmp_path):
    d = parse_description(GOOD, str(tmp_path / "pair.yaml"), tmp_path)
    assert isinstance(d.source, CopiesSource) and d.source.arm_urdf == tmp_path / "arm.urdf"
    np.testing.assert_allclose(d.source.bases[1][5], np.pi)
    assert d.grasp.second_in_object is None and d.held == {} and d.study is None
    assert d.motor("any_joint").peak_torque == 10 and d.motor("any_joint").joule_weight is None


def mutated(path: str, value):
    data = copy.deepcopy(GOOD)
    *keys, last = path.split(".")
    target = data
    for key in keys:
        target = target[key]
    if value is KeyError:
        del target[last]
    else:
        target[last] = value
    return data


@pytest.mark.parametrize(
    "path, value, fragment",
    [
        ("name", KeyError, "name: missing key"),
        ("source.urdf", "both.urdf", "give exactly one of urdf"),
        ("source.bases", [[0, 0, 0, 0, 0, 0]], "source.bases: expected two poses"),
        ("source.bases", [[0, 0, 0], [0, 0, 0, 0, 0, 0]], "source.bases[0]: expected a list of 6 numbers"),
        ("source.extra", 1, "source.extra: unknown key"),
        ("object.mass", -1.0, "object.mass: must be positive"),
        ("object.inertia", [1, 0, 0, -1, 0, 1], "object.inertia: not positive definite"),
        ("grasp.object", [0, 0], "grasp.object: expected a list of 6 numbers"),
        ("grasp.second", "later", "grasp.second: expected a list of 6 numbers"),
        ("motors.default", {"peak_torque": 1}, "motors.default.nominal_torque: missing key"),
        ("motors.default", {"peak_torque": 1, "nominal_torque": 2}, "above the peak torque"),
        ("motors.j1", {"peak_torque": 1, "nominal_torque": 1, "volts": 3}, "motors.j1.volts: unknown key"),
        ("joints", {"j1": {"lower": 1, "upper": 0}}, "joints.j1.upper: not above lower"),
        ("joints", {"j1": {"damping": -1}}, "joints.j1.damping: must not be negative"),
        ("length_scale", 0, "length_scale: must be positive"),
        ("colour", "red", "colour: unknown key"),
        ("study", {"t_final": 1}, "study.end_spread: missing key"),
    ],
)
def test_each_mistake_is_one_line_naming_the_key(tmp_path, path, value, fragment):
    with pytest.raises(ConfigError) as raised:
        parse_description(mutated(path, value), "pair.yaml", tmp_path)
    message = str(raised.value)
    assert message.startswith("pair.yaml: ") and fragment in message and "\n" not in message, message


def test_an_unknown_robot_names_the_shipped_ones():
    with pytest.raises(ConfigError, match="no such robot description.*so101_pair"):
        load_description("no_such_robot", CONFIG)


@settings(max_examples=50)
@given(st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6))
def test_a_pose_is_urdfs_rpy(pose):
    import pinocchio as pin

    matrix = pose_matrix(np.array(pose))
    np.testing.assert_allclose(matrix[:3, :3], pin.rpy.rpyToMatrix(*pose[3:]), atol=1e-12)
    np.testing.assert_allclose(matrix[:3, 3], pose[:3])
