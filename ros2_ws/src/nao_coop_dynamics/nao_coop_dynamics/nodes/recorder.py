"""``ros2 run nao_coop_dynamics recorder``: records the suite's topics into a rosbag2 directory.

``bags/<name>_<time>/`` by default, or the ``output`` parameter: metadata.yaml (version 9)
and one MCAP file (profile ros2, ros2msg schemas with their dependencies, cdr messages,
QoS profiles and type hashes in the channel metadata). Messages are kept as raw bytes
(no decoding on the hot path), taken in batches every ``batch_period`` (ros/batched_streams.py:
one wake-up per batch, not per message, with each message's DDS reception time as its log
time); chunks are flushed every ``flush_period`` so that a killed
recorder loses at most that much and a batch (SIGINT and SIGTERM lose nothing: the last batch
is taken at the stop). A topic is subscribed to once a publisher shows its type.
"""

from __future__ import annotations

import datetime
import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from nao_coop_dynamics.bags.format import qos_records
from nao_coop_dynamics.bags.reader import message_class
from nao_coop_dynamics.bags.suite_topics import LATCHED_TOPICS, SUITE_TOPICS, SUITE_TYPES
from nao_coop_dynamics.bags.writer import BagError, BagWriter
from nao_coop_kinematics.ros.batched_streams import BatchedStreams
from nao_coop_kinematics.ros.parameters import Parameters
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.throttled_log import ThrottledLog


class Recorder(Node):
    def __init__(self):
        super().__init__("recorder")
        p = self.params = Parameters(self)
        # nodes/recorder.yaml; the topics' default is SUITE_TYPES'
        v = self.values = p.declare_node(__file__, defaults={"topics": SUITE_TOPICS})
        output, name, self.wanted, self.flush_period = v.output, v.name, list(v.topics), v.flush_period
        batch_period = v.batch_period
        if not output:
            output = f"bags/{name}_{datetime.datetime.now().strftime('%Y%m%d_%H%M%S')}"
        self.log = ThrottledLog(self)
        self.streams = BatchedStreams(self, batch_period > 0, self.log.warn)
        self.batch: list[tuple[int, str, bytes]] = []
        self.subscribed: set[str] = set()  # including those whose type is not installed
        self.types: dict[str, str] = {}
        self.failed = False
        try:
            self.bag = BagWriter(output)
        except BagError as error:
            raise ValueError(str(error)) from None
        try:
            for topic in self.wanted:
                if topic in SUITE_TYPES:
                    self.subscribe(self.resolved(topic), SUITE_TYPES[topic], topic in LATCHED_TOPICS)
            self.create_timer(0.1, self.discover)
            self.create_timer(self.flush_period, self.flush)
            if batch_period > 0:
                self.create_timer(batch_period, self.write_batch, clock=Clock(clock_type=ClockType.STEADY_TIME))
            self.get_logger().info(f"recording to {self.bag.directory}")
        except BaseException:
            # a signal while starting, once the readers are in the graph (rclpy's first log line
            # alone takes tens of ms): SIGINT's KeyboardInterrupt, or an error of the context
            # SIGTERM shut down. The runner never gets this node to close: finish the bag here
            # with what the readers already hold
            self.close()
            raise

    def resolved(self, topic: str) -> str:
        return self.resolve_topic_name(topic)

    def discover(self) -> None:
        for topic in self.wanted:
            full = self.resolved(topic)
            if full in self.subscribed:
                continue
            publishers = self.get_publishers_info_by_topic(full)
            if publishers:
                latched = any(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
                self.subscribe(full, publishers[0].topic_type, latched)

    def subscribe(self, full: str, type_name: str, latched: bool) -> None:
        try:
            cls = message_class(type_name)
        except (ImportError, AttributeError, ValueError):
            self.get_logger().error(f"cannot record {full}: type {type_name} is not installed")
            self.subscribed.add(full)
            return
        qos = QoSProfile(
            depth=1000,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
        )
        self.types[full] = type_name
        self.subscribed.add(full)
        self.streams.subscribe(
            cls, full, lambda data, info, t=full: self.on_message(t, data, info), qos, raw=True, with_info=True
        )

    def register(self, topic: str) -> None:
        """The channel, on the first message: the publishers' QoS and type hash from the graph
        (none when the graph is gone: a first message in the last batch, taken at the stop)."""
        try:
            publishers = self.get_publishers_info_by_topic(topic)
        except Exception:  # noqa: BLE001 - rclpy's context already shut down (SIGINT)
            publishers = []
        type_hash = str(publishers[0].topic_type_hash) if publishers else ""
        self.bag.add_topic(topic, self.types[topic], qos_records([p.qos_profile for p in publishers]), type_hash)

    def on_message(self, topic: str, data: bytes, info: dict | None) -> None:
        if info is None:  # not batched: it has just arrived
            self.write(topic, time.time_ns(), data)
        else:  # when DDS received it: a batch is taken later
            self.batch.append((info["received_timestamp"], topic, data))

    def write_batch(self) -> None:
        """What arrived since the last batch, written in the order of reception over all topics."""
        self.streams.take_all()
        self.batch.sort(key=lambda item: item[0])
        for received, topic, data in self.batch:
            self.write(topic, received, data)
        self.batch.clear()

    def write(self, topic: str, log_time: int, data: bytes) -> None:
        if self.failed:
            return
        if topic not in self.bag.channels:
            self.register(topic)
        try:
            self.bag.write(topic, log_time, data)
        except BagError as error:
            self.fail(error)

    def flush(self) -> None:
        if self.failed:
            return
        try:
            self.bag.flush()
        except BagError as error:
            self.fail(error)

    def fail(self, error: Exception) -> None:
        # a full disk or a lost mount: stop writing (each write would fail again), keep the
        # node up so that the failure is visible; the control loop does not depend on it
        self.failed = True
        self.get_logger().error(f"recording stopped: {error}")

    def close(self) -> None:
        try:
            self.write_batch()  # what arrived since the last batch
        except Exception as error:  # noqa: BLE001 - the bag must still be finished
            print(f"recorder: the last batch could not be written ({error}); the rest is kept", flush=True)
        self.streams.close()
        try:
            path = self.bag.close()
            print(f"recorder: wrote {path} ({sum(self.bag.counts.values())} messages)", flush=True)
        except (OSError, ValueError) as error:
            print(
                f"recorder: could not finish the bag: {error}; what was written is kept: "
                f"`nao-coop bag repair {self.bag.directory}` rebuilds its summary and metadata.yaml",
                flush=True,
            )


def main(args=None) -> int:
    return run_node(Recorder, args)


if __name__ == "__main__":
    raise SystemExit(main())
