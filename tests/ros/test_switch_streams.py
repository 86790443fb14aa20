"""ros/switch_streams.py, over DDS in one process: the reference, the measured states and the plan
reach the switch's inputs, batched or a callback per message; a stale joint_states is dropped by
the gate with one line; a bad reference is logged and changes nothing."""

from __future__ import annotations

import numpy as np
import pytest
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from nao_coop_dynamics.ros.switch_streams import SwitchStreams
from nao_coop_dynamics.runtime.switch_inputs import SwitchInputs
from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.qos import LATCHED, REFERENCE, STREAM
from nao_coop_kinematics.ros.stamps import to_stamp
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_msgs.msg import ClosedChainState

from .harness import wait_for


@pytest.fixture
def nodes():
    rclpy.init()
    try:
        yield Node("streams_publisher"), Node("streams_manager")
    finally:
        rclpy.try_shutdown()


@pytest.mark.parametrize("batch_period", [0.0, 0.02], ids=["per_message", "batched"])
def test_the_streams_reach_the_inputs(nodes, config, batch_period):
    source, manager = nodes
    inputs, log = SwitchInputs(), ThrottledLog(manager)
    streams = SwitchStreams(manager, config, inputs, 0.5, batch_period, log, Clock(clock_type=ClockType.STEADY_TIME))
    executor = SingleThreadedExecutor()
    executor.add_node(manager)
    publishers = {
        "reference": source.create_publisher(ClosedChainState, "reference", REFERENCE),
        "joint_states": source.create_publisher(JointState, "joint_states", STREAM),
        "plan": source.create_publisher(JointTrajectory, "kinematics/plan", LATCHED),
    }
    wait_for(lambda: all(p.get_subscription_count() for p in publishers.values()), 10, "the manager's streams")
    now = manager.get_clock().now().nanoseconds * 1e-9
    q = np.linspace(-0.2, 0.2, 10)
    zero = np.zeros(10)
    for k in range(3):  # the samples ahead of the measured time
        publishers["reference"].publish(reference_msg(config, now + 0.01 * k, q, zero, zero, [False] * 10, 0, 0.0, 1.0))
    bad = reference_msg(config, now + 0.5, q, zero, zero, [False] * 10, 0, 0.0, 1.0)
    bad.velocity = bad.velocity[:9]
    publishers["reference"].publish(bad)
    times = now + np.array([0.1, 0.2])
    publishers["plan"].publish(plan_msg(config, times, np.stack([q, q]), np.zeros((2, 10)), np.zeros((2, 10))))

    def spun(predicate):
        def step() -> bool:
            executor.spin_once(timeout_sec=0.01)
            return predicate()

        return step

    # the reference first, as the driver's state comes after the samples it passes
    wait_for(spun(lambda: len(inputs.reference) == 3 and len(inputs.plan) == 2), 10, "the reference", period=0.0)
    state = JointState(name=list(config.joint_names), position=config.to_nao(q).tolist(), velocity=[0.0] * 10)
    state.header.stamp = to_stamp(now + 0.005)
    publishers["joint_states"].publish(state)
    stale = JointState(name=state.name, position=state.position, velocity=state.velocity)
    stale.header.stamp = to_stamp(now - 5.0)
    publishers["joint_states"].publish(stale)

    arrived = spun(lambda: inputs.q_measured is not None and sum(log.counts.values()) >= 2)
    wait_for(arrived, 10, "the state and the two drops", period=0.0)
    assert inputs.now == pytest.approx(now + 0.005, abs=1e-6)  # a stamp keeps nanoseconds
    np.testing.assert_allclose(inputs.q_measured, q, atol=1e-12)
    assert [round(t - now, 6) for t, _ in inputs.reference] == [0.01, 0.02]  # the one passed dropped
    assert log.counts == {"joint_states/stale": 1, "reference/wrong_length": 1}
    assert len(inputs.ahead()) == 4  # two streamed, then the plan past them
    streams.close()
    executor.shutdown()


def test_a_described_robots_streams_reach_the_inputs_by_its_joint_names(nodes, config):
    from nao_coop_kinematics.runtime.suite_robot import load_described_robot

    robot = load_described_robot("so101_pair")
    source, manager = nodes
    inputs, log = SwitchInputs(), ThrottledLog(manager)
    streams = SwitchStreams(manager, robot, inputs, 0.5, 0.0, log, Clock(clock_type=ClockType.STEADY_TIME))
    executor = SingleThreadedExecutor()
    executor.add_node(manager)
    reference = source.create_publisher(ClosedChainState, "reference", REFERENCE)
    states = source.create_publisher(JointState, "joint_states", STREAM)
    wait_for(lambda: reference.get_subscription_count() and states.get_subscription_count(), 10, "the streams")
    now, q, zero = manager.get_clock().now().nanoseconds * 1e-9, robot.pair.q_initial, [0.0] * robot.n
    for k in range(2):
        reference.publish(
            reference_msg(robot, now + 0.01 * k, q, np.zeros(10), np.zeros(10), [False] * 10, 0, 0.0, 1.0)
        )

    def spun(predicate):
        def step() -> bool:
            executor.spin_once(timeout_sec=0.01)
            return predicate()

        return step

    wait_for(spun(lambda: len(inputs.reference) == 2), 10, "the reference", period=0.0)  # before the state passes it
    nao = JointState(name=list(config.joint_names), position=zero, velocity=zero)  # NAO's names: not this robot's
    nao.header.stamp = to_stamp(now)
    states.publish(nao)
    state = JointState(name=list(robot.joint_names), position=q.tolist(), velocity=zero)
    state.header.stamp = to_stamp(now + 0.005)
    states.publish(state)
    arrived = spun(lambda: inputs.q_measured is not None and sum(log.counts.values()) >= 1)
    wait_for(arrived, 10, "the state and the drop", period=0.0)
    np.testing.assert_allclose(inputs.q_measured, q, atol=1e-12)
    assert len(inputs.reference) == 1  # the sample the state passed dropped
    assert log.counts == {"joint_states/unknown_names": 1}
    streams.close()
    executor.shutdown()
