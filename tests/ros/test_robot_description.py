"""``robot_description`` (ros/robot_description.py): the URDF with the run's object, published
once and latched (a late subscriber gets it); turned off, no publisher; bad sides named."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import String

from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.qos import LATCHED_IN
from nao_coop_kinematics.ros.robot_description import publish_robot_description
from nao_coop_kinematics.ros.scene_markers import DESCRIPTION_TOPIC
from nao_coop_kinematics.ros.throttled_log import ThrottledLog

from .harness import wait_for

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]


class Parameters:
    """The one declared parameter the function reads."""

    def __init__(self, publish: bool):
        self.values = {"publish_robot_description": publish}

    def get(self, name: str):
        return self.values[name]


@pytest.fixture
def node():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node("robot_description_probe", context=context)
    node.executor_for_test = SingleThreadedExecutor(context=context)
    node.executor_for_test.add_node(node)
    yield node
    node.executor_for_test.shutdown(timeout_sec=1.0)
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def test_the_description_is_latched_with_the_run_s_object(node, config):
    health = Health(node, ThrottledLog(node))
    publisher = publish_robot_description(Parameters(True), health, config, GRASP_NAO, 0.35, [0.12, 0.04, 0.06])
    assert publisher is not None and publisher.count == 1
    assert health.values()[f"published /{DESCRIPTION_TOPIC}"] == 1
    received: list = []
    # subscribed after the publication: transient local hands it over all the same
    node.create_subscription(String, DESCRIPTION_TOPIC, received.append, LATCHED_IN)
    wait_for(lambda: node.executor_for_test.spin_once(timeout_sec=0.05) or received, 20, "the latched description")
    (message,) = received
    link = ET.fromstring(message.data).find("link[@name='object']")
    assert float(link.find("inertial/mass").get("value")) == 0.35
    inertia = link.find("inertial/inertia")
    assert float(inertia.get("ixx")) == pytest.approx(0.35 / 12 * (0.04**2 + 0.06**2))  # the run's sides
    # drawn from hand to hand, its cross-section the two smaller sides
    length, *cross = (float(v) for v in link.find("visual/geometry/box").get("size").split())
    assert cross == [0.04, 0.06] and length > 0.1


def test_turned_off_nothing_is_published(node, config):
    health = Health(node, ThrottledLog(node))
    assert publish_robot_description(Parameters(False), health, config, GRASP_NAO, 0.2, [0.1, 0.05, 0.05]) is None
    assert health.publishers == {} and node.count_publishers(DESCRIPTION_TOPIC) == 0


@pytest.mark.parametrize("sides", [[0.1, -0.05, 0.05], [0.1, float("nan"), 0.05], [0.1, 0.05]])
def test_bad_sides_are_one_line_naming_the_parameter(node, config, sides):
    health = Health(node, ThrottledLog(node))
    with pytest.raises(ValueError, match=r"^object_sides: ") as error:
        publish_robot_description(Parameters(True), health, config, GRASP_NAO, 0.2, sides)
    assert "\n" not in str(error.value) and error.value.__cause__ is None
    assert health.publishers == {}
