"""``robot_description``: the URDF of the arms with the running suite's object, latched, the
ROS convention that robot_state_publisher and RViz read."""

from __future__ import annotations

from std_msgs.msg import String

from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.object_box import grasped_box
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.model.urdf import robot_urdf
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.parameters import Parameters
from nao_coop_kinematics.ros.qos import LATCHED
from nao_coop_kinematics.ros.scene_markers import DESCRIPTION_TOPIC


def publish_robot_description(
    parameters: Parameters,
    health: Health,
    config: RobotConfig,
    grasp_nao: list[float],
    mass: float,
    sides: list[float],
):
    """When the declared ``publish_robot_description`` is true, publish the URDF once, latched.

    Returns:
        The publisher, or None when turned off (where robot_state_publisher publishes it).
    """
    if not parameters.get("publish_robot_description"):
        return None
    try:
        box = grasped_box(build_model(config), config.from_nao(grasp_nao), sides, mass)
    except ValueError as error:
        raise ValueError(f"object_sides: {error}") from None
    publisher = health.publisher(String, DESCRIPTION_TOPIC, LATCHED)
    publisher.publish(String(data=robot_urdf(config, box)))
    return publisher


def publish_pair_description(parameters: Parameters, health: Health, pair):
    """A described pair's ``robot_description`` (model/pair_urdf.py: the reduced tree that its
    models are built from, with the object held), published once, latched, when the declared
    ``publish_robot_description`` is true.

    Returns:
        The publisher, or None when turned off.
    """
    from nao_coop_kinematics.model.pair_urdf import pair_urdf

    if not parameters.get("publish_robot_description"):
        return None
    publisher = health.publisher(String, DESCRIPTION_TOPIC, LATCHED)
    publisher.publish(String(data=pair_urdf(pair)))
    return publisher
