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

The streams (joint_states, reference, the plan, applied_scheme) are taken on the node's
executor (``executor``, the EventsExecutor by default); joint_states and the reference in one
batch every ``batch_period`` (ros/batched_streams.py: not a wake-up per message of every cycle;
each message is still checked, a bad one logged and counted; the readers' depths, 200, hold a
batch of at most 20 ms at 5 kHz twice over); the two services and the automatic mode
run on a second node of this process, ``scheme_manager_service``, spun on a thread of its own:
a switch waits there for the driver while the streams keep coming in (a blocking callback on
one single-threaded executor would deadlock, an ``async def`` one fails on the EventsExecutor).
"""

from __future__ import annotations

import threading
import time

import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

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
from nao_coop_kinematics.ros.parameters import (
    Parameters,
    declare_batch_period,
    declare_executor,
    declare_grasp,
    declare_model_armature,
    declare_stamp_gate,
)
from nao_coop_kinematics.ros.qos import BATCHED_STREAM, LATCHED, LATCHED_IN, REFERENCE, SERVICE
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.schemes import Scheme, SchemeError, all_schemes
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, SchemeInfo
from nao_coop_msgs.srv import ListSchemes, SetScheme

STEADY = Clock(clock_type=ClockType.STEADY_TIME)


class SchemeManager(Node):
    def __init__(self):
        super().__init__("scheme_manager")
        p = self.params = Parameters(self)
        initial = p.declare("initial_scheme", "11100-00100", "scheme at start (mask or Table 2 number)", read_only=True)
        p.declare("default_strictness", STRICT, "strictness when a request gives 0", 1, 2)
        p.declare("default_timeout", 2.0, "wait for the driver when a request gives 0 [s]", 0.01, 600.0)
        p.declare("singularity_margin", 1e-2, "unit-free sigma of J_s,dep a switch must keep", 0.0, 1.0)
        p.declare("rest_velocity", 1e-6, "the reference is at rest below this joint rate [rad/s]", 0.0, 10.0)
        p.declare("max_motors", 4, "most actuated joints a set_scheme request or the automatic mode may choose", 4, 10)
        p.declare("census_samples", 30, "random configurations of the admissibility census", 1, 10000, read_only=True)
        p.declare("auto", False, "automatic mode: switch to the scheme predicted to lose the least power")
        p.declare(
            "auto_threshold", 0.1, "automatic mode: the smallest saving of eta worth a switch (fraction)", 0.0, 1.0
        )
        p.declare("auto_dwell", 2.0, "automatic mode: least time between two switches [s]", 0.0, 3600.0)
        p.declare(
            "auto_period", 0.5, "automatic mode: how often the schemes are compared [s]", 0.01, 60.0, read_only=True
        )
        declare_executor(p)
        # at most 20 ms: the readers' depth (200) holds a batch at 5 kHz twice over
        batch_period = declare_batch_period(p, 0.02, 0.02)
        grasp, mass, sides = declare_grasp(p)
        self.gate = declare_stamp_gate(p)
        self.config, self.table = load_suite()
        try:
            scheme = parse_joint_set(self.table, initial, self.config.joint_names)
        except SchemeError as error:
            raise ValueError(f"initial_scheme: {error}") from None
        self.dynamics = suite_dynamics(self.config, grasp, mass, sides, declare_model_armature(p))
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
        self.applied_sequence = 0
        self.applied_events: dict[int, threading.Event] = {}  # set from the stream thread
        self.closing = threading.Event()
        self.busy = False
        self.q_measured: np.ndarray | None = None
        self.reference: list[tuple[float, tuple]] = []
        self.now = 0.0
        self.plan: list[tuple[float, tuple]] = []  # the kinematics node's whole plan ahead
        self.scheme_pub = self.health.publisher(ActuationScheme, "actuation_scheme", LATCHED)
        self.scheme_pub.publish(self.active)
        self.create_subscription(ActuationScheme, "sim_driver/applied_scheme", self.on_applied, LATCHED_IN)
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
        # a switch waits for the driver: on a node and thread of its own (one switch at a time:
        # its executor runs one callback at a time), the streams above keep coming in meanwhile
        self.service_node = Node("scheme_manager_service", namespace=self.get_namespace(), context=self.context)
        # every request queued: a burst is answered, not lost (the default keeps the last 10)
        self.service_node.create_service(
            SetScheme, "scheme_manager/set_scheme", self.on_set_scheme, qos_profile=SERVICE
        )
        self.service_node.create_service(
            ListSchemes, "scheme_manager/list_schemes", self.on_list_schemes, qos_profile=SERVICE
        )
        self.service_node.create_timer(p.get("auto_period"), self.auto_step, clock=STEADY)
        self.service_thread = SpinThread(self.service_node)

    def close(self) -> None:
        """Stop the service thread (run_node calls this at shutdown): a switch under way stops waiting."""
        self.closing.set()
        self.service_thread.stop()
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
        self.applied_sequence = max(self.applied_sequence, msg.sequence)
        event = self.applied_events.pop(msg.sequence, None)
        if event is not None:
            event.set()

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

    def _wait(self, event: threading.Event, timeout: float) -> bool:
        """Whether ``event`` is set within ``timeout`` (steady time); False at once on shutdown."""
        deadline = time.monotonic() + timeout
        while not event.wait(min(0.05, max(0.0, deadline - time.monotonic()))):
            if self.closing.is_set() or time.monotonic() >= deadline:
                return False
        return True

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
            self.busy,
            self.q_measured,
            ahead,
            self.params.get("singularity_margin"),
            self.config.peak_torque,
            self.params.get("default_strictness"),
            self.params.get("default_timeout"),
            self.params.get("max_motors"),
            self.redundant,
        )

    def on_set_scheme(self, request: SetScheme.Request, response: SetScheme.Response) -> SetScheme.Response:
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
        self.busy = True
        try:
            start = STEADY.now().nanoseconds * 1e-9
            if not request.activate_asap:
                while not self._reference_at_rest():
                    if STEADY.now().nanoseconds * 1e-9 - start > plan.timeout or self.closing.is_set():
                        response.message = f"refused: the reference did not come to rest within {plan.timeout:g} s"
                        self.log.info("switch/refused", f"set_scheme {request.scheme!r}: {response.message}")
                        return response
                    time.sleep(0.005)
            previous = self.active
            sequence = max(previous.sequence, self.applied_sequence) + 1
            applied = threading.Event()
            self.applied_events[sequence] = applied
            candidate = self._message(plan.scheme, sequence)
            self.scheme_pub.publish(candidate)
            remaining = max(0.0, plan.timeout - (STEADY.now().nanoseconds * 1e-9 - start))
            if self._wait(applied, remaining):
                self.active = candidate
                response.ok = True
                response.message = plan.success_message(STEADY.now().nanoseconds * 1e-9 - start, candidate.paper_number)
                self.get_logger().info(f"{previous.mask} -> {response.message}")
            else:
                self.applied_events.pop(sequence, None)
                revert = self._message(parse_joint_set(self.table, previous.mask), sequence + 1)
                self.scheme_pub.publish(revert)
                self.active = revert
                response.message = (
                    f"refused: the driver did not apply {plan.scheme} within {plan.timeout:g} s; "
                    f"{previous.mask} stays (sequence {revert.sequence})"
                )
                self.log.warn("switch/timeout", response.message)
            response.active = self.active
            return response
        finally:
            self.busy = False

    def auto_step(self) -> None:
        """The automatic mode (the paper's future work): along the known reference, switch
        to the admissible cooperative scheme predicted to lose the least power, when the
        saving exceeds ``auto_threshold``, no sooner than ``auto_dwell`` after the last switch
        and never to one that comes nearer a singularity than the margin."""
        now = STEADY.now().nanoseconds * 1e-9
        if not self.params.get("auto") or self.busy or now - self.last_switch < self.params.get("auto_dwell"):
            return
        if len(self.reference) < 2 or self.q_measured is None:
            return
        current = parse_joint_set(self.table, self.active.mask)
        choice, info = self.auto_choice(current)
        if choice is None:
            return
        request = SetScheme.Request(scheme=choice.mask, strictness=STRICT, activate_asap=True)
        response = self.on_set_scheme(request, SetScheme.Response())
        self.last_switch = STEADY.now().nanoseconds * 1e-9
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
