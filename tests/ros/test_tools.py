"""Operating the suite without ros2cli: ``nao-coop run`` starts a node as ``ros2 run`` does,
``set-scheme`` calls the scheme manager and prints its answer, ``watch`` shows the suite;
and the silent-suite paths (exit 1). Each tool alone: test_launcher.py, test_set_scheme.py,
test_watch.py, test_commands.py (bad input)."""

from __future__ import annotations

import os
import random
import subprocess
import sys
import threading

from sensor_msgs.msg import JointState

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
