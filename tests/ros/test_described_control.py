"""The driver and the controller on a described robot (``robot:=NAME``), in lock-step: the
controller takes a closed reference (planning/pair_demo_path.py, streamed by the test as the
kinematics node would),
commands the URDF's joints, and the arms track it on the exact engine within issue 25's 5 mrad;
a switch announced mid-run is adopted by both; a reference naming other joints is dropped with
a line."""

from __future__ import annotations

import numpy as np
import pytest
from kinematics.robots import pair
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.planning.pair_demo_path import demo_path
from nao_coop_kinematics.ros.qos import LATCHED, REFERENCE
from nao_coop_kinematics.ros.stamps import to_stamp
from nao_coop_kinematics.runtime.suite_robot import default_scheme, holding_schemes, load_described_robot
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand

LATCHED_IN = QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RATE = 100.0


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_a_described_robot_tracks_its_reference_and_switches(suite, name):
    p = closed_initial(pair(name))
    robot = load_described_robot(name)
    start = robot.parse(default_scheme(robot))
    path = demo_path(p, start.joints, 3.0, 0.1, RATE)
    t, q, qd, qdd = path.t, path.q, path.qd, path.qdd
    status = suite.record(ControllerStatus, "controller/status", 5000)
    commands = suite.record(EffortCommand, "controller/commands", 5000)
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED_IN)
    # the whole path at once: a history as deep as it (the suite's REFERENCE keeps 200, for a
    # node that streams a lookahead; a burst of 301 would lose its first samples)
    deep = QoSProfile(depth=len(t), durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE)
    reference = suite.probe.create_publisher(ClosedChainState, "reference", deep)
    common = (f"robot:={name}",)
    suite.start("nao_coop_dynamics", "controller", "use_sim_time:=true", *common, params_file=False)
    suite.wait_for(lambda: suite.probe.count_subscribers("reference") > 0, 60, "the controller's reference")
    actuated = [j in start.joints for j in range(p.n)]
    for k in range(len(t)):  # the whole reference ahead (the kinematics node streams it ahead too)
        reference.publish(
            ClosedChainState(
                stamp=to_stamp(float(t[k])), name=list(p.joint_names), position=q[k].tolist(),
                velocity=qd[k].tolist(), acceleration=qdd[k].tolist(), actuated=actuated,
            )
        )  # fmt: skip
    suite.start("nao_coop_dynamics", "sim_driver", *common, "mode:=lockstep", "start_subscribers:=1", params_file=False)
    last = lambda: f"1 s under control (last status: {status[-1].message!r})" if status else "a status"  # noqa: E731
    suite.wait_for(lambda: len([s for s in status if not s.stale_input]) > 100, 120, last)
    # a switch to another admissible scheme, announced as the scheme manager would
    other = robot.joint_set(holding_schemes(robot)[1][0])  # the next easiest to hold
    announce = suite.probe.create_publisher(ActuationScheme, "actuation_scheme", LATCHED)
    announce.publish(ActuationScheme(mask=other.mask, sequence=1))
    suite.wait_for(lambda: applied and applied[-1].mask == other.mask, 60, f"{other.mask} applied")
    suite.wait_for(lambda: status and status[-1].stamp.sec >= 3, 120, "the reference's end")
    controlled = [s for s in status if not s.stale_input]
    errors = np.array([s.tracking_error for s in controlled])
    rms = float(np.sqrt(np.mean(errors**2)))
    assert rms < 5e-3 and not any(s.saturated for s in controlled), rms
    assert list(commands[-1].name) == list(p.joint_names) and commands[-1].scheme_sequence == 1
    assert "no fault detection or heat model yet" in suite.log("controller")
    assert f"scheme {other.mask} adopted (sequence 1)" in suite.log("controller")


def test_a_reference_naming_other_joints_is_dropped_with_a_line(suite):
    p = closed_initial(pair("so101_pair"))
    reference = suite.probe.create_publisher(ClosedChainState, "reference", REFERENCE)
    suite.start("nao_coop_dynamics", "controller", "robot:=so101_pair", params_file=False)
    suite.wait_for(lambda: suite.probe.count_subscribers("reference") > 0, 60, "the controller's reference")
    names = [f"nao_{j}" for j in range(p.n)]
    z = [0.0] * p.n
    msg = ClosedChainState(name=names, position=z, velocity=z, acceleration=z, actuated=[False] * p.n)
    suite.wait_for(lambda: reference.publish(msg) or "reference dropped" in suite.log("controller"), 30)
    log = suite.log("controller")
    assert "nao_0" in log and "Traceback" not in log
