"""CountedPublisher (ros/health.py): it counts what it sent; a publish refused because the
context was shut down (SIGINT during a callback) is neither counted nor an error, any other
failure still raises."""

from __future__ import annotations

import pytest
import rclpy
from std_msgs.msg import String

from nao_coop_kinematics.ros.health import CountedPublisher


def test_a_publish_after_shutdown_is_not_counted_and_not_an_error():
    rclpy.init()
    node = rclpy.create_node("health_probe")
    publisher = CountedPublisher(node.create_publisher(String, "health_probe", 10))
    publisher.publish(String(data="sent"))
    assert publisher.count == 1
    rclpy.shutdown()
    publisher.publish(String(data="too late"))
    assert publisher.count == 1


def test_any_other_failure_still_raises():
    rclpy.init()
    try:
        node = rclpy.create_node("health_probe")
        publisher = CountedPublisher(node.create_publisher(String, "health_probe", 10))
        with pytest.raises(TypeError):
            publisher.publish("not a message")
    finally:
        rclpy.try_shutdown()
