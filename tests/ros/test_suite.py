"""The node suite in lock-step on simulated time: the loop closes, the switch protocol holds,
services answer good and bad requests, parameters are validated, shutdown is clean."""

from __future__ import annotations

import numpy as np
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState

from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand, KinematicsStatus
from nao_coop_msgs.srv import ListSchemes, SetScheme

NODES = ("kinematics", "controller", "scheme_manager")
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def stamp(msg_stamp) -> float:
    return msg_stamp.sec + msg_stamp.nanosec * 1e-9


def record(suite, msg_type, topic, qos=50):
    return suite.record(msg_type, topic, qos)


def test_loop_closes_and_tracks_the_demo_reference(suite):
    status = record(suite, ControllerStatus, "controller/status", 500)
    joints = record(suite, JointState, "joint_states", 500)
    passive = record(suite, JointState, "passive_joint_states", 500)
    kinematic = record(suite, KinematicsStatus, "kinematics/status", 500)
    reference = record(suite, ClosedChainState, "reference", 500)
    suite.lockstep(*NODES)
    suite.wait_for(lambda: joints and stamp(joints[-1].header.stamp) > 3.0, 120, "3 s of simulated time")
    live = [s for s in status if not s.stale_input]
    assert len(live) > 200
    # computed torque on the exact model: the error comes only from holding each torque over
    # the 10 ms step; a bound of 5 mrad is 50 times what a 1.5 s, 0.2 rad quintic needs
    assert max(s.tracking_error for s in live) < 5e-3
    assert any(s.tracking_error > 1e-6 for s in live)  # the arms did move
    assert all(len(m.name) == 10 and len(m.position) == 10 for m in reference)
    assert max(m.closure_residual for m in reference) < 1e-9
    assert passive and all(len(m.name) == 6 for m in passive)
    valid = [k for k in kinematic if k.valid]
    assert valid and max(k.closure_residual for k in valid) < 1e-10
    assert max(k.passive_disagreement for k in valid) < 1e-6
    positions = np.array([m.position for m in joints])
    assert np.abs(positions - positions[0]).max() > 0.05  # the demo moves out and back


def test_passive_rate_decimates_the_passive_joints_and_only_them(suite):
    joints = record(suite, JointState, "joint_states", 500)
    passive = record(suite, JointState, "passive_joint_states", 500)
    reference = record(suite, ClosedChainState, "reference", 500)
    suite.lockstep("kinematics", "controller", node_args=("passive_rate:=25.0",))
    suite.wait_for(lambda: joints and stamp(joints[-1].header.stamp) > 1.5, 120, "1.5 s of simulated time")
    # the passive joints first: each state's joint_states came before its passive_joint_states,
    # and the run goes on meanwhile (a snapshot of the steps first missed the newest, once)
    solved = [round(stamp(m.header.stamp), 6) for m in list(passive)]
    steps = sorted({round(stamp(m.header.stamp), 6) for m in list(joints)})
    # each for a measured state. The driver's joint_states writer keeps 10 (KEEP_LAST): a probe
    # starved for a moment loses a state that the kinematics node took (seen: 2 of 50). Such a
    # state must be a hole in the probe's record on the driver's 10 ms grid: the step before it
    # seen, and the one after it unless none after it has reached the probe yet.
    holes = [t for t in solved if t not in set(steps)]
    assert len(holes) <= len(solved) // 10, holes
    for t in holes:
        assert round(t - 0.01, 6) in steps and (round(t + 0.01, 6) in steps or t > steps[-1]), (t, holes)
    gaps = np.diff(solved[:30])
    np.testing.assert_allclose(gaps, 0.04, atol=1e-6)  # one in four of the 100 Hz steps
    samples = sorted({round(stamp(m.stamp), 6) for m in reference})
    np.testing.assert_allclose(np.diff(samples[:100]), 0.01, atol=1e-6)  # the reference at every step


@pytest.mark.parametrize("composed", [False, True], ids=["separate", "composed"])
def test_switch_protocol(suite, composed):
    """The same protocol with the driver and the controller in one process (control_loop)."""
    commands = record(suite, EffortCommand, "controller/commands", 1000)
    joints = record(suite, JointState, "joint_states", 1000)
    applied = record(suite, ActuationScheme, "sim_driver/applied_scheme", LATCHED)
    suite.lockstep(*NODES, composed=composed)
    suite.wait_for(lambda: commands, 60, "the first command")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    request = SetScheme.Request(scheme="41", activate_asap=True)
    request.timeout.sec = 10
    response = suite.call_when_ready(client, request)  # the manager may not have its first joint_states yet
    assert response.ok, response.message
    assert response.active.mask == "10100-10001" and response.active.sequence == 1
    assert response.active.paper_number == 41
    # ok only once applied: the driver had announced it
    suite.wait_for(lambda: any(a.sequence == 1 for a in applied), 10, "applied_scheme")
    n_before = len(joints)
    suite.wait_for(lambda: len(joints) > n_before + 50, 60, "50 more steps")
    # the probe takes its topics in its own order, and may take the commands later than the states
    suite.wait_for(lambda: any(c.scheme_sequence == 1 for c in commands), 10, "a command of the new scheme")
    sequences = [c.scheme_sequence for c in commands]
    assert sequences == sorted(sequences) and set(sequences) == {0, 1}  # one switch, never back
    old = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "LElbowYaw"}
    new = {"RShoulderPitch", "RElbowYaw", "LShoulderPitch", "LWristYaw"}
    # every applied cycle's torques belong to one scheme: old ones, then new ones, no mix
    phase = "old"
    for message in joints:
        loaded = {n for n, e in zip(message.name, message.effort) if abs(e) > 0.0}
        if phase == "old" and not loaded <= old:
            phase = "new"
        if phase == "new":
            assert loaded <= new, loaded
    assert phase == "new"
    # asking for the active scheme is a no-op success
    again = suite.call(client, SetScheme.Request(scheme="10100-10001"))
    assert again.ok and "already active" in again.message


@pytest.mark.parametrize(
    "scheme, strictness, fragment",
    [
        ("1111-00000", 0, "not 5+5 bits"),
        ("111", 0, "not in Table 2"),
        ("83", 0, "inadmissible"),
        ("01100-01100", 0, "inadmissible"),
        ("41", 7, "strictness 7"),
        ("RShoulderPitch,Bogus,LElbowYaw,LWristYaw", 0, "unknown joint names"),
    ],
)
def test_bad_set_scheme_requests_are_refused_with_the_reason(suite, scheme, strictness, fragment):
    suite.lockstep(*NODES)
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    joints = record(suite, JointState, "joint_states")
    suite.wait_for(lambda: joints, 60, "joint_states")
    # the manager may not have its first joint_states yet
    response = suite.call_when_ready(
        client, SetScheme.Request(scheme=scheme, strictness=strictness, activate_asap=True)
    )
    assert not response.ok and fragment in response.message, response.message
    assert response.active.mask == "11100-00100"  # the previous scheme stays


def test_list_schemes(suite):
    suite.start("nao_coop_dynamics", "scheme_manager")
    client = suite.probe.create_client(ListSchemes, "scheme_manager/list_schemes")
    distinct = suite.call(client, ListSchemes.Request(distinct=True))
    assert len(distinct.schemes) == 110 and distinct.schemes[0].mask == "11110-00000"
    assert sum(s.admissible for s in distinct.schemes) == 71
    everything = suite.call(client, ListSchemes.Request(distinct=False, admissible_only=True))
    assert len(everything.schemes) == 139
    by_mask = {s.mask: s for s in suite.call(client, ListSchemes.Request()).schemes}
    assert by_mask["11000-11000"].reason == "free rotation about B1B2"


def test_parameters_are_validated(suite):
    suite.start("nao_coop_dynamics", "controller")
    client = suite.probe.create_client(SetParameters, "controller/set_parameters")

    def set_param(name, value):
        if isinstance(value, float):
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
        return suite.call(client, SetParameters.Request(parameters=[Parameter(name=name, value=pv)])).results[0]

    assert set_param("kp", 100.0).successful
    out_of_range = set_param("kp", -5.0)
    assert not out_of_range.successful and out_of_range.reason
    wrong_type = set_param("kp", "fast")
    assert not wrong_type.successful and wrong_type.reason


def test_bad_parameter_at_start_is_a_clear_error(suite):
    process = suite.start("nao_coop_dynamics", "sim_driver", "initial_scheme:=0110-01100", label="driver")
    assert process.wait(timeout=60) == 2
    assert "initial_scheme" in suite.log("driver") and "not 5+5 bits" in suite.log("driver")
    process = suite.start("nao_coop_dynamics", "scheme_manager", "initial_scheme:=01100-01100", label="manager")
    assert process.wait(timeout=60) == 2
    assert "initial_scheme" in suite.log("manager") and "inadmissible" in suite.log("manager")
    process = suite.start("nao_coop_dynamics", "controller", "kp:=-3.0", label="controller")
    assert process.wait(timeout=60) != 0
    process = suite.start("nao_coop_dynamics", "controller", "initial_scheme:=41", label="typed")  # an int
    assert process.wait(timeout=60) == 2
    assert "initial_scheme" in suite.log("typed") and "Traceback" not in suite.log("typed")


def test_a_namespace_moves_the_whole_suite(suite):
    suite.start("nao_coop_dynamics", "sim_driver", "mode:=lockstep", "-r", "__ns:=/lab")
    joints = record(suite, JointState, "/lab/joint_states")
    suite.wait_for(lambda: joints, 60, "/lab/joint_states")
    topics = dict(suite.probe.get_topic_names_and_types())
    assert "/lab/joint_states" in topics and "/joint_states" not in topics
    assert "/clock" in topics  # stays absolute, as in ROS


def test_automatic_mode_switches_to_a_scheme_that_loses_less_power(suite):
    applied = record(suite, ActuationScheme, "sim_driver/applied_scheme", LATCHED)
    record(suite, JointState, "joint_states", 100)  # a listener the lock-step driver waits for
    suite.lockstep("kinematics", "controller")
    suite.automatic_switch(applied)
    log = suite.log("manager")
    assert "auto: 11100-00100 ->" in log and "saving" in log
    chosen = next(a for a in applied if a.sequence == 1)
    assert chosen.mask != "11100-00100"


def test_joint_trajectory_goals_are_accepted_or_refused_with_a_reason(suite):
    from builtin_interfaces.msg import Duration
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    joints = record(suite, JointState, "joint_states", 100)
    suite.lockstep("kinematics", "controller")
    suite.wait_for(lambda: joints, 60, "joint_states")
    publisher = suite.probe.create_publisher(JointTrajectory, "kinematics/joint_trajectory", 10)
    suite.wait_for(lambda: publisher.get_subscription_count() > 0, 30, "the kinematics node's subscription")
    names = ["RShoulderPitch", "RShoulderRoll", "RElbowYaw", "LElbowYaw"]  # scheme 4's actuated joints
    start = list(joints[-1].position)
    index = [list(joints[-1].name).index(n) for n in names]
    bad = JointTrajectory(
        joint_names=names[:3],
        points=[JointTrajectoryPoint(positions=[start[i] for i in index[:3]], time_from_start=Duration(sec=1))],
    )
    publisher.publish(bad)
    suite.wait_for(lambda: "refused" in suite.log("kinematics"), 30, "a refusal")
    assert "LElbowYaw" in suite.log("kinematics") and "missing" in suite.log("kinematics")
    far = JointTrajectory(
        joint_names=names,
        points=[
            JointTrajectoryPoint(
                positions=[start[index[0]] + 3.0] + [start[i] for i in index[1:]], time_from_start=Duration(sec=1)
            )
        ],
    )
    publisher.publish(far)
    suite.wait_for(lambda: suite.log("kinematics").count("refused") >= 2, 30, "a second refusal")
    good = JointTrajectory(
        joint_names=names,
        points=[JointTrajectoryPoint(positions=[start[i] + 0.05 for i in index], time_from_start=Duration(sec=1))],
    )
    publisher.publish(good)
    suite.wait_for(lambda: "accepted" in suite.log("kinematics"), 30, "an acceptance")


def test_switch_without_a_driver_times_out_and_the_previous_scheme_stays(suite):
    suite.start("nao_coop_dynamics", "scheme_manager")
    publisher = suite.probe.create_publisher(JointState, "joint_states", 10)
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    assert client.wait_for_service(timeout_sec=60)
    from nao_coop_kinematics.model.config_io import load_robot_config

    config = load_robot_config()
    grasp = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]
    message = JointState(name=config.joint_names, position=grasp, velocity=[0.0] * 10)
    suite.wait_for(lambda: publisher.get_subscription_count() > 0, 30, "the manager's subscription")
    request = SetScheme.Request(scheme="41", activate_asap=True)
    request.timeout.nanosec = 300_000_000

    def fresh_joint_state() -> None:  # older ones are stale
        message.header.stamp = suite.probe.get_clock().now().to_msg()
        publisher.publish(message)

    response = suite.call_when_ready(client, request, before=fresh_joint_state)  # until the manager has seen it
    assert not response.ok and "did not apply" in response.message, response.message
    assert response.active.mask == "11100-00100" and response.active.sequence == 2


def test_sigterm_is_a_clean_shutdown(suite):
    import signal

    suite.start("nao_coop_dynamics", "controller")
    suite.wait_for_nodes("controller")
    assert suite.stop("controller", signal.SIGTERM) == 0


def test_controller_notices_a_killed_driver_and_resumes(suite):
    import signal

    status = record(suite, ControllerStatus, "controller/status", 2000)
    joints = record(suite, JointState, "joint_states", 100)
    suite.lockstep("kinematics", "controller")
    steps = lambda: {(m.header.stamp.sec, m.header.stamp.nanosec) for m in joints}  # noqa: E731
    suite.wait_for(lambda: len(steps()) > 50, 60, "50 steps")  # distinct: a waiting driver re-offers its state
    suite.stop("sim_driver", signal.SIGKILL)
    count = len(status)
    suite.wait_for(
        lambda: any(s.stale_input and "no joint_states" in s.message for s in status[count:]),
        30,
        "a stale-input status",
    )
    assert "no joint_states for" in suite.log("controller")
    # the driver comes back: control resumes
    before = len(joints)
    suite.start("nao_coop_dynamics", "sim_driver", "mode:=lockstep", label="sim_driver_2")
    suite.wait_for(lambda: len(joints) > before + 20, 60, "steps after the restart")
    suite.wait_for(lambda: "control resumes" in suite.log("controller"), 30, "the controller resuming")
