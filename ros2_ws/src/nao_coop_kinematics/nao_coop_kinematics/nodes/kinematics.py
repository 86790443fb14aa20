"""``ros2 run nao_coop_kinematics kinematics``: owns the reference and the passive joints
(docs/nodes.md): streams ``reference``, solves and publishes ``passive_joint_states`` and
``kinematics/status`` on ``joint_states``, publishes the plan ahead on ``kinematics/plan``, takes
goals on ``kinematics/joint_trajectory`` and holds on ``kinematics/hold``. An adapter of
runtime/reference_keeper.py (goals, crossings, holds, recovery) and runtime/passive_joints.py.
"""

from __future__ import annotations

import time

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.planning.recovery import TrackingMonitor
from nao_coop_kinematics.planning.reference_streamer import ReferenceStreamer
from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states
from nao_coop_kinematics.ros.parameters import Parameters, initial_scheme_follower
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, REFERENCE, SERVICE, STREAM
from nao_coop_kinematics.ros.robot_description import publish_robot_description
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.runtime.parameter_schema import robot_quantities
from nao_coop_kinematics.runtime.passive_joints import solve_passive
from nao_coop_kinematics.runtime.reference_keeper import Outcome, ReferenceKeeper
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
        self.census = AdmissibleSchemes(admissibility(base, self.config.lower_mdh, self.config.upper_mdh))
        self.stream = ReferenceStreamer(self.q_grasp, 1.0 / self.rate, self.lookahead, self.passive_rate)
        self.set_scheme = self.create_client(SetScheme, "scheme_manager/set_scheme")
        args = (self.config, self.kernel, self.stream, self.follower, self.monitor, self.census.cooperative, p.get)
        demo = (self.demo_offsets, self.demo_duration, self.demo_moves)
        self.keeper = ReferenceKeeper(*args, time.monotonic, self.set_scheme.service_is_ready, demo)
        self.follower.choose_with(self.stand_in)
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
        """A redundant set's 4-joint scheme, chosen at the measured pose (the grasp before any)."""
        q = self.q_grasp if self.keeper.q_measured is None else self.keeper.q_measured
        scheme, warning = self.census.stand_in(joint_set, lambda m: self.kernel.sigma(q, m))
        if warning is not None:
            self.log.emit(warning)
        return scheme

    def carry_out(self, outcome: Outcome) -> None:
        """Publish the plan when it changed, request a switch if asked, log the outcome's lines."""
        if outcome.plan_changed:
            self.plan_pub.publish(plan_msg(self.config, *self.stream.remaining(0.02)))
        if outcome.request is not None:
            search, step = outcome.search, outcome.request
            request = SetScheme.Request(scheme=step.scheme.mask, strictness=SetScheme.Request.STRICT)
            request.activate_asap = True
            self.set_scheme.call_async(request).add_done_callback(lambda future: self.answered(search, step, future))
        for line in outcome.lines:
            self.log.emit(line)

    def answered(self, search, step, future) -> None:
        response = future.result()
        self.carry_out(self.keeper.answered(search, step, response.ok, response.message))

    def on_scheme(self, msg: ActuationScheme) -> None:
        try:
            self.follower.offer(msg.mask, msg.sequence)
        except SchemeError as error:
            self.log.warn("actuation_scheme/bad_scheme", f"actuation_scheme ignored: {error}")

    def on_trajectory(self, msg: JointTrajectory) -> None:
        last = (msg.points[-1].positions, stamp_seconds(msg.points[-1].time_from_start)) if msg.points else None
        self.carry_out(self.keeper.goal(msg.joint_names, last))

    def on_hold(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        response.success, response.message, outcome = self.keeper.hold()
        self.carry_out(outcome)
        return response

    # ---------------------------------------------------------------- cycle
    def on_joint_states(self, msg: JointState) -> None:
        measured = measured_joint_states(self.config, msg, self.log)
        if measured is None:
            return
        t, q, qd = measured
        verdict = self.gate.admit(t, self.get_clock().now().nanoseconds * 1e-9, self.log.warn)
        if verdict is None:
            return
        switched, outcome = self.keeper.begin_cycle(t, verdict == StampVerdict.RESTART)
        self.carry_out(outcome)
        self.stream_reference(t)
        if self.stream.passive_due(t):
            self.publish_passive(msg, q, qd)
        self.carry_out(self.keeper.watch(t, q, switched))

    def stream_reference(self, t: float) -> None:
        scheme, sequence = self.follower.scheme, self.follower.sequence
        actuated = [j in self.follower.joint_set.actuated for j in range(len(self.config.joint_names))]
        for stamp, (q, qd, qdd) in self.stream.due(t):
            sigma = self.kernel.sigma(q, scheme)
            self.reference_pub.publish(
                reference_msg(self.config, stamp, q, qd, qdd, actuated, sequence, self.kernel.residual(q), sigma)
            )

    def publish_passive(self, msg: JointState, q: np.ndarray, qd: np.ndarray) -> None:
        scheme = self.follower.scheme
        solved = solve_passive(
            self.kernel, self.chain, scheme, q, qd, self.q_solved, self.params.get("singularity_margin")
        )
        status = KinematicsStatus(
            stamp=msg.header.stamp,
            scheme_sequence=self.follower.sequence,
            closure_residual=solved.state.residual,
            min_singular_value=solved.state.sigma,
            nearest_singularity=solved.nearest_singularity,
            message=solved.message,
        )
        if not solved.valid:
            self.log.emit(solved.warning)
            self.status_pub.publish(status)
            return  # never published as valid
        self.q_solved = solved.state.q
        out = JointState()
        out.header.stamp = msg.header.stamp
        out.name = [self.config.joint_names[j] for j in scheme.dependent]
        out.position = self.config.to_nao(solved.state.q)[scheme.dependent].tolist()
        out.velocity = self.config.rate_to_nao(solved.state.qd)[scheme.dependent].tolist()
        self.passive_pub.publish(out)
        status.valid, status.passive_disagreement = True, solved.disagreement
        self.status_pub.publish(status)


def main(args=None) -> int:
    return run_node(Kinematics, args)


if __name__ == "__main__":
    raise SystemExit(main())
