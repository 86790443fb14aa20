"""Soak (issue 6): the whole suite in real time at 100 Hz for 10 minutes, recorded.

The arms move all the time (a joint_trajectory goal every 1.5 s, out and back) and the
scheme is switched every 30 s (Table 2 no. 4 <-> 41). Measured: the resident memory of each
node (growth from the end of the first minute to the end; goal <= 10 %), the closure
residual of every passive-joint solution and reference sample (goal < 1e-9), and the bag
against what the nodes published (each prints its counts at shutdown; goal: nothing lost).

    python bench/bench_soak.py [--minutes 10] [--composed]

``--composed`` runs the driver and the controller in one process (``control_loop``: in real time
they hand each other their messages in-process, and publish them for the others).
"""

from __future__ import annotations

import argparse
import pathlib
import re
import shutil
import tempfile
import time

from common import write
from processes import Processes

NODES = ["recorder", "scheme_manager", "controller", "kinematics", "sim_driver"]
COMPOSED = ["recorder", "scheme_manager", "kinematics", "control_loop"]


def rss_kib(pid: int) -> int:
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--composed", action="store_true", help="the driver and the controller in one process")
    args = parser.parse_args()
    nodes = COMPOSED if args.composed else NODES
    import numpy as np
    import rclpy
    from builtin_interfaces.msg import Duration
    from rclpy.node import Node
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from nao_coop_dynamics.bags.reader import read_messages, verify
    from nao_coop_msgs.msg import ActuationScheme
    from nao_coop_msgs.srv import SetScheme

    work = pathlib.Path(tempfile.mkdtemp(prefix="nao_coop_soak_"))
    bag = work / "soak"
    suite = Processes(work)
    processes = suite.running
    overrides = {
        "recorder": [f"output:={bag}"],
        "kinematics": ["demo_moves:=0"],
        "sim_driver": ["start_subscribers:=5"],
        "control_loop": ["start_subscribers:=5"],
    }
    rclpy.init()
    probe = Node("soak_probe")
    scheme: list[ActuationScheme] = []
    joints: list[JointState] = []
    probe.create_subscription(
        ActuationScheme,
        "actuation_scheme",
        scheme.append,
        rclpy.qos.QoSProfile(depth=10, durability=rclpy.qos.DurabilityPolicy.TRANSIENT_LOCAL),
    )
    probe.create_subscription(JointState, "joint_states", lambda m: joints.__setitem__(slice(None), [m]), 10)
    goals = probe.create_publisher(JointTrajectory, "kinematics/joint_trajectory", 10)
    client = probe.create_client(SetScheme, "scheme_manager/set_scheme")
    memory: dict[str, list[tuple[float, int]]] = {}
    switches = {"ok": 0, "refused": 0}
    try:
        for name in nodes:
            suite.start(name, *overrides.get(name, []))
            if name == "kinematics":
                # the driver's first step waits for its own subscribers only: let the other
                # matches (the recorder with every publisher) settle first
                deadline = time.monotonic() + 60
                # composed, the controller starts with the driver, after this
                expected = {"recorder", "scheme_manager", "kinematics"} | (set() if args.composed else {"controller"})
                while time.monotonic() < deadline and not expected <= set(probe.get_node_names()):
                    rclpy.spin_once(probe, timeout_sec=0.1)
                time.sleep(3.0)
        deadline = time.monotonic() + 60
        while not joints and time.monotonic() < deadline:
            rclpy.spin_once(probe, timeout_sec=0.1)
        if not joints:
            raise RuntimeError(f"the suite did not start: see {work}")
        grasp = np.array(joints[0].position)
        names = list(joints[0].name)
        start = time.monotonic()
        next_goal, next_switch, next_sample, move = start, start + 30.0, start, 0
        pending = None
        while time.monotonic() - start < args.minutes * 60:
            rclpy.spin_once(probe, timeout_sec=0.01)
            now = time.monotonic()
            if now >= next_goal and scheme:
                actuated = set(scheme[-1].actuated_joint_names)
                offset = 0.15 if move % 2 == 0 else 0.0
                positions = [g + (offset if n in actuated else 0.0) for n, g in zip(names, grasp)]
                goals.publish(
                    JointTrajectory(
                        joint_names=names,
                        points=[
                            JointTrajectoryPoint(
                                positions=positions, time_from_start=Duration(sec=1, nanosec=400_000_000)
                            )
                        ],
                    )
                )
                move += 1
                next_goal += 1.5
            if now >= next_switch and pending is None:
                target = "41" if scheme and scheme[-1].paper_number == 4 else "4"
                pending = client.call_async(SetScheme.Request(scheme=target, activate_asap=True))
                next_switch += 30.0
            if pending is not None and pending.done():
                switches["ok" if pending.result().ok else "refused"] += 1
                pending = None
            if now >= next_sample:
                for name, process in processes.items():
                    if process.poll() is not None:
                        raise RuntimeError(f"{name} exited with {process.returncode}: see {work}")
                    memory.setdefault(name, []).append((now - start, rss_kib(process.pid)))
                next_sample += 10.0
    finally:
        # publishers first, the recorder last (it drains what is in flight)
        first = ("control_loop", "kinematics") if args.composed else ("sim_driver", "kinematics", "controller")
        for name in first + ("scheme_manager", "recorder"):
            if name == "recorder":
                time.sleep(1.0)
            suite.stop(name)
        probe.destroy_node()
        rclpy.try_shutdown()

    published: dict[str, int] = {}
    for name in nodes:
        for topic, count in re.findall(r"published (\S+) (\d+)", suite.log(name)):
            published[topic] = published.get(topic, 0) + int(count)
    contents = verify(bag)
    recorded = {topic: contents.counts.get(topic, 0) for topic in published if topic != "/diagnostics"}
    lost = {topic: published[topic] - recorded[topic] for topic in recorded}
    worst_status = worst_reference = 0.0
    invalid = 0
    for topic, _, msg in read_messages(bag, {"/kinematics/status", "/reference"}):
        if topic == "/reference":
            worst_reference = max(worst_reference, msg.closure_residual)
        elif msg.valid:
            worst_status = max(worst_status, msg.closure_residual)
        else:
            invalid += 1
    growth = {}
    for name, series in memory.items():
        after_minute = next((kib for t, kib in series if t >= 60.0), series[0][1])
        growth[name] = {
            "rss_after_1_min_kib": after_minute,
            "rss_end_kib": series[-1][1],
            "growth": series[-1][1] / after_minute - 1.0,
        }
    result = {
        "minutes": args.minutes,
        "composed": args.composed,
        "memory": growth,
        "memory_series_kib": memory,
        "max_closure_residual_passive": worst_status,
        "max_closure_residual_reference": worst_reference,
        "invalid_passive_solutions": invalid,
        "published": published,
        "recorded": recorded,
        "lost": lost,
        "switches": switches,
        "goals": move,
        "goal_memory_growth": 0.10,
        "goal_residual": 1e-9,
    }
    for name, g in growth.items():
        print(
            f"{name:15s} RSS {g['rss_after_1_min_kib'] / 1024:7.1f} MiB after 1 min -> "
            f"{g['rss_end_kib'] / 1024:7.1f} MiB at the end ({100 * g['growth']:+.1f} %)"
        )
    print(
        f"closure residual: passive joints max {worst_status:.2e} ({invalid} invalid), reference max "
        f"{worst_reference:.2e}"
    )
    for topic in sorted(recorded):
        print(f"{topic:28s} published {published[topic]:7d} recorded {recorded[topic]:7d} lost {lost[topic]}")
    print(f"{move} goals, switches {switches}")
    print(f"wrote {write('soak_composed' if args.composed else 'soak', result)}")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
