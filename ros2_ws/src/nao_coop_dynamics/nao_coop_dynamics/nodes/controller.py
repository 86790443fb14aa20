"""``ros2 run nao_coop_dynamics controller``: computed-torque control of the closed chain.

On every whole, recent, in-order ``joint_states`` (runtime.stamp_gate): tau_act = CLIDM at the
measured state with the commanded acceleration (kernel.Kernel.control_cycle; 5 to 10 motors:
redundant_control.redundant_torque), the reference for its stamp from the buffered ``reference``
stream (runtime/reference_buffer.py), clamped at the peak torque; the command carries the
joint_states stamp and the scheme sequence. Nothing on this path waits for another node. eta on
``controller/status`` by power.py's rule (PowerLossIntegral); log lines at the edges
(runtime/controller_edges.py). A new scheme from ``actuation_scheme`` is adopted at the next cycle.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from nao_coop_dynamics.control.redundant_control import QP_NOT_USED, internal_target, redundant_torque
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.power import PowerLossIntegral
from nao_coop_dynamics.model.suite import load_suite, suite_dynamics, suite_redundant_dynamics
from nao_coop_dynamics.nodes.in_process import HANDED, Command, Stamp
from nao_coop_dynamics.ros.controller_status_cdr import SteadyStatusWriter
from nao_coop_dynamics.ros.effort_command_cdr import EffortCommandWriter
from nao_coop_dynamics.ros.joint_state_cdr import HEADER_STAMP, JointStateLayout
from nao_coop_dynamics.runtime.controller_edges import ControllerEdges, Report
from nao_coop_dynamics.runtime.reference_buffer import ReferenceBuffer
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states, reference_state
from nao_coop_kinematics.ros.parameters import Parameters, initial_scheme_follower
from nao_coop_kinematics.ros.qos import LATCHED_IN, REFERENCE, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import robot_quantities
from nao_coop_kinematics.runtime.stamp_gate import StampGate, StampVerdict
from nao_coop_kinematics.runtime.watchdog import Watchdog
from nao_coop_kinematics.schemes import SchemeError
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand


class Controller(Node):
    def __init__(self):
        super().__init__("controller")
        p = self.params = Parameters(self)
        self.config, self.table = load_suite()
        # nodes/controller.yaml: the values at start; gains and tolerance are live (p.get, each cycle)
        v = self.values = p.declare_node(__file__, robot_quantities(self.config, self.table))
        self.rate, self.stale_cycles = v.rate, v.stale_cycles
        grasp, mass, sides = v.grasp_nao, v.object_mass, v.object_sides
        self.gate = StampGate(v.max_input_age)
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.follower = initial_scheme_follower(p, self.table, self.config.joint_names)
        self.dynamics = suite_dynamics(self.config, grasp, mass, sides, v.model_armature)
        # the cycle's numerics (closure rates, CLIDM, the law) in one compiled call; control.computed_torque
        # is the readable reference it is tested against (tests/dynamics/test_kernel.py)
        self.kernel = Kernel(self.dynamics.model)
        self.redundant = suite_redundant_dynamics(self.config, grasp, mass, sides, self.dynamics)
        self.reference = ReferenceBuffer()
        self.power = PowerLossIntegral()  # eta so far, by power.py's trapezoid
        self.edges = ControllerEdges()
        # the cycle's messages, built once and refilled: the command as bytes, the status as a message
        self.names = self.config.joint_names
        self.command = EffortCommandWriter(self.names)  # laid out once: each cycle writes its bytes
        self.status = ControllerStatus()
        self.steady_status = SteadyStatusWriter(QP_NOT_USED)
        self.fast_joint_states, self.stamp_in = JointStateLayout(self.names), Time()
        # the stamps of the last joint_states handed over in-process (control_loop): a few, since the
        # executor may run the driver's next step before the DDS copy of the last one
        self.handed_stamps: deque[bytes] = deque(maxlen=HANDED)
        # control_loop in real time: each command handed to the driver before it is published
        self.command_sink: Callable[[Command], None] | None = None
        self.command_pub = self.health.publisher(EffortCommand, "controller/commands", STREAM)
        self.status_pub = self.health.publisher(ControllerStatus, "controller/status", STREAM)
        self.create_subscription(JointState, "joint_states", self.on_joint_states_raw, STREAM, raw=True)
        self.create_subscription(ClosedChainState, "reference", self.on_reference, REFERENCE)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        # the watchdog runs on the steady clock: when the driver (the source of simulated
        # time) dies, simulated time stops too
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.watchdog = Watchdog(1.0 / self.rate, self.stale_cycles)
        self.create_timer(1.0 / self.rate, self.watch, clock=self.steady)

    def watch(self) -> None:
        now = time.monotonic()  # the steady clock, as the watchdog is fed
        if self.power.last_time is None or not self.watchdog.stale(now):
            return  # not controlling yet, or the input is fresh
        if self.edges.input(stale=True) is not None:
            missed = self.watchdog.missed_cycles(now)
            self.log.warn(
                "stale_input", f"no joint_states for {missed} cycles: no torque commanded until they come back"
            )
        self.status_pub.publish(
            ControllerStatus(
                stamp=self.get_clock().now().to_msg(),
                scheme_sequence=self.follower.sequence,
                eta=self.power.eta,
                stale_input=True,
                message=f"no joint_states for {self.watchdog.missed_cycles(now)} cycles",
            )
        )

    def on_scheme(self, msg: ActuationScheme) -> None:
        try:
            self.follower.offer(msg.mask, msg.sequence)
        except SchemeError as error:
            self.log.warn("actuation_scheme/bad_scheme", f"actuation_scheme ignored: {error}")

    def on_reference(self, msg: ClosedChainState) -> None:
        parsed = reference_state(self.config, msg, self.log)
        if parsed is None:
            return
        self.reference.add(parsed[0], np.stack(parsed[1]))  # (q, qd, qdd) stacked: one interpolation per cycle

    def on_local_joint_states(self, data: bytes) -> None:
        """joint_states handed over in-process by a composed driver before it publishes them
        (nodes/control_loop.py): the copy DDS delivers after carries the same stamp and is skipped."""
        self.handed_stamps.append(data[HEADER_STAMP])
        self.take_joint_states(data)

    def on_joint_states_raw(self, data: bytes) -> None:
        if data[HEADER_STAMP] in self.handed_stamps:
            return  # handed over already (on_local_joint_states)
        self.take_joint_states(data)

    def take_joint_states(self, data: bytes) -> None:
        """joint_states as bytes: the usual message parsed straight from them (ros/joint_state_cdr.py,
        half the cost of rclpy's deserialization and the parse), any other deserialized and taken the
        normal way, which logs what is wrong with it."""
        fast = self.fast_joint_states.parse(data)
        if fast is None:
            self.on_joint_states(deserialize_message(data, JointState))
            return
        sec, nanosec, position, velocity = fast
        self.stamp_in.sec, self.stamp_in.nanosec = sec, nanosec
        q, qd = self.config.from_nao(position), self.config.rate_from_nao(velocity)
        self.cycle(stamp_seconds(self.stamp_in), self.stamp_in, q, qd)

    def on_joint_states(self, msg: JointState) -> None:
        measured = measured_joint_states(self.config, msg, self.log)
        if measured is not None:
            self.cycle(measured[0], msg.header.stamp, *measured[1:])

    def cycle(self, t: float, stamp_in: Time, q: np.ndarray, qd: np.ndarray) -> None:
        """One control cycle on the joint state of stamp ``stamp_in`` (``t`` s): q, qd in MDH angles."""
        clock_now = self.get_clock().now()  # the one clock read of the cycle
        now, steady = clock_now.nanoseconds * 1e-9, time.monotonic()
        verdict = self.gate.admit(t, now, self.log.warn)
        if verdict is None:
            return
        if verdict == StampVerdict.RESTART:
            # time going back with the clock is a restarted driver (simulated time from 0):
            # start afresh; the reference is re-streamed for the new time line
            self.get_logger().info(f"time went back to {t:.3f} s with the clock: the driver restarted")
            self.power.restart()
            self.reference.clear()
        self.watchdog.feed(steady)
        if self.edges.input(False) is not None:  # the input is fresh
            self.log.info("recovered", "joint_states are back: control resumes")
        adopted = self.follower.adopt()  # a new scheme is adopted at this cycle (logged once the command is out)
        reference = self.reference.at(t, self.params.get("reference_tolerance"))
        stamp = clock_now.to_msg()
        status = self.status  # reused: refilled at every cycle
        self.steady_status.begin(status, stamp, self.follower.sequence)
        if reference is None:
            status.stale_input, status.message, status.eta = True, "no reference for this time", self.power.eta
            self.steady_status.fill_redundant(status, None)  # nothing of a last redundant cycle carried over
            self.status_pub.publish(status)
            self.log_adopted(adopted)
            return
        gains = self.params.get("kp"), self.params.get("kd")  # live: a change applies at this cycle
        if self.follower.redundant:
            out = self.redundant_cycle(q, qd, reference, gains)
        else:
            out = self.kernel.control_cycle(q, qd, *reference, self.follower.scheme, *gains, self.config.peak_torque)
        eta = self.power.add(t, out.tau)
        effort = self.config.rate_to_nao(out.tau)
        if self.command_sink is not None:
            answered = Stamp(stamp_in.sec, stamp_in.nanosec)  # a copy: stamp_in is refilled next cycle
            self.command_sink(Command(self.names, effort, answered, self.follower.sequence))
        self.command_pub.publish(self.command.write(stamp, stamp_in, self.follower.sequence, effort))
        if out.status == "singular":
            status.message = f"singular configuration for {self.follower.joint_set}: no torque commanded"
        status.eta, status.tracking_error = eta, out.tracking_error
        saturated = bool(out.saturated.any())
        if saturated:
            status.saturated = True
            status.saturated_joints = [n for n, s in zip(self.names, out.saturated) if s]
        self.steady_status.fill_redundant(status, out)
        steady = self.steady_status.steady(status)  # the usual status: its bytes written in place
        self.status_pub.publish(self.steady_status.write(status) if steady else status)
        # the log lines after the cycle's messages: an rclpy log call costs up to milliseconds
        self.log_adopted(adopted)
        if steady and self.edges.quiet:
            return  # regular, unsaturated, as the last cycle: no edge to report
        self.report(out.status == "singular", out.saturated, status.message)

    def log_adopted(self, adopted: bool) -> None:
        if adopted:
            self.log.info("switch", f"scheme {self.follower.joint_set} adopted (sequence {self.follower.sequence})")

    def redundant_cycle(self, q, qd, reference, gains):
        """The cycle for 5 to 10 motors (redundant_control.redundant_torque), its parameters live."""
        p = self.params
        target = internal_target(
            self.redundant.model, p.get("internal_target"), p.get("squeeze"), p.get("internal_wrench_target")
        )
        weights = np.asarray(p.get("motor_weights"), float)
        return redundant_torque(
            self.redundant, self.follower.joint_set, q, qd, *reference, *gains, self.config.peak_torque, weights, target
        )

    def report(self, singular: bool, saturated: np.ndarray, message: str) -> None:
        """One log line (counted) at each onset and clear of a singular pose or a saturation."""
        for report in self.edges.cycle(singular, bool(saturated.any())):
            if report == Report.SINGULAR:
                self.log.warn(report, message)
            elif report == Report.SINGULAR_CLEAR:
                self.log.info(report, f"regular again under {self.follower.scheme}: torque commanded")
            elif report == Report.SATURATION:
                joints = ", ".join(n for n, s in zip(self.names, saturated) if s)
                self.log.warn(report, f"peak torque reached on {joints}: the command is clamped")
            else:
                self.log.info(report, "no motor at its peak torque any more")


def main(args=None) -> int:
    return run_node(Controller, args)


if __name__ == "__main__":
    raise SystemExit(main())
