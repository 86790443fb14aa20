"""``make demo`` / ``nao-coop demo``: the node suite on the demo trajectory, launch-free.

Starts the recorder, the scheme manager, the kinematics node, the scene node, the controller
and the simulated driver as subprocesses (100 Hz, real time or lock-step), watches them, lets the demo trajectory run,
switches the scheme mid-run through the service (Table 2 no. 4 -> 41) at 2.5 s of simulated time, stops everything
with SIGINT, then reads the bag back: tracking error, closure residual, eta per scheme
segment, switch timing, loop rate and latency, and the demo plot (:mod:`..demo_plot`). With
``--motor-fault JOINT:T`` the driver cuts those motors (its ``motor_faults``) and the summary
says what became of each fault (:mod:`..bags.faults`). With ``--robot R`` (a described pair) every
node runs R (``robot:=R``, the nodes' own defaults: config/suite.yaml is NAO's), the demo moves
along R's first closed motion and switches to the scheme next easiest to hold (:func:`robot_switch`);
the scene node draws R with its URDF's meshes.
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
from collections.abc import Callable, Sequence

from nao_coop_dynamics.bags.faults import InjectedFault
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.robot_config import ConfigError

REPO_MARKERS = ("config", "ros2_ws")


def _executable(install: pathlib.Path, package: str, name: str) -> str:
    return str(install / package / "lib" / package / name)


class NodeExited(RuntimeError):
    """A node of the demo exited (or the run stalled): the message carries its last log lines."""


def log_tail(path: pathlib.Path, lines: int = 15) -> str:
    """The last ``lines`` lines of a node's log, indented, for a failure report."""
    try:
        text = path.read_text(errors="replace").rstrip().splitlines()[-lines:]
    except OSError:
        return "    (no log)"
    return "\n".join(f"    {line}" for line in text) or "    (empty log)"


def check_out(out: pathlib.Path) -> None:
    """Refuse at once a run directory that cannot be used: one that exists and is not empty (or
    is a file), or one that cannot be created. The run writes everything inside it
    (:func:`run_paths`)."""
    if out.exists():
        if not out.is_dir():
            raise UsageError(f"--out {out}: exists and is not a directory")
        if any(out.iterdir()):
            raise UsageError(f"--out {out}: exists and is not empty (a run writes a new directory: give a new one)")
    parent = out.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        probe = parent / f".{out.name}.write_test"
        probe.write_text("")
        probe.unlink()
    except OSError as error:
        raise UsageError(f"--out {out}: cannot write to {parent}: {error.strerror or error}") from None


def run_paths(out: pathlib.Path) -> dict[str, pathlib.Path]:
    """Where a run writes, all inside ``out``: the bag (``bag/``), the nodes' logs and parameter
    files (``logs/``), the plot (``plot.png``) and the summary (``summary.json``)."""
    return {"bag": out / "bag", "logs": out / "logs", "plot": out / "plot.png", "summary": out / "summary.json"}


def demo_trajectory_end(params: list[pathlib.Path]) -> float:
    """When the kinematics node's demo trajectory ends [s after its start]: demo_moves x
    demo_duration from the params files (the last one wins), the node's defaults otherwise."""
    import yaml

    values = {"demo_moves": 4, "demo_duration": 1.5}
    for path in params:
        try:
            data = yaml.safe_load(path.read_text()) or {}
        except (OSError, yaml.YAMLError):
            continue
        for key in ("/**", "/**/kinematics", "kinematics", "/kinematics"):
            section = data.get(key) if isinstance(data, dict) else None
            given = section.get("ros__parameters", {}) if isinstance(section, dict) else {}
            values.update({k: v for k, v in given.items() if k in values and isinstance(v, (int, float))})
    return float(values["demo_moves"] * values["demo_duration"])


def demo_total(root: pathlib.Path) -> float:
    """How long a demo runs by default [s of simulated time]: the demo trajectory, then 1.5 s at
    rest (config/suite.yaml, then ``NAO_COOP_EXTRA_PARAMS``'s file when set)."""
    extra = os.environ.get("NAO_COOP_EXTRA_PARAMS")
    return demo_trajectory_end([root / "config" / "suite.yaml"] + ([pathlib.Path(extra)] if extra else [])) + 1.5


def parse_motor_fault(text: str, joint_names: Sequence[str], end: float) -> InjectedFault:
    """One ``--motor-fault JOINT:T``: joint JOINT's motor cut at T s of simulated time.

    Read as the driver reads its ``motor_faults`` (:func:`~nao_coop_dynamics.sim.faults.parse_motor_fault`),
    a cut only (no ``:PEAK``), before the run's end.

    Args:
        text: ``JOINT:T``, JOINT a NAO joint name or a 1-based joint number, T in seconds.
        joint_names: NAO's joint names, in joint order.
        end: when the run stops [s]: T must come before.

    Returns:
        The fault, its joint by name; :class:`UsageError` naming what is wrong otherwise.
    """
    from nao_coop_dynamics.sim.faults import parse_motor_fault as parse_plant_fault

    what = f"--motor-fault {text!r}"
    try:
        fault = parse_plant_fault(text, joint_names)
    except ValueError as error:  # the driver's line, said of the option
        reason = str(error).removeprefix(f"motor fault {text!r}: ")
        raise UsageError(f"{what}: {reason}") from None
    if not fault.cut:
        raise UsageError(f"{what}: the demo cuts a motor, JOINT:T (no PEAK)")
    if fault.t >= end:
        raise UsageError(f"{what}: the time must be before the run's end, {end:g} s")
    return InjectedFault(joint_names[fault.joint], fault.t)


def motor_faults(texts: Sequence[str], joint_names: Sequence[str], end: float) -> list[InjectedFault]:
    """Every ``--motor-fault`` (:func:`parse_motor_fault`), at most one per joint."""
    faults = [parse_motor_fault(text, joint_names, end) for text in texts]
    joints = [f.joint for f in faults]
    twice = sorted({j for j in joints if joints.count(j) > 1})
    if twice:
        raise UsageError(f"--motor-fault: {', '.join(twice)} given more than once (a motor is cut once)")
    return faults


def fault_parameter(faults: Sequence[InjectedFault]) -> str:
    """The driver's ``motor_faults`` for ``faults``, as a params file's value: ``JOINT:T`` each
    (the joint by name, the time exactly), a YAML flow sequence (JSON's quoting)."""
    return json.dumps([f"{f.joint}:{f.t!r}" for f in faults])


def node_yaml(node: str, values: dict) -> str:
    """A params file's entry for one node (any namespace), the values written as YAML scalars."""
    lines = "".join(f"    {k}: {v}\n" for k, v in values.items())
    return f"/**/{node}:\n  ros__parameters:\n{lines}"


def run_demo(
    root: pathlib.Path,
    seconds_before_switch: float = 2.5,
    total: float | None = None,
    switch_to: str = "41",
    out: pathlib.Path | None = None,
    lockstep: bool = False,
    stall_timeout: float = 60.0,
    engine: str = "exact",
    scene: bool = True,
    watch: Callable[[str, dict[str, int]], None] | None = None,
    compose: bool = False,
    faults: Sequence[InjectedFault] = (),
    robot: str = "",
) -> dict:
    """Run the suite; ``lockstep`` runs it on simulated time (deterministic steps), as the
    committed sample bag was recorded.

    Both times are simulated time, read from the joint_states stamps (the driver's clock: the
    wall clock in real time, ``/clock`` in lock-step), counted from the first state: the switch
    at ``seconds_before_switch``, the stop at ``total`` (default: the end of the demo trajectory
    plus 1.5 s at rest). A node that exits stops the run at once (:class:`NodeExited` with its
    last log lines), as does a simulated clock that stands still for ``stall_timeout`` s.
    ``watch(phase, pids)``, when given, is called with the nodes' process ids by name at the first
    joint_states (``"running"``) and before the nodes are stopped (``"stopping"``): the window a
    benchmark measures the nodes' CPU over (bench/bench_loop.py). ``compose`` runs the driver and
    the controller in one process (``control_loop``: their messages never leave it). ``faults``
    are cut in the plant (the driver's ``motor_faults``) and summarized from the bag. ``robot``:
    a described pair's name or file ("" for NAO), which every node is given.
    """
    import rclpy
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from nao_coop_msgs.srv import SetScheme

    install = root / "ros2_ws" / "install"
    extra_params = os.environ.get("NAO_COOP_EXTRA_PARAMS")  # a second params file, read last (benchmarks)
    if total is None:
        total = demo_total(root)
    stamp = datetime.datetime.now().strftime("%Y%m%d_%H%M%S")
    out = out or root / "bags" / f"demo_{stamp}"
    check_out(out)
    paths = run_paths(out)
    bag, logs = paths["bag"], paths["logs"]
    logs.mkdir(parents=True, exist_ok=True)
    params = root / "config" / "suite.yaml"  # NAO's values; a described robot's nodes take their own
    if robot:
        params = logs / "robot_params.yaml"
        params.write_text(f"/**:\n  ros__parameters:\n    robot: {json.dumps(robot)}\n")
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    env.setdefault("ROS_DOMAIN_ID", str(random.randint(1, 101)))  # above 101: ephemeral ports
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.update({k: env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
    # a client on another shell needs the domain (examples/switch_scheme_client.py --domain NN)
    print(f"nao-coop demo: the suite runs on ROS_DOMAIN_ID={env['ROS_DOMAIN_ID']}", file=sys.stderr, flush=True)
    processes: list[tuple[str, subprocess.Popen]] = []

    def start(package, name, *args, node_params: str = ""):
        command = [_executable(install, package, name), "--ros-args", "--params-file", str(params), *args]
        if extra_params:
            command += ["--params-file", extra_params]
        if node_params:  # per node, read last (a -p would reach both nodes of a composed process)
            path = logs / f"{name}_params.yaml"
            path.write_text(node_params)
            command += ["--params-file", str(path)]
        log = open(logs / f"{name}.log", "w")
        processes.append((name, subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)))

    def check_nodes() -> None:
        for name, process in processes:
            if process.poll() is not None:
                raise NodeExited(
                    f"the {name} node exited (code {process.returncode}); the last lines of "
                    f"{logs / (name + '.log')}:\n{log_tail(logs / (name + '.log'))}"
                )

    clock = {"first": None, "last": None, "wall": time.monotonic()}  # simulated time seen on joint_states

    def on_joint_states(msg) -> None:
        t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        if clock["first"] is None:
            clock["first"] = t
        if clock["last"] is None or t > clock["last"]:
            clock["last"], clock["wall"] = t, time.monotonic()

    def simulated() -> float:
        return 0.0 if clock["first"] is None else clock["last"] - clock["first"]

    def wait(predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while not predicate():
            check_nodes()
            if time.monotonic() > deadline:
                raise NodeExited(f"timed out after {timeout:g} s waiting for {what}")
            if clock["first"] is not None and time.monotonic() - clock["wall"] > stall_timeout:
                raise NodeExited(
                    f"simulated time stood still at {simulated():.2f} s for {stall_timeout:g} s; "
                    f"the last lines of the driver's log:\n{log_tail(logs / driver_log)}"
                )
            rclpy.spin_once(probe, timeout_sec=0.01)

    rclpy.init()
    probe = Node("demo_probe")
    probe.create_subscription(JointState, "joint_states", on_joint_states, 100)
    summary: dict = {"out": str(out), "bag": str(bag), "lockstep": lockstep, "engine": engine, "composed": compose}
    summary["robot"] = robot or "nao_t14"
    driver_log = "control_loop.log" if compose else "sim_driver.log"
    try:
        sim_time = ["-p", "use_sim_time:=true"] if lockstep else []
        start("nao_coop_dynamics", "recorder", "-p", f"output:={bag}")
        start("nao_coop_dynamics", "scheme_manager", *sim_time)
        # the joint losses fed forward where the plant has them (MuJoCo): the exact engine has none
        controller_values = {"friction_feedforward": str(engine == "mujoco").lower()}
        summary["friction_feedforward"] = engine == "mujoco"
        if lockstep:
            controller_values["use_sim_time"] = "true"
        if not compose:
            start("nao_coop_dynamics", "controller", node_params=node_yaml("controller", controller_values))
        start("nao_coop_kinematics", "kinematics", *sim_time)
        if scene:
            start("nao_coop_kinematics", "scene")  # the markers for Foxglove, recorded with the run
        client = probe.create_client(SetScheme, "scheme_manager/set_scheme")
        wait(lambda: client.wait_for_service(timeout_sec=0.05), 60, "the scheme manager's service")
        nodes = {"kinematics", "recorder"} | ({"scene"} if scene else set()) | (set() if compose else {"controller"})
        wait(lambda: nodes <= set(probe.get_node_names()), 60, f"the nodes {', '.join(sorted(nodes))}")
        # the driver's first step waits for every joint_states subscriber (the recorder too)
        # joint_states listeners: recorder, manager, controller, kinematics, this probe, the scene node
        listeners = 6 if scene else 5
        driver = {"start_subscribers": listeners, "engine": engine} | ({"mode": "lockstep"} if lockstep else {})
        if faults:
            driver["motor_faults"] = fault_parameter(faults)
        if compose:
            controller = node_yaml("controller", controller_values)
            start("nao_coop_dynamics", "control_loop", node_params=controller + node_yaml("sim_driver", driver))
        else:
            start("nao_coop_dynamics", "sim_driver", node_params=node_yaml("sim_driver", driver))
        wait(lambda: clock["first"] is not None, 60, "the first joint_states")
        if watch is not None:
            watch("running", {name: process.pid for name, process in processes})
        wait(lambda: simulated() >= seconds_before_switch, 600, f"{seconds_before_switch:g} s of simulated time")
        request = SetScheme.Request(scheme=switch_to, activate_asap=True)
        request.timeout.sec = 5
        sent, sent_at = time.monotonic(), simulated()
        future = client.call_async(request)
        wait(future.done, 30, "the answer of set_scheme")
        response = future.result()
        summary["switch"] = {
            "ok": response.ok,
            "message": response.message,
            "round_trip_ms": (time.monotonic() - sent) * 1e3,
            "to": response.active.mask,
            "requested_at_s": sent_at,
        }
        wait(lambda: simulated() >= total, 600, f"{total:g} s of simulated time")
        summary["simulated_s"] = simulated()
        if watch is not None:
            watch("stopping", {name: process.pid for name, process in processes})
    finally:
        for _, process in reversed(processes):  # the recorder last
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
                try:
                    process.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    process.kill()
        probe.destroy_node()
        rclpy.try_shutdown()
    summary["exit_codes"] = {name: process.returncode for name, process in processes}
    summary.update(analyze_bag(bag, paths["plot"], faults, robot))
    return summary


def robot_switch(robot: str) -> str:
    """The demo's switch on a described robot: the admissible scheme next easiest to hold at its
    initial configuration after the one it starts under (suite_robot.holding_schemes)."""
    from nao_coop_kinematics.runtime.suite_robot import holding_schemes, load_described_robot

    described = load_described_robot(robot)
    return described.joint_set(holding_schemes(described)[1][0]).mask


def admissible_joint_sets() -> list[frozenset[str]]:
    """The census' admissible schemes as sets of actuated joints (NAO names)."""
    from nao_coop_dynamics.study.study import admissible_schemes
    from nao_coop_kinematics.model.config_io import load_robot_config
    from nao_coop_kinematics.model.model import build_model

    config = load_robot_config()
    return [
        frozenset(config.joint_names[j] for j in s.actuated) for s in admissible_schemes(build_model(config), config)
    ]


def analyze_bag(bag: pathlib.Path, plot: pathlib.Path, faults: Sequence[InjectedFault] = (), robot: str = "") -> dict:
    """The run read back from its bag, with its plot written to ``plot`` (``robot``: its joints' names)."""
    from dataclasses import asdict

    from nao_coop_dynamics.bags.analysis import summarize
    from nao_coop_dynamics.bags.faults import fault_summary
    from nao_coop_dynamics.bags.reader import read_messages, verify

    contents = verify(bag)
    messages = list(read_messages(bag))
    run = summarize(messages, rate_hz=100.0)
    plot_run(messages, plot, robot)
    result = {"recorded": contents.counts, "run": asdict(run), "plot": str(plot)}
    if faults:
        result["faults"] = fault_summary(messages, faults, admissible_joint_sets())
    return result


def plot_run(messages, path: pathlib.Path, robot: str = "") -> None:
    """The demo plot (:func:`~nao_coop_dynamics.report.demo_plot.figure`) of a run's messages; none without
    joint_states. ``robot``: a described pair's name or file, whose joints the messages name ("": NAO)."""
    import matplotlib.pyplot as plt

    from nao_coop_dynamics.bags.series import run_series
    from nao_coop_dynamics.report.demo_plot import figure
    from nao_coop_kinematics.runtime.suite_robot import load_suite_robot

    try:
        series = run_series(messages, list(load_suite_robot(robot).joint_names))
    except ValueError:  # no joint_states: nothing ran, nothing to plot
        return
    fig = figure(series)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fault_line(fault: dict) -> str:
    """The summary's line for one fault record (:func:`~nao_coop_dynamics.bags.faults.fault_summary`)."""

    def after(key: str) -> str:
        return f"after {fault[key] * 1e3:.0f} ms"

    detected = "not detected" if fault["detected_after_s"] is None else f"detected {after('detected_after_s')}"
    head = f"  motor fault: {fault['joint']} cut at {fault['t']:.2f} s: "
    if fault["fatal"]:
        return head + f"FATAL, no admissible scheme avoids the joints lost (holding what it can); {detected}"
    if not fault["actuated"]:
        return head + f"passive then, no torque lost; {detected}"
    switched = (
        "no switch"
        if fault["switched_to"] is None
        else f"switched to {fault['switched_to']} {after('switched_after_s')}"
    )
    threshold = f"{fault['recovery_threshold'] * 1e3:.1f} mrad"
    recovered = (
        f"tracking never back under {threshold}"
        if fault["recovered_after_s"] is None
        else f"tracking back under {threshold} {after('recovered_after_s')}"
    )
    return head + ", ".join([detected, switched, recovered])


def format_summary(summary: dict) -> str:
    run = summary["run"]
    lines = [
        f"demo: bag {summary['bag']}"
        + (
            f" ({summary.get('engine', 'exact')} engine, {'lock-step, ' if summary.get('lockstep') else ''}"
            f"{summary['simulated_s']:.2f} s of simulated time)"
            if "simulated_s" in summary
            else ""
        )
    ]
    if "switch" in summary:
        s = summary["switch"]
        at = f" at {s['requested_at_s']:.2f} s" if "requested_at_s" in s else ""
        lines.append(
            f"  switch to {s['to']}{at}: {'ok' if s['ok'] else 'REFUSED'} in {s['round_trip_ms']:.0f} ms "
            f"(service round trip) - {s['message']}"
        )
    for item in run["switches"]:
        lines.append(f"  driver applied {item['mask']} {item['announced_to_applied_ms']:.1f} ms after it was announced")
    lines += [fault_line(fault) for fault in summary.get("faults", [])]
    lines += [
        f"  loop: {run['joint_states']} joint_states over {run['duration_s']:.2f} s = {run['loop_rate_hz']:.1f} Hz; "
        f"{run['commands']} commands ({100 * run.get('answered_share', float('nan')):.2f} % of the states "
        f"answered), {100 * run['on_time_share']:.2f} % before the next step; latency p50 "
        f"{run['latency_p50_ms']:.2f} ms, p99 {run['latency_p99_ms']:.2f} ms",
        f"  tracking error: max {run['tracking_error_max']:.2e} rad, rms {run['tracking_error_rms']:.2e} rad; "
        f"closure residual max {run['closure_residual_max']:.1e}; measured passive joints off the rigid closure "
        f"by at most {run.get('passive_disagreement_max', float('nan')):.1e} rad",
        "  eta per scheme segment: " + ", ".join(f"{k} {v:.3f} N^2 m^2 s" for k, v in run["eta_by_scheme"].items()),
        f"  recorded: {sum(summary['recorded'].values())} messages on {len(summary['recorded'])} topics; "
        f"plot {summary['plot']}",
    ]
    return "\n".join(lines)


def main(
    lockstep: bool = False,
    out: str | None = None,
    engine: str = "mujoco",
    scene: bool = True,
    compare: bool = False,
    compose: bool = True,
    motor_fault: Sequence[str] = (),
    robot: str = "",
) -> int:
    """``nao-coop demo``: bad input (no repository, a bag directory that cannot be used, a bad
    ``--motor-fault``) is a :class:`UsageError` before anything starts; a node that exits stops
    the run (exit 1). ``compare`` runs the other engine too, in lock-step, and prints both
    engines' tracking. ``motor_fault``: ``JOINT:T`` texts (:func:`parse_motor_fault`); with
    faults, a refused scheduled switch is not a failure (a lost motor may rule its scheme out)."""
    root = pathlib.Path(os.environ.get("NAO_COOP_ROOT", pathlib.Path.cwd()))
    if not all((root / marker).exists() for marker in REPO_MARKERS):
        raise UsageError(f"demo: run from the repository (or set NAO_COOP_ROOT); {root} has no config/ and ros2_ws/")
    faults, switch_to = [], "41"
    if robot:
        if motor_fault:
            raise UsageError("--motor-fault: the controller detects faults on NAO only so far (not with --robot)")
        try:
            switch_to = robot_switch(robot)
        except ConfigError as error:
            raise UsageError(f"--robot {robot}: {error}") from None
    if motor_fault:
        from nao_coop_kinematics.model.config_io import load_robot_config

        faults = motor_faults(motor_fault, load_robot_config().joint_names, demo_total(root))
    if out is not None:
        check_out(pathlib.Path(out))
    runs = [(engine, lockstep, pathlib.Path(out) if out else None)]
    if compare:
        other = "exact" if engine == "mujoco" else "mujoco"
        runs.append((other, True, None))  # inside the first run's directory, once it is known
    summaries = []
    for run_engine, run_lockstep, run_out in runs:
        if summaries and run_out is None:
            run_out = pathlib.Path(summaries[0]["out"]) / run_engine
        try:
            summary = run_demo(
                root,
                switch_to=switch_to,
                out=run_out,
                lockstep=run_lockstep,
                engine=run_engine,
                scene=scene,
                compose=compose,
                faults=faults,
                robot=robot,
            )
        except NodeExited as error:
            print(f"nao-coop: demo stopped: {error}", file=sys.stderr)
            return 1
        print(format_summary(summary))
        path = run_paths(pathlib.Path(summary["out"]))["summary"]
        path.write_text(json.dumps(summary, indent=1, default=str))
        print(f"  summary: {path}")
        summaries.append(summary)
    if compare:
        print("tracking by engine:")
        for summary in summaries:
            run = summary["run"]
            print(
                f"  {summary['engine']:6s} ({'lock-step' if summary['lockstep'] else 'real time'}): max "
                f"{run['tracking_error_max'] * 1e3:.1f} mrad, rms {run['tracking_error_rms'] * 1e3:.1f} mrad; "
                f"passive joints off the rigid closure by at most "
                f"{run.get('passive_disagreement_max', float('nan')):.1e} rad"
            )
    return 0 if faults or all(s.get("switch", {}).get("ok") for s in summaries) else 1
