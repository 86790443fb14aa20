"""What became of each injected motor fault (bags/faults.py): an event -> outcome table on plain
series, the recovery rule against a brute-force reading of it (hypothesis), and the same from a
synthetic bag written and read back (MotorHealth recorded and decoded)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from nao_coop_dynamics.bags.faults import (
    DETECTOR,
    RECOVERY_FACTOR,
    RECOVERY_FLOOR,
    RECOVERY_HOLD_S,
    AppliedScheme,
    HealthReport,
    InjectedFault,
    fault_outcomes,
    fault_summary,
    recovered_after,
    recovery_threshold,
)
from nao_coop_dynamics.bags.reader import read_messages
from nao_coop_dynamics.bags.writer import BagWriter
from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, MotorHealth

DT = 0.01
T = np.round(np.arange(0, 301) * DT, 10)  # 3 s of cycles
A, B, C, D, E = "A", "B", "C", "D", "E"
START = AppliedScheme(0.0, "start", frozenset({A, B}))  # A and B actuated from the start
ADMISSIBLE = [frozenset({A, B}), frozenset({B, C}), frozenset({C, D}), frozenset({A, E})]


def error_with_bump(start: float = 1.0, stop: float = 1.3, high: float = 0.05, low: float = 1e-3) -> np.ndarray:
    """A tracking error of ``low``, at ``high`` over [start, stop)."""
    return np.where((start - 1e-9 <= T) & (stop - 1e-9 > T), high, low)


def detector(t: float, *lost: str) -> HealthReport:
    return HealthReport(t, DETECTOR, frozenset(lost))


SWITCH_BC = AppliedScheme(1.04, "BC", frozenset({B, C}))
# (case, faults, reports, applied, error) -> one outcome per fault:
# (detected_after_s, switched_to, switched_after_s, recovered_after_s, actuated, fatal)
TABLE = [
    (
        "detected, switched, recovered",
        [InjectedFault(A, 1.0)],
        [detector(1.03, A)],
        [START, SWITCH_BC],
        error_with_bump(),
        [(0.03, "BC", 0.04, 0.3, True, False)],
    ),
    (
        "the operator's reports, a false alarm before the fault and another joint's do not detect",
        [InjectedFault(A, 1.0)],
        [HealthReport(1.01, "operator", frozenset({A})), detector(0.5, A), detector(1.02, B), detector(1.05, A)],
        [START, SWITCH_BC],
        error_with_bump(),
        [(0.05, "BC", 0.04, 0.3, True, False)],
    ),
    (
        "never detected, a later scheme leaving the joint still counts as the switch",
        [InjectedFault(A, 1.0)],
        [],
        [START, AppliedScheme(2.0, "BC", frozenset({B, C}))],
        error_with_bump(stop=2.1),
        [(None, "BC", 1.0, 1.1, True, False)],
    ),
    (
        "a scheme that still actuates the joint is not the switch; one applied before the fault neither",
        [InjectedFault(A, 1.0)],
        [detector(1.02, A)],
        [AppliedScheme(-1.0, "CD", frozenset({C, D})), START, AppliedScheme(1.1, "AE", frozenset({A, E}))],
        error_with_bump(),
        [(0.02, None, None, 0.3, True, False)],
    ),
    (
        "a passive joint's motor: nothing to switch from, nothing lost",
        [InjectedFault(C, 1.0)],
        [],
        [START, AppliedScheme(2.0, "CD", frozenset({C, D}))],
        np.full(T.shape, 1e-3),
        [(None, None, None, 0.0, False, False)],
    ),
    (
        "never back under the threshold",
        [InjectedFault(A, 1.0)],
        [detector(1.03, A)],
        [START, SWITCH_BC],
        error_with_bump(stop=10.0),
        [(0.03, "BC", 0.04, None, True, False)],
    ),
    (
        "back under it too late to stay 0.2 s before the run ends",
        [InjectedFault(A, 1.0)],
        [detector(1.03, A)],
        [START, SWITCH_BC],
        error_with_bump(stop=2.85),
        [(0.03, "BC", 0.04, None, True, False)],
    ),
    (
        "a stale cycle (NaN) in the run under the threshold starts it again",
        [InjectedFault(A, 1.0)],
        [detector(1.03, A)],
        [START, SWITCH_BC],
        np.where(np.isclose(T, 1.4), np.nan, error_with_bump()),
        [(0.03, "BC", 0.04, 0.41, True, False)],
    ),
    (
        "two losses: the second leaves no admissible scheme (fatal), the first did",
        [InjectedFault(A, 1.0), InjectedFault(C, 2.0)],
        [detector(1.03, A), detector(2.02, C)],
        [START, SWITCH_BC],
        np.where(T >= 2.0 - 1e-9, 0.05, error_with_bump()),
        [(0.03, "BC", 0.04, 0.3, True, False), (0.02, None, None, None, True, True)],
    ),
    (
        "the threshold is the run's before any fault, not the first fault's aftermath",
        [InjectedFault(A, 1.0), InjectedFault(B, 2.0)],
        [detector(1.03, A), detector(2.01, B)],
        [START, SWITCH_BC, AppliedScheme(2.03, "CD", frozenset({C, D}))],
        np.where((T >= 2.0 - 1e-9) & (T < 2.1 - 1e-9), 0.03, error_with_bump()),
        [(0.03, "BC", 0.04, 0.3, True, False), (0.01, "CD", 0.03, 0.1, True, False)],
    ),
]


@pytest.mark.parametrize("case, faults, reports, applied, error, expected", TABLE, ids=[row[0] for row in TABLE])
def test_each_fault_s_outcome(case, faults, reports, applied, error, expected):
    outcomes = fault_outcomes(faults, reports, applied, T, error, ADMISSIBLE)
    got = [
        (o.detected_after_s, o.switched_to, o.switched_after_s, o.recovered_after_s, o.actuated, o.fatal)
        for o in outcomes
    ]
    assert [o.joint for o in outcomes] == [f.joint for f in faults]
    for row, want in zip(got, expected):
        assert row == pytest.approx(want, abs=1e-9), case


def test_the_threshold_is_twice_the_rms_before_the_fault_or_the_floor():
    quiet = np.full(T.shape, 1e-3)
    assert recovery_threshold(T, quiet, 1.0) == RECOVERY_FLOOR
    noisy = np.where(T < 1.0, 0.02, 0.5)  # MuJoCo-like tracking before the fault, anything after
    assert recovery_threshold(T, noisy, 1.0) == pytest.approx(RECOVERY_FACTOR * 0.02)
    with_stale = np.where(np.isclose(T, 0.5), np.nan, noisy)
    assert recovery_threshold(T, with_stale, 1.0) == pytest.approx(RECOVERY_FACTOR * 0.02)
    assert recovery_threshold(T, noisy, 0.0) == RECOVERY_FLOOR  # nothing before a fault at the start


def brute_force(t, error, t_fault, threshold, hold):
    """The rule read literally: the first sample from the fault on such that every sample from it
    to ``hold`` later is finite and under the threshold, and the run lasts that long."""
    for ti in t:
        if ti < t_fault - 1e-9:
            continue
        window = (t >= ti) & (t <= ti + hold + 1e-9)
        if t[-1] < ti + hold - 1e-9:
            return None
        if np.all(np.isfinite(error[window]) & (error[window] < threshold)):
            return float(ti - t_fault)
    return None


@given(
    levels=st.lists(st.sampled_from([1e-3, 4e-3, 6e-3, 0.05, math.nan]), min_size=1, max_size=60),
    fault_step=st.integers(0, 60),
    hold_steps=st.integers(1, 25),
    offset=st.sampled_from([0.0, 1234.5]),
)
def test_recovery_is_the_first_lasting_run_under_the_threshold(levels, fault_step, hold_steps, offset):
    t = offset + np.arange(len(levels)) * DT
    error = np.array(levels)
    t_fault, hold = offset + fault_step * DT, hold_steps * DT
    got = recovered_after(t, error, t_fault, RECOVERY_FLOOR, hold)
    want = brute_force(t, error, t_fault, RECOVERY_FLOOR, hold)
    assert (got is None) == (want is None)
    if got is not None:
        assert got == pytest.approx(want, abs=1e-9) and got >= 0.0


@given(
    fault_step=st.integers(0, 280),
    report_delay=st.integers(0, 30).map(lambda k: k * DT),
    shift=st.sampled_from([0.0, 50.0]),
)
def test_every_time_is_counted_from_the_fault(fault_step, report_delay, shift):
    """The outcome does not depend on when the run started: only the delays from the fault count."""
    error = np.full(T.shape, 1e-3)
    error[fault_step : fault_step + 10] = 0.05  # 0.1 s off track

    def outcome(base):
        fault_t = base + T[fault_step]
        applied = [
            AppliedScheme(base, "start", START.actuated),
            AppliedScheme(fault_t + 0.05, "BC", SWITCH_BC.actuated),
        ]
        reports = [detector(fault_t + report_delay, A)]
        return fault_outcomes([InjectedFault(A, fault_t)], reports, applied, base + T, error, ADMISSIBLE)[0]

    first, moved = outcome(0.0), outcome(shift)
    assert first.detected_after_s == pytest.approx(report_delay, abs=1e-6)
    assert moved.detected_after_s == pytest.approx(first.detected_after_s, abs=1e-6)
    assert moved.switched_after_s == pytest.approx(0.05, abs=1e-6) and first.switched_after_s == pytest.approx(0.05)
    # back under the threshold 0.1 s after the fault, if 0.2 s of the run are left to stay there
    if fault_step + 10 + round(RECOVERY_HOLD_S / DT) <= len(T) - 1:
        assert first.recovered_after_s == pytest.approx(0.1, abs=1e-6)
        assert moved.recovered_after_s == pytest.approx(0.1, abs=1e-6)
    else:
        assert first.recovered_after_s is None and moved.recovered_after_s is None


# ---------------------------------------------------------------- from a bag
NAMES = ["RShoulderPitch", "RShoulderRoll", "RElbowYaw", "LShoulderPitch"]
T0 = 1000.0  # the first joint_states' stamp: times in the summary are counted from it


def stamp_of(msg, t: float, header: bool = False):
    stamp = msg.header.stamp if header else msg.stamp
    stamp.sec, stamp.nanosec = int(t), int(round((t - int(t)) * 1e9))
    return msg


def scheme(t: float, mask: str, names: list[str], sequence: int) -> ActuationScheme:
    return stamp_of(ActuationScheme(mask=mask, actuated_joint_names=names, sequence=sequence), t)


def write_bag(directory, with_health: bool = True):
    bag = BagWriter(directory)
    messages = []
    for k in range(301):
        t = T0 + k * DT
        error = 0.05 if 1.0 <= k * DT < 1.2 else 1e-3
        messages.append(
            (
                "/joint_states",
                stamp_of(
                    JointState(name=NAMES, position=[0.0] * 4, velocity=[0.0] * 4, effort=[0.0] * 4), t, header=True
                ),
            )
        )
        messages.append(("/controller/status", stamp_of(ControllerStatus(tracking_error=error), t)))
    messages.append(("/sim_driver/applied_scheme", scheme(0.0, "1110", NAMES[:3], 0)))  # the driver's first: stamp 0
    messages.append(("/sim_driver/applied_scheme", scheme(0.0, "1110", NAMES[:3], 0)))  # latched: recorded twice
    messages.append(("/sim_driver/applied_scheme", scheme(T0 + 1.04, "0111", NAMES[1:], 1)))
    if with_health:
        health = MotorHealth(source="detector", name=["RShoulderPitch"], state=[MotorHealth.FAILED])
        messages.append(("/motor_health", stamp_of(health, T0 + 1.03)))
        weak = MotorHealth(source="detector", name=["RElbowYaw"], state=[MotorHealth.HOT], temperature=[80.0])
        messages.append(("/motor_health", stamp_of(weak, T0 + 1.5)))  # hot is not lost
    for k, (topic, msg) in enumerate(messages):
        if topic not in bag.channels:
            bag.add_topic(topic, f"{type(msg).__module__.split('.')[0]}/msg/{type(msg).__name__}", [], "")
        bag.write(topic, k, serialize_message(msg))
    bag.close()


def test_a_bag_s_faults_from_its_messages(tmp_path):
    write_bag(tmp_path / "bag")
    # (not bags.reader.verify: rclpy's serialize_message leaves a few stray bytes after the last
    # empty array, which rosbags refuses; a message taken from DDS has none, as the demo's bags show)
    messages = list(read_messages(tmp_path / "bag"))
    assert sum(topic == "/motor_health" for topic, _, _ in messages) == 2  # recorded and decoded
    admissible = [frozenset(NAMES[:3]), frozenset(NAMES[1:])]
    faults = [InjectedFault("RShoulderPitch", 1.0), InjectedFault("RElbowYaw", 1.5)]
    first, second = fault_summary(messages, faults, admissible)
    assert first == pytest.approx(
        {
            "joint": "RShoulderPitch",
            "t": 1.0,
            "actuated": True,
            "detected_after_s": 0.03,
            "switched_to": "0111",
            "switched_after_s": 0.04,
            "recovered_after_s": 0.2,
            "recovery_threshold": RECOVERY_FLOOR,
            "fatal": False,
        },
        abs=1e-6,
    )
    # RElbowYaw after RShoulderPitch: both lost, no admissible set avoids them; HOT is not lost
    assert second["fatal"] and second["detected_after_s"] is None and second["switched_to"] is None


def test_a_bag_without_health_reports_has_undetected_faults(tmp_path):
    write_bag(tmp_path / "bag", with_health=False)
    (record,) = fault_summary(list(read_messages(tmp_path / "bag")), [InjectedFault("RShoulderPitch", 1.0)], [])
    assert record["detected_after_s"] is None and record["switched_to"] == "0111" and record["fatal"]
