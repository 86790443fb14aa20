"""Writing a bag (bags/writer.py): what is written reads back (the project's reader and
rosbags), byte for byte at its log time, with metadata.yaml's counts; a bag that cannot be
written is one BagError line."""

from __future__ import annotations

import pathlib
import tempfile

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.qos import QoSProfile
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from nao_coop_dynamics.bags.format import message_definition, qos_records
from nao_coop_dynamics.bags.reader import iter_raw, mcap_file, read_messages, verify
from nao_coop_dynamics.bags.scene import type_hash
from nao_coop_dynamics.bags.writer import BagError, BagWriter


def _joint_state(names, values, sec):
    n = len(names)
    msg = JointState(name=names, position=values[:n], velocity=values[n : 2 * n], effort=values[2 * n :])
    msg.header.stamp.sec = sec
    return msg


QOS = qos_records([QoSProfile(depth=10)])
JS_HASH, S_HASH = type_hash("sensor_msgs/msg/JointState"), type_hash("std_msgs/msg/String")  # rosbags checks them
finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
# the suite's joint states: names, and as many positions, velocities and efforts (rosbags, which
# verify() reads the bag with too, takes an empty float64 array's padding otherwise than rclpy)
joint_states = st.integers(1, 4).flatmap(
    lambda n: st.builds(
        _joint_state,
        st.lists(st.text(st.characters(codec="utf-8", exclude_characters="\x00"), max_size=12), min_size=n, max_size=n),
        st.lists(finite, min_size=3 * n, max_size=3 * n),
        st.integers(0, 2**31 - 1),
    )
)


@settings(max_examples=15)
@given(
    messages=st.lists(
        st.tuples(st.sampled_from(["/joint_states", "/x/joint_states"]), st.integers(1, 2**62 - 1), joint_states),
        min_size=1,
        max_size=12,
        unique_by=lambda m: m[1],  # log times: any order, each once (the messages are looked up by it)
    ),
    chatter=st.lists(st.text(st.characters(codec="utf-8", exclude_characters="\x00"), max_size=20), max_size=3),
)
def test_what_is_written_reads_back(messages, chatter):
    with tempfile.TemporaryDirectory() as tmp:
        bag = BagWriter(pathlib.Path(tmp) / "run")
        for topic in ("/joint_states", "/x/joint_states"):
            bag.add_topic(topic, "sensor_msgs/msg/JointState", QOS, JS_HASH)
        bag.add_topic("/chatter", "std_msgs/msg/String", QOS, S_HASH)
        written = []
        for topic, log_ns, msg in messages:
            written.append((topic, log_ns, serialize_message(msg)))
        for k, text in enumerate(chatter):
            written.append(("/chatter", 2**62 + k, serialize_message(String(data=text))))
        for k, (topic, log_ns, data) in enumerate(written):
            bag.write(topic, log_ns, data)
            if k % 5 == 4:
                bag.flush()  # a chunk closed mid-run, as the recorder does
        directory = bag.close()
        contents = verify(directory)
        assert contents.messages == len(written)
        expected = {t: sum(w[0] == t for w in written) for t in ("/joint_states", "/x/joint_states", "/chatter")}
        assert contents.metadata_counts == expected  # every topic, with or without messages
        assert contents.counts == {t: n for t, n in expected.items() if n}
        raw = [(t, ts, d) for t, _, ts, d in iter_raw(mcap_file(directory))]
        assert sorted(raw) == sorted(written)
        decoded = {(t, ts): m for t, ts, m in read_messages(directory, {"/joint_states", "/x/joint_states"})}
        for topic, log_ns, msg in messages:
            back = decoded[(topic, log_ns)]
            assert list(back.name) == msg.name and list(back.effort) == list(msg.effort)
        info = yaml.safe_load((directory / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
        times = [w[1] for w in written]
        assert info["starting_time"]["nanoseconds_since_epoch"] == min(times)
        assert info["duration"]["nanoseconds"] == max(times) - min(times)


def test_a_topic_added_twice_is_one_channel_and_a_given_definition_is_the_schema(tmp_path):
    bag = BagWriter(tmp_path / "copy")
    recorded = message_definition("std_msgs/msg/String") + "# as recorded\n"
    first = bag.add_topic("/a", "std_msgs/msg/String", QOS, S_HASH, definition=recorded)
    assert bag.add_topic("/a", "std_msgs/msg/String", QOS, S_HASH) == first
    bag.add_topic("/b", "std_msgs/msg/String", QOS, S_HASH)  # the type's schema, registered once
    bag.write("/a", 5, serialize_message(String(data="x")))
    directory = bag.close({"source": "test"})
    assert bag.close() == directory  # a second close does nothing
    ((topic, type_name, log_ns, _, definition),) = list(iter_raw(mcap_file(directory), with_schema=True))
    assert (topic, type_name, log_ns, definition) == ("/a", "std_msgs/msg/String", 5, recorded)
    contents = verify(directory)
    assert contents.metadata_counts == {"/a": 1, "/b": 0}
    info = yaml.safe_load((directory / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["custom_data"] == {"source": "test"}


def test_an_empty_bag_is_a_bag(tmp_path):
    directory = BagWriter(tmp_path / "empty").close()
    assert verify(directory).messages == 0 and (directory / "empty_0.mcap").is_file()


def test_a_bag_that_cannot_be_written_is_one_line(tmp_path):
    (tmp_path / "used").mkdir()
    (tmp_path / "used" / "x").write_text("")
    with pytest.raises(BagError, match=r"bag directory .*used exists and is not empty"):
        BagWriter(tmp_path / "used")
    with pytest.raises(BagError, match=r"^cannot write the bag at /proc/nao_coop_bag: ") as error:
        BagWriter("/proc/nao_coop_bag")
    assert "\n" not in str(error.value) and error.value.__cause__ is None
    (tmp_path / "a_file").write_text("")
    with pytest.raises(BagError, match="cannot write the bag at"):
        BagWriter(tmp_path / "a_file" / "bag")
