"""``ros2 run nao_coop_dynamics scheme_manager``: switches actuation schemes.

``scheme_manager/set_scheme`` (SetScheme) validates a request (switching.plan_switch, over the
buffered reference and the kinematics node's whole plan on ``kinematics/plan``),
optionally waits for the reference to be at rest, publishes ``actuation_scheme`` with the
next sequence and answers ``ok: true`` only once ``sim_driver/applied_scheme`` reports it
applied, within the timeout; otherwise it publishes the previous scheme again (a new
sequence) and answers ``ok: false`` with the reason. ``scheme_manager/list_schemes``
(ListSchemes) lists the schemes with their admissibility. A request may name 5 to 10
actuated joints (redundant actuation) up to ``max_motors``; the automatic mode chooses among
admissible cooperative sets of up to ``max_motors`` joints, grown from the best 4-joint one.

The streams (joint_states, reference, the plan) are taken on the node's
executor (``executor``, the EventsExecutor by default); joint_states and the reference in one
batch every ``batch_period`` (ros/batched_streams.py: not a wake-up per message of every cycle;
each message is still checked, a bad one logged and counted; the readers' depths, 200, hold a
batch of at most 20 ms at 5 kHz twice over). The two services, the automatic mode and
``sim_driver/applied_scheme`` are on a second node of this process, ``scheme_manager_service``,
spun by a SingleThreadedExecutor on a thread of its own (an ``async def`` callback fails on the
EventsExecutor). A switch is a control/switch_transaction.py transaction: ``set_scheme`` is a
coroutine that awaits its end, one request at a time (their callback group: a burst is queued,
not refused), while the driver's report and a 5 ms steady tick, in a group of their own, drive it.
"""

from __future__ import annotations

import numpy as np
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from nao_coop_dynamics.control.switch_transaction import Phase, Step, SwitchTransaction
from nao_coop_dynamics.control.switching import (
    STRICT,
    SwitchContext,
    best_grown_scheme,
    best_scheme,
    is_admissible,
    plan_switch,
)
from nao_coop_dynamics.model.suite import load_suite, suite_dynamics, suite_redundant_dynamics
from nao_coop_kinematics.actuation import parse_joint_set, table_number
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.ros.batched_streams import BatchedStreams
from nao_coop_kinematics.ros.executors import SpinThread
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states, plan_samples, reference_state
from nao_coop_kinematics.ros.parameters import Parameters, initial_scheme_follower
from nao_coop_kinematics.ros.qos import BATCHED_STREAM, LATCHED, LATCHED_IN, REFERENCE, SERVICE
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import robot_quantities
from nao_coop_kinematics.runtime.stamp_gate import StampGate
from nao_coop_kinematics.schemes import Scheme, all_schemes
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, SchemeInfo
from nao_coop_msgs.srv import ListSchemes, SetScheme

STEADY = Clock(clock_type=ClockType.STEADY_TIME)
TICK = 0.005  # [s] how often a switch under way looks at the reference and its deadline


def steady_now() -> float:
    return STEADY.now().nanoseconds * 1e-9


class SchemeManager(Node):
    def __init__(self):
        super().__init__("scheme_manager")
        p = self.params = Parameters(self)
        self.config, self.table = load_suite()
        # nodes/scheme_manager.yaml: the values at start; the live ones (not read-only) through p.get
        v = self.values = p.declare_node(__file__, robot_quantities(self.config, self.table))
        batch_period = v.batch_period
        grasp, mass, sides = v.grasp_nao, v.object_mass, v.object_sides
        self.gate = StampGate(v.max_input_age)
        scheme = initial_scheme_follower(p, self.table, self.config.joint_names).joint_set
        self.dynamics = suite_dynamics(self.config, grasp, mass, sides, v.model_armature)
        self.redundant = suite_redundant_dynamics(self.config, grasp, mass, sides, self.dynamics)
        self.verdicts = admissibility(
            build_model(self.config), self.config.lower_mdh, self.config.upper_mdh, p.get("census_samples")
        )
        self.admissible = {s for s, v in self.verdicts.items() if v.admissible}
        if not is_admissible(scheme, self.admissible):
            raise ValueError(f"initial_scheme: {scheme} is inadmissible")
        self.log = ThrottledLog(self)
        self.health = Health(self, self.log)
        self.active = self._message(scheme, 0)
        self.switch = SwitchTransaction(self.active.sequence)
        # the transaction under way: its plan, the scheme it replaces, the one announced, its end
        self.pending: tuple = (None, None, None, Future())
        self.q_measured: np.ndarray | None = None
        self.reference: list[tuple[float, tuple]] = []
        self.now = 0.0
        self.plan: list[tuple[float, tuple]] = []  # the kinematics node's whole plan ahead
        self.scheme_pub = self.health.publisher(ActuationScheme, "actuation_scheme", LATCHED)
        self.scheme_pub.publish(self.active)
        self.streams = BatchedStreams(self, batch_period > 0, self.log.warn)
        # the reference first: each joint_states drops the samples it has passed, and the service
        # thread must never see the buffer emptied halfway through a batch
        self.streams.subscribe(ClosedChainState, "reference", self.on_reference, REFERENCE)
        self.streams.subscribe(JointState, "joint_states", self.on_joint_states, BATCHED_STREAM)
        if batch_period > 0:
            self.create_timer(batch_period, self.streams.take_all, clock=STEADY)
        self.create_subscription(JointTrajectory, "kinematics/plan", self.on_plan, LATCHED_IN)
        self.last_switch = -1e9
        self.candidates = sorted(s for s in self.admissible if s.cooperative)
        # a switch waits for the driver: on a node and thread of its own, the streams above keep
        # coming in meanwhile. One request at a time: a coroutine holds its group while it awaits
        self.service_node = Node("scheme_manager_service", namespace=self.get_namespace(), context=self.context)
        requests, events = MutuallyExclusiveCallbackGroup(), MutuallyExclusiveCallbackGroup()
        # every request queued: a burst is answered, not lost (the default keeps the last 10)
        for kind, name, callback in (
            (SetScheme, "set_scheme", self.on_set_scheme),
            (ListSchemes, "list_schemes", self.on_list_schemes),
        ):
            self.service_node.create_service(
                kind, f"scheme_manager/{name}", callback, qos_profile=SERVICE, callback_group=requests
            )
        self.service_node.create_timer(p.get("auto_period"), self.auto_step, callback_group=requests, clock=STEADY)
        self.service_node.create_subscription(
            ActuationScheme, "sim_driver/applied_scheme", self.on_applied, LATCHED_IN, callback_group=events
        )
        self.ticker = self.service_node.create_timer(
            TICK, self.on_tick, callback_group=events, clock=STEADY, autostart=False
        )
        self.service_thread = SpinThread(self.service_node)

    def close(self) -> None:
        """Stop the service thread (run_node calls this at shutdown): a switch under way ends as
        if its time were up (the previous scheme published again; its answer goes nowhere)."""
        self.service_thread.stop()
        if self.switch.busy and self.context.ok():
            self.carry_out(self.switch.close(steady_now()))
        self.service_node.destroy_node()
        self.streams.close()

    def _message(self, scheme: Scheme, sequence: int) -> ActuationScheme:
        return ActuationScheme(
            stamp=self.get_clock().now().to_msg(),
            mask=scheme.mask,
            actuated_joint_names=[self.config.joint_names[j] for j in scheme.actuated],
            paper_number=table_number(self.table, scheme),
            sequence=sequence,
        )

    # ---------------------------------------------------------------- inputs
    def on_applied(self, msg: ActuationScheme) -> None:
        self.carry_out(self.switch.applied(msg.sequence, steady_now()))

    def on_tick(self) -> None:
        self.carry_out(self.switch.tick(steady_now(), self._reference_at_rest()))

    def on_joint_states(self, msg: JointState) -> None:
        measured = measured_joint_states(self.config, msg, self.log)
        if measured is None:
            return
        t, q, _ = measured
        if self.gate.admit(t, self.get_clock().now().nanoseconds * 1e-9, self.log.warn) is None:
            return
        self.now, self.q_measured = t, q
        self.reference = [(t, s) for t, s in self.reference if t >= self.now - 1e-9]

    def on_plan(self, msg: JointTrajectory) -> None:
        plan = plan_samples(self.config, msg, self.log)
        if plan is not None:
            self.plan = plan

    def on_reference(self, msg: ClosedChainState) -> None:
        parsed = reference_state(self.config, msg, self.log)
        if parsed is None:
            return
        t, sample = parsed
        self.reference = [(tt, s) for tt, s in self.reference if tt < t]
        self.reference.append((t, sample))

    # ---------------------------------------------------------------- services
    def on_list_schemes(self, request: ListSchemes.Request, response: ListSchemes.Response) -> ListSchemes.Response:
        schemes = self.table.distinct() if request.distinct else all_schemes()
        for scheme in schemes:
            verdict = self.verdicts[scheme]
            if request.admissible_only and not verdict.admissible:
                continue
            response.schemes.append(
                SchemeInfo(
                    mask=scheme.mask,
                    paper_number=self.table.number(scheme),
                    mirror_mask=scheme.mirror().mask,
                    self_symmetric=scheme.self_symmetric,
                    admissible=verdict.admissible,
                    reason=verdict.reason or "",
                    cooperative=scheme.cooperative,
                )
            )
        return response

    def switch_context(self) -> SwitchContext:
        """What a request is screened against; the reference ahead is the buffered stream and
        then the kinematics node's whole plan (a singularity further on refuses a switch too)."""
        ahead = [sample for _, sample in self.reference]
        last = self.reference[-1][0] if self.reference else self.now
        ahead += [sample for t, sample in self.plan if t > last + 1e-9]
        return SwitchContext(
            self.table,
            self.config.joint_names,
            parse_joint_set(self.table, self.active.mask),
            self.admissible,
            self.switch.busy,
            self.q_measured,
            ahead,
            self.params.get("singularity_margin"),
            self.config.peak_torque,
            self.params.get("default_strictness"),
            self.params.get("default_timeout"),
            self.params.get("max_motors"),
            self.redundant,
        )

    async def on_set_scheme(self, request: SetScheme.Request, response: SetScheme.Response) -> SetScheme.Response:
        response.active = self.active
        timeout = request.timeout.sec + request.timeout.nanosec * 1e-9
        plan = plan_switch(request.scheme, request.strictness, timeout, self.switch_context(), self.dynamics)
        if plan.answer is not None:
            response.ok, response.message = plan.answer
            self.log.info(
                "switch/refused" if not response.ok else "switch/noop",
                f"set_scheme {request.scheme!r}: {response.message}",
            )
            return response
        previous, ended = self.active, Future()
        self.pending = (plan, previous, None, ended)
        self.ticker.reset()
        at_rest = self._reference_at_rest()
        self.carry_out(self.switch.begin(steady_now(), plan.timeout, not request.activate_asap, at_rest))
        step: Step = await ended  # set by carry_out, from on_tick or on_applied
        response.ok = step.outcome == Phase.SWITCHED
        if step.outcome == Phase.SWITCHED:
            response.message = plan.success_message(step.waited, self.active.paper_number)
            self.get_logger().info(f"{previous.mask} -> {response.message}")
        elif step.outcome == Phase.NOT_AT_REST:
            response.message = f"refused: the reference did not come to rest within {plan.timeout:g} s"
            self.log.info("switch/refused", f"set_scheme {request.scheme!r}: {response.message}")
        else:
            response.message = (
                f"refused: the driver did not apply {plan.scheme} within {plan.timeout:g} s; "
                f"{previous.mask} stays (sequence {self.active.sequence})"
            )
            self.log.warn("switch/timeout", response.message)
        response.active = self.active
        return response

    def carry_out(self, step: Step) -> None:
        """Publish what a step of the transaction says; at its end, stop the tick and wake the request."""
        plan, previous, candidate, ended = self.pending
        if step.publish is not None:
            candidate = self._message(plan.scheme, step.publish)
            self.pending = (plan, previous, candidate, ended)
            self.scheme_pub.publish(candidate)
        if step.revert is not None:
            self.active = self._message(parse_joint_set(self.table, previous.mask), step.revert)
            self.scheme_pub.publish(self.active)
        if step.outcome is not None:
            if step.outcome == Phase.SWITCHED:
                self.active = candidate
            self.ticker.cancel()
            ended.set_result(step)

    async def auto_step(self) -> None:
        """The automatic mode (the paper's future work): along the known reference, switch
        to the admissible cooperative scheme predicted to lose the least power, when the
        saving exceeds ``auto_threshold``, no sooner than ``auto_dwell`` after the last switch
        and never to one that comes nearer a singularity than the margin."""
        now = steady_now()
        if not self.params.get("auto") or self.switch.busy or now - self.last_switch < self.params.get("auto_dwell"):
            return
        if len(self.reference) < 2 or self.q_measured is None:
            return
        current = parse_joint_set(self.table, self.active.mask)
        choice, info = self.auto_choice(current)
        if choice is None:
            return
        request = SetScheme.Request(scheme=choice.mask, strictness=STRICT, activate_asap=True)
        response = await self.on_set_scheme(request, SetScheme.Response())
        self.last_switch = steady_now()
        self.get_logger().info(
            f"auto: {current} -> {choice} (predicted eta {info['current_eta']:.3g} -> "
            f"{info['best_eta']:.3g}, saving {100 * info['saving']:.0f} %): {response.message}"
        )

    def auto_choice(self, current):
        """switching.best_scheme over the 4-joint candidates, or with ``max_motors`` above 4
        switching.best_grown_scheme (redundant sets grown greedily from the best 4-joint one)."""
        p = self.params
        common = (list(self.reference), p.get("singularity_margin"), self.config.peak_torque, p.get("auto_threshold"))
        if p.get("max_motors") == 4:
            return best_scheme(self.dynamics, current, self.candidates, *common, self.redundant)
        return best_grown_scheme(
            self.dynamics, self.redundant, current, self.candidates, self.admissible, *common, p.get("max_motors")
        )

    def _reference_at_rest(self) -> bool:
        limit = self.params.get("rest_velocity")
        return all(np.abs(qd).max() <= limit for _, (_, qd, _) in self.reference)


def main(args=None) -> int:
    return run_node(SchemeManager, args)


if __name__ == "__main__":
    raise SystemExit(main())
