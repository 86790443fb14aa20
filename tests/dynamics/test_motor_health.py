"""The motors' health (runtime/motor_health.py): reports checked whole, held, and what the
controller reads from them; a report -> outcome table, bad reports refused with their reason."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.runtime.motor_health import MotorHealthRecord, MotorState

OK, FAILED, WEAK, HOT = (int(s) for s in MotorState)
NAN = float("nan")


@pytest.fixture
def record(config) -> MotorHealthRecord:
    return MotorHealthRecord.nominal(config.joint_names, config.peak_torque)


def test_the_states_are_the_message_constants():
    import pathlib

    msg = pathlib.Path(__file__).resolve().parents[2] / "ros2_ws/src/nao_coop_msgs/msg/MotorHealth.msg"
    constants = dict(
        line.split()[1:4:2] for line in msg.read_text().splitlines() if line.startswith("uint8 ") and "=" in line
    )
    assert {name: int(value) for name, value in constants.items()} == {s.name: int(s) for s in MotorState}


def test_at_start_every_motor_is_ok_at_its_own_peak(config, record):
    assert record.failed == frozenset() and record.hot == {} and record.last_stamp is None
    np.testing.assert_array_equal(record.peak_torque, config.peak_torque)


def test_failed_weak_and_hot_joints_and_what_the_controller_reads(config, record):
    update = record.report(
        1.0,
        "operator",
        ["RElbowYaw", "LShoulderPitch", "LWristYaw"],
        [FAILED, WEAK, HOT],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 71.5],
    )
    assert update.error is None and update.changed == (2, 5, 9)
    health = update.health
    assert health.failed == frozenset({2}) and health.hot == {9: 71.5}
    peak = np.array(config.peak_torque, float)
    peak[2], peak[5] = 0.0, 1.0
    np.testing.assert_array_equal(health.peak_torque, peak)
    assert health.joints[5].source == "operator" and health.joints[5].stamp == 1.0
    assert math.isnan(health.joints[5].temperature)


def test_a_joint_not_named_keeps_its_state_and_a_later_report_clears_it(record):
    first = record.report(1.0, "detector", ["RShoulderPitch"], [FAILED]).health
    second = first.report(2.0, "operator", ["LElbowYaw"], [FAILED]).health
    assert second.failed == frozenset({0, 7})
    cleared = second.report(2.0, "operator", ["RShoulderPitch"], [OK])  # the same stamp is not older
    assert cleared.error is None and cleared.health.failed == frozenset({7}) and cleared.changed == (0,)
    assert cleared.health.joints[0].peak == record.joints[0].peak


# (stamp, source, names, states, peaks, temperatures) -> the refusal's words
BAD = [
    ((1.0, "op", ["RShoulderPitch", "Nose"], [OK, OK], (), ()), "unknown joint names ['Nose']"),
    ((1.0, "op", ["RShoulderPitch"], [OK, OK], (), ()), "2 state values for 1 names"),
    ((1.0, "op", ["RShoulderPitch", "RElbowYaw"], [WEAK, OK], [1.0], ()), "1 peak_torque values for 2 names"),
    ((1.0, "op", ["RShoulderPitch"], [HOT], (), [50.0, 60.0]), "2 temperature values for 1 names"),
    ((1.0, "op", ["RShoulderPitch"], [WEAK], [NAN], ()), "peak_torque NaN for ['RShoulderPitch']"),
    ((1.0, "op", ["RShoulderPitch"], [OK], [NAN], ()), "peak_torque NaN"),
    ((1.0, "op", ["RShoulderPitch"], [HOT], (), [NAN]), "temperature NaN"),
    ((1.0, "op", ["RShoulderPitch"], [WEAK], [-0.5], ()), "negative peak_torque for ['RShoulderPitch']"),
    ((1.0, "op", ["RShoulderPitch"], [WEAK], [9.0], ()), "at most its own, 2.26908 N m, got 9.0"),
    ((1.0, "op", ["RShoulderPitch"], [WEAK], (), ()), "WEAK without a peak_torque"),
    ((1.0, "op", ["RShoulderPitch"], [HOT], (), ()), "HOT without a temperature"),
    ((1.0, "op", ["RShoulderPitch"], [HOT], (), [-300.0]), "is not a temperature"),
    ((1.0, "op", ["RShoulderPitch"], [7], (), ()), "unknown states [('RShoulderPitch', 7)]"),
    (
        (1.0, "op", ["RShoulderPitch", "RShoulderPitch"], [FAILED, OK], (), ()),
        "contradictory states for RShoulderPitch",
    ),
    ((1.0, "op", ["RElbowYaw", "RElbowYaw"], [WEAK, WEAK], [1.0, 0.5], ()), "contradictory states for RElbowYaw"),
    ((1.0, "op", ["RElbowYaw", "RElbowYaw"], [FAILED, FAILED], (), ()), "RElbowYaw named 2 times"),
    ((1.0, "", ["RElbowYaw"], [FAILED], (), ()), "no source"),
    ((1.0, "op", [], [], (), ()), "no joint named"),
    ((NAN, "op", ["RElbowYaw"], [FAILED], (), ()), "stamp nan is not finite"),
    ((0.5, "op", ["RElbowYaw"], [FAILED], (), ()), "stamp 0.500 s is older than the last report's, 1.000 s"),
]


@pytest.mark.parametrize("report, words", BAD, ids=[w for _, w in BAD])
def test_a_bad_report_is_refused_whole_with_one_line_naming_what(record, report, words):
    base = record.report(1.0, "operator", ["LWristYaw"], [FAILED]).health
    update = base.report(*report)
    assert update.error is not None and words in update.error and "\n" not in update.error
    assert update.error.startswith(f"motor_health from {report[1] or '?'} refused: ")
    assert update.health is base and update.changed == ()


@given(
    picks=st.lists(st.tuples(st.integers(0, 9), st.sampled_from([OK, FAILED, WEAK, HOT])), min_size=1, max_size=10),
    fraction=st.floats(0.0, 1.0),
)
def test_an_accepted_report_sets_exactly_the_named_joints(config, picks, fraction):
    record = MotorHealthRecord.nominal(config.joint_names, config.peak_torque)
    chosen = dict(picks)  # one state per joint
    names = [config.joint_names[j] for j in chosen]
    peaks = [fraction * config.peak_torque[j] for j in chosen]
    update = record.report(3.0, "detector", names, list(chosen.values()), peaks, [40.0] * len(names))
    assert update.error is None
    health = update.health
    assert health.failed == {j for j, s in chosen.items() if s == FAILED}
    for j in range(10):
        expected = {FAILED: 0.0, WEAK: fraction * config.peak_torque[j]}.get(chosen.get(j), config.peak_torque[j])
        assert health.peak_torque[j] == pytest.approx(expected)
        assert health.joints[j].state == chosen.get(j, OK)
    assert set(update.changed) == {j for j, s in chosen.items() if s != OK}


def test_a_message_s_arrays_are_taken_as_lists_are(record):
    import array

    update = record.report(
        1.0, "operator", ["RElbowYaw"], array.array("B", [WEAK]), array.array("d", [0.5]), array.array("d")
    )
    assert update.error is None and update.health.peak_torque[2] == 0.5
    update = record.report(1.0, "operator", np.array(["RElbowYaw"]), np.array([FAILED], np.uint8))
    assert update.error is None and update.health.failed == {2}
