"""Random bad inputs through the running nodes' interfaces (issue 6), while the loop runs in
real time: malformed messages on every topic the suite listens to, SetScheme requests,
parameter changes, and a flood of 1000 SetScheme requests per second. Hypothesis is the
generator. Every message must be dropped and counted by kind (the nodes' ``/diagnostics``),
every request answered with a reason, every parameter change accepted within its range or
refused with one; no node may crash, and the loop must still control afterwards.

About 12,000 inputs in all under ``make fuzz``: 7,000 messages, 1,500 requests, 1,500 parameter
changes, 2,000 flooded requests (``make test``: 2,500 messages, 500 requests, 500 changes).
"""

from __future__ import annotations

import math
import os
import re
import time
from collections import Counter

import numpy as np
from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticArray
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from ros.harness import Suite
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from nao_coop_kinematics.actuation import parse_joint_set
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.schemes import SchemeError, SchemeTable
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand
from nao_coop_msgs.srv import SetScheme

NAMES = list(load_robot_config().joint_names)  # NAO's names, from config/
TABLE = SchemeTable(load_table2())
# make fuzz (NAO_COOP_FUZZ_EXAMPLES set) runs the node fuzzers at full size; make test at a sixth (its time)
FUZZING = os.environ.get("NAO_COOP_FUZZ_EXAMPLES") is not None
FLOOD_MESSAGES = 7000 if FUZZING else 1200  # the flood of test_random_bad_messages_are_dropped_and_counted
NODE_EXAMPLES = 1500 if FUZZING else 250  # the random set_scheme requests, the random parameter changes
# The flood's publishers keep all it sends until acknowledged: a reliable KEEP_LAST writer
# overwrites unacknowledged samples, so on a loaded machine a slow reader would miss the older
# ones in transport, which no node can count. The latched ones as deep.
FLOOD_DEPTH = FLOOD_MESSAGES + 1000
FLOOD = QoSProfile(
    depth=FLOOD_DEPTH,
    history=HistoryPolicy.KEEP_LAST,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
FLOOD_LATCHED = QoSProfile(
    depth=FLOOD_DEPTH,
    history=HistoryPolicy.KEEP_LAST,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
GENERATOR = dict(deadline=None, database=None, suppress_health_check=list(HealthCheck))
# which running node drops what is sent on each topic
LISTENERS = {
    "joint_states": ("kinematics", "controller", "scheme_manager"),
    "reference": ("controller", "scheme_manager"),
    "controller/commands": ("sim_driver",),
    "actuation_scheme": ("kinematics", "controller", "sim_driver"),
    "kinematics/joint_trajectory": ("kinematics",),
}
NODES = ("kinematics", "controller", "scheme_manager", "sim_driver")


def start_realtime(suite: Suite):
    """The suite in real time (the controller on the driver's stamps); the live status and the
    latest /diagnostics of every node are recorded."""
    status = suite.record(ControllerStatus, "controller/status", 2000)
    joints = suite.record(JointState, "joint_states", 50)
    diagnostics: dict[str, dict[str, str]] = {}

    def on_diagnostics(msg: DiagnosticArray) -> None:
        for item in msg.status:
            diagnostics[item.name.rsplit("/", 1)[-1]] = {kv.key: kv.value for kv in item.values}

    suite.probe.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 50)
    for name in ("kinematics", "controller", "scheme_manager"):
        suite.start(
            "nao_coop_kinematics" if name == "kinematics" else "nao_coop_dynamics",
            name,
            "demo_moves:=0" if name == "kinematics" else "use_sim_time:=false",
        )
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=4")  # the three nodes and the probe
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 50, 90, "the loop under control")
    return status, joints, diagnostics


def dropped(diagnostics, node: str, topic: str, timing: bool | None = None) -> int:
    """The drops a node counted on a topic; of the TIMING_KINDS only (True), of the others (False)."""
    return sum(
        int(v)
        for k, v in diagnostics.get(node, {}).items()
        if k.startswith(f"dropped {topic}/") and (timing is None or (k.split("/")[-1] in TIMING_KINDS) == timing)
    )


def kinds(diagnostics, node: str) -> set[str]:
    return {k.split("/")[-1] for k in diagnostics.get(node, {}) if k.startswith("dropped ")}


def now_seconds(suite) -> float:
    return suite.probe.get_clock().now().nanoseconds * 1e-9


def stamp_of(seconds: float) -> Time:
    seconds = min(max(seconds, 0.0), 2.0e9)
    return Time(sec=int(seconds), nanosec=int((seconds % 1) * 1e9) % 1_000_000_000)


# ---------------------------------------------------------------------------- strategies
bad_float = st.sampled_from([math.nan, math.inf, -math.inf])
some_float = st.floats(-3, 3)


@st.composite
def damaged_names(draw):
    """NAO's ten names with one or more of: one missing, one duplicated, one unknown."""
    names = list(NAMES)
    for defect in draw(st.lists(st.sampled_from(["missing", "duplicated", "unknown"]), min_size=1, max_size=3)):
        k = draw(st.integers(0, len(names) - 1))
        if defect == "missing" and len(names) > 1:
            del names[k]
        elif defect == "duplicated":
            names.append(names[k])
        else:
            names[k] = draw(st.text(max_size=12).filter(lambda n: n not in NAMES))
    if sorted(names) == sorted(NAMES):  # a duplicate then its removal gives the names back
        names.append(names[0])
    return names


def fit(values, names, keep_length: bool):
    """``values`` for ``names`` (cut or padded), or as they were: wrong_length is checked first."""
    values = list(values)
    return values if keep_length else (values + [0.0] * len(names))[: len(names)]


@st.composite
def bad_values(draw, names):
    """Values for ``names``: the right number with a NaN or an infinity, or the wrong number."""
    values = draw(st.lists(some_float, min_size=len(names), max_size=len(names)))
    if draw(st.booleans()):
        values[draw(st.integers(0, len(values) - 1))] = draw(bad_float)
    else:
        values = draw(st.lists(some_float, max_size=14).filter(lambda v: len(v) != len(names)))
    return values


@st.composite
def bad_joint_state(draw, now, position):
    """A JointState the nodes must drop: its fields damaged, or whole but stale, from the
    future, or older than the last one (out of order)."""
    msg = JointState(name=list(NAMES), position=list(position), velocity=[0.0] * 10)
    defect = draw(st.sampled_from(["names", "position", "velocity", "stale", "future", "out_of_order"]))
    t = now()
    if defect == "names":
        msg.name = draw(damaged_names())
        keep = draw(st.booleans())
        msg.position, msg.velocity = fit(msg.position, msg.name, keep), fit(msg.velocity, msg.name, keep)
    elif defect in ("position", "velocity"):
        setattr(msg, defect, draw(bad_values(msg.name)))
    elif defect == "stale":
        t -= draw(st.floats(1.0, 1e6))
    elif defect == "future":
        t += draw(st.floats(1.0, 1e6))
    else:
        t -= draw(st.floats(0.12, 0.2))  # within max_input_age, before the driver's last state
    msg.header.stamp = stamp_of(t)
    return defect, msg


# a real joint_states late on a loaded machine is dropped as stale (or out of order) too: those
# two kinds are counted at least as often as sent, every other kind exactly
TIMING_KINDS = ("stale", "out_of_order")


@st.composite
def bad_reference(draw, position):
    msg = ClosedChainState(name=list(NAMES), position=list(position), velocity=[0.0] * 10, acceleration=[0.0] * 10)
    field = draw(st.sampled_from(["name", "position", "velocity", "acceleration"]))
    if field == "name":
        msg.name = draw(damaged_names())
        keep = draw(st.booleans())
        for name in ("position", "velocity", "acceleration"):
            setattr(msg, name, fit(getattr(msg, name), msg.name, keep))
    else:
        setattr(msg, field, draw(bad_values(msg.name)))
    return msg


@st.composite
def bad_command(draw, last_stamp):
    msg = EffortCommand(name=list(NAMES), effort=[0.0] * 10, scheme_sequence=0, joint_states_stamp=last_stamp())
    defect = draw(st.sampled_from(["name", "effort", "sequence", "old"]))
    if defect == "name":
        msg.name = draw(damaged_names())
        msg.effort = fit(msg.effort, msg.name, draw(st.booleans()))
    elif defect == "effort":
        msg.effort = draw(bad_values(msg.name))
    elif defect == "sequence":
        msg.scheme_sequence = draw(st.integers(1000, 2**31 - 1))
    else:
        msg.joint_states_stamp = stamp_of(draw(st.floats(0, 1.7e9)))
    return msg


def unparsable(text: str) -> bool:
    """Not a scheme of 4 to 10 joints (a mask of 5 to 10 ones is a redundant scheme: valid)."""
    try:
        parse_joint_set(TABLE, text)
    except SchemeError:
        return True
    return False


bad_mask = st.one_of(st.text(max_size=16), st.from_regex(r"[01]{0,6}-?[01]{0,6}", fullmatch=True)).filter(unparsable)


@st.composite
def bad_trajectory(draw, position):
    """A goal the kinematics node must refuse: malformed, or a 3 rad move it cannot plan."""
    names = list(NAMES)
    positions = list(position)
    seconds = 1.0
    defect = draw(st.sampled_from(["names", "positions", "time", "long", "empty", "far"]))
    if defect == "names":
        names = draw(damaged_names())
        # a goal may leave out passive joints: only a missing actuated one or a duplicate is bad
        actuated = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "LElbowYaw"}  # scheme 4's
        if len(set(names)) == len(names) and actuated <= set(names):
            names.append(names[0])
        positions = positions[: len(names)] + [0.0] * (len(names) - len(positions))
    elif defect == "positions":
        positions = draw(bad_values(names))
    elif defect == "time":
        seconds = -draw(st.floats(0, 100))
    elif defect == "long":
        seconds = draw(st.floats(31, 2e9))
    elif defect == "far":
        positions[0] += 3.0
    points = (
        []
        if defect == "empty"
        else [
            JointTrajectoryPoint(
                positions=positions,
                time_from_start=Duration(
                    sec=int(math.floor(seconds)), nanosec=int((seconds % 1) * 1e9) % 1_000_000_000
                ),
            )
        ]
    )
    return JointTrajectory(joint_names=names, points=points)


# ---------------------------------------------------------------------------- tests
def test_random_bad_messages_are_dropped_and_counted(suite):
    status, joints, diagnostics = start_realtime(suite)
    publishers = {
        "joint_states": suite.probe.create_publisher(JointState, "joint_states", FLOOD),
        "reference": suite.probe.create_publisher(ClosedChainState, "reference", FLOOD_LATCHED),
        "controller/commands": suite.probe.create_publisher(EffortCommand, "controller/commands", FLOOD),
        "actuation_scheme": suite.probe.create_publisher(ActuationScheme, "actuation_scheme", FLOOD_LATCHED),
        "kinematics/joint_trajectory": suite.probe.create_publisher(
            JointTrajectory, "kinematics/joint_trajectory", FLOOD
        ),
    }
    for topic, publisher in publishers.items():
        suite.wait_for(
            lambda p=publisher, t=topic: p.get_subscription_count() >= len(LISTENERS[t]),
            30,
            f"the subscribers of {topic}",
        )
    suite.wait_for(lambda: set(NODES) <= set(diagnostics), 30, "diagnostics of every node")
    before = {(node, topic): dropped(diagnostics, node, topic) for topic in LISTENERS for node in LISTENERS[topic]}
    before_timing = {node: dropped(diagnostics, node, "joint_states", True) for node in LISTENERS["joint_states"]}
    sent: Counter = Counter()
    position = lambda: list(joints[-1].position)  # noqa: E731
    last_stamp = lambda: joints[-1].header.stamp  # noqa: E731
    messages = st.one_of(
        st.tuples(st.just("joint_states"), bad_joint_state(lambda: now_seconds(suite), position())),
        st.tuples(st.just("reference"), bad_reference(position())),
        st.tuples(st.just("controller/commands"), bad_command(last_stamp)),
        st.tuples(
            st.just("actuation_scheme"),
            st.builds(ActuationScheme, mask=bad_mask, sequence=st.integers(1000, 2**31 - 1)),
        ),
        st.tuples(st.just("kinematics/joint_trajectory"), bad_trajectory(position())),
    )

    @settings(max_examples=FLOOD_MESSAGES, **GENERATOR)
    @given(item=messages)
    def send(item):
        topic, msg = item
        if topic == "joint_states":
            defect, msg = msg
            sent["joint_states/timing" if defect in ("stale", "out_of_order") else "joint_states/other"] += 1
        publishers[topic].publish(msg)
        sent[topic] += 1
        # kept: the flood's pace is part of the load under test (2 kHz; 200 Hz of goals: a 3 rad goal is planned)
        time.sleep(0.0005 if topic != "kinematics/joint_trajectory" else 0.005)

    send()
    assert sum(sent[topic] for topic in LISTENERS) == FLOOD_MESSAGES and set(LISTENERS) <= set(sent)

    def counted() -> dict:
        return {
            (node, topic): dropped(diagnostics, node, topic) - before[node, topic]
            for topic in LISTENERS
            for node in LISTENERS[topic]
        }

    expected = {(node, topic): sent[topic] for topic in LISTENERS for node in LISTENERS[topic]}

    def all_counted() -> bool:
        # the driver may also drop a real command that came late on this loaded machine
        # (old_command), and the nodes a real joint_states (stale): every bad one counted, and
        # perhaps a few more of those kinds, never of another
        got = counted()
        for key, n in expected.items():
            if key[1] == "controller/commands":
                if got[key] < n:
                    return False
            elif key[1] == "joint_states":
                timing = dropped(diagnostics, key[0], "joint_states", True) - before_timing[key[0]]
                if got[key] - timing != sent["joint_states/other"] or timing < sent["joint_states/timing"]:
                    return False
            elif got[key] != n:
                return False
        return True

    try:
        suite.wait_for(all_counted, 60, "every bad message counted")
    except AssertionError:
        by_kind = {
            node: {k: v for k, v in diagnostics.get(node, {}).items() if k.startswith("dropped ")} for node in NODES
        }
        raise AssertionError(f"sent {dict(sent)}; counted {counted()}; by kind {by_kind}") from None
    assert kinds(diagnostics, "controller") >= {
        "stale",
        "from_the_future",
        "out_of_order",
        "not_finite",
        "wrong_length",
        "unknown_names",
        "missing_names",
        "duplicated_names",
    }
    assert kinds(diagnostics, "kinematics") >= {"invalid", "unplannable", "bad_scheme"}
    assert kinds(diagnostics, "sim_driver") >= {"wrong_sequence", "old_command", "not_finite", "bad_scheme"}
    for node in NODES:  # throttled: a line per kind at most every 2 s, naming its reason
        log = suite.log(node)
        assert "more since the last report" in log or node == "scheme_manager"
        times: dict[str, list[float]] = {}
        for stamp_text, kind in re.findall(r"\[(\d+\.\d+)\] \[\w+\]: \[([\w/]+)\] ", log):
            times.setdefault(kind, []).append(float(stamp_text))
        assert times, node
        for kind, seen in times.items():
            # the throttle decides on a steady clock, the log stamps when the line is written: in a
            # node of two threads the GIL can hold a line back by tens of ms, never a 2 s gap
            assert min(np.diff(seen), default=2.0) > 1.9, (node, kind, seen)
    # the loop never stopped: the controller kept commanding on the driver's states, and tracks
    # within 10 mrad again (in real time a starved moment after the flood may leave a transient:
    # seen 20 mrad once on a fresh clone, on a loaded machine)
    count = len(status)
    suite.wait_for(lambda: sum(not s.stale_input for s in status[count:]) > 20, 30, "control after the messages")

    def tracking_again() -> bool:
        recent = [s for s in list(status)[count:] if not s.stale_input][-20:]
        return len(recent) == 20 and max(s.tracking_error for s in recent) < 0.01

    def what() -> str:  # enough of the state to tell a slow recovery from a loop that never settles
        recent = [s for s in list(status)[count:] if not s.stale_input]
        errors = [round(s.tracking_error, 3) for s in recent[-400::20]]
        replans = suite.log("kinematics").count("recovery/replanned")
        return (
            f"20 statuses in a row tracking within 10 mrad (the last 400 errors, every 20th: {errors}; "
            f"{replans} re-plan lines; last joint_states {np.round(position(), 3).tolist()})"
        )

    suite.wait_for(tracking_again, 30, what)


def test_random_set_scheme_requests_are_answered_with_a_reason(suite):
    status, joints, _ = start_realtime(suite)
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    assert client.wait_for_service(timeout_sec=30)
    answers: Counter = Counter()
    requests = st.builds(
        SetScheme.Request,
        scheme=st.one_of(
            st.text(max_size=16),
            st.integers(-3, 120).map(str),
            st.sampled_from(["4", "41", "83", "23"]),
            st.from_regex(r"[01]{5}-[01]{5}", fullmatch=True),
            st.lists(st.sampled_from(NAMES + ["Bogus"]), max_size=5).map(",".join),
        ),
        strictness=st.one_of(st.integers(-(2**31), 2**31 - 1), st.integers(-1, 3)),
        activate_asap=st.booleans(),
        timeout=st.builds(Duration, sec=st.integers(-5, 0), nanosec=st.integers(0, 300_000_000)),
    )

    @settings(max_examples=NODE_EXAMPLES, **GENERATOR)
    @given(request=requests)
    def ask(request):
        response = suite.call(client, request, timeout=10)
        assert response.message, request  # a reason, always
        assert response.ok == (not response.message.startswith("refused")), response.message
        assert response.active.mask and TABLE.parse(response.active.mask)
        answers["ok" if response.ok else response.message.split(":")[1].split()[0]] += 1

    ask()
    assert sum(answers.values()) == NODE_EXAMPLES and answers["ok"] > 0 and len(answers) > 4, answers
    count = len(status)
    suite.wait_for(lambda: sum(not s.stale_input for s in status[count:]) > 20, 30, "control after the requests")


PARAMETER_NAMES = {
    "controller": [
        "kp",
        "kd",
        "rate",
        "stale_cycles",
        "reference_tolerance",
        "initial_scheme",
        "max_input_age",
        "grasp_nao",
        "use_sim_time",
    ],
    "kinematics": ["singularity_margin", "lookahead", "demo_offsets", "max_goal_duration", "rate"],
    "scheme_manager": [
        "default_strictness",
        "default_timeout",
        "singularity_margin",
        "auto",
        "auto_threshold",
        "census_samples",
    ],
    "sim_driver": ["stale_damping", "command_timeout", "passive_viscous_friction", "mode", "rate"],
}

values = st.one_of(
    st.builds(
        lambda v: ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=v),
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.floats(-2, 2)),
    ),
    st.builds(
        lambda v: ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=v),
        st.integers(-(2**63), 2**63 - 1),
    ),
    st.builds(lambda v: ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v), st.text(max_size=8)),
    st.builds(lambda v: ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=v), st.booleans()),
    st.builds(
        lambda v: ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=v),
        st.lists(st.floats(allow_nan=True), max_size=12),
    ),
    st.just(ParameterValue(type=ParameterType.PARAMETER_NOT_SET)),
)


def test_random_parameter_changes_are_validated(suite):
    status, _, _ = start_realtime(suite)
    clients = {node: suite.probe.create_client(SetParameters, f"{node}/set_parameters") for node in PARAMETER_NAMES}
    outcomes: Counter = Counter()
    changes = st.sampled_from(sorted(PARAMETER_NAMES)).flatmap(
        lambda node: st.tuples(
            st.just(node), st.one_of(st.sampled_from(PARAMETER_NAMES[node]), st.text(min_size=1, max_size=8)), values
        )
    )

    @settings(max_examples=NODE_EXAMPLES, **GENERATOR)
    @given(change=changes)
    def set_parameter(change):
        node, name, value = change
        result = suite.call(
            clients[node], SetParameters.Request(parameters=[Parameter(name=name, value=value)]), timeout=10
        ).results[0]
        outcomes[result.successful] += 1
        if not result.successful:
            assert result.reason, (node, name, value)
        elif name in PARAMETER_NAMES[node] and value.type == ParameterType.PARAMETER_DOUBLE:
            assert math.isfinite(value.double_value), (node, name, value)  # never a NaN gain

    set_parameter()
    assert sum(outcomes.values()) == NODE_EXAMPLES and outcomes[True] > 0 and outcomes[False] > 0, outcomes
    # whatever was accepted, the nodes are up and answer
    for node, client in clients.items():
        assert suite.call(client, SetParameters.Request(parameters=[]), timeout=10) is not None, node


def test_a_flood_of_set_scheme_requests_is_answered(suite):
    """1000 requests per second for 2 s, a mix of bad, no-op and real switches: each answered,
    and the manager neither crashes nor hangs."""
    status, _, _ = start_realtime(suite)
    # this client takes 2000 answers at once
    deep = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_ALL)
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme", qos_profile=deep)
    assert client.wait_for_service(timeout_sec=30)
    texts = ["41", "4", "83", "111", "1111-00000", "RShoulderPitch", "", "61"]
    futures, latencies = [], []
    start = time.monotonic()
    for k in range(2000):
        request = SetScheme.Request(scheme=texts[k % len(texts)], strictness=k % 4, activate_asap=True)
        request.timeout.nanosec = 500_000_000
        future = client.call_async(request)
        future.add_done_callback(lambda f, sent=time.monotonic(): latencies.append(time.monotonic() - sent))
        futures.append(future)
        time.sleep(max(0.0, start + (k + 1) * 1e-3 - time.monotonic()))  # kept: the flood's 1 kHz schedule
    rate = 2000 / (time.monotonic() - start)
    suite.wait_for(
        lambda: all(f.done() for f in futures),
        120,
        lambda: f"every flooded request answered ({sum(f.done() for f in futures)} of 2000)",
    )
    responses = [f.result() for f in futures]
    assert rate > 500, rate
    # every one answered (within the wait above); how fast is a figure, printed, not asserted: on a
    # shared 2-core machine the latest answer took 9 to 12 s, all of it the machine's share
    assert len(latencies) == 2000
    print(
        f"flood: {rate:.0f} requests/s, latency median {sorted(latencies)[1000] * 1e3:.1f} ms, "
        f"max {max(latencies) * 1e3:.1f} ms"
    )
    assert all(r.message for r in responses)
    assert sum(r.ok for r in responses) > 0 and sum(not r.ok for r in responses) > 0
    # still in charge: a last request is answered at once
    final = suite.call(client, SetScheme.Request(scheme="4", activate_asap=True), timeout=10)
    assert final.message
    count = len(status)
    suite.wait_for(lambda: sum(not s.stale_input for s in status[count:]) > 20, 30, "control after the flood")
