"""The kinematics node on a described robot (``robot:=NAME``), with the controller and the driver
in lock-step: it streams a closed demo reference of the URDF's joints from the description's
initial configuration (runtime/kinematics_chain.py, closure/pair_closure_kernel.py), publishes
valid passive joints, and the arms track it within issue 25's 5 mrad; a switch announced
mid-run is adopted by all three; a goal naming the URDF's joints is planned, one naming NAO's
refused in one line; its ``robot_description`` is the pair's URDF with the object held; joint_states
naming other joints are dropped with a line."""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from nao_coop_kinematics.model.pair_urdf import OBJECT_LINK
from nao_coop_kinematics.ros.qos import LATCHED
from nao_coop_kinematics.ros.stamps import to_duration
from nao_coop_kinematics.runtime.suite_robot import holding_schemes, load_described_robot
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, KinematicsStatus

LATCHED_IN = QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_the_kinematics_node_drives_a_described_robot(suite, name):
    robot = load_described_robot(name)
    other = robot.joint_set(holding_schemes(robot)[1][0])  # the next easiest to hold after the default
    status = suite.record(ControllerStatus, "controller/status", 5000)
    kinematics = suite.record(KinematicsStatus, "kinematics/status", 5000)
    passive = suite.record(JointState, "passive_joint_states", 5000)
    suite.record(JointState, "joint_states", 5000)  # the lock-step driver waits for this probe too
    reference = suite.record(ClosedChainState, "reference", 5000)
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED_IN)
    description = suite.record(String, "robot_description", LATCHED_IN)
    common = (f"robot:={name}", "demo_moves:=2", "demo_duration:=1.0")
    suite.lockstep("kinematics", "controller", node_args=common, driver_args=(f"robot:={name}",), params_file=False)
    suite.wait_for(lambda: len(status) > 50 and passive, 120, "the loop under control")
    announce = suite.probe.create_publisher(ActuationScheme, "actuation_scheme", LATCHED)
    announce.publish(ActuationScheme(mask=other.mask, sequence=1))  # as the scheme manager would
    suite.wait_for(lambda: applied and applied[-1].mask == other.mask, 60, f"{other.mask} applied")
    suite.wait_for(lambda: status and status[-1].stamp.sec >= 3, 120, "the demo's end")
    errors = np.array([s.tracking_error for s in status if not s.stale_input])
    rms = float(np.sqrt(np.mean(errors**2)))
    assert rms < 5e-3 and not any(s.saturated for s in status), rms
    assert list(reference[-1].name) == list(robot.joint_names)
    assert max(abs(r.closure_residual) for r in reference) < 1e-9
    moved = np.ptp(np.array([r.position for r in reference]), axis=0).max()
    assert moved > 0.1, moved  # the demo moved (0.15 rad at most on its largest joint)
    valid = [k for k in kinematics if k.valid]
    assert valid and max(k.passive_disagreement for k in valid) < 5e-3
    assert set(passive[-1].name) == {robot.joint_names[j] for j in other.dependent}
    assert kinematics[-1].scheme_sequence == 1 and reference[-1].actuated == [j in other.joints for j in range(robot.n)]
    assert OBJECT_LINK in description[-1].data
    # a goal of the URDF's joints: planned; of NAO's: refused in one line
    goals = suite.probe.create_publisher(JointTrajectory, "kinematics/joint_trajectory", 10)
    suite.wait_for(lambda: goals.get_subscription_count() > 0, 60, "the kinematics node's goals")
    q_end = np.array(reference[-1].position)
    target = q_end.copy()
    target[other.actuated] += 0.5 * np.array(moved_direction(reference, other.actuated))
    for names, text in ((robot.joint_names, "joint_trajectory accepted"), (["LShoulderPitch"], "unknown joint names")):
        point = JointTrajectoryPoint(positions=target[: len(names)].tolist(), time_from_start=to_duration(1.0))
        goals.publish(JointTrajectory(joint_names=list(names), points=[point]))
        suite.wait_for(lambda text=text: text in suite.log("kinematics"), 60, text)
    # joint_states naming NAO's joints: dropped with a line, by every node of the robot
    bad = suite.probe.create_publisher(JointState, "joint_states", 10)
    nao = JointState(name=[f"nao_{j}" for j in range(robot.n)], position=[0.0] * robot.n)
    for node in ("kinematics", "controller"):
        dropped = lambda node=node: bad.publish(nao) or "joint_states dropped: unknown joint names" in suite.log(node)  # noqa: E731
        suite.wait_for(dropped, 60, f"the {node} dropping joint_states of other joints")
    assert "Traceback" not in suite.log("kinematics") + suite.log("controller")


def moved_direction(reference, actuated) -> list[float]:
    """The demo's move of ``actuated`` at its turn (the largest distance from the start): a goal
    along it stays on the closed motion the demo showed to be regular."""
    q = np.array([r.position for r in reference])[:, actuated]
    far = int(np.abs(q - q[0]).max(axis=1).argmax())
    return (q[far] - q[0]).tolist()
