"""runtime/description_guard.py: a robot_description is judged by the chain's kinematics and
inertias. The node's own (with its object or without), and a copy written back with its joints
is the same robot; another robot's, a link's mass changed, a missing joint or
text that is not a URDF is refused in one line naming why. A description file changed under
the node is said once, and said again when it comes back."""

from __future__ import annotations

import functools
import shutil

import pytest

from nao_coop_kinematics.model.pair_urdf import pair_urdf
from nao_coop_kinematics.runtime.description_guard import DescriptionGuard, description_files
from nao_coop_kinematics.runtime.log_line import Severity
from nao_coop_kinematics.runtime.suite_robot import load_described_robot

from .robots import heavier


@functools.cache
def robot(name: str):
    return load_described_robot(name)


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_its_own_description_is_the_same_robot(name):
    guard = DescriptionGuard(robot(name))
    for text in (pair_urdf(robot(name).pair), robot(name).pair.reduced.urdf):
        line = guard.received(text)
        assert line.severity == Severity.INFO and robot(name).fingerprint in line.text


@pytest.mark.parametrize(
    ("text", "why"),
    [
        (lambda: pair_urdf(robot("baxter").pair), "it has no joint"),
        (lambda: heavier(robot("so101_pair").pair.reduced.urdf), "placement, axis or body inertia differs"),
        (lambda: "<robot", "not XML"),
        (lambda: "<robot name='x'><link name='a'/></robot>", "it has no joint"),
    ],
)
def test_another_robot_is_refused_naming_why(text, why):
    line = DescriptionGuard(robot("so101_pair")).received(text())
    assert line.severity == Severity.WARN and line.kind == "robot_description/other_robot"
    assert line.text.startswith("robot_description ignored: not so101_pair") and why in line.text, line.text


def test_a_file_changed_under_the_node_is_said_once_and_its_return_too(tmp_path):
    files = [tmp_path / "pair.yaml", tmp_path / "arm.urdf"]
    for source, copy in zip(description_files(robot("so101_pair")), files):
        shutil.copy(source, copy)
    guard = DescriptionGuard(robot("so101_pair"), files)
    assert guard.files_changed() is None
    original = files[1].read_text()
    files[1].write_text(heavier(original))
    line = guard.files_changed()
    assert line.severity == Severity.WARN and "changed under the running node" in line.text
    assert robot("so101_pair").fingerprint in line.text and guard.files_changed() is None  # said once
    files[1].write_text(original)
    assert "back as at start" in guard.files_changed().text
    files[0].unlink()
    assert "changed under the running node" in guard.files_changed().text  # a file gone is a change too
