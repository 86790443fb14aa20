"""Fault injection figures (issue 6), real time at 100 Hz: kill -9 of the driver (time until
the controller reports stale input, and until control resumes after a restart), of the
controller (time until the driver applies damping; the arms' speeds afterwards), and of
the recorder (what the repaired bag lost). The tests assert the behaviour; this measures it.

    python bench/bench_faults.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import pathlib
import re
import shutil
import signal
import tempfile
import time

from common import write
from processes import Processes


def wait(probe, predicate, timeout: float, what: str) -> None:
    import rclpy

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rclpy.spin_once(probe, timeout_sec=0.005)
        if predicate():
            return
    raise RuntimeError(f"timed out waiting for {what}")


def log_time(text: str, fragment: str, after: float) -> float | None:
    """The wall-clock stamp of the first ROS log line containing ``fragment`` at or after ``after``."""
    for line in text.splitlines():
        match = re.search(r"\[(\d+\.\d+)\]", line)
        if fragment in line and match and float(match.group(1)) >= after:
            return float(match.group(1))
    return None


def one_run(work: pathlib.Path) -> dict:
    import numpy as np
    import rclpy
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from nao_coop_dynamics.bags.reader import iter_raw, verify
    from nao_coop_dynamics.bags.repair import repair
    from nao_coop_msgs.msg import ControllerStatus

    suite = Processes(work)
    rclpy.init()
    probe = Node("faults_probe")
    status: list[tuple[float, ControllerStatus]] = []
    joints: list[tuple[float, JointState]] = []
    probe.create_subscription(
        ControllerStatus, "controller/status", lambda m: status.append((time.monotonic(), m)), 100
    )
    probe.create_subscription(JointState, "joint_states", lambda m: joints.append((time.monotonic(), m)), 100)
    out: dict = {}
    try:
        suite.start("recorder", f"output:={work / 'bag'}")
        suite.start("kinematics")
        suite.start("controller")
        suite.start("sim_driver", "start_subscribers:=4")
        wait(probe, lambda: sum(not m.stale_input for _, m in status) > 100, 90, "the loop under control")

        # the driver killed: until the controller reports stale input
        suite.stop("sim_driver", signal.SIGKILL)
        killed = time.monotonic()
        last_state = joints[-1][0]
        wait(
            probe,
            lambda: any(m.stale_input and "no joint_states" in m.message for t, m in status if t > killed),
            10,
            "a stale-input status",
        )
        first = next((t, m) for t, m in status if t > killed and m.stale_input and "no joint_states" in m.message)
        out["driver_killed"] = {
            "stale_after_last_state_ms": 1e3 * (first[0] - last_state),
            "reported_missed_cycles": int(re.search(r"for (\d+) cycles", first[1].message)[1]),
        }
        restarted = time.monotonic()
        suite.start("sim_driver", "start_subscribers:=4", label="sim_driver_2")
        wait(probe, lambda: any(not m.stale_input for t, m in status if t > restarted), 60, "control again")
        out["driver_killed"]["control_again_after_restart_s"] = (
            next(t for t, m in status if t > restarted and not m.stale_input) - restarted
        )

        # the controller killed: until the driver applies damping; the arms afterwards
        time.sleep(1.0)
        killed_wall = time.time()
        killed = time.monotonic()
        suite.stop("controller", signal.SIGKILL)
        wait(probe, lambda: joints[-1][0] > killed + 4.0, 30, "4 s without a controller")
        noticed = log_time(suite.log("sim_driver_2"), "no command from the controller", killed_wall)
        velocity = np.array([m.velocity for t, m in joints if t > killed])
        position = np.array([m.position for t, m in joints if t > killed])
        out["controller_killed"] = {
            "damping_after_kill_ms": None if noticed is None else 1e3 * (noticed - killed_wall),
            "max_speed_rad_s": float(np.abs(velocity).max()),
            "max_speed_last_second_rad_s": float(np.abs(velocity[-100:]).max()),
            "largest_sag_rad": float(np.abs(position - position[0]).max()),
        }

        # the recorder killed: what the repaired bag holds
        killed_ns = time.time_ns()
        suite.stop("recorder", signal.SIGKILL)
        repair(work / "bag")
        contents = verify(work / "bag")
        last = max(t for _, _, t, _ in iter_raw(contents.mcap))
        out["recorder_killed"] = {"lost_before_kill_s": (killed_ns - last) * 1e-9, "messages_kept": contents.messages}
    finally:
        for label in list(suite.running):
            suite.stop(label)
        probe.destroy_node()
        rclpy.try_shutdown()
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    runs = []
    for k in range(args.repeat):
        work = pathlib.Path(tempfile.mkdtemp(prefix="nao_coop_faults_"))
        try:
            runs.append(one_run(work))
        finally:
            shutil.rmtree(work, ignore_errors=True)
        r = runs[-1]
        d, c, b = r["driver_killed"], r["controller_killed"], r["recorder_killed"]
        # None: the driver was already damping (a late command just before the kill)
        damping = "already damping" if c["damping_after_kill_ms"] is None else f"{c['damping_after_kill_ms']:.0f} ms"
        print(
            f"run {k}: driver killed -> stale input {d['stale_after_last_state_ms']:.0f} ms after the last state "
            f"({d['reported_missed_cycles']} cycles reported), control {d['control_again_after_restart_s']:.2f} s "
            f"after the restart; controller killed -> damping after {damping}, top "
            f"speed {c['max_speed_rad_s']:.2f} rad/s ({c['max_speed_last_second_rad_s']:.2f} in the last second), "
            f"sag {c['largest_sag_rad']:.2f} rad; recorder killed -> {b['lost_before_kill_s']:.2f} s lost, "
            f"{b['messages_kept']} messages kept"
        )
    print(f"wrote {write('faults', {'runs': runs, 'goal_stale_cycles': 3, 'goal_recorder_loss_s': 1.0})}")


if __name__ == "__main__":
    main()
