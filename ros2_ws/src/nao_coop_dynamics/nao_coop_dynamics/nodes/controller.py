"""``ros2 run nao_coop_dynamics controller``: computed-torque control of the closed chain.

On every ``joint_states`` message: tau_act = CLIDM at the measured state with the commanded
actuated acceleration (kernel.Kernel.control_cycle, control.computed_torque compiled), the
reference for that stamp taken from the buffered ``reference`` stream
(control.reference_sample); clamped at the peak torque. joint_states are used only when
whole, recent and in order (nao_coop_kinematics.runtime.stamp_gate). The command carries the
joint_states stamp and the scheme sequence. Nothing on this path waits for another node.
A new scheme from ``actuation_scheme`` is adopted at the next cycle. A redundant scheme (5 to
10 motors) runs redundant_control.redundant_torque instead (feedback on the 4 DoF, the k
torques distributed within the peak torques towards the ``internal_target``); its internal
wrench and the distribution's status are on ``controller/status``.
"""

from __future__ import annotations

import bisect
import time
from collections import deque
from collections.abc import Callable

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from nao_coop_dynamics.control.control import reference_sample
from nao_coop_dynamics.control.redundant_control import QP_NOT_USED, TARGET_MODES, internal_target, redundant_torque
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.suite import load_suite, suite_dynamics, suite_redundant_dynamics
from nao_coop_dynamics.nodes.in_process import HANDED, Command, Stamp
from nao_coop_dynamics.ros.controller_status_cdr import SteadyStatusWriter
from nao_coop_dynamics.ros.effort_command_cdr import EffortCommandWriter
from nao_coop_dynamics.ros.joint_state_cdr import HEADER_STAMP, JointStateLayout
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states, reference_state
from nao_coop_kinematics.ros.parameters import (
    Parameters,
    declare_executor,
    declare_grasp,
    declare_model_armature,
    declare_scheme_follower,
    declare_stamp_gate,
)
from nao_coop_kinematics.ros.qos import LATCHED_IN, REFERENCE, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.edges import Edge, EdgeDetector
from nao_coop_kinematics.runtime.stamp_gate import StampVerdict
from nao_coop_kinematics.runtime.watchdog import Watchdog
from nao_coop_kinematics.schemes import SchemeError
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand


class Controller(Node):
    def __init__(self):
        super().__init__("controller")
        p = self.params = Parameters(self)
        # gains and tolerance apply at the next cycle; the rest is fixed at start (read-only)
        p.declare("kp", 400.0, "position gain [1/s^2]", 0.0, 1e5)
        p.declare("kd", 40.0, "velocity gain [1/s]", 0.0, 1e4)
        self.rate = p.declare(
            "rate", 100.0, "control rate, for the joint_states watchdog [Hz]", 1.0, 5000.0, read_only=True
        )
        self.stale_cycles = p.declare(
            "stale_cycles", 3, "joint_states missing for this many cycles: stale input", 1, 1000, read_only=True
        )
        p.declare(
            "reference_tolerance",
            0.006,
            "largest gap between a joint_states stamp and the last reference sample, when no later one has come [s]",
            0.0,
            1.0,
        )
        p.declare(
            "internal_target",
            "none",
            "redundant schemes: none (least power), squeeze or wrench (internal_wrench_target)",
            choices=TARGET_MODES,
        )
        p.declare("squeeze", 0.0, "redundant schemes: the squeeze between the hands [N]", -100.0, 100.0)
        p.declare(
            "internal_wrench_target",
            [0.0] * 6,
            "redundant schemes: the left hand's internal wrench [N; N m], object frame",
            -100.0,
            100.0,
            length=6,
        )
        p.declare(
            "motor_weights", [1.0] * 10, "redundant schemes: power-loss weight of each joint", 1e-6, 1e6, length=10
        )
        declare_executor(p)
        grasp, mass, sides = declare_grasp(p)
        self.gate = declare_stamp_gate(p)
        self.config, self.table = load_suite()
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.follower = declare_scheme_follower(p, self.table, self.config.joint_names)
        self.dynamics = suite_dynamics(self.config, grasp, mass, sides, declare_model_armature(p))
        # the cycle's numerics (closure rates, CLIDM, the law) in one compiled call; control.computed_torque
        # is the readable reference it is tested against (tests/dynamics/test_kernel.py)
        self.kernel = Kernel(self.dynamics.model)
        self.redundant = suite_redundant_dynamics(self.config, grasp, mass, sides, self.dynamics)
        self.ref_times: list[float] = []
        self.ref_samples: list[np.ndarray] = []  # (q, qd, qdd) stacked: one interpolation per cycle
        self.eta = 0.0
        self.last_time: float | None = None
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
        self.reported_stale = False
        self.saturation, self.singular = EdgeDetector(), EdgeDetector()
        self.create_timer(1.0 / self.rate, self.watch, clock=self.steady)

    def watch(self) -> None:
        now = time.monotonic()  # the steady clock, as the watchdog is fed
        if self.last_time is None or not self.watchdog.stale(now):
            return  # not controlling yet, or the input is fresh
        if not self.reported_stale:
            self.log.warn(
                "stale_input",
                f"no joint_states for {self.watchdog.missed_cycles(now)} cycles: "
                f"no torque commanded until they come back",
            )
            self.reported_stale = True
        self.status_pub.publish(
            ControllerStatus(
                stamp=self.get_clock().now().to_msg(),
                scheme_sequence=self.follower.sequence,
                eta=self.eta,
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
        t, sample = parsed
        if self.ref_times and t <= self.ref_times[-1]:
            # a re-planned reference replaces what it overlaps
            cut = bisect.bisect_left(self.ref_times, t)
            del self.ref_times[cut:], self.ref_samples[cut:]
        self.ref_times.append(t)
        self.ref_samples.append(np.stack(sample))

    def reference_at(self, t: float):
        """The reference for time t (control.reference_sample); what is past is dropped."""
        k = bisect.bisect_right(self.ref_times, t + 1e-9) - 1
        if k > 0:  # keep the sample at or before t
            del self.ref_times[:k], self.ref_samples[:k]
        return reference_sample(self.ref_times, self.ref_samples, t, self.params.get("reference_tolerance"))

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
            self.last_time = None
            self.ref_times.clear()
            self.ref_samples.clear()
        self.watchdog.feed(steady)
        if self.reported_stale:
            self.log.info("recovered", "joint_states are back: control resumes")
            self.reported_stale = False
        adopted = self.follower.adopt()  # a new scheme is adopted at this cycle (logged once the command is out)
        reference = self.reference_at(t)
        stamp = clock_now.to_msg()
        status = self.status
        status.stamp, status.scheme_sequence, status.tracking_error = stamp, self.follower.sequence, 0.0
        # the message is reused: a field is reset only when the last cycle set it (setters check types)
        if status.message:
            status.message = ""
        if status.stale_input:
            status.stale_input = False
        if status.saturated:
            status.saturated, status.saturated_joints = False, []
        if reference is None:
            status.stale_input, status.message, status.eta = True, "no reference for this time", self.eta
            redundant_status(status, None)  # nothing of a last redundant cycle carried over
            self.status_pub.publish(status)
            self.log_adopted(adopted)
            return
        gains = self.params.get("kp"), self.params.get("kd")  # live: a change applies at this cycle
        if self.follower.redundant:
            out = self.redundant_cycle(q, qd, reference, gains)
        else:
            out = self.kernel.control_cycle(q, qd, *reference, self.follower.scheme, *gains, self.config.peak_torque)
        if self.last_time is not None:
            self.eta += float(out.tau @ out.tau) * max(0.0, t - self.last_time)
        self.last_time = t
        effort = self.config.rate_to_nao(out.tau)
        if self.command_sink is not None:
            answered = Stamp(stamp_in.sec, stamp_in.nanosec)  # a copy: stamp_in is refilled next cycle
            self.command_sink(Command(self.names, effort, answered, self.follower.sequence))
        self.command_pub.publish(self.command.write(stamp, stamp_in, self.follower.sequence, effort))
        if out.status == "singular":
            status.message = f"singular configuration for {self.follower.joint_set}: no torque commanded"
        status.eta, status.tracking_error = self.eta, out.tracking_error
        saturated = bool(out.saturated.any())
        if saturated:
            status.saturated = True
            status.saturated_joints = [n for n, s in zip(self.names, out.saturated) if s]
        redundant_status(status, out)
        steady = self.steady_status.steady(status)  # the usual status: its bytes written in place
        self.status_pub.publish(self.steady_status.write(status) if steady else status)
        # the log lines after the cycle's messages: an rclpy log call costs up to milliseconds
        self.log_adopted(adopted)
        if steady and not (self.singular.active or self.saturation.active):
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
        edge = self.singular.update(singular)
        if edge == Edge.ONSET:
            self.log.warn("singular", message)
        elif edge == Edge.CLEAR:
            self.log.info("singular_clear", f"regular again under {self.follower.scheme}: torque commanded")
        edge = self.saturation.update(bool(saturated.any()))
        if edge == Edge.ONSET:
            joints = [n for n, s in zip(self.config.joint_names, saturated) if s]
            self.log.warn("saturation", f"peak torque reached on {', '.join(joints)}: the command is clamped")
        elif edge == Edge.CLEAR:
            self.log.info("saturation_clear", "no motor at its peak torque any more")


NAN6 = [float("nan")] * 6


def redundant_status(status: ControllerStatus, out) -> None:
    """The internal wrench and the distribution's status of a cycle (NaN and "not_used" for the
    compiled 4-motor cycle, which has none)."""
    qp_status = getattr(out, "qp_status", QP_NOT_USED)
    if qp_status == QP_NOT_USED:
        # the message is reused: reset only after a redundant cycle (an array setter costs microseconds)
        if status.qp_status != QP_NOT_USED:
            status.internal_wrench = status.internal_wrench_target = status.internal_wrench_missing = NAN6
            status.qp_status = QP_NOT_USED
        return
    status.qp_status = qp_status
    status.internal_wrench = out.internal.tolist()
    status.internal_wrench_target = out.target.tolist()
    status.internal_wrench_missing = out.missing.tolist()


def main(args=None) -> int:
    return run_node(Controller, args)


if __name__ == "__main__":
    raise SystemExit(main())
