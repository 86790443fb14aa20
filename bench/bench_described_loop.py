"""The whole suite on a described robot in real time, composed (issue 25's goal for Baxter: >= 99.9 %
of the commands on time at 100 Hz): ``nao-coop demo --robot R`` as cli.demo.run_demo runs it
(recorder, scheme manager, kinematics node, scene node, and the driver with the controller in one
process), its live switch included, read back from its bag. Per run: commands on time (out before
the next step), the loop's rate (the driver's steps: a plant too slow for the machine steps
late), the joint_states -> command latency p50 / p99, the tracking error, and each
node's CPU per cycle (utime + stime over the joint_states recorded between the first state and
the stop). Several runs: these machines are shared, and one run's figure is noisy.

    python bench/bench_described_loop.py [--robot baxter] [--engine exact|mujoco] [--runs 3] [--seconds 7.5]
"""

from __future__ import annotations

import argparse
import os
import pathlib
import shutil
import tempfile
import time

import numpy as np
from common import write
from processes import TICK, cpu_seconds

GOAL_ON_TIME = 0.999


def one_run(root: pathlib.Path, robot: str, engine: str, seconds: float) -> dict:
    from dataclasses import asdict

    from nao_coop_dynamics.bags.analysis import summarize
    from nao_coop_dynamics.bags.reader import read_messages
    from nao_coop_dynamics.cli.demo import robot_switch, run_demo, run_paths

    marks: dict[str, tuple[int, dict[str, float]]] = {}

    def watch(phase: str, pids: dict[str, int]) -> None:
        marks[phase] = (time.time_ns(), {name: cpu_seconds(pid) for name, pid in pids.items()})

    work = pathlib.Path(tempfile.mkdtemp(prefix="nao_coop_described_loop_"))
    load = os.getloadavg()[0]
    try:
        run_demo(
            root,
            seconds_before_switch=2.5,
            total=seconds,
            switch_to=robot_switch(robot),
            out=work / "run",
            engine=engine,
            watch=watch,
            compose=True,
            robot=robot,
        )
        messages = list(read_messages(run_paths(work / "run")["bag"]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    run = asdict(summarize(messages, rate_hz=100.0))
    (t0, cpu0), (t1, cpu1) = marks["running"], marks["stopping"]
    cycles = sum(1 for topic, t, _ in messages if topic.endswith("/joint_states") and t0 <= t <= t1)
    return {
        "load_average_1min_at_start": load,
        "loop_rate_hz": run["loop_rate_hz"],
        "states": sum(1 for topic, _, _ in messages if topic.endswith("/joint_states") and "passive" not in topic),
        "commands": run["commands"],
        "on_time_share": run["on_time_share"],
        "answered_share": run["answered_share"],
        "latency_p50_ms": run["latency_p50_ms"],
        "latency_p99_ms": run["latency_p99_ms"],
        "tracking_error_rms_rad": run["tracking_error_rms"],
        "tracking_error_max_rad": run["tracking_error_max"],
        "cpu_resolution_us_per_cycle": 1e6 / TICK / max(cycles, 1),
        "cpu_us_per_cycle": {name: 1e6 * (cpu1[name] - cpu0[name]) / max(cycles, 1) for name in cpu0},
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--robot", default="baxter", help="a described robot (config/robots/NAME.yaml) or file")
    parser.add_argument("--engine", default="exact", choices=("exact", "mujoco"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=7.5, help="seconds per run (the demo: 7.5)")
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parents[1]
    # a domain of its own: another suite on this machine would mix in
    os.environ.setdefault("ROS_DOMAIN_ID", str(60 + os.getpid() % 40))
    runs = []
    for k in range(args.runs):
        r = one_run(root, args.robot, args.engine, args.seconds)
        runs.append(r)
        cpu = ", ".join(f"{name} {us:.0f}" for name, us in r["cpu_us_per_cycle"].items())
        print(
            f"{args.robot} composed, {args.engine}, run {k + 1}: loop {r['loop_rate_hz']:.1f} Hz, {r['states']} "
            f"states, {r['commands']} commands, "
            f"{100 * r['on_time_share']:.2f} % on time (goal >= {100 * GOAL_ON_TIME:.1f} %), latency p50 "
            f"{r['latency_p50_ms']:.2f} ms p99 {r['latency_p99_ms']:.2f} ms, tracking rms "
            f"{1e3 * r['tracking_error_rms_rad']:.2f} mrad max {1e3 * r['tracking_error_max_rad']:.2f} mrad, "
            f"load {r['load_average_1min_at_start']:.2f}; CPU per cycle [us]: {cpu}"
        )
    shares = [r["on_time_share"] for r in runs]
    print(
        f"on time: median {100 * float(np.median(shares)):.2f} %, worst {100 * min(shares):.2f} % over {len(runs)} runs"
    )
    result = {
        "robot": args.robot,
        "engine": args.engine,
        "layout": "composed",
        "rate_hz": 100.0,
        "cores": os.cpu_count(),
        "goal_on_time_share": GOAL_ON_TIME,
        "runs": runs,
        "on_time_share_median": float(np.median(shares)),
        "on_time_share_worst": min(shares),
    }
    print(f"wrote {write('described_loop', result)}")


if __name__ == "__main__":
    main()
