"""``ros2 run nao_coop_dynamics sim_driver``: the simulated NAO arms.

Integrates the closed chain's direct dynamics in full coordinates (KKT, RK4 + projection)
with the commanded torques on the actuated joints and none on the passive ones (optional
viscous friction there). Joint modes follow the switch protocol: a new scheme announced on
``actuation_scheme`` is applied exactly when the first command carrying its sequence
arrives, and announced on ``sim_driver/applied_scheme``. Commands for any other sequence
are never applied. A scheme may actuate 4 to 10 joints (redundant actuation): the command's
torques are applied on exactly the scheme's actuated joints. Publishes ``joint_states`` (position,
velocity, effort) at ``rate``.
Without fresh commands: zero motor torque with joint damping, integrated in substeps of at
most ``free_substep`` (the free chain has a fast mode a 10 ms RK4 step cannot follow).

Modes: ``realtime`` (a wall-clock timer) or ``lockstep`` (each step waits for the command
computed from the previous joint_states; simulated time on ``/clock``), for deterministic tests.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

import numpy as np
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite, suite_object
from nao_coop_dynamics.nodes.in_process import HANDED, Command, command_key
from nao_coop_dynamics.ros.joint_state_cdr import JointStateWriter
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.plant import ENGINES, PlantMismatch, Push
from nao_coop_dynamics.sim.plant import advance as advance_plant
from nao_coop_kinematics.actuation import parse_joint_set, table_number
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.joint_limits import apply_stops
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.parameters import Parameters, declare_executor, declare_grasp
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds, to_stamp
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.edges import Edge, EdgeDetector
from nao_coop_kinematics.runtime.joint_states import JointStateError, order_by_name
from nao_coop_kinematics.schemes import SchemeError
from nao_coop_msgs.msg import ActuationScheme, EffortCommand

ROUND_TRIPS = 1 << 16


class SimDriver(Node):
    def __init__(self):
        super().__init__("sim_driver")
        self.params = Parameters(self)
        p = self.params
        self.rate = p.declare("rate", 100.0, "simulation and joint_states rate [Hz]", 1.0, 5000.0, read_only=True)
        self.mode = p.declare(
            "mode", "realtime", "realtime or lockstep", choices=("realtime", "lockstep"), read_only=True
        )
        p.declare(
            "passive_viscous_friction",
            0.0,
            "exact engine: viscous friction of passive joints [N m s/rad]",
            0.0,
            10.0,
            read_only=True,
        )
        p.declare("stale_damping", 0.05, "joint damping when no command arrives [N m s/rad]", 0.0, 10.0)
        p.declare("command_timeout", 0.05, "realtime: a command older than this is stale [s]", 0.001, 10.0)
        p.declare(
            "lockstep_timeout",
            1.0,
            "lockstep: wall time to wait for a command before stepping without one [s]",
            0.01,
            60.0,
        )
        p.declare(
            "free_substep",
            0.001,
            "longest integration step while no command arrives [s]: with every "
            "joint free the chain has a fast mode (the light wrist links) that RK4 at 10 ms cannot follow",
            1e-5,
            0.1,
        )
        p.declare(
            "runaway_speed", 20.0, "a joint faster than this is a failed step: the state is held [rad/s]", 0.1, 1000.0
        )
        p.declare(
            "start_commands",
            5,
            "realtime: steps under a fresh command before a missing command means "
            "zero torque (before that the arms are held)",
            1,
            1000,
        )
        p.declare("joint_stops", True, "NAO's joint ranges are stops: a joint is held at the end of its range")
        self.start_subscribers = p.declare(
            "start_subscribers",
            0,
            "wait for this many joint_states subscribers before the first step "
            "(all participants, a recorder among them, connected)",
            0,
            100,
            read_only=True,
        )
        self.initial_scheme = p.declare(
            "initial_scheme", "11100-00100", "scheme at start (mask or Table 2 number)", read_only=True
        )
        self.engine = p.declare(
            "engine",
            "exact",
            "the plant: exact (the project's KKT dynamics, exact closure) "
            "or mujoco (an independent engine: soft welds, joint limits, friction)",
            choices=ENGINES,
            read_only=True,
        )
        mismatch = self.declare_mismatch(p)
        declare_executor(p)
        grasp, mass, sides = declare_grasp(p)
        self.config, self.table = load_suite()
        try:
            scheme = parse_joint_set(self.table, self.initial_scheme, self.config.joint_names)
        except SchemeError as error:
            raise ValueError(f"initial_scheme: {error}") from None
        self.model, self.q = grasped_suite_model(self.config, grasp, mass, sides)
        self.qd = np.zeros(10)
        self.chain = ClosedChain(self.model)  # for the joint stops of the exact engine
        grasped, q_grasp = suite_object(self.config, grasp, mass, sides)
        options = (
            {"passive_friction": PassiveFriction(viscous=p.get("passive_viscous_friction"))}
            if self.engine == "exact"
            else {"settings": load_mujoco_settings()}
        )
        self.plant = make_plant(self.engine, self.config, q_grasp, grasped, scheme.actuated, mismatch, **options)
        self.applied = ActuationScheme(
            mask=scheme.mask,
            paper_number=table_number(self.table, scheme),
            sequence=0,
            actuated_joint_names=[self.config.joint_names[j] for j in scheme.actuated],
        )
        self.scheme = scheme
        self.pending: ActuationScheme | None = None
        # a command for a newer scheme than the driver has been told of: the controller heard
        # actuation_scheme first; it waits here for the announcement instead of being dropped
        # (in lock-step a dropped one stalls the step until lockstep_timeout)
        self.early: EffortCommand | Command | None = None
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.step_count = 0
        self.last_effort = np.zeros(10)
        self.command: tuple[float, np.ndarray] | None = None  # (wall receive time, tau MDH)
        self.waiting_since = time.monotonic()
        self.silent = False
        self.offered_to_all = False
        self.stops = EdgeDetector()
        self.controlled_steps = 0

        # laid out once, written in place at every step: the publish sends bytes
        self.state = JointStateWriter(self.config.joint_names)
        self.local_readers: list[Callable[[bytes], None]] = []
        # real time: joint_states stamp -> its command here, for the last ROUND_TRIPS commands
        self.round_trips, self.commands_timed = np.full(ROUND_TRIPS, np.nan), 0
        self.joint_pub = self.health.publisher(JointState, "joint_states", STREAM)
        self.applied_pub = self.health.publisher(ActuationScheme, "sim_driver/applied_scheme", LATCHED)
        self.clock_pub = self.health.publisher(Clock, "/clock", 10) if self.mode == "lockstep" else None
        self.handed_commands: deque[tuple[int, int, int]] = deque(maxlen=HANDED)  # the last few handed over
        self.create_subscription(EffortCommand, "controller/commands", self.on_command_topic, STREAM)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        self.applied.stamp = to_stamp(self.t)
        self.applied_pub.publish(self.applied)
        if self.mode == "realtime":
            self.create_timer(1.0 / self.rate, self.realtime_step)
        else:
            self.publish_state()
            self.create_timer(0.05, self.lockstep_watch)  # re-offer the state, detect a silent controller
        self.get_logger().info(
            f"sim_driver: {self.engine} engine, {self.mode} at {self.rate:g} Hz, scheme {scheme.mask}"
        )

    @staticmethod
    def declare_mismatch(p: Parameters) -> PlantMismatch:
        """Plant-only parameters: what the arms really are, not what the controller is told."""
        mass = p.declare(
            "plant_object_mass", 0.0, "the object's true mass [kg]; 0: as object_mass", 0.0, 10.0, read_only=True
        )
        offset = p.declare(
            "plant_com_offset",
            [0.0, 0.0, 0.0],
            "the object's true centre of mass minus the nominal one, in frame 5 [m]",
            -0.5,
            0.5,
            length=3,
            read_only=True,
        )
        scale = p.declare(
            "plant_link_mass_scale", 1.0, "a factor on every link's mass and inertia", 0.1, 10.0, read_only=True
        )
        push_time = p.declare(
            "push_time",
            -1.0,
            "mujoco: an external wrench on the object from this plant time [s]; negative: none",
            -1.0,
            1e6,
            read_only=True,
        )
        duration = p.declare("push_duration", 0.1, "mujoco: its duration [s]", 1e-3, 100.0, read_only=True)
        wrench = p.declare(
            "push_wrench",
            [0.0] * 6,
            "mujoco: the wrench [force N; moment N m], world axes",
            -100.0,
            100.0,
            length=6,
            read_only=True,
        )
        push = Push(push_time, duration, np.asarray(wrench, float)) if push_time >= 0 else None
        return PlantMismatch(
            object_mass=mass or None, com_offset=np.asarray(offset, float), link_mass_scale=scale, push=push
        )

    # ---------------------------------------------------------------- inputs
    def on_scheme(self, msg: ActuationScheme) -> None:
        if msg.sequence == self.applied.sequence:
            return
        try:
            parse_joint_set(self.table, msg.mask)
        except SchemeError as error:
            self.log.warn("actuation_scheme/bad_scheme", f"actuation_scheme ignored: {error}")
            return
        self.pending = msg
        early, self.early = self.early, None
        if early is not None and early.scheme_sequence == msg.sequence:
            self.on_command(early)

    def _command_torque(self, msg: EffortCommand | Command) -> np.ndarray | None:
        """The torque of a command, or None (dropped, logged): checked whole before a
        pending scheme is applied on its sequence, so that a bad command changes nothing."""
        try:
            effort = order_by_name(msg.name, msg.effort, self.config.joint_names, "effort")
        except JointStateError as error:
            self.log.warn(f"controller/commands/{error.kind}", f"command dropped: {error}")
            return None
        answered = stamp_seconds(msg.joint_states_stamp)
        now = stamp_seconds(self.now_stamp())
        window = 0.5 / self.rate if self.mode == "lockstep" else self.params.get("command_timeout")
        if abs(answered - now) > window:
            self.log.warn(
                "controller/commands/old_command",
                f"command for the joint_states of {answered:.3f} s dropped at {now:.3f} s (window {window:g} s)",
            )
            return None
        if self.mode == "realtime":
            self.round_trips[self.commands_timed % ROUND_TRIPS] = now - answered
            self.commands_timed += 1
        if self.pending is not None and msg.scheme_sequence == self.pending.sequence:
            self.applied, self.pending = self.pending, None
            self.scheme = parse_joint_set(self.table, self.applied.mask)
            self.plant.set_scheme(self.scheme.actuated)
            self.applied.stamp = self.now_stamp()
            self.applied_pub.publish(self.applied)
            self.get_logger().info(f"applied scheme {self.applied.mask} (sequence {self.applied.sequence})")
        if msg.scheme_sequence == self.applied.sequence + 1 and self.pending is None:
            # the next scheme, not announced here yet: taken when it is (on_scheme), checked again then
            self.early = msg
            return None
        if msg.scheme_sequence != self.applied.sequence:
            self.log.warn(
                "controller/commands/wrong_sequence",
                f"command for scheme sequence {msg.scheme_sequence} dropped; applying sequence {self.applied.sequence}",
            )
            return None
        tau = np.zeros(10)
        act = self.scheme.actuated
        tau[act] = self.config.rate_from_nao(effort)[act]  # passive joints carry no motor torque
        return np.clip(tau, -self.config.peak_torque, self.config.peak_torque)

    def on_command_topic(self, msg: EffortCommand) -> None:
        if command_key(msg) in self.handed_commands:
            return  # handed over already (take_local_command)
        self.on_command(msg)

    def take_local_command(self, command: Command) -> None:
        """A command handed over in-process by a composed controller before it publishes it
        (nodes/in_process.py): checked and applied as one from DDS, whose copy is then skipped."""
        self.handed_commands.append(command_key(command))
        self.on_command(command)

    def on_command(self, msg: EffortCommand | Command) -> None:
        if self.mode == "lockstep" and self.t == 0.0:
            if not self._participants_ready():
                return
            if not self.offered_to_all:
                # offer the first state once more, now that everyone listens (a recorder
                # among them), and step on the command computed from that offer
                self.offered_to_all = True
                self.publish_state()
                return
        tau = self._command_torque(msg)
        if tau is None:
            return
        if self.mode == "realtime":
            self.command = (time.monotonic(), tau)
            return
        if self.silent:
            self.get_logger().info("commands are back: control resumes")
            self.silent = False
        self.advance(tau)

    # ---------------------------------------------------------------- stepping
    @property
    def t(self) -> float:
        """Simulated time: a step count, so that stamps are exact multiples of the step."""
        return self.step_count / self.rate

    def advance(self, tau: np.ndarray | None) -> None:
        """One step under the commanded torque, or, when ``tau`` is None, under joint damping
        alone (in substeps of at most ``free_substep``: the damping follows the velocity)."""
        step, verdict = advance_plant(
            self.plant,
            tau,
            1.0 / self.rate,
            self.params.get("stale_damping"),
            self.params.get("free_substep"),
            self.params.get("runaway_speed"),
        )
        q, qd = step.q, step.qd
        if verdict == "failed":
            # a singular KKT system (the chain at a constraint singularity) or a blow-up: the
            # plant kept the last state, at rest
            self.log.warn("integration", f"step failed (closure residual {step.residual:.2e}): state held at rest")
        else:
            if verdict == "closure_warning":
                self.log.warn("closure", f"closure residual {step.residual:.2e} after the step ({self.engine})")
            if self.engine == "exact":  # MuJoCo has the joint ranges as limits of its own
                q, qd = self.stop_at_limits(q, qd)
                self.plant.set_state(q, qd)
        self.q, self.qd = q, qd
        self.last_effort = self.damped(qd) if tau is None else step.tau
        self.step_count += 1
        self.publish_state()
        self.waiting_since = time.monotonic()

    def stop_at_limits(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """NAO's joint ranges as stops (``joint_stops``), logged at each onset and release."""
        if not self.params.get("joint_stops"):
            return q, qd
        result = apply_stops(self.chain, q, qd, self.config.lower_mdh, self.config.upper_mdh)
        edge = self.stops.update(bool(result.stopped.any()))
        if edge == Edge.ONSET:
            names = [n for n, s in zip(self.config.joint_names, result.stopped) if s]
            self.log.warn("joint_stop", f"{', '.join(names)} at the end of NAO's range: held at the stop")
        elif edge == Edge.CLEAR:
            self.log.info("joint_stop_clear", "every joint within its range again")
        return result.q, result.qd

    def damped(self, qd: np.ndarray) -> np.ndarray:
        """No command: zero motor torque, joint damping so that the arms come to rest."""
        return -self.params.get("stale_damping") * qd

    def realtime_step(self) -> None:
        if self.step_count == 0 and not self._participants_ready():
            return
        fresh = self.command is not None and time.monotonic() - self.command[0] <= self.params.get("command_timeout")
        if not fresh and self.controlled_steps < self.params.get("start_commands"):
            # until control is established the arms are held where they are (motors stiff, as
            # NAO holds its pose before a controller takes over): offer the state, do not
            # integrate (a controller still waiting for its reference would let them sag)
            self.publish_state()
            return
        if fresh:
            if self.silent:
                self.log.info("recovered", "commands are back: control resumes")
                self.silent = False
            self.controlled_steps += 1
            self.advance(self.command[1])
        else:
            if not self.silent:
                self.log.warn("stale_input", "no command from the controller: zero torque with joint damping")
                self.silent = True
            self.advance(None)

    def _participants_ready(self) -> bool:
        return self.joint_pub.get_subscription_count() >= self.start_subscribers

    def lockstep_watch(self) -> None:
        waited = time.monotonic() - self.waiting_since
        if self.t > 0.0 and waited > self.params.get("lockstep_timeout"):
            if not self.silent:
                self.get_logger().warning("no command from the controller: stepping with zero torque and damping")
                self.silent = True
            self.advance(None)
        elif waited > 0.1:
            self.publish_state(clock=self.t == 0.0)  # offer the state again (a subscriber may have joined late)

    def close(self) -> None:
        """At the stop, in real time: one line of the round trip, joint_states stamp -> the
        command answering it here (what the controller's stamps leave out: the command's way back)."""
        timed = self.round_trips[np.isfinite(self.round_trips)]
        if len(timed):
            p50, p99 = np.percentile(timed, [50, 99]) * 1e3
            print(
                f"sim_driver: command round trip p50 {p50:.3f} ms p99 {p99:.3f} ms (last {len(timed)} commands)",
                flush=True,
            )

    def add_local_reader(self, reader: Callable[[bytes], None]) -> None:
        """A joint_states reader in this process (control_loop's controller, nodes/in_process.py),
        handed each state's bytes before the publish, so that its cycle does not wait for the
        hand-off to every other reader. Real time only (wired by control_loop then)."""
        self.local_readers.append(reader)

    def now_stamp(self):
        """Simulated time in lock-step, the node's clock in real time."""
        return to_stamp(self.t) if self.mode == "lockstep" else self.get_clock().now().to_msg()

    def publish_state(self, clock: bool = True) -> None:
        stamp = self.now_stamp()
        if self.clock_pub is not None and clock:
            self.clock_pub.publish(Clock(clock=stamp))
        c = self.config
        state = self.state.write(
            stamp.sec, stamp.nanosec, c.to_nao(self.q), c.rate_to_nao(self.qd), c.rate_to_nao(self.last_effort)
        )
        for reader in self.local_readers:
            reader(state)
        self.joint_pub.publish(state)


def main(args=None) -> int:
    return run_node(SimDriver, args)


if __name__ == "__main__":
    raise SystemExit(main())
