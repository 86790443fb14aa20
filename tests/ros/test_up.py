"""``nao-coop up`` (tools/up.py): the suite's launch file run in one command; the loop runs,
one SIGINT to ``up`` stops every node cleanly, a node that fails is reported while the others
run on, and nodes never outlive a killed ``up``."""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess

import numpy as np
from sensor_msgs.msg import JointState

from nao_coop_dynamics.tools.up import default_launch_file
from nao_coop_kinematics.ros.qos import STREAM

from .harness import wait_for
from .real_time import assert_tracked, late_steps, overload_lines, seconds

SUITE = default_launch_file(os.environ["AMENT_PREFIX_PATH"])


def start_up(tmp_path, *args: str) -> tuple[subprocess.Popen, object]:
    log = open(tmp_path / "up.log", "w+")
    process = subprocess.Popen(["nao-coop", "up", *args], stdout=log, stderr=subprocess.STDOUT, text=True)
    return process, log


def output(log) -> str:
    log.flush()
    return pathlib.Path(log.name).read_text()


def children(text: str) -> list[int]:
    """The pids ``up`` said it started."""
    return [int(line.split("(pid ")[1].split(")")[0]) for line in text.splitlines() if "(pid " in line]


def stop_up(process, log) -> str:
    """One SIGINT to ``up``: it exits 0, every node stopped cleanly, no traceback; its output."""
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=60) == 0, output(log)
    text = output(log)
    assert "[up] every node stopped cleanly" in text and "Traceback" not in text, text
    return text


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_the_installed_launch_file_is_the_source_s():
    source = os.path.join(os.path.dirname(__file__), "..", "..", "ros2_ws", "src", "nao_coop_dynamics", "launch")
    assert SUITE.read_text() == open(os.path.join(source, "suite.launch.xml")).read()


def test_up_runs_the_loop_and_one_sigint_stops_every_node(suite, tmp_path):
    joints = suite.record(JointState, "joint_states", STREAM)
    process, log = start_up(
        tmp_path,
        "engine:=exact",
        "friction_feedforward:=false",
        "scene:=false",
        "record:=true",
        f"bag:={tmp_path / 'bag'}",
    )
    try:
        wait_for(lambda: len(joints) > 100, 120, lambda: f"100 joint_states from up:\n{output(log)[-3000:]}")
        started = children(output(log))
        assert len(started) == 4  # the recorder, the manager, the kinematics node, control_loop
        text = stop_up(process, log)  # to up alone: it signals each node once
    finally:
        if process.poll() is None:
            process.kill()
    assert "[control_loop] " in text and "[kinematics] " in text  # each node's lines, prefixed
    # the recorder was stopped last: after every other node had exited
    lines = text.splitlines()
    exits = [k for k, line in enumerate(lines) if line.startswith("[up] ") and "exited with code 0" in line]
    assert "recorder" in lines[exits[-1]], lines
    assert not any(alive(pid) for pid in started)
    assert (tmp_path / "bag" / "metadata.yaml").is_file()  # the bag was finished


def test_a_node_that_fails_is_one_line_and_the_others_run_on(suite, tmp_path):
    # a file, not -p kp:=-5.0: rclpy lets the suite file's /**/controller entry win over a -p (/**)
    gains = tmp_path / "gains.yaml"
    gains.write_text("/**/controller:\n  ros__parameters:\n    kp: -5.0\n")
    bad = tmp_path / "bad.launch.xml"
    bad.write_text(
        SUITE.read_text().replace(
            '<param name="engine" value="$(var engine)"/>',
            f'<param name="engine" value="$(var engine)"/><param from="{gains}"/>',
        )
    )
    joints = suite.record(JointState, "joint_states", STREAM)
    process, log = start_up(tmp_path, "--launch", str(bad), "engine:=exact", "scene:=false")
    try:
        wait_for(lambda: "[up] control_loop exited with code 2" in output(log), 120, lambda: output(log)[-3000:])
        assert "error: controller: parameter kp" in output(log)
        assert process.poll() is None and not joints  # up and the other nodes still run
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=60) == 1
    finally:
        if process.poll() is None:
            process.kill()
    assert "[up] control_loop ended with code 2" in output(log)


def test_the_nodes_die_with_a_killed_up(tmp_path):
    process, log = start_up(tmp_path, "engine:=exact", "scene:=false")
    try:
        wait_for(lambda: len(children(output(log))) == 3, 60, lambda: output(log))
        started = children(output(log))
        process.kill()  # no chance to stop them: PR_SET_PDEATHSIG does
        process.wait()
        wait_for(lambda: not any(alive(pid) for pid in started), 60, "the nodes' end")
    finally:
        if process.poll() is None:
            process.kill()


def test_bad_launch_input_is_one_line_and_starts_nothing(tmp_path):
    for args, fragment in (
        (["nope:=1"], "launch argument 'nope' is not declared by suite.launch.xml"),
        (["engine"], "expected NAME:=VALUE"),
        (["--launch", str(tmp_path / "missing.xml")], "No such file"),
    ):
        result = subprocess.run(["nao-coop", "up", *args], capture_output=True, text=True, timeout=60)
        assert result.returncode == 2 and fragment in result.stderr, result.stderr
        assert "Traceback" not in result.stderr and "started" not in result.stdout


def test_up_robot_runs_the_whole_suite_on_a_described_pair(suite, tmp_path):
    """``nao-coop up --robot so101_pair``: every node on two SO-101s from config/suite.yaml (NAO's
    own values are the nodes' defaults), the loop on the URDF's joints, the scene with its meshes,
    the demo tracked; one SIGINT stops it all."""
    from visualization_msgs.msg import MarkerArray

    from nao_coop_kinematics.runtime.suite_robot import load_described_robot
    from nao_coop_msgs.msg import ControllerStatus

    names = list(load_described_robot("so101_pair").joint_names)
    joints = suite.record(JointState, "joint_states", STREAM)
    status = suite.record(ControllerStatus, "controller/status", STREAM)
    scenes = suite.record(MarkerArray, "nao_coop/scene", STREAM)
    process, log = start_up(tmp_path, "--robot", "so101_pair", "engine:=exact", "friction_feedforward:=false")
    try:
        wait_for(lambda: len(status) > 200 and scenes, 120, lambda: f"the loop and the scene:\n{output(log)[-3000:]}")
        assert list(joints[-1].name) == names
        assert len(children(output(log))) == 4  # the manager, the kinematics node, the scene, control_loop
        # issue 25's 5 mrad is an rms, met by a loop that keeps real time (ros/real_time.py)
        window = status[-100:]
        tracked = np.array([s.tracking_error for s in window if not s.stale_input])
        steps = [seconds(j.header.stamp) for j in joints if seconds(j.header.stamp) >= seconds(window[0].stamp)]
        shortfalls = late_steps(steps, 0.01) + overload_lines([output(log)])
        shortfalls += [f"{len(window) - len(tracked)} stale cycles"] * (len(tracked) < len(window))
        assert len(tracked) and np.isfinite(tracked).all()
        assert_tracked(float(np.sqrt(np.mean(tracked**2))), 5e-3, shortfalls)
        assert any(k.mesh_resource.startswith("package://") for k in scenes[-1].markers)
        stop_up(process, log)
    finally:
        if process.poll() is None:
            process.kill()


def test_up_refuses_two_robots_in_one_line(tmp_path):
    result = subprocess.run(
        ["nao-coop", "up", "--robot", "baxter", "robot:=so101_pair"], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 2 and "--robot baxter and robot:=so101_pair: give one" in result.stderr
    assert "Traceback" not in result.stderr
