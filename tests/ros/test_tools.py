"""Operating the suite without ros2cli: ``nao-coop run`` starts a node as ``ros2 run`` does,
``set-scheme`` calls the scheme manager and prints its answer, ``watch`` shows the suite;
and their bad input (exit 2, one line) and the silent-suite paths (exit 1)."""

from __future__ import annotations

import os
import random
import subprocess
import sys
import threading

import pytest
from sensor_msgs.msg import JointState

from nao_coop_dynamics.tools import launcher
from nao_coop_dynamics.tools.commands import main
from nao_coop_dynamics.tools.watch import WatchState, render
from ros.harness import PARAMS

TOOLS = [sys.executable, "-m", "nao_coop_dynamics.tools.commands"]


def _tool(suite, *argv, timeout=90):
    return subprocess.run([*TOOLS, *argv], env=suite.env, capture_output=True, text=True, timeout=timeout)


def test_run_set_scheme_and_watch_against_a_running_manager(suite, config):
    log = suite.tmp / "scheme_manager.log"
    with open(log, "w") as stream:  # the child keeps its own copy of the descriptor
        argv = [*TOOLS, "run", "nao_coop_dynamics", "scheme_manager", "--ros-args", "--params-file", str(PARAMS)]
        process = subprocess.Popen(argv, env=suite.env, stdout=stream, stderr=subprocess.STDOUT)
    suite.processes["scheme_manager"] = (process, log)  # the harness stops it and checks its exit code
    suite.node_names["scheme_manager"] = "scheme_manager"
    suite.wait_for_nodes("scheme_manager", timeout=60)

    publisher = suite.probe.create_publisher(JointState, "joint_states", 10)
    grasp = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]
    stop = threading.Event()

    def publish():  # recent joint states for the manager, as a driver would send
        while True:
            message = JointState(name=config.joint_names, position=grasp, velocity=[0.0] * 10)
            message.header.stamp = suite.probe.get_clock().now().to_msg()
            publisher.publish(message)
            if stop.wait(0.05):  # a slow driver's 20 Hz, until the test ends
                return

    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    try:
        # the active scheme: a no-op success
        for _ in range(20):
            result = _tool(suite, "set-scheme", "11100-00100", "--timeout", "30")
            if "no joint_states" not in result.stdout:
                break
        assert result.returncode == 0, result.stdout + result.stderr
        assert result.stdout.startswith("ok: active scheme no. 4 11100-00100") and "already active" in result.stdout
        # another scheme with no driver to apply it: refused with the reason, exit 1
        result = _tool(suite, "set-scheme", "41", "--switch-timeout", "0.3", "--timeout", "30")
        assert result.returncode == 1 and result.stdout.startswith("refused: active scheme no. 4"), result.stdout
        assert "did not apply" in result.stdout
        # watch sees the latched scheme and the joint states
        result = _tool(suite, "watch", "--duration", "4", "--plain")
        assert result.returncode == 0, result.stderr
        last = result.stdout.strip().split("\n\n")[-1]
        assert "no. 4 11100-00100" in last and "RShoulderPitch" in last
    finally:
        stop.set()
        thread.join()
    assert suite.stop("scheme_manager") == 0  # the node exec'd by run stops cleanly on SIGINT


def test_watch_shows_the_running_loop(suite):
    from nao_coop_msgs.msg import ControllerStatus

    status = suite.record(ControllerStatus, "controller/status", 50)
    suite.record(JointState, "joint_states", 50)
    suite.lockstep("kinematics", "controller", "scheme_manager")
    suite.wait_for(lambda: status, 120, "the controller's first status")
    result = _tool(suite, "watch", "--duration", "5", "--plain", "--refresh", "1")
    assert result.returncode == 0, result.stderr
    last = result.stdout.strip().split("\n\n")[-1]
    lines = {line[:20].strip(): line[20:] for line in last.splitlines() if len(line) > 20}
    rate = float(lines["loop rate"].split()[0])
    assert rate > 1.0, last  # lock-step runs as fast as the nodes answer
    assert "rad" in lines["tracking error"] and "N^2 m^2 s" in lines["eta"]
    assert lines["saturation"].strip() in ("none",) or "SATURATED" in lines["saturation"]
    assert float(lines["singularity margin"].split()[0]) > 0, last
    assert "no. 4 11100-00100" in lines["active scheme"]


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["run", "nao_coop_dynamics", "no_such_node"], "it has: control_loop, controller"),
        (["run", "no_such_package", "x"], "not found in AMENT_PREFIX_PATH"),
        (["run", "nao_coop_dynamics"], "required"),
        (["set-scheme", "1111-00000"], "not 5+5 bits"),
        (["set-scheme", "41", "--strictness", "lenient"], "invalid choice"),
        (["set-scheme", "41", "--timeout", "-1"], "outside [0.001, 3600] (seconds)"),
        (["watch", "--duration", "0"], "outside [0.001, 3600] (seconds)"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, fragment):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and fragment in err and len(err.strip().splitlines()) == 1


def test_no_service_and_silent_suite_exit_1(tmp_path):
    # a domain of its own, where no suite of this run is (conftest's is taken by the others)
    domain = random.Random().choice([d for d in range(1, 102) if str(d) != os.environ.get("ROS_DOMAIN_ID")])
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    result = subprocess.run(
        [*TOOLS, "set-scheme", "41", "--timeout", "0.5"], env=env, capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 1 and "no service scheme_manager/set_scheme within 0.5 s" in result.stderr
    result = subprocess.run([*TOOLS, "watch", "--duration", "0.5"], env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode == 1 and "nothing received" in result.stderr


def test_launcher_finds_what_ros2_run_would(tmp_path):
    for prefix, has in ((tmp_path / "a", False), (tmp_path / "b", True)):
        (prefix / launcher.MARKER).mkdir(parents=True)
        if has:
            (prefix / launcher.MARKER / "pkg").write_text("")
            (prefix / "lib" / "pkg").mkdir(parents=True)
            exe = prefix / "lib" / "pkg" / "node"
            exe.write_text("#!/bin/sh\n")
            exe.chmod(0o755)
            (prefix / "lib" / "pkg" / "data.txt").write_text("")  # not executable: not offered
    path = os.pathsep.join([str(tmp_path / "a"), str(tmp_path / "b")])
    assert launcher.find_executable("pkg", "node", path) == tmp_path / "b" / "lib" / "pkg" / "node"
    assert launcher.executables("pkg", tmp_path / "b") == ["node"]
    with pytest.raises(launcher.LaunchError, match="it has: node"):
        launcher.find_executable("pkg", "data.txt", path)
    with pytest.raises(launcher.LaunchError, match="empty"):
        launcher.find_executable("pkg", "node", "")


def test_watch_screen_from_messages():
    from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, KinematicsStatus

    state = WatchState()
    assert not state.received and "no actuation_scheme yet" in "\n".join(render(state, 0.0))
    state.note(
        "actuation_scheme",
        ActuationScheme(mask="10100-10001", paper_number=41, sequence=2, actuated_joint_names=["RShoulderPitch"]),
        0.0,
    )
    for k in range(101):  # 100 Hz for one second
        state.note(
            "controller/status",
            ControllerStatus(
                eta=1.5, tracking_error=2e-3, saturated=k == 100, saturated_joints=["LWristYaw"] if k == 100 else []
            ),
            k * 0.01,
        )
    state.note(
        "kinematics/status", KinematicsStatus(min_singular_value=5e-3, nearest_singularity="serial", valid=True), 1.0
    )
    screen = "\n".join(render(state, 1.0))
    assert "no. 41 10100-10001" in screen and "switch 2" in screen
    assert "100.0 Hz" in screen and "2.000e-03 rad" in screen and "1.5 N^2 m^2 s" in screen
    assert "SATURATED: LWristYaw" in screen and "WARNING: near a singularity" in screen
    assert state.rate("controller/status", 10.0) == 0.0  # nothing in the last window


def test_watch_and_set_scheme_show_a_redundant_scheme_and_its_internal_wrench():
    from nao_coop_dynamics.tools.set_scheme import describe
    from nao_coop_msgs.msg import ActuationScheme, ControllerStatus
    from nao_coop_msgs.srv import SetScheme

    five = ActuationScheme(mask="10110-10001", paper_number=0, sequence=3, actuated_joint_names=["RShoulderPitch"])
    assert describe(SetScheme.Response(ok=True, active=five)).startswith("ok: active scheme 10110-10001 (5 motors)")
    state = WatchState()
    state.note("actuation_scheme", five, 0.0)
    status = ControllerStatus(qp_status="solved")
    status.internal_wrench = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    status.internal_wrench_missing = [0.25, 0.0, 0.0, 0.0, -0.5, 0.0]
    state.note("controller/status", status, 0.0)
    screen = "\n".join(render(state, 0.0))
    assert "10110-10001 (5 motors)" in screen and "QP solved; target missed by 0.5" in screen
    status.internal_wrench_missing = [float("nan")] * 6
    state.note("controller/status", status, 0.01)
    assert "no target" in "\n".join(render(state, 0.01))
    state.note("controller/status", ControllerStatus(qp_status="not_used"), 0.02)  # 4 motors: no line
    assert "internal wrench" not in "\n".join(render(state, 0.02))
