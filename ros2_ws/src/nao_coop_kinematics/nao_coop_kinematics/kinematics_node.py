"""``ros2 run nao_coop_kinematics kinematics``: owns the reference and the passive joints.

- Streams ``reference`` (ClosedChainState): one sample per control step, stamped with the
  time it is for, ``lookahead`` steps ahead of the measured time; the demo trajectory from
  parameters, then goals from ``kinematics/joint_trajectory`` (refused with a logged reason
  when they cannot be followed under the active scheme; with ``auto_scheme``, planned under
  another admissible cooperative scheme, switched to through the scheme manager first).
- On every ``joint_states``: solves the closure from the measured actuated joints, publishes
  ``passive_joint_states`` and ``kinematics/status`` (disagreement with the measured passive
  joints; a closure failure or a near-singular pose is flagged with the nearest singularity
  type and never published as valid).
"""
from __future__ import annotations

import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from .census import admissibility
from .closure import ClosedChain, dependent_sigma
from .config_io import load_robot_config, load_table2
from .model import build_model, with_grasp
from .reference import PlanningError, plan_path
from .ros_common import (LATCHED_IN, REFERENCE, STREAM, Health, Parameters, SchemeFollower, ThrottledLog, declare_grasp,
                         declare_stamp_gate, measured_joint_states, spin, to_stamp)
from .schemes import SchemeTable
from .singularities import analyze
from .timeline import Timeline
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, KinematicsStatus
from nao_coop_msgs.srv import SetScheme


class Kinematics(Node):
    def __init__(self):
        super().__init__("kinematics")
        p = self.params = Parameters(self)
        self.rate = p.declare("rate", 100.0, "control rate: one reference sample per step [Hz]", 1.0, 5000.0,
                              read_only=True)
        self.lookahead = p.declare("lookahead", 10, "reference samples published ahead of the measured time", 1, 1000,
                                   read_only=True)
        p.declare("singularity_margin", 1e-2,
                  "smallest singular value of J_s,dep (unit-free) below which a pose is near-singular", 0.0, 1.0)
        self.demo_offsets = p.declare("demo_offsets", [0.2, 0.1, 0.1, 0.1],
                                      "demo: moves of the initial scheme's actuated joints, NAO angles [rad]",
                                      -1.0, 1.0, length=4, read_only=True)
        self.demo_duration = p.declare("demo_duration", 1.5, "demo: duration of each move [s]", 0.05, 60.0,
                                       read_only=True)
        self.demo_moves = p.declare("demo_moves", 4, "demo: number of moves (out and back alternately); 0: none",
                                    0, 1000, read_only=True)
        # a goal is planned whole on arrival: its length bounds the planning time and memory
        p.declare("max_goal_duration", 30.0, "longest joint_trajectory goal accepted [s]", 0.01, 3600.0)
        p.declare("auto_scheme", False, "a goal the active scheme cannot follow (a singularity on the way) is "
                  "planned under another admissible cooperative scheme, switched to before the goal starts")
        p.declare("auto_search_time", 0.08, "automatic mode: longest search for that scheme [s] (it plans in the "
                  "callback: the lookahead must cover it)", 0.0, 10.0)
        grasp, _, _ = declare_grasp(p)
        self.gate = declare_stamp_gate(p)
        self.config = load_robot_config()
        self.table = SchemeTable(load_table2())
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.follower = SchemeFollower(p, self.table, self.config.joint_names, self.log)
        q_grasp = self.config.from_nao(np.asarray(grasp, float))
        base = build_model(self.config)
        self.chain = ClosedChain(with_grasp(base, q_grasp, None))
        verdicts = admissibility(base, self.config.lower_mdh, self.config.upper_mdh)
        self.cooperative = sorted(s for s, v in verdicts.items() if v.admissible and s.cooperative)
        self.set_scheme = self.create_client(SetScheme, "scheme_manager/set_scheme")
        self.q_grasp = q_grasp
        self.timeline = Timeline(q_grasp)
        self.dt = 1.0 / self.rate
        self.t0: float | None = None
        self.next_k = 0
        self.q_solved = q_grasp.copy()
        self.reference_pub = self.health.publisher(ClosedChainState, "reference", REFERENCE)
        self.passive_pub = self.health.publisher(JointState, "passive_joint_states", STREAM)
        self.status_pub = self.health.publisher(KinematicsStatus, "kinematics/status", STREAM)
        self.create_subscription(JointState, "joint_states", self.on_joint_states, STREAM)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.follower.on_message, LATCHED_IN)
        self.create_subscription(JointTrajectory, "kinematics/joint_trajectory", self.on_trajectory, STREAM)

    # ---------------------------------------------------------------- planning
    def plan_demo(self, start: float) -> None:
        act = self.follower.scheme.act_index
        offsets = np.array(self.demo_offsets) * self.config.nao_sign[act]  # NAO -> MDH
        q = self.q_grasp
        base = q[act].copy()
        for move in range(self.demo_moves):
            goal = base + (offsets if move % 2 == 0 else 0.0)
            try:
                path = self._plan(q, goal, self.demo_duration)
            except PlanningError as error:
                self.get_logger().error(f"demo trajectory refused: {error}")
                return
            self.timeline.append(start, path)
            start += path.duration
            q = path.q[-1]

    def _plan(self, q_start, goal, duration, scheme=None):
        return plan_path(self.chain, scheme or self.follower.scheme, q_start, goal, duration, self.dt,
                         self.config.lower_mdh, self.config.upper_mdh, self.params.get("singularity_margin"))

    def on_trajectory(self, msg: JointTrajectory) -> None:
        if not msg.points:
            self.log.warn("kinematics/joint_trajectory/invalid", "joint_trajectory refused: no points")
            return
        point = msg.points[-1]
        names = list(msg.joint_names)
        duration = point.time_from_start.sec + point.time_from_start.nanosec * 1e-9
        act_names = [self.config.joint_names[j] for j in self.follower.scheme.actuated]
        missing = [n for n in act_names if n not in names]
        problems = []
        if len(set(names)) != len(names):
            problems.append("duplicated joint names")
        if len(point.positions) != len(names):
            problems.append(f"{len(point.positions)} positions for {len(names)} joint names")
        if missing:
            problems.append(f"the actuated joints {missing} of {self.follower.scheme} are missing")
        unknown = [n for n in names if n not in self.config.joint_names]
        if unknown:
            problems.append(f"unknown joint names {unknown}")
        if not duration > 0:
            problems.append("time_from_start of the last point must be positive")
        elif duration > self.params.get("max_goal_duration"):
            problems.append(f"time_from_start {duration:g} s exceeds max_goal_duration "
                            f"{self.params.get('max_goal_duration'):g} s")
        if not problems and not np.all(np.isfinite(point.positions)):
            problems.append("positions not finite")
        if problems:
            self.log.warn("kinematics/joint_trajectory/invalid", f"joint_trajectory refused: {'; '.join(problems)}")
            return
        goal_nao = np.zeros(10)
        for name, value in zip(names, point.positions):
            goal_nao[self.config.joint_names.index(name)] = value
        given = {self.config.joint_names.index(name) for name in names}
        goal = self.config.from_nao(goal_nao)
        now = self.now_time()
        start = max(now, self.timeline.end_time or now)
        try:
            path = self._plan(self.timeline.end_configuration(), goal[self.follower.scheme.act_index], duration)
        except PlanningError as error:
            if self.params.get("auto_scheme"):
                self.cross(goal, given, duration, error)
            else:
                self.log.warn("kinematics/joint_trajectory/unplannable", f"joint_trajectory refused: {error}")
            return
        self.timeline.append(start, path)
        self.get_logger().info(f"joint_trajectory accepted: {duration:.2f} s from t = {start:.2f} s")

    def cross(self, goal: np.ndarray, given: set[int], duration: float, error: PlanningError) -> None:
        """Automatic mode: the goal under another admissible cooperative scheme whose actuated
        joints it gives, planned with the same checks (margin, ranges, branch); that scheme is
        requested from the scheme manager (STRICT: it checks the pose and the torques) and the
        goal starts once it is applied. A refused switch moves on to the next scheme."""
        active = self.follower.scheme
        # the schemes sharing most actuated joints with the active one first: the least change
        candidates = sorted((s for s in self.cooperative if s != active and set(s.act_index) <= given),
                            key=lambda s: (-len(set(s.actuated) & set(active.actuated)), s.mask))
        deadline = time.monotonic() + self.params.get("auto_search_time")
        self._search(candidates, goal, duration, error, self.timeline.end_configuration(),
                     len(self.timeline.segments), deadline, [])

    def _search(self, candidates, goal, duration, error, q_from, version, deadline, refusals) -> None:
        while candidates and time.monotonic() <= deadline + 0.5 * len(refusals):  # each refusal: a new budget
            scheme, candidates = candidates[0], candidates[1:]
            try:
                path = self._plan(q_from, goal[scheme.act_index], duration, scheme)
            except PlanningError:
                continue
            if not self.set_scheme.service_is_ready():
                refusals.append("no scheme manager")
                break
            request = SetScheme.Request(scheme=scheme.mask, strictness=SetScheme.Request.STRICT, activate_asap=True)
            future = self.set_scheme.call_async(request)
            future.add_done_callback(lambda f: self._crossed(f, scheme, path, (candidates, goal, duration, error,
                                                                               q_from, version, deadline, refusals)))
            self.get_logger().info(f"joint_trajectory: not followable under {self.follower.scheme} ({error}); "
                                   f"planned under {scheme}, switching")
            return
        self.log.warn("kinematics/joint_trajectory/unplannable",
                      f"joint_trajectory refused: {error}; no other admissible scheme takes it"
                      + (f" (switches refused: {'; '.join(refusals)})" if refusals else ""))

    def _crossed(self, future, scheme, path, search) -> None:
        candidates, goal, duration, error, q_from, version, deadline, refusals = search
        response = future.result()
        if not response.ok:
            self._search(candidates, goal, duration, error, q_from, version, deadline,
                         refusals + [f"{scheme}: {response.message}"])
            return
        if len(self.timeline.segments) != version or not np.array_equal(self.timeline.end_configuration(), q_from):
            self.log.warn("kinematics/joint_trajectory/superseded",
                          "joint_trajectory dropped: another goal came first while the scheme was switched")
            return
        now = self.now_time()
        start = max(now, self.timeline.end_time or now)
        self.timeline.append(start, path)
        self.get_logger().info(f"joint_trajectory accepted under {scheme}: {path.duration:.2f} s from "
                               f"t = {start:.2f} s ({response.message})")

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
        now = self.get_clock().now().nanoseconds * 1e-9
        verdict = self.gate.admit(t, now, self.log)
        if verdict is None:
            return
        if verdict == "restart":
            # time went back with the clock: a restarted driver (simulated time from 0)
            self.get_logger().info(f"time went back to {t:.3f} s: the reference starts again")
            self.t0, self.next_k = None, 0
            self.timeline = Timeline(self.q_grasp)
        self.follower.adopt()  # a new scheme is adopted at this cycle
        if self.t0 is None:
            self.t0 = t
            self.plan_demo(t)
        self.stream_reference(t)
        self.solve_passive(msg, q, qd)

    def stream_reference(self, t: float) -> None:
        actuated = [j in self.follower.scheme.actuated for j in range(10)]
        horizon = int(np.floor((t - self.t0) / self.dt + 1e-9)) + self.lookahead
        while self.next_k <= horizon:
            stamp = self.t0 + self.next_k * self.dt
            q, qd, qdd = self.timeline.sample(stamp)
            msg = ClosedChainState(stamp=to_stamp(stamp), name=self.config.joint_names,
                                   position=self.config.to_nao(q).tolist(),
                                   velocity=self.config.rate_to_nao(qd).tolist(),
                                   acceleration=self.config.rate_to_nao(qdd).tolist(), actuated=actuated,
                                   scheme_sequence=self.follower.sequence, closure_residual=self.chain.residual(q))
            msg.min_singular_value = float(self._sigma(q))
            self.reference_pub.publish(msg)
            self.next_k += 1
        self.timeline.prune(t)

    def _sigma(self, q):
        return dependent_sigma(self.chain.constraint_jacobian(q), self.follower.scheme.dependent)

    def solve_passive(self, msg: JointState, q: np.ndarray, qd: np.ndarray) -> None:
        act, dep = self.follower.scheme.act_index, self.follower.scheme.dep_index
        solved = self.chain.solve_positions(self.follower.scheme, q[act], self.q_solved)
        status = KinematicsStatus(stamp=msg.header.stamp, scheme_sequence=self.follower.sequence,
                                  closure_residual=solved.residual, min_singular_value=solved.min_sigma,
                                  nearest_singularity="none")
        names = [self.config.joint_names[j] for j in dep]
        margin = self.params.get("singularity_margin")
        if not solved.ok or solved.min_sigma < margin:
            kind = analyze(self.chain, solved.q if solved.status != "unreachable" else q, self.follower.scheme).kind
            status.nearest_singularity = kind if kind != "regular" else "actuation"
            status.message = (f"closure {solved.status}" if not solved.ok else
                              f"near a singularity (sigma {solved.min_sigma:.2e} < {margin:.2e})")
            self.log.warn("singular", f"passive joints not valid: {status.message}")
            self.status_pub.publish(status)
            return  # never published as valid
        self.q_solved = solved.q
        qd_solved = self.chain.velocities(solved.q, self.follower.scheme, qd[act])
        out = JointState()
        out.header.stamp = msg.header.stamp
        out.name = names
        out.position = self.config.to_nao(solved.q)[dep].tolist()
        out.velocity = self.config.rate_to_nao(qd_solved)[dep].tolist()
        self.passive_pub.publish(out)
        status.valid = True
        status.passive_disagreement = float(np.abs(solved.q[dep] - q[dep]).max())
        self.status_pub.publish(status)


def main(args=None) -> int:
    return spin(Kinematics, args)


if __name__ == "__main__":
    raise SystemExit(main())
