"""ros/description_watch.py in a running node: the controller on a described robot (a copy of
so101_pair's description) refuses another robot's ``robot_description`` in one line and takes
its own with a line naming its fingerprint; a change to its URDF under the running node is
said once, and the node runs on with the robot it loaded."""

from __future__ import annotations

import pathlib

import yaml
from kinematics.robots import heavier
from std_msgs.msg import String

from nao_coop_kinematics.model.pair_urdf import pair_urdf
from nao_coop_kinematics.ros.qos import LATCHED
from nao_coop_kinematics.runtime.description_guard import description_files
from nao_coop_kinematics.runtime.suite_robot import load_described_robot

REPO = pathlib.Path(__file__).resolve().parents[2]


def copied_description(tmp_path) -> tuple[pathlib.Path, pathlib.Path]:
    """so101_pair's description and its arm's URDF, copied into ``tmp_path`` (the URDF by path)."""
    urdf = tmp_path / "so101.urdf"
    urdf.write_text(description_files(load_described_robot("so101_pair"))[1].read_text())
    data = yaml.safe_load((REPO / "config" / "robots" / "so101_pair.yaml").read_text())
    data["source"]["arm_urdf"] = str(urdf)
    path = tmp_path / "my_arms.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path, urdf


def test_another_robots_description_and_a_changed_file_are_said_in_one_line(suite, tmp_path):
    path, urdf = copied_description(tmp_path)
    suite.start("nao_coop_dynamics", "controller", f"robot:={path}", params_file=False)
    suite.wait_for(lambda: "no fault detection" in suite.log("controller"), 60, "the controller's start")
    description = suite.probe.create_publisher(String, "robot_description", LATCHED)
    description.publish(String(data=pair_urdf(load_described_robot("baxter").pair)))
    suite.wait_for(lambda: "robot_description ignored: not so101_pair" in suite.log("controller"), 60, "the refusal")
    assert "it has no joint" in suite.log("controller")
    description.publish(String(data=pair_urdf(load_described_robot(str(path)).pair)))
    own = f"robot_description: so101_pair ({load_described_robot(str(path)).fingerprint}), the robot this node runs"
    suite.wait_for(lambda: own in suite.log("controller"), 60, "its own taken")
    text = urdf.read_text()
    urdf.write_text(heavier(text, 2.0))
    suite.wait_for(lambda: "changed under the running node" in suite.log("controller"), 30, "the change said")
    log = suite.log("controller")
    assert log.count("changed under the running node") == 1 and "Traceback" not in log
    assert suite.processes["controller"][0].poll() is None  # it runs on
