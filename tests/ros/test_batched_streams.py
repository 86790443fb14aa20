"""ros/batched_streams.py: a batch holds every message in order (or the newest only), with its
DDS reception time; nothing wakes the executor between batches; a sample that cannot be read is
reported in one line and the rest is taken; not batched, a callback per message."""

from __future__ import annotations

import time

import pytest
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from nao_coop_kinematics.ros.batched_streams import BatchedStreams
from nao_coop_kinematics.ros.executors import make_executor

from .harness import wait_for

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


@pytest.fixture
def nodes():
    rclpy.init()
    try:
        yield Node("batch_publisher"), Node("batch_watcher")
    finally:
        rclpy.try_shutdown()


def wait_matched(publisher, count: int = 1) -> None:
    wait_for(lambda: publisher.get_subscription_count() >= count, 10, f"{count} matched subscribers")


def take_until(streams: BatchedStreams, predicate, timeout: float = 5.0) -> None:
    """The node's batches, taken until ``predicate``."""

    def taken() -> bool:
        streams.take_all()
        return bool(predicate())

    wait_for(lambda: bool(predicate()) or taken(), timeout, "the batch", period=0.02)


def test_a_batch_holds_every_message_in_order_with_its_reception_time(nodes):
    source, watcher = nodes
    reports: list = []
    streams = BatchedStreams(watcher, True, lambda kind, line: reports.append((kind, line)))
    every, newest, raw = [], [], []
    streams.subscribe(String, "chatter", lambda msg, info: every.append((msg.data, info)), QOS, with_info=True)
    streams.subscribe(String, "chatter", newest.append, QOS, latest_only=True)
    streams.subscribe(String, "chatter", raw.append, QOS, raw=True)
    publisher = source.create_publisher(String, "chatter", QOS)
    wait_matched(publisher, 3)
    before = time.time_ns()
    for k in range(20):
        publisher.publish(String(data=str(k)))
    after = time.time_ns()
    time.sleep(0.2)  # kept: time passes with no take_all, the behaviour under test
    assert not every and not newest  # nothing is taken before the batch
    take_until(streams, lambda: len(every) == 20)
    assert [data for data, _ in every] == [str(k) for k in range(20)]
    received = [info["received_timestamp"] for _, info in every]
    assert received == sorted(received) and before <= received[0] and received[-1] <= after + 10**9
    assert [m.data for m in newest] == ["19"]  # one message of the batch, the newest
    assert len(raw) == 20 and all(isinstance(b, bytes) for b in raw)
    assert not reports
    streams.close()


def test_no_executor_wakes_for_a_batched_stream(nodes):
    source, watcher = nodes
    streams = BatchedStreams(watcher, True, lambda kind, line: None)
    got: list = []
    streams.subscribe(String, "chatter", got.append, QOS)
    executor = make_executor("events")
    executor.add_node(watcher)
    publisher = source.create_publisher(String, "chatter", QOS)
    wait_matched(publisher)
    publisher.publish(String(data="x"))
    executor.spin_once(timeout_sec=0.3)
    assert not got  # the reader holds it until the node takes its batch
    take_until(streams, lambda: got)
    assert got[0].data == "x"
    executor.shutdown()
    streams.close()


def test_a_sample_that_cannot_be_read_is_reported_and_the_rest_taken(nodes):
    source, watcher = nodes
    reports: list = []
    streams = BatchedStreams(watcher, True, lambda kind, line: reports.append((kind, line)))
    newest: list = []
    streams.subscribe(JointState, "joint_states", newest.append, QOS, latest_only=True)
    publisher = source.create_publisher(JointState, "joint_states", QOS)
    wait_matched(publisher)
    publisher.publish(JointState(name=["a"], position=[1.0]))
    take_until(streams, lambda: newest)
    publisher.publish(b"\x00\x01\x00\x00\xff\xff\xff\x7f")  # a CDR header, then a string length of 2 GB
    take_until(streams, lambda: reports)
    assert len(newest) == 1 and len(reports) == 1
    kind, line = reports[0]
    assert kind == "joint_states/malformed" and "\n" not in line
    publisher.publish(JointState(name=["b"], position=[2.0]))
    take_until(streams, lambda: len(newest) == 2)
    assert newest[-1].name == ["b"]
    streams.close()


def test_not_batched_each_message_reaches_its_callback_on_the_executor(nodes):
    source, watcher = nodes
    streams = BatchedStreams(watcher, False, lambda kind, line: None)
    got: list = []
    streams.subscribe(String, "chatter", lambda msg, info: got.append((msg.data, info)), QOS, with_info=True)
    assert not streams.batched
    executor = make_executor("events")
    executor.add_node(watcher)
    publisher = source.create_publisher(String, "chatter", QOS)
    wait_matched(publisher)
    for k in range(3):
        publisher.publish(String(data=str(k)))
    deadline = time.monotonic() + 5
    while len(got) < 3 and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    assert got == [("0", None), ("1", None), ("2", None)]
    executor.shutdown()


def test_a_batched_stream_follows_the_watchers_namespace_and_remapping():
    rclpy.init(args=["--ros-args", "-r", "chatter:=remapped"])
    try:
        watcher = Node("batch_watcher", namespace="/arm")
        streams = BatchedStreams(watcher, True, lambda kind, line: None)
        streams.subscribe(String, "chatter", lambda msg: None, QOS)
        assert streams.streams[0].subscription.topic_name == "/arm/remapped"
        streams.close()
    finally:
        rclpy.try_shutdown()
