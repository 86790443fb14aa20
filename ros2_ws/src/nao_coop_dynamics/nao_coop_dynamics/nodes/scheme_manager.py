"""``ros2 run nao_coop_dynamics scheme_manager``: switches actuation schemes (docs/nodes.md, "The
switch protocol"), an adapter of runtime/scheme_switcher.py. The streams are taken on the node's
executor; the services, the automatic modes and ``sim_driver/applied_scheme`` on a second node,
``scheme_manager_service``, spun by a SingleThreadedExecutor on a thread of its own (an ``async def``
callback fails on the EventsExecutor): ``set_scheme`` is a coroutine awaiting the transaction's end,
one request at a time, while the driver's report and a 5 ms steady tick drive it. A fault switch the
loop announced on ``actuation_scheme`` is ratified there too, ``motor_health`` followed, and the
controller's temperatures on /diagnostics handed to the thermal rotation (runtime/hold_rotation.py).
A described robot (``robot:=NAME``) runs the same switcher on its own census and CLIDM
(runtime/pair_switcher.py): m motors exactly, no thermal rotation yet."""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup as Group
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future

from nao_coop_dynamics.control.switch_transaction import Phase, Step, screened_answer
from nao_coop_dynamics.control.switching import STRICT, auto_report
from nao_coop_dynamics.ros.motor_health_msgs import diagnostics_temperatures, health_fields
from nao_coop_dynamics.ros.switch_streams import SwitchStreams
from nao_coop_dynamics.runtime.fault_response import refusal_kind
from nao_coop_dynamics.runtime.pair_switcher import pair_switcher, refusals
from nao_coop_dynamics.runtime.scheme_switcher import suite_switcher
from nao_coop_kinematics.ros.description_watch import watch_description
from nao_coop_kinematics.ros.executors import SpinThread
from nao_coop_kinematics.ros.health import Health
from nao_coop_kinematics.ros.parameters import Parameters, robot_scheme_follower
from nao_coop_kinematics.ros.qos import LATCHED, LATCHED_IN, SERVICE, STREAM
from nao_coop_kinematics.ros.runner import run_node
from nao_coop_kinematics.ros.scheme_msgs import scheme_message
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_kinematics.ros.throttled_log import ThrottledLog
from nao_coop_kinematics.runtime.parameter_schema import suite_quantities
from nao_coop_kinematics.runtime.suite_robot import NaoRobot
from nao_coop_kinematics.schemes import JointSet
from nao_coop_msgs.msg import ActuationScheme, MotorHealth, SchemeInfo
from nao_coop_msgs.srv import ListSchemes, SetScheme

STEADY = Clock(clock_type=ClockType.STEADY_TIME)
TICK = 0.005  # [s] how often a switch under way looks at the reference and its deadline


def steady_now() -> float:
    return STEADY.now().nanoseconds * 1e-9


class SchemeManager(Node):
    def __init__(self):
        super().__init__("scheme_manager")
        p = self.params = Parameters(self)
        robot = p.declare_robot(__file__)  # NAO's or a described pair (runtime/suite_robot.py)
        # nodes/scheme_manager.yaml: the values at start; the live ones (not read-only) through p.get
        v = self.values = p.declare_node(__file__, suite_quantities(robot))
        scheme = robot_scheme_follower(p, robot).joint_set  # NAO's or the robot's own parse
        if isinstance(robot, NaoRobot):
            self.config, self.table = robot.config, robot.table
            self.switch = suite_switcher(self.config, self.table, v, scheme, p.get)  # raises for an inadmissible one
        else:
            p.refuse_nao_only(v, robot.name)
            self.config, self.table = robot, None  # the message adapters take the robot itself
            self.switch = pair_switcher(robot, v, scheme, p.get)  # raises: m motors exactly, admissible
            p.checks.update(refusals(robot))  # a later change refused in the same words
            self.get_logger().info(f"{robot.name} ({robot.fingerprint}): {robot.m} motors exactly, no heat model yet")
        self.log = ThrottledLog(self)
        watch_description(self, robot, self.log)  # another robot's robot_description, a file changed
        self.health = Health(self, self.log)
        self.controller = f"{self.get_namespace().rstrip('/')}/controller"  # its status on /diagnostics
        self.active = self._message(scheme, 0)
        self.candidate, self.ended = self.active, Future()  # the scheme announced, the request's end
        self.scheme_pub = self.health.publisher(ActuationScheme, "actuation_scheme", LATCHED)
        self.scheme_pub.publish(self.active)
        inputs = self.switch.inputs
        self.streams = SwitchStreams(self, self.config, inputs, v.max_input_age, v.batch_period, self.log, STEADY)
        # a switch waits for the driver: on a node and thread of its own, the streams above keep
        # coming in meanwhile. One request at a time: a coroutine holds its group while it awaits
        side = self.service_node = Node("scheme_manager_service", namespace=self.get_namespace(), context=self.context)
        requests, events = Group(), Group()
        queued = dict(qos_profile=SERVICE, callback_group=requests)  # a burst is answered, not lost (SERVICE)
        side.create_service(SetScheme, "scheme_manager/set_scheme", self.on_set_scheme, **queued)
        side.create_service(ListSchemes, "scheme_manager/list_schemes", self.on_list_schemes, **queued)
        side.create_timer(p.get("auto_period"), self.auto_step, callback_group=requests, clock=STEADY)
        side.create_subscription(DiagnosticArray, "/diagnostics", self.on_diagnostics, 10, callback_group=requests)
        for topic, callback in (
            ("sim_driver/applied_scheme", self.on_applied),
            ("actuation_scheme", self.on_announced),
        ):
            side.create_subscription(ActuationScheme, topic, callback, LATCHED_IN, callback_group=events)
        side.create_subscription(MotorHealth, "motor_health", self.on_motor_health, STREAM, callback_group=events)
        self.ticker = side.create_timer(TICK, self.on_tick, callback_group=events, clock=STEADY, autostart=False)
        self.service_thread = SpinThread(self.service_node)

    def close(self) -> None:
        """Stop the service thread (run_node calls this at shutdown): a switch under way ends as
        if its time were up (the previous scheme published again; its answer goes nowhere)."""
        self.service_thread.stop()
        if self.switch.busy and self.context.ok():
            self.carry_out(self.switch.close(steady_now()))
        self.service_node.destroy_node()
        self.streams.close()

    def _message(self, scheme: JointSet, sequence: int) -> ActuationScheme:
        return scheme_message(self.config.joint_names, self.table, scheme, sequence, self.get_clock().now().to_msg())

    # ---------------------------------------------------------------- inputs
    def on_applied(self, msg: ActuationScheme) -> None:
        self.carry_out(self.switch.applied(msg.sequence, steady_now()))

    def on_announced(self, msg: ActuationScheme) -> None:
        """A fault switch (the loop's): ratified, in force under its sequence, republished as ours."""
        if (step := self.switch.ratify(msg.sequence, msg.mask, steady_now())) is not None:
            self.active = msg
            self.scheme_pub.publish(self.active)
            self.get_logger().warning(self.switch.ratified_line(msg.mask, msg.sequence))
            self.carry_out(step)  # a request under way is answered: superseded

    def on_motor_health(self, msg: MotorHealth) -> None:
        if (error := self.switch.health_report(*health_fields(msg))) is not None:
            self.log.warn(refusal_kind(error), error)

    def on_tick(self) -> None:
        self.carry_out(self.switch.tick(steady_now()))

    async def on_diagnostics(self, msg: DiagnosticArray) -> None:
        """The controller's estimated temperatures: the thermal rotation's look, and the switch it asks for."""
        for temperature in diagnostics_temperatures(msg, self.controller, self.config.joint_names):
            look = self.switch.thermal_look(stamp_seconds(msg.header.stamp), temperature)
            if look.line is not None:
                self.log.warn("thermal_rotation", look.line)
            if (asked := look.request) is not None:
                current, answer = self.switch.active, await self.request(asked.scheme.mask, asked.strictness)
                self.switch.rotation.answered(answer.ok)
                text = f"thermal rotation ({asked.reason}): {current} -> {asked.scheme}: {answer.message}"
                self.get_logger().info(text)

    # ---------------------------------------------------------------- services
    def on_list_schemes(self, request: ListSchemes.Request, response: ListSchemes.Response) -> ListSchemes.Response:
        rows = self.switch.scheme_rows(self.table, request.distinct, request.admissible_only)
        response.schemes = [SchemeInfo(**row._asdict()) for row in rows]
        return response

    async def on_set_scheme(self, request: SetScheme.Request, response: SetScheme.Response) -> SetScheme.Response:
        timeout = request.timeout.sec + request.timeout.nanosec * 1e-9
        plan = self.switch.screen(request.scheme, request.strictness, timeout)
        if plan.answer is not None:
            answer = screened_answer(plan, request.scheme)
        else:
            self.ended = Future()
            self.ticker.reset()
            self.carry_out(self.switch.begin(plan, request.scheme, request.activate_asap, steady_now()))
            step: Step = await self.ended  # set by carry_out, from on_tick or on_applied
            answer = self.switch.answer(step, self.active.paper_number)
        self.log.emit(answer.line)
        response.ok, response.message, response.active = answer.ok, answer.message, self.active
        return response

    async def request(self, mask: str, strictness: int) -> SetScheme.Response:
        """A switch of the automatic modes, as a set_scheme request at once."""
        request = SetScheme.Request(scheme=mask, strictness=strictness, activate_asap=True)
        return await self.on_set_scheme(request, SetScheme.Response())

    def carry_out(self, step: Step) -> None:
        """Publish what a step of the transaction says; at its end, stop the tick and wake the request."""
        if step.publish is not None:
            self.candidate = self._message(self.switch.plan.scheme, step.publish)
            self.scheme_pub.publish(self.candidate)
        if step.revert is not None:
            self.active = self._message(self.switch.active, step.revert)
            self.scheme_pub.publish(self.active)
        if step.outcome is not None:
            if step.outcome == Phase.SWITCHED:
                self.active = self.candidate
            self.ticker.cancel()
            if not self.ended.done():
                self.ended.set_result(step)

    async def auto_step(self) -> None:
        """The automatic mode (the paper's future work): a switch to SchemeSwitcher.auto's choice."""
        current, found = self.switch.active, self.switch.auto(steady_now())
        if found is not None:
            response = await self.request(found[0].mask, STRICT)
            self.switch.last_switch = steady_now()
            self.get_logger().info(auto_report(current, *found, response.message))


def main(args=None) -> int:
    return run_node(SchemeManager, args)


if __name__ == "__main__":
    raise SystemExit(main())
