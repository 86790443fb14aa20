"""``ros2 run nao_coop_kinematics kinematics``: owns the reference and the passive joints.

- Streams ``reference`` (ClosedChainState): one sample per control step, stamped with the
  time it is for, ``lookahead`` steps ahead of the measured time; the demo trajectory from
  parameters, then goals from ``kinematics/joint_trajectory`` (refused with a logged reason
  when they cannot be followed under the active scheme; with ``auto_scheme``, planned under
  another admissible cooperative scheme, switched to through the scheme manager first).
- On every ``joint_states`` (at most ``passive_rate`` times a second when it is not 0):
  solves the closure from the measured actuated joints, publishes
  ``passive_joint_states`` and ``kinematics/status`` (disagreement with the measured passive
  joints; a closure failure or a near-singular pose is flagged with the nearest singularity
  type and never published as valid).
- Publishes the whole plan ahead on ``kinematics/plan`` (JointTrajectory, latched) whenever
  it changes: the scheme manager checks a switch over all of it.
- ``kinematics/hold`` (std_srvs/Trigger): the reference holds at the measured pose.
- ``robot_description`` (std_msgs/String, transient local): the URDF of the arms with the
  suite's object, unless ``publish_robot_description`` is false (where robot_state_publisher
  publishes it).
- Recovery: when the actuated joints stay further than ``recover_threshold`` from the
  reference for ``recover_cycles`` cycles (a switch that saturated, a controller outage), or
  a new scheme is adopted that far, the reference is re-planned from the measured state back
  to where it was going (held at the measured pose when that cannot be planned).
- Redundant schemes (5 to 10 motors): the closure is solved, and goals and re-plans are
  planned, under a 4-joint scheme the set contains (the admissible one farthest from its
  singularity at the measured pose when the set is adopted); ``reference`` flags all k
  actuated joints, its sigma and ``kinematics/status`` are that 4-joint scheme's.
"""

from __future__ import annotations

import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

from nao_coop_kinematics.actuation import ActuatedSet, regular_minimal
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.analysis.singularities import analyze
from nao_coop_kinematics.closure.closure import ClosedChain, ClosureStatus
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.planning.goal import GoalError, parse_goal
from nao_coop_kinematics.planning.recovery import TrackingMonitor, recovery_path
from nao_coop_kinematics.planning.reference import PlanningError, plan_path
from nao_coop_kinematics.planning.scheme_crossing import CrossingSearch, crossing_candidates
from nao_coop_kinematics.planning.timeline import Timeline
from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states
from nao_coop_kinematics.ros.parameters import (
    Parameters,
    declare_executor,
    declare_grasp,
    declare_scheme_follower,
    declare_stamp_gate,
)
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, REFERENCE, SERVICE, STREAM
from nao_coop_kinematics.ros.robot_description import publish_robot_description
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.stamp_gate import StampVerdict
from nao_coop_kinematics.schemes import SchemeError, SchemeTable
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, KinematicsStatus
from nao_coop_msgs.srv import SetScheme


class Kinematics(Node):
    def __init__(self):
        super().__init__("kinematics")
        p = self.params = Parameters(self)
        self.rate = p.declare(
            "rate", 100.0, "control rate: one reference sample per step [Hz]", 1.0, 5000.0, read_only=True
        )
        self.lookahead = p.declare(
            "lookahead", 10, "reference samples published ahead of the measured time", 1, 1000, read_only=True
        )
        # the passive joints are watched, not controlled: above NAO's 100 Hz they need not follow every step
        self.passive_rate = p.declare(
            "passive_rate",
            0.0,
            "most passive_joint_states and kinematics/status per second of joint_states stamps; 0: every joint_states",
            0.0,
            5000.0,
            read_only=True,
        )
        self.passive_slot: int | None = None
        p.declare(
            "singularity_margin",
            1e-2,
            "smallest singular value of J_s,dep (unit-free) below which a pose is near-singular",
            0.0,
            1.0,
        )
        self.demo_offsets = p.declare(
            "demo_offsets",
            [0.2, 0.1, 0.1, 0.1],
            "demo: moves of the initial scheme's actuated joints, NAO angles [rad]",
            -1.0,
            1.0,
            length=4,
            read_only=True,
        )
        self.demo_duration = p.declare(
            "demo_duration", 1.5, "demo: duration of each move [s]", 0.05, 60.0, read_only=True
        )
        self.demo_moves = p.declare(
            "demo_moves", 4, "demo: number of moves (out and back alternately); 0: none", 0, 1000, read_only=True
        )
        # a goal is planned whole on arrival: its length bounds the planning time and memory
        p.declare("max_goal_duration", 30.0, "longest joint_trajectory goal accepted [s]", 0.01, 3600.0)
        p.declare(
            "auto_scheme",
            False,
            "a goal the active scheme cannot follow (a singularity on the way) is "
            "planned under another admissible cooperative scheme, switched to before the goal starts",
        )
        p.declare(
            "auto_search_time",
            0.08,
            "automatic mode: longest search for that scheme [s] (it plans in the "
            "callback: the lookahead must cover it)",
            0.0,
            10.0,
        )
        p.declare("recover_threshold", 0.1, "tracking is lost beyond this actuated-joint error [rad]", 1e-3, 10.0)
        self.monitor = TrackingMonitor(
            p.get("recover_threshold"),
            p.declare("recover_cycles", 20, "cycles of lost tracking before a re-plan", 1, 100000, read_only=True),
        )
        p.declare("recover_speed", 0.5, "largest joint speed of a re-planned move [rad/s]", 0.01, 10.0)
        declare_executor(p)
        grasp, mass, sides = declare_grasp(p)
        self.gate = declare_stamp_gate(p)
        self.config = load_robot_config()
        self.follower = declare_scheme_follower(p, SchemeTable(load_table2()), self.config.joint_names)
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.q_grasp = self.config.from_nao(np.asarray(grasp, float))
        base = build_model(self.config)
        grasped = with_grasp(base, self.q_grasp, None)
        # the cycle and the planning in compiled code (closure_kernel); the Python chain only
        # names the nearest singularity, off the regular path
        self.kernel, self.chain = ClosureKernel(grasped), ClosedChain(grasped)
        verdicts = admissibility(base, self.config.lower_mdh, self.config.upper_mdh)
        self.cooperative = sorted(s for s, v in verdicts.items() if v.admissible and s.cooperative)
        self.admissible = {s for s, v in verdicts.items() if v.admissible}
        self.q_measured: np.ndarray | None = None
        self.follower.choose_with(self.stand_in)
        self.set_scheme = self.create_client(SetScheme, "scheme_manager/set_scheme")
        self.timeline = Timeline(self.q_grasp)
        self.dt = 1.0 / self.rate
        self.t0: float | None = None
        self.next_k = 0
        self.q_solved = self.q_grasp.copy()
        self.reference_pub = self.health.publisher(ClosedChainState, "reference", REFERENCE)
        self.passive_pub = self.health.publisher(JointState, "passive_joint_states", STREAM)
        self.status_pub = self.health.publisher(KinematicsStatus, "kinematics/status", STREAM)
        self.plan_pub = self.health.publisher(JointTrajectory, "kinematics/plan", LATCHED)
        self.description_pub = publish_robot_description(p, self.health, self.config, grasp, mass, sides, default=True)
        self.create_service(Trigger, "kinematics/hold", self.on_hold, qos_profile=SERVICE)
        self.create_subscription(JointState, "joint_states", self.on_joint_states, STREAM)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        self.create_subscription(JointTrajectory, "kinematics/joint_trajectory", self.on_trajectory, STREAM)

    def stand_in(self, joint_set: ActuatedSet):
        """A redundant set's 4-joint scheme: the contained admissible one with the largest sigma
        of J_s,dep at the measured pose (the grasp before any measurement)."""
        q = self.q_grasp if self.q_measured is None else self.q_measured
        sigma = lambda m: self.kernel.sigma(q, m)  # noqa: E731
        try:
            return regular_minimal(joint_set, self.admissible, sigma)
        except SchemeError:
            # an inadmissible set (the scheme manager never announces one): followed under its
            # most regular 4-joint scheme all the same, whose solves are flagged singular
            self.log.warn(
                "actuation_scheme/inadmissible", f"{joint_set} is inadmissible: the passive joints are not valid"
            )
            return regular_minimal(joint_set, joint_set.minimal_schemes(), sigma)

    # ---------------------------------------------------------------- planning
    def plan(self, q_start, q_act_goal, duration, scheme=None):
        return plan_path(
            self.kernel,
            scheme or self.follower.scheme,
            q_start,
            q_act_goal,
            duration,
            self.dt,
            self.config.lower_mdh,
            self.config.upper_mdh,
            self.params.get("singularity_margin"),
        )

    def plan_demo(self, start: float) -> None:
        act = self.follower.scheme.actuated
        offsets = np.array(self.demo_offsets) * self.config.nao_sign[act]  # NAO -> MDH
        q = self.q_grasp
        for move in range(self.demo_moves):
            try:
                path = self.plan(q, self.q_grasp[act] + (offsets if move % 2 == 0 else 0.0), self.demo_duration)
            except PlanningError as error:
                self.get_logger().error(f"demo trajectory refused: {error}")
                return
            self.timeline.append(start, path)
            start += path.duration
            q = path.q[-1]
        self.publish_plan()

    def start_time(self) -> float:
        now = self.now_time()
        return max(now, self.timeline.end_time or now)

    def on_scheme(self, msg: ActuationScheme) -> None:
        try:
            self.follower.offer(msg.mask, msg.sequence)
        except SchemeError as error:
            self.log.warn("actuation_scheme/bad_scheme", f"actuation_scheme ignored: {error}")

    def on_trajectory(self, msg: JointTrajectory) -> None:
        if not msg.points:
            self.log.warn("kinematics/joint_trajectory/invalid", "joint_trajectory refused: no points")
            return
        point = msg.points[-1]
        try:
            goal = parse_goal(
                msg.joint_names,
                point.positions,
                stamp_seconds(point.time_from_start),
                self.config.joint_names,
                self.follower.scheme,
                self.params.get("max_goal_duration"),
            )
        except GoalError as error:
            self.log.warn("kinematics/joint_trajectory/invalid", f"joint_trajectory refused: {error}")
            return
        q_goal = self.config.from_nao(goal.q_nao)
        try:
            path = self.plan(self.timeline.end_configuration(), q_goal[self.follower.scheme.actuated], goal.duration)
        except PlanningError as error:
            if self.params.get("auto_scheme"):
                candidates = crossing_candidates(self.cooperative, self.follower.scheme, goal.given)
                self.search(
                    CrossingSearch(
                        candidates,
                        q_goal,
                        goal.duration,
                        str(error),
                        self.timeline.end_configuration(),
                        len(self.timeline.segments),
                        time.monotonic() + self.params.get("auto_search_time"),
                    )
                )
            else:
                self.log.warn("kinematics/joint_trajectory/unplannable", f"joint_trajectory refused: {error}")
            return
        start = self.start_time()
        self.timeline.append(start, path)
        self.publish_plan()
        self.get_logger().info(f"joint_trajectory accepted: {goal.duration:.2f} s from t = {start:.2f} s")

    def search(self, search: CrossingSearch) -> None:
        """Automatic mode: the next scheme that plans the goal is requested from the scheme
        manager (STRICT: it checks the pose and the torques); the goal starts once applied."""
        found = search.next_plan(
            lambda s: self.plan(search.q_from, search.goal[s.actuated], search.duration, s), time.monotonic
        )
        if found is not None and not self.set_scheme.service_is_ready():
            search.refusals.append("no scheme manager")
            found = None
        if found is None:
            self.log.warn("kinematics/joint_trajectory/unplannable", search.failure())
            return
        scheme, path = found
        request = SetScheme.Request(scheme=scheme.mask, strictness=SetScheme.Request.STRICT, activate_asap=True)
        self.set_scheme.call_async(request).add_done_callback(lambda f: self.crossed(f, scheme, path, search))
        self.get_logger().info(
            f"joint_trajectory: not followable under {self.follower.scheme} ({search.reason}); "
            f"planned under {scheme}, switching"
        )

    def crossed(self, future, scheme, path, search: CrossingSearch) -> None:
        response = future.result()
        if not response.ok:
            search.refuse(scheme, response.message)
            self.search(search)
            return
        if len(self.timeline.segments) != search.version or not np.array_equal(
            self.timeline.end_configuration(), search.q_from
        ):
            self.log.warn(
                "kinematics/joint_trajectory/superseded",
                "joint_trajectory dropped: another goal came first while the scheme was switched",
            )
            return
        start = self.start_time()
        self.timeline.append(start, path)
        self.publish_plan()
        self.get_logger().info(
            f"joint_trajectory accepted under {scheme}: {path.duration:.2f} s from "
            f"t = {start:.2f} s ({response.message})"
        )

    def publish_plan(self) -> None:
        self.plan_pub.publish(plan_msg(self.config, *self.timeline.remaining(self.now_time(), 0.02)))

    def on_hold(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self.q_measured is None or self.t0 is None:
            response.message = "no joint_states yet: nothing to hold"
            return response
        self.hold(self.q_measured, "hold requested")
        response.success, response.message = True, f"holding at the measured pose under {self.follower.scheme}"
        return response

    def restart_reference(self, timeline: Timeline) -> float:
        """Replace the reference from the next sample on (the samples already streamed ahead are
        streamed again: the controller drops what a re-planned reference overlaps); returns
        the time of that sample."""
        self.next_k = max(0, self.next_k - self.lookahead) + 1
        self.timeline = timeline
        return self.t0 + self.next_k * self.dt

    def hold(self, q: np.ndarray, why: str) -> None:
        """The reference holds at rest at ``q`` from the next sample on."""
        self.restart_reference(Timeline(q))
        self.publish_plan()
        self.log.info("recovery/hold", f"{why}: the reference holds at the measured pose")

    def recover(self, why: str) -> None:
        """Re-plan from the measured state back to where the reference was going."""
        path = recovery_path(
            self.kernel,
            self.follower.scheme,
            self.q_measured,
            self.timeline.end_configuration(),
            self.dt,
            self.config.lower_mdh,
            self.config.upper_mdh,
            self.params.get("singularity_margin"),
            self.params.get("recover_speed"),
        )
        if path is None:
            self.hold(self.q_measured, f"{why}; no way back can be planned under {self.follower.scheme}")
            return
        start = self.restart_reference(Timeline(self.q_measured))
        self.timeline.append(start, path)
        self.publish_plan()
        self.log.info(
            "recovery/replanned",
            f"{why}: re-planned from the measured state, back in {path.duration:.2f} s from t = {start:.2f} s",
        )

    def now_time(self) -> float:
        if self.t0 is None:
            return 0.0
        return self.t0 + (self.next_k - self.lookahead) * self.dt

    # ---------------------------------------------------------------- cycle
    def on_joint_states(self, msg: JointState) -> None:
        measured = measured_joint_states(self.config, msg, self.log)
        if measured is None:
            return
        t, q, qd = measured
        verdict = self.gate.admit(t, self.get_clock().now().nanoseconds * 1e-9, self.log.warn)
        if verdict is None:
            return
        if verdict == StampVerdict.RESTART:
            # time went back with the clock: a restarted driver (simulated time from 0)
            self.get_logger().info(f"time went back to {t:.3f} s: the reference starts again")
            self.t0, self.next_k, self.passive_slot = None, 0, None
            self.timeline = Timeline(self.q_grasp)
        switched = self.follower.adopt()  # a new scheme is adopted at this cycle
        if self.t0 is None:
            self.t0 = t
            self.plan_demo(t)
        self.stream_reference(t)
        slot = None if self.passive_rate == 0.0 else int((t - self.t0) * self.passive_rate + 1e-6)
        if slot is None or slot != self.passive_slot:
            self.passive_slot = slot
            self.solve_passive(msg, q, qd)
        self.watch_tracking(t, q, switched)

    def watch_tracking(self, t: float, q: np.ndarray, switched: bool) -> None:
        """Re-plan when tracking is lost, or when a scheme is adopted far from the reference."""
        act = self.follower.scheme.actuated
        self.q_measured = q
        error = float(np.abs(self.timeline.sample(t)[0][act] - q[act]).max())
        self.monitor.threshold = self.params.get("recover_threshold")
        lost = self.monitor.update(error)
        if lost or (switched and error > self.monitor.threshold):
            self.recover(f"{'tracking lost' if lost else 'scheme adopted'} ({error:.3f} rad from the reference)")

    def stream_reference(self, t: float) -> None:
        scheme = self.follower.scheme
        actuated = [j in self.follower.joint_set.actuated for j in range(len(self.config.joint_names))]
        horizon = int(np.floor((t - self.t0) / self.dt + 1e-9)) + self.lookahead
        while self.next_k <= horizon:
            stamp = self.t0 + self.next_k * self.dt
            q, qd, qdd = self.timeline.sample(stamp)
            sigma = self.kernel.sigma(q, scheme)
            self.reference_pub.publish(
                reference_msg(
                    self.config, stamp, q, qd, qdd, actuated, self.follower.sequence, self.kernel.residual(q), sigma
                )
            )
            self.next_k += 1
        self.timeline.prune(t)

    def solve_passive(self, msg: JointState, q: np.ndarray, qd: np.ndarray) -> None:
        scheme = self.follower.scheme
        solved = self.kernel.closure_state(scheme, q[scheme.actuated], qd[scheme.actuated], self.q_solved)
        status = KinematicsStatus(
            stamp=msg.header.stamp,
            scheme_sequence=self.follower.sequence,
            closure_residual=solved.residual,
            min_singular_value=solved.sigma,
            nearest_singularity="none",
        )
        margin = self.params.get("singularity_margin")
        if solved.status != ClosureStatus.OK or solved.sigma < margin:
            kind = analyze(self.chain, solved.q if solved.status != ClosureStatus.UNREACHABLE else q, scheme).kind
            status.nearest_singularity = kind if kind != "regular" else "actuation"
            status.message = (
                f"closure {solved.status}"
                if solved.status != ClosureStatus.OK
                else f"near a singularity (sigma {solved.sigma:.2e} < {margin:.2e})"
            )
            self.log.warn("singular", f"passive joints not valid: {status.message}")
            self.status_pub.publish(status)
            return  # never published as valid
        self.q_solved = solved.q
        out = JointState()
        out.header.stamp = msg.header.stamp
        out.name = [self.config.joint_names[j] for j in scheme.dependent]
        out.position = self.config.to_nao(solved.q)[scheme.dependent].tolist()
        out.velocity = self.config.rate_to_nao(solved.qd)[scheme.dependent].tolist()
        self.passive_pub.publish(out)
        status.valid = True
        status.passive_disagreement = float(np.abs(solved.q[scheme.dependent] - q[scheme.dependent]).max())
        self.status_pub.publish(status)


def main(args=None) -> int:
    return run_node(Kinematics, args)


if __name__ == "__main__":
    raise SystemExit(main())
