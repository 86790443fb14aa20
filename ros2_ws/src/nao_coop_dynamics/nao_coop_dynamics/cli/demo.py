"""``make demo`` / ``nao-coop demo``: the node suite on the demo trajectory, launch-free.

Starts the recorder, the scheme manager, the kinematics node, the scene node, the controller
and the simulated driver as subprocesses (real time, 100 Hz), lets the demo trajectory run,
switches the scheme mid-run through the service (Table 2 no. 4 -> 41), stops everything
with SIGINT, then reads the bag back: tracking error, closure residual, eta per scheme
segment, switch timing, loop rate and latency, and the demo plot (:mod:`..demo_plot`).
"""
from __future__ import annotations

import datetime
import json
import os
import pathlib
import random
import signal
import subprocess
import sys
import time

REPO_MARKERS = ("config", "ros2_ws")


def _executable(install: pathlib.Path, package: str, name: str) -> str:
    return str(install / package / "lib" / package / name)


def run_demo(root: pathlib.Path, seconds_before_switch: float = 2.5, total: float = 7.5,
             switch_to: str = "41", out: pathlib.Path | None = None, lockstep: bool = False) -> dict:
    """Run the suite; ``lockstep`` runs it on simulated time (deterministic steps), as the
    committed sample bag was recorded."""
    import rclpy
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from nao_coop_msgs.srv import SetScheme

    install = root / "ros2_ws" / "install"
    params = root / "config" / "suite.yaml"
    stamp = datetime.datetime.now().strftime("%Y%m%d_%H%M%S")
    bag = out or root / "bags" / f"demo_{stamp}"
    logs = bag.parent / f"{bag.name}_logs"
    logs.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    env.setdefault("ROS_DOMAIN_ID", str(random.randint(1, 101)))  # above 101: ephemeral ports
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.update({k: env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
    processes: list[tuple[str, subprocess.Popen]] = []

    extra_params = os.environ.get("NAO_COOP_EXTRA_PARAMS")  # a second params file, read last (benchmarks)

    def start(package, name, *args):
        command = [_executable(install, package, name), "--ros-args", "--params-file", str(params), *args]
        if extra_params:
            command += ["--params-file", extra_params]
        log = open(logs / f"{name}.log", "w")
        processes.append((name, subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)))

    rclpy.init()
    probe = Node("demo_probe")
    joints: list = []
    probe.create_subscription(JointState, "joint_states", joints.append, 100)
    summary: dict = {"bag": str(bag)}
    try:
        sim_time = ["-p", "use_sim_time:=true"] if lockstep else []
        start("nao_coop_dynamics", "recorder", "-p", f"output:={bag}")
        start("nao_coop_dynamics", "scheme_manager", *sim_time)
        start("nao_coop_dynamics", "controller", *sim_time)
        start("nao_coop_kinematics", "kinematics", *sim_time)
        start("nao_coop_kinematics", "scene")  # the markers for Foxglove, recorded with the run
        client = probe.create_client(SetScheme, "scheme_manager/set_scheme")
        if not client.wait_for_service(timeout_sec=60):
            raise RuntimeError("the scheme manager did not come up")
        _wait(probe, lambda: {"controller", "kinematics", "recorder", "scene"} <= set(probe.get_node_names()), 60)
        # the driver's first step waits for every joint_states subscriber (the recorder too)
        driver = ["-p", "start_subscribers:=5"] + (["-p", "mode:=lockstep"] if lockstep else [])
        start("nao_coop_dynamics", "sim_driver", *driver)
        _wait(probe, lambda: len(joints) > 0, 60)
        t_start = time.monotonic()
        _wait(probe, lambda: time.monotonic() - t_start > seconds_before_switch, 60)
        request = SetScheme.Request(scheme=switch_to, activate_asap=True)
        request.timeout.sec = 5
        sent = time.monotonic()
        future = client.call_async(request)
        _wait(probe, future.done, 30)
        response = future.result()
        summary["switch"] = {"ok": response.ok, "message": response.message,
                             "round_trip_ms": (time.monotonic() - sent) * 1e3, "to": response.active.mask}
        _wait(probe, lambda: time.monotonic() - t_start > total, 120)
    finally:
        for name, process in reversed(processes):  # the recorder last
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
                try:
                    process.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    process.kill()
        probe.destroy_node()
        rclpy.try_shutdown()
    summary["exit_codes"] = {name: process.returncode for name, process in processes}
    summary.update(analyze_bag(bag, root))
    return summary


def _wait(node, predicate, timeout):
    import rclpy

    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise RuntimeError(f"timed out after {timeout} s")
        rclpy.spin_once(node, timeout_sec=0.01)


def analyze_bag(bag: pathlib.Path, root: pathlib.Path) -> dict:
    from dataclasses import asdict

    from ..bags.analysis import summarize
    from ..bags.reader import read_messages, verify

    contents = verify(bag)
    messages = list(read_messages(bag))
    run = summarize(messages, rate_hz=100.0)
    plot = bag.parent / f"{bag.name}.png"
    plot_run(messages, plot)
    return {"recorded": contents.counts, "run": asdict(run), "plot": str(plot)}


def plot_run(messages, path: pathlib.Path) -> None:
    """The demo plot (:func:`nao_coop_dynamics.demo_plot.figure`) of a run's messages; none without joint_states."""
    import matplotlib.pyplot as plt

    from nao_coop_kinematics.config_io import load_robot_config

    from ..bags.series import run_series
    from ..demo_plot import figure

    try:
        series = run_series(messages, load_robot_config().joint_names)
    except ValueError:  # no joint_states: nothing ran, nothing to plot
        return
    fig = figure(series)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def format_summary(summary: dict) -> str:
    run = summary["run"]
    lines = [f"demo: bag {summary['bag']}"]
    if "switch" in summary:
        s = summary["switch"]
        lines.append(f"  switch to {s['to']}: {'ok' if s['ok'] else 'REFUSED'} in {s['round_trip_ms']:.0f} ms "
                     f"(service round trip) - {s['message']}")
    for item in run["switches"]:
        lines.append(f"  driver applied {item['mask']} {item['announced_to_applied_ms']:.1f} ms after it was announced")
    lines += [
        f"  loop: {run['joint_states']} joint_states over {run['duration_s']:.2f} s = {run['loop_rate_hz']:.1f} Hz; "
        f"{run['commands']} commands, {100 * run['on_time_share']:.2f} % before the next step; latency p50 "
        f"{run['latency_p50_ms']:.2f} ms, p99 {run['latency_p99_ms']:.2f} ms",
        f"  tracking error: max {run['tracking_error_max']:.2e} rad, rms {run['tracking_error_rms']:.2e} rad; "
        f"closure residual max {run['closure_residual_max']:.1e}",
        "  eta per scheme segment: " + ", ".join(f"{k} {v:.3f} N^2 m^2 s" for k, v in run["eta_by_scheme"].items()),
        f"  recorded: {sum(summary['recorded'].values())} messages on {len(summary['recorded'])} topics; "
        f"plot {summary['plot']}",
    ]
    return "\n".join(lines)


def main(lockstep: bool = False, out: str | None = None) -> int:
    root = pathlib.Path(os.environ.get("NAO_COOP_ROOT", pathlib.Path.cwd()))
    if not all((root / marker).exists() for marker in REPO_MARKERS):
        print(f"demo: run from the repository (or set NAO_COOP_ROOT); {root} has no config/ and ros2_ws/",
              file=sys.stderr)
        return 2
    summary = run_demo(root, out=pathlib.Path(out) if out else None, lockstep=lockstep, total=2.5 if lockstep else 7.5,
                       seconds_before_switch=1.0 if lockstep else 2.5)
    print(format_summary(summary))
    path = pathlib.Path(summary["bag"]).parent / f"{pathlib.Path(summary['bag']).name}_summary.json"
    path.write_text(json.dumps(summary, indent=1, default=str))
    print(f"  summary: {path}")
    return 0 if summary.get("switch", {}).get("ok") else 1
