"""``ros2 run nao_coop_dynamics replay BAG``: plays a bag's topics with their original timing.

Parameters: ``rate`` (time factor, 2.0 plays twice as fast), ``topics`` (only these; empty:
all), ``loop`` (start again at the end). Messages go out as the recorded bytes, with the
QoS durability each topic was recorded with. The node exits at the end unless looping.
"""

from __future__ import annotations

import pathlib
import sys
import time

import rclpy
import yaml
from mcap.reader import make_reader
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from nao_coop_dynamics.bags.reader import BagFormatError, iter_raw, mcap_file, message_class, upgraded
from nao_coop_kinematics.ros.parameters import Parameters


def _latched_topics(path) -> set[str]:
    latched = set()
    with open(path, "rb") as stream:
        summary = make_reader(stream).get_summary()
    for channel in summary.channels.values() if summary else []:
        try:
            profiles = yaml.safe_load(channel.metadata.get("offered_qos_profiles", "")) or []
        except yaml.YAMLError:
            profiles = []
        if any(p.get("durability") == "transient_local" for p in profiles if isinstance(p, dict)):
            latched.add(channel.topic)
    return latched


class Replay(Node):
    def __init__(self, bag: str):
        super().__init__("replay")
        v = self.values = Parameters(self).declare_node(__file__)  # nodes/replay.yaml
        self.rate, self.loop, self.wait_for = v.rate, v.loop, v.wait_for_subscribers
        self.topics = set(v.topics) - {""}
        try:
            path = mcap_file(pathlib.Path(bag))
            raw = (r for r in iter_raw(path, with_schema=True) if not self.topics or r[0] in self.topics)
            self.records = list(upgraded(raw))  # a bag of older message definitions plays as today's
            latched = _latched_topics(path)
        except BagFormatError as error:
            raise ValueError(str(error)) from None
        self.records.sort(key=lambda r: r[2])
        self.publishers_by_topic = {}
        for topic, type_name, _, _ in self.records:
            if topic not in self.publishers_by_topic:
                durability = DurabilityPolicy.TRANSIENT_LOCAL if topic in latched else DurabilityPolicy.VOLATILE
                qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=durability)
                self.publishers_by_topic[topic] = self.create_publisher(message_class(type_name), topic, qos)
        self.get_logger().info(
            f"replaying {len(self.records)} messages on {len(self.publishers_by_topic)} topics at x{self.rate:g}"
        )

    def play(self) -> int:
        deadline = time.monotonic() + 30.0
        while (
            self.wait_for
            and time.monotonic() < deadline
            and rclpy.ok()
            and any(
                publisher.get_subscription_count() < self.wait_for for publisher in self.publishers_by_topic.values()
            )
        ):
            time.sleep(0.05)
        short = [t for t, pub in self.publishers_by_topic.items() if pub.get_subscription_count() < self.wait_for]
        if short:  # said, not silent: a test or a user waiting 30 s should know what for
            self.get_logger().warning(
                f"playing after 30 s with fewer than {self.wait_for} subscribers on {', '.join(sorted(short))}"
            )
        time.sleep(0.2 if self.wait_for else 0.0)  # matched is not yet reliable delivery: a short grace
        while rclpy.ok():
            if not self.records:
                return 0
            start_log, start_wall = self.records[0][2], time.monotonic()
            for topic, _, log_time, data in self.records:
                due = start_wall + (log_time - start_log) * 1e-9 / self.rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                if not rclpy.ok():
                    return 0
                self.publishers_by_topic[topic].publish(data)
            if not self.loop:
                return 0
        return 0


def main(args=None) -> int:
    argv = sys.argv[1:] if args is None else args
    positional = (
        [a for a in argv[: argv.index("--ros-args")] if not a.startswith("-")]
        if "--ros-args" in argv
        else [a for a in argv if not a.startswith("-")]
    )
    if len(positional) != 1:
        print("usage: replay BAG [--ros-args -p rate:=1.0 -p topics:=[...] -p loop:=false]", file=sys.stderr)
        return 2
    rclpy.init(args=argv)  # SIGINT and SIGTERM shut the context down: play() then stops
    try:
        node = Replay(positional[0])
    except ValueError as error:
        print(f"replay: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        code = node.play()
        time.sleep(0.5)  # let the last messages leave
    except KeyboardInterrupt:
        code = 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == "__main__":
    raise SystemExit(main())
