"""The scene added to a bag (bags/scene.py; its command: test_cli_bag_scene.py): the committed
sample gains the scene and the description, and reads back with the project's reader; the
copied messages are untouched."""

from __future__ import annotations

import pathlib

import numpy as np
import pinocchio as pin
import pytest

from nao_coop_dynamics.bags.reader import BagFormatError, iter_raw, mcap_file, read_messages, verify
from nao_coop_dynamics.bags.scene import add_scene
from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.runtime.params_file import load_suite_object
from nao_coop_kinematics.viz.scene import JOINTS

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


@pytest.fixture(scope="module")
def scene_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("bags") / "with_scene"
    return add_scene(SAMPLE, out, load_suite_object())


def test_scene_and_description_read_back(scene_bag, config):
    contents = verify(scene_bag.out)
    original = verify(SAMPLE)
    assert contents.counts[scene_bag.scene_topic] == scene_bag.scenes > 10
    assert contents.counts[scene_bag.description_topic] == 1
    assert {t: n for t, n in contents.counts.items() if t in original.counts} == original.counts
    # every copied message is byte for byte the original, at the same log time
    copied = sorted((t, ts, d) for t, _, ts, d in iter_raw(mcap_file(scene_bag.out)) if t in original.counts)
    assert copied == sorted((t, ts, d) for t, _, ts, d in iter_raw(mcap_file(SAMPLE)))
    (description,) = [m for t, _, m in read_messages(scene_bag.out, {scene_bag.description_topic})]
    assert pin.buildModelFromXML(description.data).existFrame("object")


def test_scene_shows_the_recorded_joint_states(scene_bag, config):
    """The joints of each scene sit where the model puts them at the joint_states it is stamped with."""
    messages = list(read_messages(scene_bag.out, {"/joint_states", scene_bag.scene_topic}))
    states = {(m.header.stamp.sec, m.header.stamp.nanosec): m for t, _, m in messages if t == "/joint_states"}
    scenes = [m for t, _, m in messages if t == scene_bag.scene_topic]
    for scene in scenes[:: max(1, len(scenes) // 8)]:
        stamp = scene.markers[0].header.stamp
        state = states[(stamp.sec, stamp.nanosec)]
        q = config.from_nao(np.array(state.position))  # the recorder keeps NAO's name order
        assert list(state.name) == config.joint_names
        frames = forward_kinematics(config.mdh, q)
        joints = sorted((k for k in scene.markers if k.ns == JOINTS), key=lambda k: k.id)
        got = np.array([[k.pose.position.x, k.pose.position.y, k.pose.position.z] for k in joints])
        assert np.allclose(got, [f[:3, 3] for f in frames], atol=1e-9)


def test_a_bag_with_a_scene_is_refused(scene_bag, tmp_path):
    with pytest.raises(BagFormatError, match="already has"):
        add_scene(scene_bag.out, tmp_path / "again", load_suite_object())


def test_the_foxglove_layout_shows_what_the_bag_holds(scene_bag):
    """Every topic and field the layout plots is in a bag with the scene, with that field."""
    import json
    import re

    from nao_coop_dynamics.bags.reader import message_class

    layout = json.loads((SAMPLE.parents[1] / "config" / "foxglove_layout.json").read_text())
    contents = verify(scene_bag.out)
    used = set(layout["configById"]["3D!arms"]["topics"])
    paths = [p["value"] for config in layout["configById"].values() for p in config.get("paths", [])]
    assert used <= set(contents.types) and scene_bag.scene_topic in used
    assert paths
    for value in paths:
        topic, field_path = value.split(".", 1)
        assert topic in contents.types, value
        field = re.sub(r"\[\d+\]$", "", field_path)
        assert field in message_class(contents.types[topic]).get_fields_and_field_types(), value
    for config in layout["configById"].values():
        if "topicPath" in config:
            assert config["topicPath"] in contents.types
