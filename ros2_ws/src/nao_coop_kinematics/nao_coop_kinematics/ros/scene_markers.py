"""The scene (:mod:`nao_coop_kinematics.viz.scene`) on ROS: markers to a MarkerArray, and the
suite's messages to the scene's inputs. Shared by the scene node and ``nao-coop bag scene``
(which replays a bag through :class:`SceneTracker`)."""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker as MarkerMsg
from visualization_msgs.msg import MarkerArray

from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.runtime.joint_states import JointStateError, measured_state
from nao_coop_kinematics.schemes import SchemeError, parse_mask
from nao_coop_kinematics.viz.scene import FRAME_ID, Marker, Scene, SceneInputs

KINDS = {
    "CUBE": MarkerMsg.CUBE,
    "CYLINDER": MarkerMsg.CYLINDER,
    "SPHERE": MarkerMsg.SPHERE,
    "LINE_STRIP": MarkerMsg.LINE_STRIP,
    "LINE_LIST": MarkerMsg.LINE_LIST,
    "TEXT_VIEW_FACING": MarkerMsg.TEXT_VIEW_FACING,
    "MESH_RESOURCE": MarkerMsg.MESH_RESOURCE,
}
# the suite's topics the scene follows (relative names)
INPUT_TOPICS = ("joint_states", "actuation_scheme", "controller/status", "kinematics/status")
SCENE_TOPIC = "nao_coop/scene"
DESCRIPTION_TOPIC = "robot_description"


def _colour(rgba) -> ColorRGBA:
    r, g, b, a = (float(v) for v in rgba)
    return ColorRGBA(r=r, g=g, b=b, a=a)


def marker_message(marker: Marker, stamp, frame_id: str = FRAME_ID) -> MarkerMsg:
    """One scene marker as visualization_msgs/Marker (action ADD, in ``frame_id``: NAO's torso
    frame, or a described pair's base link); a mesh in the marker's colour."""
    msg = MarkerMsg()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.ns, msg.id, msg.type, msg.action = marker.namespace, int(marker.id), KINDS[marker.kind], MarkerMsg.ADD
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in marker.position)
    (msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z, msg.pose.orientation.w) = (
        float(v) for v in marker.orientation
    )
    msg.scale.x, msg.scale.y, msg.scale.z = (float(v) for v in marker.scale)
    msg.color = _colour(marker.colour)
    msg.points = [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in marker.points]
    msg.colors = [_colour(c) for c in marker.colours]
    msg.text = marker.text
    msg.mesh_resource = marker.mesh_resource
    return msg


def marker_array(markers: list[Marker], stamp, frame_id: str = FRAME_ID) -> MarkerArray:
    return MarkerArray(markers=[marker_message(m, stamp, frame_id) for m in markers])


class SceneTracker:
    """The latest of each input, from the suite's messages; :meth:`markers` draws them.

    ``update`` takes a relative topic name (one of INPUT_TOPICS) and its message; it returns
    None, or the reason a message was not used (the caller logs it).

    Args:
        scene: NAO's :class:`Scene` or a described pair's ``viz.pair_scene.PairScene``.
        config: what the joint_states are read with (NAO's config, or the described robot).
        margin: the singularity threshold shown.
        parse: the actuation_scheme's mask to a scheme (NAO's masks, or the robot's own parse).
    """

    def __init__(self, scene: Scene, config: RobotConfig, margin: float, parse=parse_mask):
        self.scene, self.config, self.parse = scene, config, parse
        self.inputs = SceneInputs(margin=margin)
        self.stamp = None  # of the last joint_states used
        self.changed = False

    def update(self, topic: str, msg) -> str | None:
        handler = {
            "joint_states": self.on_joint_states,
            "actuation_scheme": self.on_scheme,
            "controller/status": self.on_controller_status,
            "kinematics/status": self.on_kinematics_status,
        }.get(topic)
        if handler is None:
            return f"{topic}: not an input of the scene"
        problem = handler(msg)
        if problem is None:
            self.changed = True
        return problem

    def on_joint_states(self, msg) -> str | None:
        try:
            q, _ = measured_state(self.config, list(msg.name), list(msg.position), list(msg.velocity))
        except JointStateError as error:
            return f"joint_states: {error}"
        self.inputs.q, self.stamp = q, msg.header.stamp
        return None

    def on_scheme(self, msg) -> str | None:
        try:
            self.inputs.scheme = self.parse(msg.mask)
        except SchemeError as error:
            return f"actuation_scheme: {error}"
        self.inputs.paper_number = int(msg.paper_number) if msg.paper_number > 0 else None
        return None

    def on_controller_status(self, msg) -> str | None:
        values = (msg.eta, msg.tracking_error)
        if not all(np.isfinite(v) for v in values):
            return "controller/status: eta or tracking error not finite"
        self.inputs.eta = None if msg.stale_input and msg.eta == 0 else float(msg.eta)
        self.inputs.tracking_error = None if msg.stale_input else float(msg.tracking_error)
        self.inputs.saturated_joints = tuple(msg.saturated_joints) if msg.saturated else ()
        return None

    def on_kinematics_status(self, msg) -> str | None:
        if not np.isfinite(msg.min_singular_value):
            return "kinematics/status: min_singular_value not finite"
        self.inputs.sigma = float(msg.min_singular_value)
        self.inputs.nearest_singularity = str(msg.nearest_singularity)
        return None

    def markers(self) -> list[Marker]:
        self.changed = False
        return self.scene.markers(self.inputs)
