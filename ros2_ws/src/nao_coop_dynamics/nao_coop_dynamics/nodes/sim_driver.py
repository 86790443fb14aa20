"""``ros2 run nao_coop_dynamics sim_driver``: the simulated NAO arms.

Steps the arms (sim/stepper.py, exact or MuJoCo) under the commanded torques on the scheme's
actuated joints, publishes ``joint_states`` at ``rate``. A scheme announced on
``actuation_scheme`` is applied by the first command of its sequence and announced on
``sim_driver/applied_scheme`` (the protocol: runtime/driver_protocol.py). ``realtime`` (a
timer) or ``lockstep`` (each step waits for its command; simulated time on ``/clock``).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

import numpy as np
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from nao_coop_dynamics.model.suite import load_suite
from nao_coop_dynamics.nodes.in_process import HANDED, Command, command_key
from nao_coop_dynamics.ros.joint_state_cdr import JointStateWriter
from nao_coop_dynamics.runtime.driver_protocol import Announcement, CommandVerdict, DriverProtocol, StepVerdict
from nao_coop_dynamics.runtime.round_trips import RoundTrips
from nao_coop_dynamics.sim.stepper import suite_stepper
from nao_coop_kinematics.actuation import parse_joint_set, table_number
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.parameters import Parameters, initial_scheme_follower
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds, to_stamp
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.joint_states import JointStateError, order_by_name
from nao_coop_kinematics.runtime.parameter_schema import robot_quantities
from nao_coop_msgs.msg import ActuationScheme, EffortCommand


class SimDriver(Node):
    def __init__(self):
        super().__init__("sim_driver")
        p = self.params = Parameters(self)
        self.config, self.table = c, table = load_suite()
        # nodes/sim_driver.yaml: the values at start; the live ones (not read-only) through p.get
        v = self.values = p.declare_node(__file__, robot_quantities(c, table))
        self.rate, self.mode, self.engine, self.start_subscribers = v.rate, v.mode, v.engine, v.start_subscribers
        scheme = initial_scheme_follower(p, table, c.joint_names).joint_set
        self.stepper = suite_stepper(c, v, scheme.actuated)
        names = [c.joint_names[j] for j in scheme.actuated]
        number = table_number(table, scheme)
        applied = ActuationScheme(mask=scheme.mask, paper_number=number, actuated_joint_names=names)
        self.lockstep = self.mode == "lockstep"
        self.protocol = DriverProtocol(
            Announcement(0, scheme, applied), lambda mask: parse_joint_set(table, mask), self.lockstep, 1 / self.rate
        )
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.command: tuple[float, np.ndarray] | None = None  # (steady receive time, tau MDH)
        self.waiting_since = time.monotonic()
        self.state = JointStateWriter(c.joint_names)  # laid out once, written in place at every step
        self.local_readers: list[Callable[[bytes], None]] = []
        self.round_trips = RoundTrips()  # real time: joint_states stamp -> its command here
        self.joint_pub = self.health.publisher(JointState, "joint_states", STREAM)
        self.applied_pub = self.health.publisher(ActuationScheme, "sim_driver/applied_scheme", LATCHED)
        self.clock_pub = self.health.publisher(Clock, "/clock", 10) if self.lockstep else None
        self.handed_commands: deque[tuple[int, int, int]] = deque(maxlen=HANDED)  # the last few handed over
        self.create_subscription(EffortCommand, "controller/commands", self.on_command_topic, STREAM)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        applied.stamp = to_stamp(0.0)
        self.applied_pub.publish(applied)
        if self.lockstep:
            self.publish_state()
            self.create_timer(0.05, self.lockstep_watch)  # re-offer the state, detect a silent controller
        else:
            self.create_timer(1.0 / self.rate, self.realtime_step)
        mode = f"{self.engine} engine, {self.mode} at {self.rate:g} Hz"
        self.get_logger().info(f"sim_driver: {mode}, scheme {scheme.mask}")

    def on_scheme(self, msg: ActuationScheme) -> None:
        released = self.protocol.announce(msg.sequence, msg.mask, msg, self.log.warn).released
        if released is not None:
            self.on_command(released)  # the early command for it: checked again now

    def on_command_topic(self, msg: EffortCommand) -> None:
        if command_key(msg) in self.handed_commands:
            return  # handed over already (take_local_command)
        self.on_command(msg)

    def take_local_command(self, command: Command) -> None:
        """A command handed over in-process by a composed controller (nodes/in_process.py):
        checked as one from DDS, whose copy is then skipped."""
        self.handed_commands.append(command_key(command))
        self.on_command(command)

    def on_command(self, msg: EffortCommand | Command) -> None:
        if self.lockstep and self.stepper.step_count == 0:
            start = self.protocol.lockstep_start(self.joint_pub.get_subscription_count() >= self.start_subscribers)
            if start is not None:
                return self.act(start, None)
        tau = self.command_torque(msg)
        if tau is None:
            return
        if self.lockstep:
            self.act(self.protocol.commanded(), tau)
        else:
            self.command = (time.monotonic(), tau)

    def command_torque(self, msg: EffortCommand | Command) -> np.ndarray | None:
        """The torque of a command, or None (dropped, logged): checked whole before it applies a scheme."""
        try:
            effort = order_by_name(msg.name, msg.effort, self.config.joint_names, "effort")
        except JointStateError as error:
            self.log.warn(f"controller/commands/{error.kind}", f"command dropped: {error}")
            return None
        answered, now = stamp_seconds(msg.joint_states_stamp), stamp_seconds(self.now_stamp())
        timeout = self.params.get("command_timeout")
        verdict = self.protocol.command(msg.scheme_sequence, answered, now, timeout, msg, self.log.warn)
        if verdict == CommandVerdict.OLD_COMMAND:
            return None
        if not self.lockstep:
            self.round_trips.record(now - answered)
        applied = self.protocol.applied
        if verdict == CommandVerdict.SWITCH:
            self.stepper.plant.set_scheme(applied.scheme.actuated)
            applied.message.stamp = self.now_stamp()
            self.applied_pub.publish(applied.message)
            self.get_logger().info(f"applied scheme {applied.message.mask} (sequence {applied.sequence})")
        if not verdict.taken:
            return None  # dropped, or early: taken when its scheme is announced (on_scheme)
        return self.stepper.motor_torque(effort, applied.scheme.actuated)

    def realtime_step(self) -> None:
        ready = self.stepper.step_count > 0 or self.joint_pub.get_subscription_count() >= self.start_subscribers
        (at, tau), p = self.command or (None, None), self.params
        verdict = self.protocol.tick(ready, time.monotonic(), at, p.get("command_timeout"), p.get("start_commands"))
        self.act(verdict, tau)

    def lockstep_watch(self) -> None:
        waited = time.monotonic() - self.waiting_since
        self.act(self.protocol.watch(self.stepper.step_count > 0, waited, self.params.get("lockstep_timeout")), None)

    def act(self, verdict: StepVerdict, tau: np.ndarray | None) -> None:
        """What the protocol says: nothing, the state offered again, or a step (a line when commands stop or resume)."""
        if verdict == StepVerdict.HOLD:
            self.publish_state(clock=self.stepper.step_count == 0)  # (a subscriber may have joined late)
        if not verdict.steps:
            return
        if (line := self.protocol.step_line(verdict)) is not None:
            self.log.emit(line)
        self.advance(tau if verdict.commanded else None)

    def advance(self, tau: np.ndarray | None) -> None:
        """One step (sim/stepper.py) under ``tau``, or joint damping alone when it is None."""
        p = self.params
        step = self.stepper.step(
            tau, p.get("stale_damping"), p.get("free_substep"), p.get("runaway_speed"), p.get("joint_stops")
        )
        for warning, kind, message in step.lines:
            (self.log.warn if warning else self.log.info)(kind, message)
        self.publish_state()
        self.waiting_since = time.monotonic()

    def close(self) -> None:
        """At the stop, in real time: the round trips (the command's way back, which the controller's stamps miss)."""
        if (summary := self.round_trips.summary()) is not None:
            print(f"sim_driver: command round trip {summary}", flush=True)

    def add_local_reader(self, reader: Callable[[bytes], None]) -> None:
        """A joint_states reader in this process (nodes/in_process.py), handed each state before the publish."""
        self.local_readers.append(reader)

    def now_stamp(self):
        """Simulated time in lock-step, the node's clock in real time."""
        return to_stamp(self.stepper.t) if self.lockstep else self.get_clock().now().to_msg()

    def publish_state(self, clock: bool = True) -> None:
        stamp, c, s = self.now_stamp(), self.config, self.stepper
        if self.clock_pub is not None and clock:
            self.clock_pub.publish(Clock(clock=stamp))
        q, qd, effort = c.to_nao(s.q), c.rate_to_nao(s.qd), c.rate_to_nao(s.last_effort)
        data = self.state.write(stamp.sec, stamp.nanosec, q, qd, effort)
        for reader in self.local_readers:
            reader(data)
        self.joint_pub.publish(data)


def main(args=None) -> int:
    return run_node(SimDriver, args)


if __name__ == "__main__":
    raise SystemExit(main())
