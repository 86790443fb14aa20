"""``nao-coop bag scene BAG --out NEW``: a copy of a bag with the scene added.

Every message of BAG is copied as it is (same log times, QoS and type hashes); the scene
(``nao_coop/scene``, visualization_msgs/MarkerArray) is computed from the recorded
``joint_states``, ``actuation_scheme``, ``controller/status`` and ``kinematics/status`` as
the scene node would have published it: at ``rate`` in log time, whenever an input changed,
stamped with the joint_states it shows. ``robot_description`` (std_msgs/String, the URDF
with the run's object) is written once, at the start. Topics go in the namespace of the
recorded joint_states. BAG is only read.
"""

from __future__ import annotations

import json
import pathlib
from dataclasses import dataclass

from nao_coop_dynamics.bags.analysis import topic_key
from nao_coop_dynamics.bags.format import qos_records
from nao_coop_dynamics.bags.reader import BagFormatError, Decoder, iter_raw, mcap_file, read_metadata
from nao_coop_dynamics.bags.writer import BagWriter
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.suite_io import SuiteObject
from nao_coop_kinematics.model.urdf import robot_urdf
from nao_coop_kinematics.ros.scene_markers import (
    DESCRIPTION_TOPIC,
    INPUT_TOPICS,
    SCENE_TOPIC,
    SceneTracker,
    marker_array,
)
from nao_coop_kinematics.viz.scene import Scene

SCENE_TYPE = "visualization_msgs/msg/MarkerArray"
DESCRIPTION_TYPE = "std_msgs/msg/String"


@dataclass
class SceneAdded:
    out: pathlib.Path
    copied: int
    scenes: int
    scene_topic: str
    description_topic: str


def type_hash(type_name: str) -> str:
    """The RIHS01 hash of an installed message type (its rosidl .json type description)."""
    import os

    package, _, name = type_name.partition("/msg/")
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(":"):
        path = pathlib.Path(prefix) / "share" / package / "msg" / f"{name}.json"
        if path.is_file():
            hashes = json.loads(path.read_text())["type_hashes"]
            return next(h["hash_string"] for h in hashes if h["type_name"] == type_name)
    raise FileNotFoundError(f"no type description for {type_name} on AMENT_PREFIX_PATH")


def _namespace(topics: list[str]) -> str:
    joint_states = [t for t in topics if topic_key(t) == "joint_states"]
    if not joint_states:
        raise BagFormatError("the bag has no joint_states: there is nothing to show")
    return joint_states[0][: -len("joint_states")]  # "/" or "/ns/"


def add_scene(
    source: str | pathlib.Path,
    out: str | pathlib.Path,
    suite: SuiteObject,
    rate: float = 30.0,
    margin: float = 1e-2,
    config_file: str | None = None,
) -> SceneAdded:
    """Copy ``source`` to ``out`` with the scene and the robot description added.

    Args:
        source: a rosbag2 directory recorded by the suite (read only).
        out: the new bag's directory (must not exist, or be empty).
        suite: the run's grasp and object (``runtime.params_file.load_suite_object`` of its params file).
        rate: scene rate in log time [Hz].
        margin: singularity threshold the margin is shown against.
        config_file: the robot file (default ``config/nao_t14.yaml``).

    Returns:
        What was written. Raises BagFormatError for a bag that cannot be read or already
        has a scene, BagError for one that cannot be written.
    """
    from rclpy.qos import QoSProfile
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from nao_coop_kinematics.ros.qos import LATCHED, STREAM

    source = pathlib.Path(source)
    path = mcap_file(source)  # first: it says when the directory is not there
    info = read_metadata(source)
    topics = [t["topic_metadata"] for t in info["topics_with_message_count"]]
    names = [t["name"] for t in topics]
    namespace = _namespace(names)
    scene_topic, description_topic = namespace + SCENE_TOPIC, namespace + DESCRIPTION_TOPIC
    present = {scene_topic, description_topic} & set(names)
    if present:
        raise BagFormatError(f"{source}: already has {', '.join(sorted(present))}")
    config = load_robot_config(config_file)
    model = build_model(config)
    box = suite.box(config, model)
    tracker = SceneTracker(Scene(config, model, box), config, margin)

    records = sorted(iter_raw(path, with_schema=True), key=lambda r: r[2])
    definitions = {type_name: definition for _, type_name, _, _, definition in records}  # as recorded
    writer = BagWriter(out)
    try:
        for topic in topics:
            writer.add_topic(
                topic["name"],
                topic["type"],
                topic.get("offered_qos_profiles") or [],
                topic.get("type_description_hash", ""),
                definitions.get(topic["type"]),
            )
        writer.add_topic(
            description_topic, DESCRIPTION_TYPE, qos_records([QoSProfile(**_qos(LATCHED))]), type_hash(DESCRIPTION_TYPE)
        )
        writer.add_topic(scene_topic, SCENE_TYPE, qos_records([QoSProfile(**_qos(STREAM))]), type_hash(SCENE_TYPE))
        if not records:
            raise BagFormatError(f"{source}: no messages")
        period = round(1e9 / rate)
        next_tick = records[0][2]
        writer.write(description_topic, records[0][2], serialize_message(String(data=robot_urdf(config, box))))
        decoder = Decoder()
        copied = scenes = 0

        def emit_until(log_ns: int) -> None:
            nonlocal next_tick, scenes
            while next_tick <= log_ns:
                if tracker.changed and tracker.stamp is not None:
                    writer.write(
                        scene_topic, next_tick, serialize_message(marker_array(tracker.markers(), tracker.stamp))
                    )
                    scenes += 1
                next_tick += period

        for topic, type_name, log_ns, data, definition in records:
            emit_until(log_ns)
            writer.write(topic, log_ns, data)
            copied += 1
            key = topic_key(topic)
            if key in INPUT_TOPICS and topic.startswith(namespace):
                tracker.update(key, decoder(type_name, definition, data))  # a bad message is skipped, as the node does
        emit_until(records[-1][2] + period)
    finally:
        custom = dict(info.get("custom_data") or {})
        custom["nao_coop_scene"] = f"scene and robot_description added from {source.name} by nao-coop bag scene"
        writer.close(custom)
    return SceneAdded(
        out=writer.directory, copied=copied, scenes=scenes, scene_topic=scene_topic, description_topic=description_topic
    )


def _qos(profile) -> dict:
    return {
        "history": profile.history,
        "depth": profile.depth,
        "reliability": profile.reliability,
        "durability": profile.durability,
    }
