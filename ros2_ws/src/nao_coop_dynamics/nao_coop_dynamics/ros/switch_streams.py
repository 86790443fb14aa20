"""The scheme manager's streams, into the switch's inputs (runtime/switch_inputs.py): the reference,
the measured joint_states (through a stamp gate) and the kinematics node's plan. The two streams
are taken in batches when ``batch_period`` is positive (ros/batched_streams.py)."""

from __future__ import annotations

from rclpy.clock import Clock
from rclpy.node import Node
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from nao_coop_dynamics.runtime.switch_inputs import SwitchInputs
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.ros.batched_streams import BatchedStreams
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states, plan_samples, reference_state
from nao_coop_kinematics.ros.qos import BATCHED_STREAM, LATCHED_IN, REFERENCE_IN
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.stamp_gate import StampGate
from nao_coop_kinematics.runtime.suite_robot import DescribedRobot
from nao_coop_msgs.msg import ClosedChainState


class SwitchStreams:
    """Args: the node; the robot (NAO's RobotConfig, or a DescribedRobot: its joint names and its
    identity conversions under RobotConfig's names); the inputs fed; the gate's max_input_age [s];
    the batch period [s] (0: a callback per message); the node's log; the batch timer's clock."""

    def __init__(
        self,
        node: Node,
        config: RobotConfig | DescribedRobot,
        inputs: SwitchInputs,
        max_input_age: float,
        batch_period: float,
        log: ThrottledLog,
        clock: Clock,
    ):
        self.node, self.config, self.inputs, self.log = node, config, inputs, log
        self.gate = StampGate(max_input_age)
        self.streams = BatchedStreams(node, batch_period > 0, log.warn)
        # the reference first: each joint_states drops the samples it has passed, and the service
        # thread must never see the buffer emptied halfway through a batch
        self.streams.subscribe(ClosedChainState, "reference", self.on_reference, REFERENCE_IN)
        self.streams.subscribe(JointState, "joint_states", self.on_joint_states, BATCHED_STREAM)
        if batch_period > 0:
            node.create_timer(batch_period, self.streams.take_all, clock=clock)
        node.create_subscription(JointTrajectory, "kinematics/plan", self.on_plan, LATCHED_IN)

    def on_joint_states(self, msg: JointState) -> None:
        measured = measured_joint_states(self.config, msg, self.log)
        now = self.node.get_clock().now().nanoseconds * 1e-9
        if measured is not None and self.gate.admit(measured[0], now, self.log.warn) is not None:
            self.inputs.measured(measured[0], measured[1])

    def on_plan(self, msg: JointTrajectory) -> None:
        if (plan := plan_samples(self.config, msg, self.log)) is not None:
            self.inputs.planned(plan)

    def on_reference(self, msg: ClosedChainState) -> None:
        if (parsed := reference_state(self.config, msg, self.log)) is not None:
            self.inputs.streamed(*parsed)

    def close(self) -> None:
        self.streams.close()
