"""``ros2 run nao_coop_kinematics scene``: the suite as markers, for Foxglove and RViz.

Publishes ``nao_coop/scene`` (visualization_msgs/MarkerArray) at ``rate`` (steady time, 30 Hz
by default) whenever an input changed, from the latest ``joint_states``, ``actuation_scheme``,
``controller/status`` and ``kinematics/status``: NAO's scene in its torso frame ``torso``
(:mod:`nao_coop_kinematics.viz.scene`), or a described pair's with its URDF's meshes in its base
link (``robot``, :mod:`nao_coop_kinematics.viz.pair_scene`); the markers carry the stamp of the
joint_states they show. Off the control path: nothing waits for it, and with ``batch_inputs``
(the default) it takes its inputs only when it publishes, the newest of each
(ros/batched_streams.py), instead of waking at every message of every cycle. With
``publish_robot_description: true`` (false by default: in the suite the kinematics node
publishes it) it also publishes ``robot_description`` (std_msgs/String, the URDF with the run's
object, transient local), for a scene node run on its own beside a replayed bag. A described
robot's node refuses another robot's ``robot_description`` in one line, and says when its
description's files change (ros/description_watch.py).
"""

from __future__ import annotations

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.object_box import grasped_box
from nao_coop_kinematics.ros.batched_streams import BatchedStreams
from nao_coop_kinematics.ros.description_watch import watch_description
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.marker_cdr import marker_array_cdr
from nao_coop_kinematics.ros.parameters import Parameters
from nao_coop_kinematics.ros.qos import LATCHED_IN, STREAM
from nao_coop_kinematics.ros.robot_description import publish_pair_description, publish_robot_description
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.scene_markers import SCENE_TOPIC, SceneTracker
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import suite_quantities
from nao_coop_kinematics.runtime.suite_robot import NaoRobot
from nao_coop_kinematics.viz.pair_scene import PairScene
from nao_coop_kinematics.viz.scene import FRAME_ID, Scene
from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, KinematicsStatus


class SceneNode(Node):
    def __init__(self):
        super().__init__("scene")
        p = self.params = Parameters(self)
        robot = p.declare_robot(__file__)  # NAO's or a described pair (runtime/suite_robot.py)
        v = self.values = p.declare_node(__file__, suite_quantities(robot))  # nodes/scene.yaml
        rate, batch, margin = v.rate, v.batch_inputs, v.singularity_margin
        self.log = ThrottledLog(self)
        watch_description(self, robot, self.log)
        self.health = Health(self, self.log)
        self.scene_pub = self.health.publisher(MarkerArray, SCENE_TOPIC, STREAM)
        # the kinematics node publishes robot_description in the suite; on its own (a replayed bag) this one can
        if isinstance(robot, NaoRobot):
            config, grasp, mass, sides = robot.config, v.grasp_nao, v.object_mass, v.object_sides
            model = build_model(config)
            try:
                box = grasped_box(model, config.from_nao(grasp), sides, mass)
            except ValueError as error:
                raise ValueError(f"object_sides: {error}") from None
            self.tracker = SceneTracker(Scene(config, model, box), config, margin)
            self.frame_id = FRAME_ID
            self.description_pub = publish_robot_description(p, self.health, config, grasp, mass, sides)
        else:
            p.refuse_nao_only(v, robot.name)
            scene = PairScene(robot.pair)
            self.tracker = SceneTracker(scene, robot, margin, robot.parse)
            self.frame_id = scene.frame_id
            self.description_pub = publish_pair_description(p, self.health, robot.pair)
        self.streams = BatchedStreams(self, batch, self.log.warn)
        for topic, msg_type, qos in (
            ("joint_states", JointState, STREAM),
            ("actuation_scheme", ActuationScheme, LATCHED_IN),
            ("controller/status", ControllerStatus, STREAM),
            ("kinematics/status", KinematicsStatus, STREAM),
        ):
            self.streams.subscribe(msg_type, topic, lambda msg, t=topic: self.on_input(t, msg), qos, latest_only=True)
        self.create_timer(1.0 / rate, self.publish, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def on_input(self, topic: str, msg) -> None:
        problem = self.tracker.update(topic, msg)
        if problem is not None:
            self.log.warn(f"{topic}/invalid", f"{problem} (message ignored)")

    def publish(self) -> None:
        self.streams.take_all()
        if not self.tracker.changed:
            return
        stamp = self.tracker.stamp if self.tracker.stamp is not None else self.get_clock().now().to_msg()
        # the bytes written directly: a tenth of building the messages and serializing them
        self.scene_pub.publish(marker_array_cdr(self.tracker.markers(), stamp.sec, stamp.nanosec, self.frame_id))

    def close(self) -> None:
        self.streams.close()


def main(args=None) -> int:
    return run_node(SceneNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
