"""``ros2 run nao_coop_dynamics controller``: computed-torque control of the closed chain.

On each ``joint_states`` taken (runtime/controller_core.py: the stamp gate, the watchdog, the scheme
adopted at a cycle, the buffered ``reference``, eta, the lines at the edges): CLIDM at the measured state
with the commanded acceleration (kernel.Kernel.control_cycle; 5 to 10 motors: redundant_control), clamped
at the peak torque; the command carries the state's stamp and the scheme sequence. Nothing waits here.
After the cycle's messages: the motors' temperatures (runtime/motor_temperatures.py, on /diagnostics)
and the fault loop (runtime/fault_loop.py: the detector, reports on ``motor_health``, a lost motor
answered from a fallback table computed off the cycle).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState

from nao_coop_dynamics.control.redundant_control import QP_NOT_USED, redundant_cycle
from nao_coop_dynamics.control.tracking_terms import IntegralAction, friction_feedforward
from nao_coop_dynamics.nodes.controller_setup import controller_parts
from nao_coop_dynamics.nodes.in_process import HANDED, Command, Stamp
from nao_coop_dynamics.ros.controller_status_cdr import SteadyStatusWriter
from nao_coop_dynamics.ros.effort_command_cdr import EffortCommandWriter
from nao_coop_dynamics.ros.joint_state_intake import JointStateIntake
from nao_coop_dynamics.ros.motor_health_msgs import health_fields, health_message
from nao_coop_dynamics.runtime.controller_core import NO_JOINTS, ControllerCore
from nao_coop_dynamics.runtime.fault_response import Outcome
from nao_coop_kinematics.ros.description_watch import watch_description
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import reference_state
from nao_coop_kinematics.ros.parameters import Parameters
from nao_coop_kinematics.ros.qos import DEEP_INPUT, LATCHED, LATCHED_IN, REFERENCE_IN, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.scheme_msgs import scheme_message
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import suite_quantities
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand, MotorHealth


class Controller(Node):
    def __init__(self):
        super().__init__("controller")
        p = self.params = Parameters(self)
        self.robot = robot = p.declare_robot(__file__)  # NAO's or a described pair (runtime/suite_robot.py)
        self.names = robot.joint_names
        # nodes/controller.yaml: the values at start; gains and tolerance are live (p.get, each cycle)
        v = self.values = p.declare_node(__file__, suite_quantities(robot))
        self.rate, self.stale_cycles = v.rate, v.stale_cycles
        self.log = ThrottledLog(self)
        watch_description(self, robot, self.log)  # another robot's robot_description, a file changed
        self.health = Health(self, self.log)
        self.integral = IntegralAction(len(self.names), v.integral_limit, v.stale_cycles / v.rate)
        for name, value in vars(controller_parts(robot, v, p, self.get_logger().info)).items():
            setattr(self, name, value)  # the law, its model, the fault loop and heat model (controller_setup.py)
        self.core = ControllerCore(self.follower, self.rate, self.stale_cycles, v.max_input_age, self.log.emit)
        if self.temperatures is not None:
            self.health.parts.append(lambda: self.temperatures.status(self.names, p.get("thermal_warning_margin")))
        # the cycle's messages, built once and refilled: the command as bytes, the status as a message
        self.command = EffortCommandWriter(self.names)  # laid out once: each cycle writes its bytes
        self.status, self.steady_status = ControllerStatus(), SteadyStatusWriter(QP_NOT_USED)
        self.stamp, self.clock_handle = Time(), self.get_clock().handle  # the cycle's stamp, refilled
        self.intake = JointStateIntake(
            self.config, self.cycle, self.log, HANDED
        )  # control_loop hands states to it, too
        # control_loop in real time: each command handed to the driver before it is published
        self.command_sink: Callable[[Command], None] | None = None
        self.command_pub = self.health.publisher(EffortCommand, "controller/commands", STREAM)
        self.status_pub = self.health.publisher(ControllerStatus, "controller/status", STREAM)
        self.create_subscription(JointState, "joint_states", self.intake.delivered, DEEP_INPUT, raw=True)
        self.create_subscription(ClosedChainState, "reference", self.on_reference, REFERENCE_IN)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        self.fault_message = ""
        self.faults.start(self.follower.joint_set, self.core.reference, time.monotonic())  # no cycle without one
        self.scheme_pub = self.health.publisher(ActuationScheme, "actuation_scheme", LATCHED)
        self.motor_health_pub = self.health.publisher(MotorHealth, "motor_health", LATCHED)
        self.create_subscription(MotorHealth, "motor_health", self.on_motor_health, STREAM)
        # the watchdog on the steady clock: when the driver (the source of simulated time) dies, time stops too
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / self.rate, self.watch, clock=self.steady)
        self.create_timer(0.1, self.renew_table, clock=self.steady)

    def renew_table(self) -> None:
        self.faults.renew(self.follower.joint_set, self.core.reference, time.monotonic())

    def on_motor_health(self, msg: MotorHealth) -> None:
        for outcome in self.faults.report(
            health_fields(msg), self.follower.joint_set, self.core.known_sequence, time.monotonic()
        ):
            self.act(outcome)

    def act(self, outcome: Outcome) -> None:
        """What the fault response says, as messages: the detector's report, a fault switch (announced
        and offered to this controller's follower: adopted at the next cycle), the lines, the error."""
        if outcome.report is not None:
            self.motor_health_pub.publish(health_message(outcome.report))
        if outcome.announce is not None:
            scheme, sequence = outcome.announce
            stamp = self.get_clock().now().to_msg()
            self.scheme_pub.publish(scheme_message(self.names, self.table, scheme, sequence, stamp))
            self.core.offer(scheme.mask, sequence)
        for line in outcome.lines:
            self.log.emit(line)
        if outcome.error is not None:
            self.fault_message = self.health.error = outcome.error

    def watch(self) -> None:
        message = self.core.watch(time.monotonic())  # the steady clock, as the watchdog is fed
        if message is not None:  # stale: a status says so at every cycle
            stamp, sequence, eta = self.get_clock().now().to_msg(), self.follower.sequence, self.core.power.eta
            status = ControllerStatus(stamp=stamp, scheme_sequence=sequence, eta=eta, stale_input=True, message=message)
            self.status_pub.publish(status)

    def on_scheme(self, msg: ActuationScheme) -> None:
        self.core.offer(msg.mask, msg.sequence)

    def on_reference(self, msg: ClosedChainState) -> None:
        if (parsed := reference_state(self.config, msg, self.log)) is not None:  # (q, qd, qdd) stacked
            self.core.reference.add(parsed[0], np.stack(parsed[1]))

    def cycle(self, t: float, stamp_in: Time, q: np.ndarray, qd: np.ndarray) -> None:
        """One control cycle on the joint state of stamp ``stamp_in`` (``t`` s): q, qd in MDH angles."""
        # the one clock read of the cycle: rclpy's Clock.now() does the same read, then builds a Time
        # and its message (5 to 10 us a cycle); the handle follows simulated time as the clock does
        now, core, p = self.clock_handle.get_now().nanoseconds, self.core, self.params
        if not core.begin(t, now * 1e-9, time.monotonic(), p.get("reference_tolerance")):
            return  # dropped
        follower, status, reference, stamp = self.follower, self.status, core.sample, self.stamp
        stamp.sec, stamp.nanosec = divmod(now, 1_000_000_000)  # reused: the cycle's messages are out before the next
        self.steady_status.begin(status, stamp, follower.sequence)  # status is reused: refilled at every cycle
        if reference is None:
            status.stale_input, status.message, status.eta = True, "no reference for this time", core.power.eta
            self.steady_status.fill_redundant(status, None)  # nothing of a last redundant cycle carried over
            self.status_pub.publish(status)
            return core.end(False)
        kp, kd, peak = p.get("kp"), p.get("kd"), self.faults.response.peak  # live; a lost motor's peak 0
        reference = self.integral.reference(t, q, reference, p.get("ki"))
        if self.law is not None:
            out = self.law.cycle(q, qd, reference, follower.joint_set, kp, kd)
        elif follower.redundant:
            out = redundant_cycle(self.redundant, follower.joint_set, q, qd, reference, kp, kd, peak, p.get)
        else:
            extra = None if self.friction is None else friction_feedforward(*self.friction, qd, reference[1])
            out = self.kernel.control_cycle(q, qd, *reference, follower.scheme, kp, kd, peak, gamma_extra=extra)
        self.integral.saturated = saturated = bool(out.saturated.any())
        eta, effort = core.power.add(t, out.tau), self.config.rate_to_nao(out.tau)
        if self.command_sink is not None:  # a copy of the stamp: stamp_in is refilled next cycle
            self.command_sink(Command(self.names, effort, Stamp(stamp_in.sec, stamp_in.nanosec), follower.sequence))
        self.command_pub.publish(self.command.write(stamp, stamp_in, follower.sequence, effort))
        status.eta, status.tracking_error = eta, out.tracking_error
        singular, joints = out.status == "singular", NO_JOINTS
        if singular or self.fault_message:
            status.message = core.singular_text if singular else self.fault_message
        if saturated:
            joints = status.saturated_joints = [n for n, s in zip(self.names, out.saturated) if s]
            status.saturated = True
        self.steady_status.fill_redundant(status, out)
        steady = self.steady_status.steady(status)  # the usual status: its bytes written in place
        self.status_pub.publish(self.steady_status.write(status) if steady else status)
        core.end(True, singular, joints)  # the log lines after the cycle's messages
        if self.temperatures is not None:
            self.temperatures.update(t, out.tau)  # off the cycle's path too: its messages are out
        known, now = core.known_sequence, time.monotonic()
        for outcome in self.faults.after_cycle(t, q, qd, out.tau, follower.joint_set, known, now):
            self.act(outcome)

    def close(self) -> None:
        if not self.faults.stop():
            print("controller: the fallback table worker is still computing: the process ends without it", flush=True)
            self.abandoned_threads = True  # ros/runner.py: os._exit after the clean-up, not finalization


def main(args=None) -> int:
    return run_node(Controller, args)


if __name__ == "__main__":
    raise SystemExit(main())
