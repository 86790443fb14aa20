"""The rosbag2 format (bags/format.py): a type's ros2msg schema with each dependency once, the
field types a definition depends on, QoS as rosbag2 writes it, and metadata.yaml's counts."""

from __future__ import annotations

import pathlib

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.duration import Duration, Infinite
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosbags.typesys import get_types_from_msg

from nao_coop_dynamics.bags.format import (
    INFINITE,
    SEPARATOR,
    dump_metadata,
    dump_qos,
    field_types,
    message_definition,
    metadata,
    qos_records,
)
from nao_coop_dynamics.bags.reader import iter_raw, mcap_file

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


def test_field_types_are_the_message_fields_only():
    definition = "\n".join(
        [
            "# a comment: Header is not a field here",
            "Header header",
            "string<=8 label  # a bounded string",
            "float64[] values",
            "geometry_msgs/Point[3] corners",
            "geometry_msgs/msg/Pose pose",
            "SchemeInfo[<=4] schemes",
            "uint8 MODE_A = 1",
            'string NAME="x"',
            "int32 count 7",
            "",
        ]
    )
    assert field_types(definition, "nao_coop_msgs") == [
        "std_msgs/msg/Header",
        "geometry_msgs/msg/Point",
        "geometry_msgs/msg/Pose",
        "nao_coop_msgs/msg/SchemeInfo",
    ]


@pytest.mark.parametrize(
    "type_name",
    ["sensor_msgs/msg/JointState", "nao_coop_msgs/msg/ControllerStatus", "visualization_msgs/msg/MarkerArray"],
)
def test_a_definition_holds_each_dependency_once_and_parses(type_name):
    text = message_definition(type_name)
    dependencies = [line.removeprefix("MSG: ") for line in text.splitlines() if line.startswith("MSG: ")]
    assert len(dependencies) == len(set(dependencies)) and text.count(SEPARATOR) == len(dependencies)
    assert text.endswith("\n") and not text.startswith(SEPARATOR)
    # every type any part refers to is among them: the schema is complete
    parts = text.split(SEPARATOR + "\n")
    for part in parts[1:]:
        head, body = part.split("\n", 1)
        name = head.removeprefix("MSG: ")
        for needed in field_types(body, name.split("/")[0]):
            assert needed.replace("/msg/", "/") in dependencies, (name, needed)
    assert type_name in get_types_from_msg(text, type_name)  # rosbags reads it as ros2 bag does


def test_the_sample_s_unchanged_types_carry_the_installed_definition():
    recorded = {t: d for _, t, _, _, d in iter_raw(mcap_file(SAMPLE), with_schema=True)}
    for type_name in ("sensor_msgs/msg/JointState", "rosgraph_msgs/msg/Clock"):
        assert recorded[type_name] == message_definition(type_name)


def test_an_unknown_type_is_named():
    with pytest.raises(FileNotFoundError, match="no .msg file for nao_coop_msgs/msg/NoSuchType"):
        message_definition("nao_coop_msgs/msg/NoSuchType")


def test_qos_as_rosbag2_writes_it():
    profile = QoSProfile(
        depth=7,
        history=HistoryPolicy.KEEP_LAST,
        reliability=ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
        deadline=Duration(seconds=1, nanoseconds=500_000_000),
        lifespan=Infinite,
    )
    (record,) = qos_records([profile])
    assert record == {
        "history": "keep_last",
        "depth": 7,
        "reliability": "best_effort",
        "durability": "transient_local",
        "deadline": {"sec": 1, "nsec": 500_000_000},
        "lifespan": INFINITE,  # as rmw's infinite duration, which rosbag2 writes
        "liveliness": "system_default",
        "liveliness_lease_duration": {"sec": 0, "nsec": 0},  # the default: rmw's own
        "avoid_ros_namespace_conventions": False,
    }
    assert yaml.safe_load(dump_qos([record])) == [record]
    assert qos_records([]) == []


counts = st.dictionaries(st.sampled_from(["/a", "/b", "/joint_states", "/x/y"]), st.integers(0, 10**6))


@settings(max_examples=50)
@given(counts=counts, start=st.integers(0, 2**62), length=st.integers(-(10**9), 10**12))
def test_metadata_counts_add_up_and_read_back(counts, start, length):
    topics = [{"name": n, "type": "std_msgs/msg/String", "qos": [], "hash": f"RIHS01_{n}"} for n in counts]
    info = yaml.safe_load(dump_metadata(metadata("b_0.mcap", topics, counts, start, start + length)))
    bag = info["rosbag2_bagfile_information"]
    assert bag["version"] == 9 and bag["storage_identifier"] == "mcap" and bag["ros_distro"] == "jazzy"
    assert bag["message_count"] == sum(counts.values()) == bag["files"][0]["message_count"]
    assert bag["duration"]["nanoseconds"] == max(0, length) == bag["files"][0]["duration"]["nanoseconds"]
    assert bag["starting_time"]["nanoseconds_since_epoch"] == start
    assert {t["topic_metadata"]["name"]: t["message_count"] for t in bag["topics_with_message_count"]} == counts
    assert all(t["topic_metadata"]["serialization_format"] == "cdr" for t in bag["topics_with_message_count"])
    assert bag["relative_file_paths"] == ["b_0.mcap"] and bag["custom_data"] is None


def test_custom_data_is_kept():
    info = metadata("b_0.mcap", [], {}, 0, 0, {"repaired_by": "nao-coop bag repair"})
    assert info["rosbag2_bagfile_information"]["custom_data"] == {"repaired_by": "nao-coop bag repair"}
