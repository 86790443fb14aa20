"""What every nao-coop node shares: parameters with descriptors and ranges, throttled
logs per kind of problem, QoS profiles, the grasped model from parameters, clean shutdown.

Only ROS plumbing lives here; the mathematics is in the pure modules.
"""
from __future__ import annotations

import signal
import time
from typing import Any, Callable, Sequence

import numpy as np
import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# The scheme in force: late joiners get the last one.
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE,
                     history=HistoryPolicy.KEEP_LAST)
# Its subscribers: a few of slack, so that a burst (bad ones among them) does not hide the last.
LATCHED_IN = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE,
                        history=HistoryPolicy.KEEP_LAST)
# Streams: reliable, a few samples of slack (the controller buffers the reference).
STREAM = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# The reference: kept for late joiners too (a controller matched after the first samples
# were streamed would otherwise wait for them forever in lock-step, where time stands still).
REFERENCE = QoSProfile(depth=200, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE,
                       history=HistoryPolicy.KEEP_LAST)


class Parameters:
    """Declares parameters with descriptors, validates every change, reads them typed."""

    def __init__(self, node: Node):
        self.node = node
        self.checks: dict[str, Callable[[Any], str | None]] = {}
        node.add_on_set_parameters_callback(self._on_set)

    def declare(self, name: str, default: Any, description: str, low: float | None = None,
                high: float | None = None, length: int | None = None, choices: Sequence[str] | None = None,
                read_only: bool = False) -> Any:
        descriptor = ParameterDescriptor(description=description, read_only=read_only)
        if low is not None and high is not None:
            if isinstance(default, bool) or not isinstance(default, (int, float)):
                pass
            elif isinstance(default, int):
                descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=0)]
            else:
                descriptor.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high),
                                                                      step=0.0)]
        if choices is not None:
            descriptor.additional_constraints = f"one of: {', '.join(choices)}"

        def check(value: Any) -> str | None:
            if length is not None and len(value) != length:
                return f"{name}: expected {length} values, got {len(value)}"
            if isinstance(value, (list, tuple)) and not all(np.isfinite(v) for v in value if isinstance(v, float)):
                return f"{name}: values must be finite"
            if isinstance(value, float) and not np.isfinite(value):
                return f"{name}: must be finite"
            if choices is not None and value not in choices:
                return f"{name}: {value!r} is not one of {', '.join(choices)}"
            if low is not None and high is not None and isinstance(value, (list, tuple)):
                bad = [v for v in value if not low <= v <= high]
                if bad:
                    return f"{name}: values {bad} outside [{low}, {high}]"
            return None

        self.checks[name] = check
        try:
            self.node.declare_parameter(name, default, descriptor)
        except rclpy.exceptions.ParameterException as error:  # e.g. a params file with 31 for "31"
            raise ValueError(f"parameter {name}: {error}") from None
        problem = check(self.get(name))
        if problem:
            raise ValueError(f"parameter {problem}")
        return self.get(name)

    def get(self, name: str) -> Any:
        value = self.node.get_parameter(name).value
        return list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value

    def _on_set(self, parameters) -> SetParametersResult:
        for parameter in parameters:
            check = self.checks.get(parameter.name)
            if check is None:
                continue
            value = parameter.value
            value = list(value) if hasattr(value, "tolist") or isinstance(value, (list, tuple)) else value
            try:
                problem = check(value)
            except TypeError as error:
                problem = f"{parameter.name}: wrong type ({error})"
            if problem:
                return SetParametersResult(successful=False, reason=problem)
        return SetParametersResult(successful=True)


class ThrottledLog:
    """One warning per kind of problem per period, with the count of the suppressed ones."""

    def __init__(self, node: Node, period: float = 2.0):
        self.node, self.period = node, period
        self.last: dict[str, float] = {}
        self.suppressed: dict[str, int] = {}
        self.counts: dict[str, int] = {}

    def warn(self, kind: str, message: str) -> None:
        self.counts[kind] = self.counts.get(kind, 0) + 1
        now = time.monotonic()
        if now - self.last.get(kind, -1e9) >= self.period:
            extra = self.suppressed.pop(kind, 0)
            suffix = f" ({extra} more since the last report)" if extra else ""
            self.node.get_logger().warning(f"[{kind}] {message}{suffix}")
            self.last[kind] = now
        else:
            self.suppressed[kind] = self.suppressed.get(kind, 0) + 1


class CountedPublisher:
    """A publisher that counts what it sent: the soak compares the counts with the bag."""

    def __init__(self, publisher):
        self.publisher, self.count = publisher, 0

    def publish(self, msg) -> None:
        # counted first: a signal between the two must not hide a message that was sent (a
        # failed publish raises anyway)
        self.count += 1
        self.publisher.publish(msg)

    def __getattr__(self, name: str):
        return getattr(self.publisher, name)


class Health:
    """What a node has dropped (by kind, from its ThrottledLog) and published (by topic), on
    ``/diagnostics`` (diagnostic_msgs/DiagnosticArray) every ``period`` of steady time, and
    printed at shutdown. A robotics lab's monitors (rqt_runtime_monitor, aggregators) read it."""

    def __init__(self, node: Node, log: ThrottledLog, period: float = 1.0):
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.clock import Clock, ClockType

        self.node, self.log = node, log
        self.publishers: dict[str, CountedPublisher] = {}
        self.diagnostics_pub = node.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.timer = node.create_timer(period, self.publish, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def publisher(self, msg_type, topic: str, qos) -> CountedPublisher:
        counted = CountedPublisher(self.node.create_publisher(msg_type, topic, qos))
        self.publishers[counted.topic_name] = counted
        return counted

    def values(self) -> dict[str, int]:
        # input rejections are "topic/kind"; other warnings (a failed step, a singular pose) plain
        out = {f"{'dropped' if '/' in kind else 'warned'} {kind}": n for kind, n in sorted(self.log.counts.items())}
        out.update({f"published {topic}": p.count for topic, p in sorted(self.publishers.items())})
        return out

    def publish(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        dropped = sum(n for kind, n in self.log.counts.items() if "/" in kind)
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if dropped else DiagnosticStatus.OK,
            name=self.node.get_fully_qualified_name(), hardware_id="nao_t14",
            message=f"{dropped} inputs dropped" if dropped else "ok",
            values=[KeyValue(key=k, value=str(v)) for k, v in self.values().items()])
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.node.get_clock().now().to_msg()
        self.diagnostics_pub.publish(array)

    def report(self) -> str:
        return "; ".join(f"{k} {v}" for k, v in self.values().items())


def stamp_seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def to_stamp(seconds: float):
    from builtin_interfaces.msg import Time

    sec, nanosec = divmod(int(round(seconds * 1e9)), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def declare_grasp(parameters: Parameters) -> tuple[list[float], float, list[float]]:
    """The shared grasp parameters (config/suite.yaml, section /**)."""
    grasp = parameters.declare("grasp_nao", [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0],
                               "grasp configuration, NAO's joint angles [rad]: defines the object frame 11",
                               -3.2, 3.2, length=10, read_only=True)
    mass = parameters.declare("object_mass", 0.2, "mass of the grasped box [kg]", 0.0, 5.0, read_only=True)
    sides = parameters.declare("object_sides", [0.1, 0.05, 0.05], "sides of the grasped box [m]", 0.0, 1.0,
                               length=3, read_only=True)
    return grasp, mass, sides


def spin(node_factory: Callable[[], Node], args: list[str] | None = None, executor=None) -> int:
    """Init, spin until SIGINT or SIGTERM, shut down cleanly; a bad parameter is exit code 2."""
    rclpy.init(args=args)  # rclpy handles SIGINT and SIGTERM: both shut the context down
    try:
        node = node_factory()
    except ValueError as error:
        print(f"error: {error}", flush=True)
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:
        # SIGINT while the node is being built (it is in the graph before its constructor
        # ends: the kinematics node's census takes a moment): a clean exit
        rclpy.try_shutdown()
        return 0
    except Exception:
        if rclpy.ok():
            raise
        return 0  # the context was shut down by a signal during start-up
    try:
        if not rclpy.ok():
            pass  # a signal arrived while the node was starting: stop at once, cleanly
        elif executor is not None:
            executor.add_node(node)
            executor.spin()
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    except Exception:  # a callback caught by the shutdown (its context is gone): not an error
        # rclpy's signal handler may still be shutting the context down: give it a moment
        time.sleep(0.2)
        if rclpy.ok():
            raise
    finally:
        # a second signal during the clean-up must not interrupt it (a bag being finished)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        closer = getattr(node, "close", None)
        if closer is not None:
            closer()
        health = getattr(node, "health", None)
        if health is not None:
            print(f"{node.get_name()}: {health.report()}", flush=True)
        try:
            node.destroy_node()
        finally:
            rclpy.try_shutdown()
    return 0


class SchemeFollower:
    """The actuation scheme a node works under (kinematics, controller): the initial one from
    the ``initial_scheme`` parameter; a new one from ``actuation_scheme`` is adopted at the
    node's next cycle (:meth:`adopt`), with its sequence number."""

    def __init__(self, parameters: Parameters, table, joint_names: Sequence[str], log: ThrottledLog):
        from .schemes import SchemeError

        text = parameters.declare("initial_scheme", "11100-00100", "scheme at start (mask or Table 2 number)",
                                  read_only=True)
        try:
            self.scheme = table.parse(text, joint_names)
        except SchemeError as error:
            raise ValueError(f"initial_scheme: {error}") from None
        self.table, self.log = table, log
        self.sequence = 0
        self.pending = None

    def on_message(self, msg) -> None:
        from .schemes import SchemeError

        try:
            scheme = self.table.parse(msg.mask)
        except SchemeError as error:
            self.log.warn("actuation_scheme/bad_scheme", f"actuation_scheme ignored: {error}")
            return
        if msg.sequence != self.sequence:
            self.pending = (msg.sequence, scheme)

    def adopt(self) -> None:
        if self.pending is not None:
            self.sequence, self.scheme = self.pending
            self.pending = None


class Watchdog:
    """Input freshness by cycles: stale when nothing arrived for ``cycles`` periods. Pure
    (times are passed in), so that it can be tested without a clock."""

    def __init__(self, period: float, cycles: int):
        self.period, self.cycles = period, cycles
        self.last: float | None = None

    def feed(self, now: float) -> None:
        self.last = now

    def stale(self, now: float) -> bool:
        return self.last is not None and now - self.last > self.cycles * self.period

    def missed_cycles(self, now: float) -> int:
        return 0 if self.last is None else int((now - self.last) / self.period)


class StampGate:
    """Which joint_states a node uses: recent (within ``max_age`` of the node's clock, either
    way) and in order. Time going back is taken only when the node's own clock went back
    too: simulated time starting again from 0 (a restarted lock-step driver). A single stamp
    from the future would otherwise make every later state look out of order. Pure: the
    times are passed in."""

    def __init__(self, max_age: float):
        self.max_age = max_age
        self.last: float | None = None

    def check(self, t: float, now: float) -> str:
        """"ok", "restart" (time went back with the clock) or the kind of a drop."""
        if now - t > self.max_age:
            return "stale"
        if t - now > self.max_age:
            return "from_the_future"
        if self.last is not None and t < self.last:
            return "restart" if now < self.last else "out_of_order"
        return "ok"

    def accept(self, t: float) -> None:
        self.last = t

    def admit(self, t: float, now: float, log: "ThrottledLog") -> str | None:
        """``check`` then, for a drop, the throttled log and None; otherwise the state is
        accepted and "ok" or "restart" returned."""
        verdict = self.check(t, now)
        if verdict not in ("ok", "restart"):
            log.warn(f"joint_states/{verdict}", f"joint_states dropped: {self.explain(verdict, t, now)}")
            return None
        self.accept(t)
        return verdict

    def explain(self, kind: str, t: float, now: float) -> str:
        if kind == "out_of_order":
            return f"joint_states stamp {t:.3f} s is before the last one, {self.last:.3f} s"
        return f"joint_states stamp {t:.3f} s is {abs(now - t):.3f} s from the node's clock {now:.3f} s " \
               f"(max_input_age {self.max_age:g} s)"


def declare_stamp_gate(parameters: Parameters) -> StampGate:
    age = parameters.declare("max_input_age", 0.25, "joint_states further than this from the node's clock "
                             "(either way) are dropped as stale [s]", 1e-3, 3600.0, read_only=True)
    return StampGate(age)


def measured_joint_states(config, msg, log: ThrottledLog, topic: str = "joint_states"):
    """(stamp seconds, q, qd) in MDH angles from a JointState, or None, logged (throttled per
    kind of problem, ``topic/kind``) when it cannot be used."""
    from .joint_states import JointStateError, measured_state

    try:
        q, qd = measured_state(config, list(msg.name), list(msg.position), list(msg.velocity))
    except JointStateError as error:
        log.warn(f"{topic}/{error.kind}", f"{topic} dropped: {error}")
        return None
    return stamp_seconds(msg.header.stamp), q, qd
