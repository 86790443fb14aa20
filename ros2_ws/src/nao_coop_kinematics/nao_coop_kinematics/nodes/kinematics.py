"""``ros2 run nao_coop_kinematics kinematics``: owns the reference and the passive joints
(docs/nodes.md): streams ``reference``, solves and publishes ``passive_joint_states`` and
``kinematics/status`` on ``joint_states``, publishes the plan ahead on ``kinematics/plan``, takes
goals on ``kinematics/joint_trajectory`` and holds on ``kinematics/hold``. An adapter of
runtime/kinematics_core.py (the cycle, the scheme followed) and runtime/reference_keeper.py
(goals, crossings, holds, recovery): it converts messages and publishes. The robot is NAO's
or a described pair (``robot``, runtime/suite_robot.py), whose chain runtime/kinematics_chain.py builds.
"""

from __future__ import annotations

import time

from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

from nao_coop_kinematics.planning.recovery import TrackingMonitor
from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.description_watch import watch_description
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states
from nao_coop_kinematics.ros.parameters import Parameters, robot_scheme_follower
from nao_coop_kinematics.ros.qos import DEEP_INPUT, LATCHED, LATCHED_IN, REFERENCE, SERVICE, STREAM
from nao_coop_kinematics.ros.robot_description import publish_pair_description, publish_robot_description
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.kinematics_chain import nao_chain, pair_chain
from nao_coop_kinematics.runtime.kinematics_core import KinematicsCore
from nao_coop_kinematics.runtime.parameter_schema import suite_quantities
from nao_coop_kinematics.runtime.passive_joints import PassiveJoints
from nao_coop_kinematics.runtime.plan_worker import PlanWorker
from nao_coop_kinematics.runtime.reference_keeper import Outcome
from nao_coop_kinematics.runtime.suite_robot import NaoRobot
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, KinematicsStatus
from nao_coop_msgs.srv import SetScheme


class Kinematics(Node):
    def __init__(self):
        super().__init__("kinematics")
        p = self.params = Parameters(self)
        robot = p.declare_robot(__file__)  # NAO's or a described pair (runtime/suite_robot.py)
        # nodes/kinematics.yaml: the values at start; the live ones (not read-only) through p.get
        v = self.values = p.declare_node(__file__, suite_quantities(robot))
        if isinstance(robot, NaoRobot):
            self.config = c = robot.config
            chain = nao_chain(c, v.grasp_nao)
        else:
            p.refuse_nao_only(v, robot.name)
            self.config = c = robot  # the message adapters take the robot itself
            chain = pair_chain(robot)
        self.log = ThrottledLog(self)
        watch_description(self, robot, self.log)  # another robot's robot_description, a file changed
        self.health = Health(self, self.log)
        self.set_scheme = self.create_client(SetScheme, "scheme_manager/set_scheme")
        self.core = KinematicsCore(
            c,
            robot_scheme_follower(p, robot),
            chain,
            v.rate,
            v.lookahead,
            v.passive_rate,
            TrackingMonitor(v.recover_threshold, v.recover_cycles),
            v.max_input_age,
            p.get,
            time.monotonic,
            self.set_scheme.service_is_ready,
            (v.demo_offsets, v.demo_duration, v.demo_moves),
            self.log.emit,
        )
        self.keeper, self.stream, self.follower = self.core.keeper, self.core.stream, self.core.follower
        # a described pair's ways back off the callback, on simulated time too (its Python planner
        # takes 0.1-0.5 s: in the callback the controller ran out of reference and the lock-step
        # driver stepped the arms without torque); NAO's compiled one takes milliseconds and stays
        # in it, so that NAO's lock-step runs stay deterministic (docs/reliability.md)
        self.plans = PlanWorker(lambda job: job.plan(), threaded=not isinstance(robot, NaoRobot))
        self.reference_pub = self.health.publisher(ClosedChainState, "reference", REFERENCE)
        self.passive_pub = self.health.publisher(JointState, "passive_joint_states", STREAM)
        self.status_pub = self.health.publisher(KinematicsStatus, "kinematics/status", STREAM)
        self.plan_pub = self.health.publisher(JointTrajectory, "kinematics/plan", LATCHED)
        if isinstance(robot, NaoRobot):
            description = (v.grasp_nao, v.object_mass, v.object_sides)
            self.description_pub = publish_robot_description(p, self.health, c, *description)
        else:
            self.description_pub = publish_pair_description(p, self.health, robot.pair)
        self.create_service(Trigger, "kinematics/hold", self.on_hold, qos_profile=SERVICE)
        # deep inputs: a niced node left waiting while others run loses no goal or state unseen
        self.create_subscription(JointState, "joint_states", self.on_joint_states, DEEP_INPUT)
        self.create_subscription(ActuationScheme, "actuation_scheme", self.on_scheme, LATCHED_IN)
        self.create_subscription(JointTrajectory, "kinematics/joint_trajectory", self.on_trajectory, DEEP_INPUT)

    def carry_out(self, outcome: Outcome) -> None:
        """Plan a way back if asked, publish the plan when it changed, request a switch if asked,
        log the outcome's lines."""
        if outcome.recovery is not None:
            self.plans.submit(outcome.recovery)
            if (planned := self.plans.take()) is not None:  # planned in submit (unthreaded): streamed at once
                outcome = outcome.then(self.keeper.recovered(*planned))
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
        self.core.offer(msg.mask, msg.sequence)

    def on_trajectory(self, msg: JointTrajectory) -> None:
        last = (msg.points[-1].positions, stamp_seconds(msg.points[-1].time_from_start)) if msg.points else None
        self.carry_out(self.keeper.goal(msg.joint_names, last))

    def on_hold(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        response.success, response.message, outcome = self.keeper.hold()
        self.carry_out(outcome)
        return response

    def on_joint_states(self, msg: JointState) -> None:
        measured = measured_joint_states(self.config, msg, self.log)
        if measured is None:
            return
        t, q, qd = measured
        core = self.core
        outcome = core.start(t, self.get_clock().now().nanoseconds * 1e-9)
        if outcome is None:
            return
        if (planned := self.plans.take()) is not None:  # a way back, streamed from this state on
            outcome = outcome.then(self.keeper.recovered(*planned))
        self.carry_out(outcome)
        c, actuated, sequence = self.config, core.actuated_flags(), self.follower.sequence
        for s in core.due(t):
            self.reference_pub.publish(
                reference_msg(c, s.stamp, s.q, s.qd, s.qdd, actuated, sequence, s.residual, s.sigma)
            )
        if (solved := core.passive(t, q, qd)) is not None:
            self.publish_passive(msg, solved)
        self.carry_out(core.end(t, q))

    def close(self) -> None:
        if not self.plans.stop():
            print("kinematics: a way back is still being planned: the process ends without it", flush=True)
            self.abandoned_threads = True  # ros/runner.py: os._exit after the clean-up, not finalization

    def publish_passive(self, msg: JointState, solved: PassiveJoints) -> None:
        """``kinematics/status`` for a solve, and ``passive_joint_states`` when it is valid."""
        status = KinematicsStatus(
            stamp=msg.header.stamp,
            scheme_sequence=self.follower.sequence,
            closure_residual=solved.state.residual,
            min_singular_value=solved.state.sigma,
            nearest_singularity=solved.nearest_singularity,
            message=solved.message,
        )
        if solved.valid:  # never published as valid otherwise
            dependent, c = self.follower.scheme.dependent, self.config
            out = JointState()
            out.header.stamp = msg.header.stamp
            out.name = [c.joint_names[j] for j in dependent]
            out.position = c.to_nao(solved.state.q)[dependent].tolist()
            out.velocity = c.rate_to_nao(solved.state.qd)[dependent].tolist()
            self.passive_pub.publish(out)
            status.valid, status.passive_disagreement = True, solved.disagreement
        self.status_pub.publish(status)


def main(args=None) -> int:
    return run_node(Kinematics, args)


if __name__ == "__main__":
    raise SystemExit(main())
