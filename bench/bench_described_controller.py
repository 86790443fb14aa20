"""The controller's cycle in-process on a described robot (issue 25's goal for Baxter: <= 80 us
in the composed layout at 100 Hz), as bench_loop.py measures NAO's: the Controller node built in
this process with ``robot:=NAME``, fed the demo path's states as serialized joint_states (what
its raw subscription takes) through ``intake.delivered``, the path buffered as its reference,
each call timed, its command and status published to a matched subscriber. The parts, in the
same run: the law (control/pair_cycle.py) and the compiled kernel call alone.

    python bench/bench_described_controller.py [--quick]
"""

from __future__ import annotations

import gc
import os
import sys
import time

import numpy as np
from common import write

QUICK = "--quick" in sys.argv
ROBOTS = ["so101_pair", "baxter"]
SECONDS = 2.0 if QUICK else 6.0
RATE = 100.0


def percentiles(samples: list[float]) -> dict:
    a = np.asarray(samples) * 1e6
    return {"p50_us": float(np.percentile(a, 50)), "p99_us": float(np.percentile(a, 99)), "mean_us": float(a.mean())}


def measure(name: str) -> dict:
    import rclpy
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    from nao_coop_dynamics.nodes.controller import Controller
    from nao_coop_kinematics.planning.pair_demo_path import demo_path
    from nao_coop_kinematics.ros.qos import STREAM
    from nao_coop_kinematics.ros.stamps import to_stamp
    from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_described_robot
    from nao_coop_msgs.msg import ClosedChainState, ControllerStatus, EffortCommand

    robot = load_described_robot(name)
    scheme = robot.parse(default_scheme(robot))
    path = demo_path(robot.pair, scheme.joints, SECONDS, 0.1, RATE)
    rclpy.init(args=["--ros-args", "-p", f"robot:={name}", "-p", "max_input_age:=3600.0"])
    try:
        node = Controller()
        node.get_logger().info("in-process cycle benchmark")  # rclpy's first log is slow
        listener = rclpy.create_node("bench_listener")
        got = {"commands": 0}
        listener.create_subscription(
            EffortCommand, "controller/commands", lambda m: got.update(commands=got["commands"] + 1), STREAM
        )
        listener.create_subscription(ControllerStatus, "controller/status", lambda m: None, STREAM)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and (
            node.command_pub.get_subscription_count() < 1 or node.status_pub.get_subscription_count() < 1
        ):
            rclpy.spin_once(listener, timeout_sec=0.05)
        names, flags = list(robot.joint_names), [j in scheme.joints for j in range(robot.n)]
        t0 = time.time()  # the stamps on the node's clock (max_input_age widened above)
        for k in range(len(path.t)):
            stamp = to_stamp(t0 + float(path.t[k]))
            msg = ClosedChainState(stamp=stamp, name=names, position=path.q[k].tolist(), actuated=flags)
            msg.velocity, msg.acceleration = path.qd[k].tolist(), path.qdd[k].tolist()
            node.on_reference(msg)
        states = []
        for k in range(len(path.t)):
            state = JointState(name=names, position=path.q[k].tolist(), velocity=path.qd[k].tolist())
            state.header.stamp = to_stamp(t0 + float(path.t[k]))
            states.append(serialize_message(state))
        gc.collect()
        gc.freeze()  # as run_node does
        cycle = []
        for data in states:
            start = time.perf_counter()
            node.intake.delivered(data)
            cycle.append(time.perf_counter() - start)
        law, kernel, gains = [], [], (node.params.get("kp"), node.params.get("kd"))
        k = len(path.t) // 2
        reference = (path.q[k], path.qd[k], path.qdd[k])
        native, a, z = node.law.law.kernel.native, list(scheme.joints), np.zeros(robot.n)
        for _ in range(len(states)):
            start = time.perf_counter()
            node.law.cycle(path.q[k], path.qd[k], reference, scheme, *gains)
            law.append(time.perf_counter() - start)
            start = time.perf_counter()
            native.command(path.q[k], path.qd[k], *reference, a, *gains, z, z)
            kernel.append(time.perf_counter() - start)
        health = node.health.report()
        commanded = got["commands"]
        listener.destroy_node()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    return {
        "robot": name,
        "joints": robot.n,
        "mobility": robot.m,
        "cycles": len(cycle),
        "health": health,
        "commands_received": commanded,
        "cycle": percentiles(cycle),
        "part_law": percentiles(law),
        "part_compiled_kernel": percentiles(kernel),
    }


def main() -> None:
    os.environ.setdefault("ROS_DOMAIN_ID", "84")  # a domain of its own: no other node answers
    runs = [measure(name) for name in ROBOTS]
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for r in runs:
        c, law, kernel = r["cycle"], r["part_law"], r["part_compiled_kernel"]
        print(
            f"{r['robot']} ({r['joints']} joints, m {r['mobility']}): cycle in-process p50 {c['p50_us']:.0f} us, "
            f"p99 {c['p99_us']:.0f} us over {r['cycles']} cycles (goal for Baxter <= 80 us); the law "
            f"{law['p50_us']:.0f} us, its compiled kernel {kernel['p50_us']:.0f} us; "
            f"{r['commands_received']} commands received"
        )
    print(f"wrote {write('described_controller', {'quick': QUICK, 'load_average': os.getloadavg(), 'runs': runs})}")


if __name__ == "__main__":
    main()
