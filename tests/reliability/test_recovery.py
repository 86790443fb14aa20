"""Off the happy path: the loop recovers by itself from wherever the arms were left, and a
BEST_EFFORT switch never goes into a singularity (issue 13)."""

from __future__ import annotations

import signal
import time

import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.planning.reference import plan_path
from nao_coop_msgs.msg import ActuationScheme, ControllerStatus
from nao_coop_msgs.srv import SetScheme

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
CONFIG, TABLE = load_suite()
MODEL, Q_GRASP = grasped_suite_model(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05])
LONG_DEMO = ("demo_moves:=40",)  # the reference keeps moving for the whole test


def seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def demo_path():
    """The demo's first move under the initial scheme (no. 4), as the kinematics node plans it."""
    dynamics = ClosedLoopDynamics(MODEL)
    initial = TABLE.parse("4")
    offsets = np.array([0.2, 0.1, 0.1, 0.1]) * CONFIG.nao_sign[initial.actuated]
    path = plan_path(
        ClosureKernel(MODEL),
        initial,
        Q_GRASP,
        Q_GRASP[initial.actuated] + offsets,
        1.5,
        0.01,
        CONFIG.lower_mdh,
        CONFIG.upper_mdh,
        1e-2,
    )
    return dynamics, path


def saturating_scheme():
    """The admissible cooperative scheme, regular along the demo (sigma above the margin),
    that needs the most torque on it: a BEST_EFFORT switch to it saturates the motors."""
    dynamics, path = demo_path()
    verdicts = admissibility(build_model(CONFIG), CONFIG.lower_mdh, CONFIG.upper_mdh)
    best, best_ratio = None, 1.0
    for scheme in sorted(s for s, v in verdicts.items() if v.admissible and s.cooperative):
        results = [dynamics.inverse(path.q[k], path.qd[k], path.qdd[k], scheme) for k in range(0, len(path.t), 5)]
        if any(r.status == "singular" or r.min_sigma < 2e-2 for r in results):
            continue
        ratio = max(float(np.max(np.abs(r.tau) / CONFIG.peak_torque)) for r in results)
        if ratio > best_ratio:
            best, best_ratio = scheme, ratio
    assert best is not None and best_ratio > 2.0, best_ratio
    return best


def start_lockstep(suite):
    status = suite.record(ControllerStatus, "controller/status", 20000)
    suite.record(JointState, "joint_states", 10)  # the lock-step driver waits for every listener, this probe too
    applied = suite.record(
        ActuationScheme, "sim_driver/applied_scheme", QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    )
    suite.lockstep("kinematics", "controller", "scheme_manager", node_args=LONG_DEMO)
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 30, 90, "the loop under control")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    return status, applied, client


def switch(suite, client, scheme: str, strictness: int):
    request = SetScheme.Request(scheme=scheme, strictness=strictness, activate_asap=True)
    return suite.call_when_ready(client, request)  # "no joint_states yet" until the manager's first one


def tracking_after(status, t_from: float) -> list[ControllerStatus]:
    return [s for s in status if not s.stale_input and seconds(s.stamp) >= t_from]


def test_best_effort_never_switches_into_a_singularity(suite):
    """No. 14 is singular at the grasp, where every move of the demo returns, though regular
    mid-move: BEST_EFFORT refuses it (the whole plan is checked), nothing changes."""
    status, applied, client = start_lockstep(suite)
    response = switch(suite, client, "14", SetScheme.Request.BEST_EFFORT)
    assert not response.ok and "singular" in response.message, response.message
    assert "14" not in [str(a.paper_number) for a in applied]
    assert "set_scheme '14': refused" in suite.log("scheme_manager")  # visible in the log
    t_now = seconds(status[-1].stamp)
    suite.wait_for(lambda: len(tracking_after(status, t_now + 0.5)) > 20, 60, "control after the refusal")
    assert max(s.tracking_error for s in tracking_after(status, t_now)) < 0.02


def test_a_saturating_switch_then_a_regular_one_recovers_within_2_s(suite):
    """The stuck-switch sequence: a BEST_EFFORT switch to a scheme that saturates mid-move
    drives the arms off the reference; a switch back to a regular scheme (no. 41) brings the
    loop back to tracking by itself within 2 s (the reference is re-planned from the
    measured state), with no restart."""
    scheme = saturating_scheme()
    status, applied, client = start_lockstep(suite)
    response = switch(suite, client, scheme.mask, SetScheme.Request.BEST_EFFORT)
    assert response.ok, response.message
    suite.wait_for(lambda: sum(s.saturated for s in status) > 20, 60, "the motors saturating")
    assert "peak torque reached" in suite.log("controller")
    response = switch(suite, client, "41", SetScheme.Request.BEST_EFFORT)
    assert response.ok, response.message
    t_switch = seconds(status[-1].stamp)
    suite.wait_for(lambda: len(tracking_after(status, t_switch + 3.0)) > 10, 120, "3 s after the switch back")
    settled = [s for s in tracking_after(status, t_switch + 2.0) if seconds(s.stamp) <= t_switch + 3.0]
    assert settled and max(s.tracking_error for s in settled) < 0.02, max(s.tracking_error for s in settled)
    assert not any(s.saturated for s in settled)
    assert "re-planned from the measured state" in suite.log("kinematics") or "holds at" in suite.log("kinematics")


def test_hold_brings_the_arms_to_rest_at_the_measured_pose(suite):
    status, _, _ = start_lockstep(suite)
    hold = suite.probe.create_client(Trigger, "kinematics/hold")
    response = suite.call(hold, Trigger.Request())
    assert response.success, response.message
    t_hold = seconds(status[-1].stamp)
    suite.wait_for(lambda: len(tracking_after(status, t_hold + 2.0)) > 10, 60, "2 s after the hold")
    joints = suite.record(JointState, "joint_states", 100)
    suite.wait_for(lambda: len(joints) > 20, 30, "joint states after the hold")
    assert np.abs(np.array([m.velocity for m in joints[-10:]])).max() < 1e-3  # at rest
    assert max(s.tracking_error for s in tracking_after(status, t_hold + 0.5)) < 0.02


def test_a_controller_outage_recovers_within_2_s_of_the_restart(suite):
    """Real time: kill -9 the controller, the arms sag under damping; a new controller brings
    the loop back to tracking by itself within 2 s (the kinematics node re-plans from the
    measured state)."""
    status = suite.record(ControllerStatus, "controller/status", 20000)
    suite.record(JointState, "joint_states", 10)  # the third listener the driver waits for
    suite.start("nao_coop_kinematics", "kinematics", *LONG_DEMO)
    suite.start("nao_coop_dynamics", "controller")
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=3")
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 100, 90, "the loop under control")
    suite.stop("controller", signal.SIGKILL)
    suite.wait_for(lambda: "zero torque with joint damping" in suite.log("sim_driver"), 30, "the driver damping")
    # kept: the outage is the behaviour under test, 2 s of real time in which the arms sag
    time.sleep(2.0)
    count = len(status)
    suite.start("nao_coop_dynamics", "controller", label="controller_2")
    suite.wait_for(lambda: any(not s.stale_input for s in status[count:]), 60, "the new controller commanding")
    t_back = next(seconds(s.stamp) for s in status[count:] if not s.stale_input)
    suite.wait_for(lambda: len(tracking_after(status[count:], t_back + 3.0)) > 10, 60, "3 s of the new controller")
    settled = [s for s in tracking_after(status[count:], t_back + 2.0) if seconds(s.stamp) <= t_back + 3.0]
    # real time on a shared machine: a late command lets the arms sag for a step, so the bound is
    # the demo's on a busy machine (55 mrad), against the 2 rad the arms sagged
    assert settled and max(s.tracking_error for s in settled) < 0.05, max(s.tracking_error for s in settled)


def test_the_driver_holds_the_arms_until_control_is_established(suite):
    """Real time: no integration before the controller commands (no sag, no jump at start)."""
    joints = suite.record(JointState, "joint_states", 5000)
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=1")
    suite.wait_for(lambda: len(joints) > 100, 60, "1 s of joint states without a controller")
    positions = np.array([m.position for m in joints])
    assert np.abs(positions - positions[0]).max() == 0.0  # held exactly: nothing integrated
    assert np.abs(np.array([m.velocity for m in joints])).max() == 0.0
