"""Where a watching node's CPU goes (issue 26, item 3): the DDS floor of taking streams. The
suite runs in real time at 100 Hz (``nao-coop up engine:=exact scene:=false``); beside it,
bare processes that only hold subscriptions on a node no executor spins (as ros/batched_streams.py
holds a watching node's streams), raw, never taken: what Fast DDS and rmw spend receiving
the samples. Each process's utime + stime over WINDOW s, per 10 ms cycle:

- ``idle``: the bare process on a domain without the suite (its own threads);
- ``reliable``: joint_states, controller/status and kinematics/status (a scene node's streams),
  RELIABLE as the suite's readers;
- ``best_effort``: the same three BEST_EFFORT;
- the suite's own nodes over the same window, for scale.

    python bench/bench_dds_floor.py [--window 30]
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import time

from common import write
from processes import cpu_seconds

STREAMS = ("joint_states", "controller/status", "kinematics/status")


def holder(reliability: str) -> None:
    """The bare subscriber: STREAMS on an unspun node until SIGINT."""
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    from nao_coop_msgs.msg import ControllerStatus, KinematicsStatus

    rclpy.init()
    node = Node("dds_floor_holder")
    qos = QoSProfile(depth=10, reliability=getattr(ReliabilityPolicy, reliability.upper()))
    for topic, msg_type in zip(STREAMS, (JointState, ControllerStatus, KinematicsStatus)):
        node.create_subscription(msg_type, topic, lambda msg: None, qos, raw=True)
    try:
        signal.sigwait({signal.SIGINT, signal.SIGTERM})
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def per_cycle_us(pids: dict[str, int], window: float) -> dict[str, float]:
    before = {k: cpu_seconds(p) for k, p in pids.items()}
    time.sleep(window)
    return {k: 1e6 * (cpu_seconds(p) - before[k]) / (window * 100.0) for k, p in pids.items()}


def spawn(*args: str, env=None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, __file__, *args], env=env or os.environ)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--window", type=float, default=30.0)
    parser.add_argument("--holder", choices=("reliable", "best_effort"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.holder:
        holder(args.holder)
        return 0
    domain = random.randint(1, 50)
    idle_env = dict(os.environ, ROS_DOMAIN_ID=str(domain + 50))
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    up = subprocess.Popen(
        ["nao-coop", "up", "engine:=exact", "scene:=false"], stdout=subprocess.PIPE, text=True, start_new_session=True
    )
    nodes: dict[str, int] = {}
    holders = {}
    try:
        for line in up.stdout:
            if "(pid " in line:
                name = line.split("started ")[1].split(" ")[0]
                nodes[name] = int(line.split("(pid ")[1].split(")")[0])
            if "nodes running" in line:
                break
        holders = {
            "idle": spawn("--holder", "reliable", env=idle_env),
            "reliable": spawn("--holder", "reliable"),
            "best_effort": spawn("--holder", "best_effort"),
        }
        time.sleep(10.0)  # the loop under way, the holders matched
        figures = per_cycle_us({**{k: p.pid for k, p in holders.items()}, **nodes}, args.window)
    finally:
        for process in holders.values():
            process.send_signal(signal.SIGINT)
        up.send_signal(signal.SIGINT)
        for process in (*holders.values(), up):
            try:
                process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
    result = {"window_s": args.window, "cpu_per_cycle_us": figures, "streams": list(STREAMS)}
    result["per_stream_us"] = (figures["reliable"] - figures["idle"]) / len(STREAMS)
    for name, value in figures.items():
        print(f"{name:16s} {value:7.0f} us of CPU per 10 ms cycle")
    print(f"receiving one 100 Hz stream (reliable): {result['per_stream_us']:.0f} us per cycle")
    print(f"wrote {write('dds_floor', result)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
