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
from nao_coop_kinematics.planning.reference_streamer import ReferenceStreamer
from nao_coop_kinematics.planning.scheme_crossing import Crossing, CrossingSearch, CrossingStep, crossing_candidates
from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states
from nao_coop_kinematics.ros.parameters import Parameters, initial_scheme_follower
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, REFERENCE, SERVICE, STREAM
from nao_coop_kinematics.ros.robot_description import publish_robot_description
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import robot_quantities
from nao_coop_kinematics.runtime.stamp_gate import StampGate, StampVerdict
from nao_coop_kinematics.schemes import SchemeError, SchemeTable
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, KinematicsStatus
from nao_coop_msgs.srv import SetScheme


class Kinematics(Node):
    def __init__(self):
        super().__init__("kinematics")
        p = self.params = Parameters(self)
        self.config = load_robot_config()
        table = SchemeTable(load_table2())
        # nodes/kinematics.yaml: the values at start; the live ones (not read-only) through p.get
        v = self.values = p.declare_node(__file__, robot_quantities(self.config, table))
        self.rate, self.lookahead, self.passive_rate = v.rate, v.lookahead, v.passive_rate
        self.demo_offsets, self.demo_duration, self.demo_moves = v.demo_offsets, v.demo_duration, v.demo_moves
        self.monitor = TrackingMonitor(v.recover_threshold, v.recover_cycles)
        grasp, mass, sides = v.grasp_nao, v.object_mass, v.object_sides
        self.gate = StampGate(v.max_input_age)
        self.follower = initial_scheme_follower(p, table, self.config.joint_names)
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
        self.dt = 1.0 / self.rate
        self.stream = ReferenceStreamer(self.q_grasp, self.dt, self.lookahead, self.passive_rate)
        self.q_solved = self.q_grasp.copy()
        self.reference_pub = self.health.publisher(ClosedChainState, "reference", REFERENCE)
        self.passive_pub = self.health.publisher(JointState, "passive_joint_states", STREAM)
        self.status_pub = self.health.publisher(KinematicsStatus, "kinematics/status", STREAM)
        self.plan_pub = self.health.publisher(JointTrajectory, "kinematics/plan", LATCHED)
        self.description_pub = publish_robot_description(p, self.health, self.config, grasp, mass, sides)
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
        goals = [self.q_grasp[act] + (offsets if move % 2 == 0 else 0.0) for move in range(self.demo_moves)]
        try:
            self.stream.plan_demo(start, lambda q, goal: self.plan(q, goal, self.demo_duration), goals)
        except PlanningError as error:
            self.get_logger().error(f"demo trajectory refused: {error}")
            return
        self.publish_plan()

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
        q_goal, timeline = self.config.from_nao(goal.q_nao), self.stream.timeline
        try:
            path = self.plan(timeline.end_configuration(), q_goal[self.follower.scheme.actuated], goal.duration)
        except PlanningError as error:
            if not self.params.get("auto_scheme"):
                self.log.warn("kinematics/joint_trajectory/unplannable", f"joint_trajectory refused: {error}")
                return
            candidates = crossing_candidates(self.cooperative, self.follower.scheme, goal.given)
            deadline = time.monotonic() + self.params.get("auto_search_time")
            search = CrossingSearch(
                candidates,
                q_goal,
                goal.duration,
                str(error),
                timeline.end_configuration(),
                len(timeline.segments),
                deadline,
            )
            self.cross(search, self.search_on(search))
            return
        start = self.stream.append(path)
        self.publish_plan()
        self.get_logger().info(f"joint_trajectory accepted: {goal.duration:.2f} s from t = {start:.2f} s")

    def search_on(self, search: CrossingSearch) -> CrossingStep:
        """The crossing search's next step: the next candidate that plans, if any."""
        plan = lambda scheme: self.plan(search.q_from, search.goal[scheme.actuated], search.duration, scheme)  # noqa: E731
        return search.start(plan, time.monotonic, self.set_scheme.service_is_ready())

    def cross(self, search: CrossingSearch, step: CrossingStep) -> None:
        """Automatic mode: what the crossing search says next; the switch is requested from the
        scheme manager (STRICT: it checks the pose and the torques), the goal starts once applied."""
        if step.action == Crossing.REFUSED:
            self.log.warn("kinematics/joint_trajectory/unplannable", step.message)
        elif step.action == Crossing.SUPERSEDED:
            self.log.warn(
                "kinematics/joint_trajectory/superseded",
                "joint_trajectory dropped: another goal came first while the scheme was switched",
            )
        elif step.action == Crossing.ACCEPTED:
            start = self.stream.append(step.path)
            self.publish_plan()
            self.get_logger().info(
                f"joint_trajectory accepted under {step.scheme}: {step.path.duration:.2f} s from "
                f"t = {start:.2f} s ({step.message})"
            )
        else:
            request = SetScheme.Request(scheme=step.scheme.mask, strictness=SetScheme.Request.STRICT)
            request.activate_asap = True
            self.set_scheme.call_async(request).add_done_callback(lambda future: self.answered(search, step, future))
            self.get_logger().info(
                f"joint_trajectory: not followable under {self.follower.scheme} ({search.reason}); "
                f"planned under {step.scheme}, switching"
            )

    def answered(self, search: CrossingSearch, request: CrossingStep, future) -> None:
        response, timeline = future.result(), self.stream.timeline
        step = search.answered(
            request, response.ok, response.message, len(timeline.segments), timeline.end_configuration()
        )
        self.cross(search, step or self.search_on(search))

    def publish_plan(self) -> None:
        self.plan_pub.publish(plan_msg(self.config, *self.stream.remaining(0.02)))

    def on_hold(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self.q_measured is None or self.stream.t0 is None:
            response.message = "no joint_states yet: nothing to hold"
            return response
        self.hold(self.q_measured, "hold requested")
        response.success, response.message = True, f"holding at the measured pose under {self.follower.scheme}"
        return response

    def hold(self, q: np.ndarray, why: str) -> None:
        """The reference holds at rest at ``q`` from the next sample on."""
        self.stream.restart(q)
        self.publish_plan()
        self.log.info("recovery/hold", f"{why}: the reference holds at the measured pose")

    def recover(self, why: str) -> None:
        """Re-plan from the measured state back to where the reference was going."""
        path = recovery_path(
            self.kernel,
            self.follower.scheme,
            self.q_measured,
            self.stream.timeline.end_configuration(),
            self.dt,
            self.config.lower_mdh,
            self.config.upper_mdh,
            self.params.get("singularity_margin"),
            self.params.get("recover_speed"),
        )
        if path is None:
            self.hold(self.q_measured, f"{why}; no way back can be planned under {self.follower.scheme}")
            return
        start = self.stream.restart(self.q_measured, path)
        self.publish_plan()
        self.log.info(
            "recovery/replanned",
            f"{why}: re-planned from the measured state, back in {path.duration:.2f} s from t = {start:.2f} s",
        )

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
            self.stream.reset()
        switched = self.follower.adopt()  # a new scheme is adopted at this cycle
        if self.stream.begin(t):
            self.plan_demo(t)
        self.stream_reference(t)
        if self.stream.passive_due(t):
            self.solve_passive(msg, q, qd)
        self.watch_tracking(t, q, switched)

    def watch_tracking(self, t: float, q: np.ndarray, switched: bool) -> None:
        """Re-plan when tracking is lost, or when a scheme is adopted far from the reference."""
        self.q_measured = q
        error = self.stream.tracking_error(t, q, self.follower.scheme.actuated)
        self.monitor.threshold = self.params.get("recover_threshold")
        lost = self.monitor.update(error)
        if lost or (switched and error > self.monitor.threshold):
            self.recover(f"{'tracking lost' if lost else 'scheme adopted'} ({error:.3f} rad from the reference)")

    def stream_reference(self, t: float) -> None:
        scheme, sequence = self.follower.scheme, self.follower.sequence
        actuated = [j in self.follower.joint_set.actuated for j in range(len(self.config.joint_names))]
        for stamp, (q, qd, qdd) in self.stream.due(t):
            sigma = self.kernel.sigma(q, scheme)
            self.reference_pub.publish(
                reference_msg(self.config, stamp, q, qd, qdd, actuated, sequence, self.kernel.residual(q), sigma)
            )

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
