"""model/robot_fingerprint.py: a copy of a description elsewhere is the same robot, another object
mass or grasp or robot is not, and the label follows the numbers."""

from __future__ import annotations

import dataclasses
import pathlib

import pinocchio as pin
import yaml

from nao_coop_kinematics.model.arm_pair import build_arm_pair
from nao_coop_kinematics.model.robot_description import load_description, parse_description
from nao_coop_kinematics.model.robot_fingerprint import robot_fingerprint, same_robot

from .robots import CONFIG, SHIPPED, pair


def copied(name: str, tmp_path: pathlib.Path, change=None):
    """The shipped description written elsewhere, its URDF path made absolute, changed by ``change``."""
    data = yaml.safe_load((CONFIG / "robots" / f"{name}.yaml").read_text())
    source = data["source"]
    key = "urdf" if "urdf" in source else "arm_urdf"
    source[key] = str(getattr(load_description(name, CONFIG).source, key))
    if change is not None:
        change(data)
    path = tmp_path / f"{name}_copy.yaml"
    path.write_text(yaml.safe_dump(data))
    return build_arm_pair(parse_description(yaml.safe_load(path.read_text()), str(path)))


def test_a_copy_elsewhere_is_the_same_robot_and_a_change_is_not(tmp_path):
    original = pair("so101_pair")
    copy = copied("so101_pair", tmp_path)
    assert same_robot(original, copy) and robot_fingerprint(original) == robot_fingerprint(copy)

    def heavier(data):
        data["object"]["mass"] = data["object"]["mass"] * 1.01

    assert not same_robot(original, copied("so101_pair", tmp_path, heavier))

    def stiffer(data):  # a small inertia 1 % off: relative, not absolute, tolerance
        data["object"]["inertia"] = [1.01 * v for v in data["object"]["inertia"]]

    assert not same_robot(original, copied("so101_pair", tmp_path, stiffer))


def test_every_shipped_robot_differs_from_every_other():
    pairs = [pair(name) for name in SHIPPED if name != "nao_t14"]
    for i, a in enumerate(pairs):
        assert same_robot(a, a)
        for b in pairs[i + 1 :]:
            assert not same_robot(a, b) and robot_fingerprint(a) != robot_fingerprint(b)


def test_renamed_joints_are_the_same_robot():
    original = pair("ur5_pair")
    ids = [original.model.getJointId(n) for n in original.joint_names]
    model = pin.Model(original.model)
    for j in range(1, model.njoints):
        model.names[j] = f"joint_{j}"
    renamed = dataclasses.replace(original, model=model, joint_names=tuple(f"joint_{j}" for j in ids))
    assert same_robot(original, renamed)
