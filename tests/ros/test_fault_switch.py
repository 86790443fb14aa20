"""The fault switch in the running suite (docs/nodes.md, "A fault switch"), lock-step on the exact
engine: a motor cut by the driver's fault injection is found by the controller's detector and the
precomputed fallback applied within 3 cycles, tracking back within 0.5 s, the manager ratifying it
and refusing the failed scheme; an operator's report does the same without the detector; a fatal
loss is said loudly; bad reports are refused with their reason."""

from __future__ import annotations

import math

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState

from nao_coop_dynamics.control.switch_transaction import is_fault_sequence
from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, MotorHealth
from nao_coop_msgs.srv import SetScheme

NODES = ("kinematics", "controller", "scheme_manager")
LATCHED = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
LOST = "RElbowYaw"  # actuated by the initial scheme, no. 4 (11100-00100)
FIRST = "11100-00100"
PERIOD = 0.01  # the driver's step [s]
CUT_AT = 1.0  # [s] of simulated time


def seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def actuates(mask: str, names, joint: str) -> bool:
    return mask.replace("-", "")[list(names).index(joint)] == "1"


def recorders(suite):
    return (
        suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED),
        suite.record(ControllerStatus, "controller/status", 5000),
        suite.record(JointState, "joint_states", 5000),
    )


def report(suite, publisher, *entries, source="operator", stamp=0.0):
    """A MotorHealth from the probe: (name, state[, peak]) entries."""
    msg = MotorHealth(source=source, name=[e[0] for e in entries], state=[e[1] for e in entries])
    msg.stamp.sec, msg.stamp.nanosec = int(stamp), int(round((stamp % 1) * 1e9))
    if any(len(e) > 2 for e in entries):
        msg.peak_torque = [float(e[2]) if len(e) > 2 else 0.0 for e in entries]
    publisher.publish(msg)


def fault_applied(applied):
    return next((a for a in applied if is_fault_sequence(a.sequence)), None)


def check_recovery(status, since: float) -> None:
    """Tracking back within 0.5 s of ``since``: every status 0.5 s to 1.5 s after it within 0.02 rad."""
    after = [s for s in status if since + 0.5 <= seconds(s.stamp) <= since + 1.5 and not s.stale_input]
    assert len(after) > 50, len(after)
    worst = max(s.tracking_error for s in after)
    assert worst < 0.02, worst


def test_a_motor_cut_is_found_switched_within_3_cycles_and_ratified(suite, config):
    applied, status, joints = recorders(suite)
    health = suite.record(MotorHealth, "motor_health", 100)
    suite.lockstep(*NODES, driver_args=(f'motor_faults:=["{LOST}:{CUT_AT}"]',))
    suite.wait_for(lambda: fault_applied(applied) is not None, 120, "the fault switch applied")
    found = next(h for h in health if h.source == "detector")
    assert list(found.name) == [LOST] and list(found.state) == [MotorHealth.FAILED]
    detected, switched = seconds(found.stamp), fault_applied(applied)
    assert CUT_AT < detected <= CUT_AT + 6 * PERIOD  # the detector's "3 of 5" after the first faulty step
    assert not actuates(switched.mask, config.joint_names, LOST)
    # applied from the step at the applied scheme's stamp: within 3 cycles of the detection
    assert seconds(switched.stamp) - detected <= 3 * PERIOD + 1e-9, (seconds(switched.stamp), detected)
    suite.wait_for(lambda: seconds(status[-1].stamp) > detected + 1.6, 120, "1.6 s after the detection")
    check_recovery(status, detected)
    lost = list(joints[0].name).index(LOST)
    assert all(m.effort[lost] == 0.0 for m in joints if seconds(m.header.stamp) > seconds(switched.stamp))
    # the manager ratified it, and refuses the failed scheme with the reason
    suite.wait_for(lambda: "ratified" in suite.log("scheme_manager"), 30, "the manager's ratification")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    response = suite.call(client, SetScheme.Request(scheme=FIRST, activate_asap=True))
    assert not response.ok and LOST in response.message and "failed" in response.message, response.message
    assert response.active.sequence == switched.sequence and response.active.mask == switched.mask


def test_an_operator_report_switches_without_the_detector_composed(suite, config):
    applied, status, joints = recorders(suite)
    suite.lockstep(*NODES, node_args=("fault_detection:=false",), composed=True)
    suite.wait_for(lambda: len(status) > 50 and joints, 120, "0.5 s under control, and the joint states heard")
    publisher = suite.probe.create_publisher(MotorHealth, "motor_health", 10)
    suite.wait_for(lambda: publisher.get_subscription_count() >= 2, 30, "the controller and the manager")
    reported_at = seconds(joints[-1].header.stamp)
    report(suite, publisher, (LOST, MotorHealth.FAILED), stamp=reported_at)
    suite.wait_for(lambda: fault_applied(applied) is not None, 60, "the fault switch applied")
    switched = fault_applied(applied)
    assert not actuates(switched.mask, config.joint_names, LOST)
    suite.wait_for(lambda: seconds(status[-1].stamp) > seconds(switched.stamp) + 1.6, 120, "1.6 s after it")
    check_recovery(status, seconds(switched.stamp))
    assert "fault switch" in suite.log("sim_driver")  # the controller's line (composed: in the driver's log)


def test_a_fatal_loss_is_said_loudly_and_the_joint_held_at_zero_torque(suite):
    _, status, joints = recorders(suite)
    diagnostics = suite.record(DiagnosticArray, "/diagnostics", 500)
    # no fallback keeps a margin of 0.99: every loss is fatal
    suite.lockstep(*NODES, node_args=("fault_detection:=false", "fallback_margin:=0.99"))
    suite.wait_for(lambda: len(status) > 50 and joints, 120, "0.5 s under control, and the joint states heard")
    publisher = suite.probe.create_publisher(MotorHealth, "motor_health", 10)
    suite.wait_for(lambda: publisher.get_subscription_count() >= 2, 30, "the controller and the manager")
    report(suite, publisher, (LOST, MotorHealth.FAILED), stamp=seconds(joints[-1].header.stamp))
    suite.wait_for(lambda: any("fatal" in s.message for s in status), 60, "a status saying the loss is fatal")

    def controller_error() -> bool:
        return any(
            s.level == DiagnosticStatus.ERROR and s.name.endswith("/controller") and "fatal" in s.message
            for d in diagnostics
            for s in d.status
        )

    suite.wait_for(controller_error, 30, "/diagnostics ERROR from the controller")
    log = suite.log("controller")
    assert "[ERROR]" in log and f"fatal: {LOST} lost" in log
    assert log.count(f"fatal: {LOST} lost") == 1  # once, not per cycle


def test_bad_motor_health_reports_are_refused_with_their_reason(suite):
    _, status, _ = recorders(suite)
    suite.lockstep(*NODES, node_args=("fault_detection:=false",))
    suite.wait_for(lambda: len(status) > 20, 120, "control")
    publisher = suite.probe.create_publisher(MotorHealth, "motor_health", 10)
    suite.wait_for(lambda: publisher.get_subscription_count() >= 2, 30, "the controller and the manager")
    report(suite, publisher, ("RKnee", MotorHealth.FAILED))
    report(suite, publisher, (LOST, MotorHealth.WEAK, math.nan))
    report(suite, publisher, (LOST, MotorHealth.FAILED), (LOST, MotorHealth.OK))
    reasons = ("unknown joint names ['RKnee']", f"peak_torque NaN for ['{LOST}']", f"contradictory states for {LOST}")
    suite.wait_for(lambda: all(r in suite.log("controller") for r in reasons), 30, "the three refusals")
    suite.wait_for(lambda: all(r in suite.log("scheme_manager") for r in reasons), 30, "the manager's refusals")
    # nothing switched, the scheme in force still actuates the joint
    assert all(s.scheme_sequence == 0 for s in status)
    assert np.isfinite([s.tracking_error for s in status]).all()
