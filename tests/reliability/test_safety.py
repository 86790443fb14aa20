"""Physical safety (issue 6): a goal through a singularity of the active scheme is refused,
or, in automatic mode, crossed under a scheme regular along it; torques never exceed the
peak torque; a closure failure holds the last safe state."""

from __future__ import annotations

import numpy as np
import pytest
from builtin_interfaces.msg import Duration
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.planning.reference import PlanningError, plan_path
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, KinematicsStatus

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
CONFIG, TABLE = load_suite()
MODEL, Q_GRASP = grasped_suite_model(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05])
# Under 10101-00010 the move from the grasp to this configuration comes nearer a singularity
# than the margin (1e-2); under 11100-00100 (no. 4) it does not, and under 10001-10010, the
# scheme the kinematics node finds first, it needs at most 0.42 x the peak torque. Found by a
# random search from the grasp (goals reached under no. 4).
ACTIVE = TABLE.parse("10101-00010")
GOAL_NAO = [-0.07915, 0.09674, 0.90414, 0.37293, 0.18131, 0.40324, 0.59659, -1.09762, -0.95666, -0.49071]


def singular_goal_nao() -> list[float]:
    """The goal, checked: refused under the active scheme for a singularity, fine under no. 4."""
    kernel = ClosureKernel(MODEL)
    goal = CONFIG.from_nao(np.array(GOAL_NAO))
    args = (0.01, CONFIG.lower_mdh, CONFIG.upper_mdh, 1e-2)
    with pytest.raises(PlanningError, match="singularity of 10101-00010"):
        plan_path(kernel, ACTIVE, Q_GRASP, goal[ACTIVE.actuated], 1.0, *args)
    regular = TABLE.parse("4")
    plan_path(kernel, regular, Q_GRASP, goal[regular.actuated], 1.0, *args)
    return GOAL_NAO


def run_goal(suite, auto: bool):
    applied = suite.record(
        ActuationScheme, "sim_driver/applied_scheme", QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    )  # the initial one too
    reference = suite.record(ClosedChainState, "reference", 2000)
    joints = suite.record(JointState, "joint_states", 200)
    # lock-step: deterministic (in real time a late command on this shared machine may leave
    # the free chain damped for a moment, from which a scheme near its torque limits may not
    # recover: that is the driver's and the scheme's business, not what is tested here)
    common = ("initial_scheme:=10101-00010",)
    suite.lockstep(
        "kinematics",
        "controller",
        "scheme_manager",
        node_args=(*common, "demo_moves:=0", f"auto_scheme:={str(auto).lower()}"),
        driver_args=common,
    )
    suite.wait_for(lambda: len({m.header.stamp.nanosec for m in joints}) > 50, 90, "the loop running")
    publisher = suite.probe.create_publisher(JointTrajectory, "kinematics/joint_trajectory", 10)
    suite.wait_for(lambda: publisher.get_subscription_count() > 0, 30, "the kinematics node's subscription")
    goal = singular_goal_nao()
    publisher.publish(
        JointTrajectory(
            joint_names=CONFIG.joint_names,
            points=[JointTrajectoryPoint(positions=goal, time_from_start=Duration(sec=1))],
        )
    )
    return applied, reference, joints, goal


def test_a_goal_through_a_singularity_is_refused(suite):
    applied, _, joints, _ = run_goal(suite, auto=False)
    suite.wait_for(lambda: "refused" in suite.log("kinematics"), 30, "the refusal")
    assert "singularity of 10101-00010" in suite.log("kinematics")
    seen = len(joints)  # then 50 more steps of the loop (0.5 s at 100 Hz) in which nothing may happen
    suite.wait_for(lambda: len(joints) >= seen + 50, 30, "50 more joint_states after the refusal")
    assert {a.mask for a in applied} == {"10101-00010"}  # nothing switched, nothing moved
    recent = np.array([m.position for m in joints[-20:]])
    assert np.abs(recent - recent[0]).max() < 1e-3


def test_automatic_mode_crosses_it_under_a_regular_scheme(suite):
    applied, reference, joints, goal = run_goal(suite, auto=True)
    suite.wait_for(lambda: "accepted under" in suite.log("kinematics"), 60, "the goal accepted under another scheme")
    log = suite.log("kinematics")
    assert "not followable under 10101-00010" in log and "switching" in log
    new = [a for a in applied if a.mask != "10101-00010"]
    assert new, "the driver applied another scheme"
    scheme = TABLE.parse(new[-1].mask)
    # the goal is reached; every reference sample of the move keeps the margin of the new scheme
    status = suite.record(ControllerStatus, "controller/status", 2000)
    suite.wait_for(
        lambda: np.abs(np.array(joints[-1].position) - goal).max() < 0.02,
        60,
        lambda: (
            f"the goal reached: off by {np.round(np.array(joints[-1].position) - goal, 3).tolist()}; "
            f"tracking error max "
            f"{max((m.tracking_error for m in status), default=0):.3g}, saturated "
            f"{sorted({j for m in status for j in m.saturated_joints})}, stale {sum(m.stale_input for m in status)}"
        ),
    )
    moving = [r for r in reference if r.scheme_sequence == new[-1].sequence and max(map(abs, r.velocity)) > 1e-6]
    assert moving and min(r.min_singular_value for r in moving) >= 1e-2, scheme
    assert "refused" not in log


@settings(max_examples=300, deadline=None)
@given(
    error=st.lists(st.floats(-0.5, 0.5), min_size=10, max_size=10),
    rate=st.lists(st.floats(-20, 20), min_size=10, max_size=10),
    gain=st.floats(0, 1e5),
)
def test_the_commanded_torque_never_exceeds_the_peak_torque(error, rate, gain):
    """Whatever the tracking error, rates and gains, the command is within the peak torque
    (or zero when singular), and saturation is reported where it clamps."""
    dynamics = ClosedLoopDynamics(MODEL)
    scheme = TABLE.parse("4")
    q_ref = Q_GRASP
    out = computed_torque(
        dynamics,
        scheme,
        Q_GRASP,
        np.zeros(10),
        q_ref + np.array(error),
        np.array(rate),
        np.zeros(10),
        gain,
        gain / 10,
        CONFIG.peak_torque,
    )
    assert np.all(np.abs(out.tau) <= CONFIG.peak_torque + 1e-12)
    assert np.all(out.tau[scheme.dependent] == 0.0)
    if out.saturated.any():
        assert np.allclose(np.abs(out.tau[out.saturated]), CONFIG.peak_torque[out.saturated])


def test_a_closure_failure_holds_the_last_safe_state(suite):
    """The kinematics node given actuated joints the chain cannot close at: the status says
    so, nothing is published as valid, the last solution is kept and used again after."""
    status = suite.record(KinematicsStatus, "kinematics/status", 100)
    passive = suite.record(JointState, "passive_joint_states", 100)
    suite.start("nao_coop_kinematics", "kinematics", "demo_moves:=0")
    publisher = suite.probe.create_publisher(JointState, "joint_states", 10)
    suite.wait_for(lambda: publisher.get_subscription_count() > 0, 30, "the kinematics node's subscription")

    def send(position):
        msg = JointState(name=CONFIG.joint_names, position=list(position), velocity=[0.0] * 10)
        msg.header.stamp = suite.probe.get_clock().now().to_msg()
        publisher.publish(msg)

    def send_until(position, predicate, what: str) -> None:
        """``position`` sent again at every poll until the node's answers satisfy ``predicate``."""
        suite.wait_for(lambda: send(position) or predicate(), 30, what, period=0.05)

    def invalid() -> int:
        return sum(not s.valid and "closure" in s.message for s in status)

    send_until(GRASP, lambda: any(s.valid for s in status), "a valid solution")  # the grasp itself: valid
    far = list(GRASP)
    far[1] += 1.5  # the right shoulder roll 1.5 rad out: the hands cannot keep the object
    send_until(far, lambda: invalid() > 0, "an invalid status")
    valid_before = len(passive)  # the node answers in order: the grasp's answers are in
    first = invalid()
    send_until(far, lambda: invalid() >= first + 3, "three more invalid statuses")
    assert len(passive) == valid_before  # nothing published as valid
    send_until(GRASP, lambda: len(passive) > valid_before, "valid again")
    assert status[-1].valid and status[-1].closure_residual < 1e-10
    assert "passive joints not valid" in suite.log("kinematics")
