"""``ros2 run nao_coop_dynamics sim_driver``: the simulated arms, NAO's or (``robot``) any
described pair's (sim/pair_stepper.py: its plant from the URDF, its joints on every message).

Steps the arms (sim/stepper.py, exact or MuJoCo) under the commanded torques on the scheme's
actuated joints, publishes ``joint_states`` at ``rate``. A scheme announced on
``actuation_scheme`` is applied by the first command of its sequence and announced on
``sim_driver/applied_scheme`` (the protocol: runtime/driver_protocol.py). ``realtime`` (a
timer) or ``lockstep`` (each step waits for its command; simulated time on ``/clock``). An
adapter of runtime/driver_core.py: it converts messages and publishes what the core says.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from nao_coop_dynamics.nodes.in_process import HANDED, Command, command_key
from nao_coop_dynamics.ros.joint_state_cdr import JointStateWriter
from nao_coop_dynamics.runtime.driver_core import DriverCore, Incoming, Reaction
from nao_coop_dynamics.runtime.driver_protocol import Announcement, DriverProtocol
from nao_coop_dynamics.sim.pair_stepper import pair_stepper
from nao_coop_dynamics.sim.stepper import suite_stepper
from nao_coop_kinematics.ros.description_watch import watch_description
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.parameters import Parameters, initial_scheme_follower
from nao_coop_kinematics.ros.qos import DEEP_INPUT, LATCHED, LATCHED_IN, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds, to_stamp
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import suite_quantities
from nao_coop_kinematics.runtime.suite_robot import NaoRobot
from nao_coop_msgs.msg import ActuationScheme, EffortCommand


class SimDriver(Node):
    def __init__(self):
        super().__init__("sim_driver")
        p = self.params = Parameters(self)
        self.robot = robot = p.declare_robot(__file__)  # NAO's or a described pair (runtime/suite_robot.py)
        # nodes/sim_driver.yaml: the values at start; the live ones (not read-only) through p.get
        v = self.values = p.declare_node(__file__, suite_quantities(robot))
        self.rate, self.mode, self.engine, self.start_subscribers = v.rate, v.mode, v.engine, v.start_subscribers
        names = robot.joint_names
        if isinstance(robot, NaoRobot):
            scheme = initial_scheme_follower(p, robot.table, names).joint_set
            self.stepper = suite_stepper(robot.config, v, scheme.actuated)
        else:
            self.params.refuse_nao_only(v, robot.name)
            scheme = robot.parse(v.initial_scheme)
            self.stepper = pair_stepper(robot, v, scheme.actuated)
        applied = ActuationScheme(
            mask=scheme.mask,
            paper_number=robot.paper_number(scheme),
            actuated_joint_names=[names[j] for j in scheme.actuated],
        )
        self.lockstep = self.mode == "lockstep"
        start = Announcement(0, scheme, applied)
        self.protocol = DriverProtocol(start, robot.parse, self.lockstep, 1 / self.rate)
        self.log = ThrottledLog(self)
        watch_description(self, robot, self.log)  # another robot's robot_description, a file changed
        self.health = Health(self, self.log)
        self.core = DriverCore(self.protocol, self.stepper, names, p.get, self.log.emit, time.monotonic())
        self.round_trips = self.core.round_trips
        self.state = JointStateWriter(names)  # laid out once, written in place at every step
        self.local_readers: list[Callable[[bytes], None]] = []
        self.joint_pub = self.health.publisher(JointState, "joint_states", STREAM)
        self.applied_pub = self.health.publisher(ActuationScheme, "sim_driver/applied_scheme", LATCHED)
        self.clock_pub = self.health.publisher(Clock, "/clock", 10) if self.lockstep else None
        self.handed_commands: deque[tuple[int, int, int]] = deque(maxlen=HANDED)  # the last few handed over
        self.create_subscription(EffortCommand, "controller/commands", self.on_command_topic, DEEP_INPUT)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        applied.stamp = to_stamp(0.0)
        self.applied_pub.publish(applied)
        if self.lockstep:
            self.publish_state()
            self.create_timer(0.05, self.lockstep_watch)  # re-offer the state, detect a silent controller
        else:
            self.create_timer(1.0 / self.rate, self.realtime_step)
        mode = f"{self.engine} engine, {self.mode} at {self.rate:g} Hz"
        self.get_logger().info(f"sim_driver: {robot.name}, {mode}, scheme {scheme.mask}")

    @property
    def command(self):
        """Real time: the last taken command (steady receive time, tau MDH), or None."""
        return self.core.command_at

    def ready(self) -> bool:
        """Every participant listens (``start_subscribers`` of joint_states)."""
        return self.joint_pub.get_subscription_count() >= self.start_subscribers

    def on_scheme(self, msg: ActuationScheme) -> None:
        now = self.now_seconds()
        self.react(self.core.announce(msg.sequence, msg.mask, msg, now, time.monotonic(), self.ready()), now)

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
        incoming = Incoming(msg.name, msg.effort, stamp_seconds(msg.joint_states_stamp), msg.scheme_sequence)
        now = self.now_seconds()
        self.react(self.core.command(incoming, now, time.monotonic(), self.lockstep and self.ready()), now)

    def realtime_step(self) -> None:
        self.react(self.core.tick(self.ready(), time.monotonic()))

    def lockstep_watch(self) -> None:
        self.react(self.core.watch(time.monotonic()))

    def react(self, reaction: Reaction, now: float = 0.0) -> None:
        """Announce a scheme just applied (stamped ``now``, when the command applying it came), then the state."""
        if reaction.applied is not None:
            message = reaction.applied.message
            message.stamp = to_stamp(now)
            self.applied_pub.publish(message)
        if reaction.publish:
            self.publish_state(reaction.clock)

    def close(self) -> None:
        """At the stop, in real time: the round trips (the command's way back, which the controller's stamps miss)."""
        if (summary := self.round_trips.summary()) is not None:
            print(f"sim_driver: command round trip {summary}", flush=True)

    def add_local_reader(self, reader: Callable[[bytes], None]) -> None:
        """A joint_states reader in this process (nodes/in_process.py), handed each state before the publish."""
        self.local_readers.append(reader)

    def now_seconds(self) -> float:
        """Simulated time in lock-step, the node's clock in real time [s]."""
        return self.stepper.t if self.lockstep else self.get_clock().now().nanoseconds * 1e-9

    def now_stamp(self):
        """Simulated time in lock-step, the node's clock in real time."""
        return to_stamp(self.stepper.t) if self.lockstep else self.get_clock().now().to_msg()

    def publish_state(self, clock: bool = True) -> None:
        stamp, r, s = self.now_stamp(), self.robot, self.stepper
        if self.clock_pub is not None and clock:
            self.clock_pub.publish(Clock(clock=stamp))
        q, qd, effort = r.to_message(s.q), r.rate_to_message(s.qd), r.rate_to_message(s.last_effort)
        data = self.state.write(stamp.sec, stamp.nanosec, q, qd, effort)
        for reader in self.local_readers:
            reader(data)
        self.joint_pub.publish(data)


def main(args=None) -> int:
    return run_node(SimDriver, args)


if __name__ == "__main__":
    raise SystemExit(main())
