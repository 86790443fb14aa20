"""The controller's answer to a lost motor (runtime/fault_response.py): event -> outcome tables
(reports, detections, tables late or for another scheme, fatal losses), and the fault switch's
sequences, which never collide with the manager's (switch_transaction, driver_protocol)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.control.fallbacks import Fallback, FallbackKind, FallbackTable, Prediction, remainder
from nao_coop_dynamics.control.switch_transaction import (
    FAULT_SEQUENCE_STRIDE,
    Phase,
    SwitchTransaction,
    fault_sequence,
    is_fault_sequence,
    next_sequence,
)
from nao_coop_dynamics.runtime.driver_protocol import Announcement, CommandVerdict, DriverProtocol, SchemeVerdict
from nao_coop_dynamics.runtime.fault_detector import Detection, Verdict
from nao_coop_dynamics.runtime.fault_response import FAILED_FRACTION, Action, FaultResponse, refusal_kind
from nao_coop_dynamics.runtime.motor_health import MotorHealthRecord, MotorState
from nao_coop_kinematics.actuation import parse_actuated
from nao_coop_kinematics.runtime.log_line import Severity
from nao_coop_kinematics.schemes import parse_mask

CURRENT = parse_mask("11100-00100")  # joints 0, 1, 2, 7
FALLBACK = parse_mask("10010-10010")
BEST_EFFORT = parse_mask("10010-10001")
FIVE = parse_actuated("11100-10100")
GOOD = Prediction(0.05, 0.1, 0.5)


def table(current, kind, lost=2, best_effort=None):
    """A fallback table of ``current`` whose every entry is ``kind`` (``lost``'s is the one read)."""
    entries = []
    for j in current.joints:
        if kind == FallbackKind.SWITCH:
            entries.append(Fallback(j, kind, FALLBACK, GOOD, None, f"joint {j} lost: switch to {FALLBACK}"))
        elif kind == FallbackKind.REDISTRIBUTE:
            rest = remainder(current, j)
            entries.append(Fallback(j, kind, rest, GOOD, None, f"joint {j} lost: redistributes"))
        else:
            entries.append(Fallback(j, kind, None, None, best_effort, f"fatal: joint {j} lost, none: hold what it can"))
    return FallbackTable(current, tuple(entries))


@pytest.fixture
def response(config):
    return FaultResponse(MotorHealthRecord.nominal(config.joint_names, config.peak_torque))


def failed(config, joint):
    return dict(names=[config.joint_names[joint]], states=[int(MotorState.FAILED)], peak_torque=[], temperature=[])


# (table kind, best effort, after) -> (action, announced scheme and sequence, error said)
REPORT_CASES = [
    ("switch", FallbackKind.SWITCH, None, 0, Action.SWITCH, (FALLBACK, 1000), False),
    ("switch after a fault", FallbackKind.SWITCH, None, 1003, Action.SWITCH, (FALLBACK, 2000), False),
    ("more than half a stride on", FallbackKind.SWITCH, None, 1500, Action.SWITCH, (FALLBACK, 3000), False),
    ("fatal, best effort", FallbackKind.FATAL, BEST_EFFORT, 4, Action.BEST_EFFORT, (BEST_EFFORT, 1000), True),
    ("fatal, nothing regular", FallbackKind.FATAL, None, 4, Action.HOLD, None, True),
]


@pytest.mark.parametrize(
    "name, kind, best, after, action, announce, error", REPORT_CASES, ids=[c[0] for c in REPORT_CASES]
)
def test_a_reported_failure_is_answered_from_the_table(
    config, response, name, kind, best, after, action, announce, error
):
    response.table = table(CURRENT, kind, best_effort=best)
    out = response.report(1.0, "operator", **failed(config, 2), current=CURRENT, after=after)
    assert out.actions == ((2, action),) and out.announce == announce
    assert response.peak[2] == 0.0 and response.failed == {2}  # the law clamps the lost motor at 0
    assert (out.error is not None) == error and (response.error is not None) == error
    if error:
        (line,) = out.lines
        assert line.severity == Severity.ERROR and line.kind is None and line.text.startswith("fatal: joint 2 lost")
    else:
        assert all(line.severity == Severity.WARN for line in out.lines)


def test_a_redundant_set_redistributes_without_a_switch(config, response):
    response.table = table(FIVE, FallbackKind.REDISTRIBUTE)
    out = response.report(1.0, "operator", **failed(config, 7), current=FIVE, after=0)
    assert out.actions == ((7, Action.REDISTRIBUTE),) and out.announce is None and out.error is None
    assert response.peak[7] == 0.0


def test_a_joint_the_scheme_does_not_actuate_changes_only_the_health(config, response):
    response.table = table(CURRENT, FallbackKind.SWITCH)
    out = response.report(1.0, "operator", **failed(config, 4), current=CURRENT, after=0)
    assert out.actions == () and out.announce is None and response.failed == {4}


@pytest.mark.parametrize("late", ["no table", "another scheme's"])
def test_without_the_current_table_the_joint_waits_at_zero_torque_then_switches(config, response, late):
    response.table = None if late == "no table" else table(parse_mask("10100-10001"), FallbackKind.SWITCH)
    out = response.report(1.0, "operator", **failed(config, 2), current=CURRENT, after=0)
    assert out.actions == ((2, Action.PENDING),) and out.announce is None and response.peak[2] == 0.0
    ready = response.table_ready(table(CURRENT, FallbackKind.SWITCH), CURRENT, 0)
    assert ready.actions == ((2, Action.SWITCH),) and ready.announce == (FALLBACK, 1000)
    assert response.table_ready(table(CURRENT, FallbackKind.SWITCH), CURRENT, 0).actions == ()  # answered once


def test_a_held_fatal_loss_is_said_once_and_switched_when_a_table_allows(config, response):
    response.table = table(CURRENT, FallbackKind.FATAL)
    assert response.report(1.0, "operator", **failed(config, 2), current=CURRENT, after=0).actions == (
        (2, Action.HOLD),
    )
    assert response.table_ready(table(CURRENT, FallbackKind.FATAL), CURRENT, 0).lines == ()  # not said again
    assert response.table_ready(table(CURRENT, FallbackKind.SWITCH), CURRENT, 0).announce == (FALLBACK, 1000)


@pytest.mark.parametrize(
    "entries, reason",
    [
        ((["RKnee"], [1]), "unknown joint names"),
        ((["RElbowYaw"], [2], [math.nan]), "peak_torque NaN"),
        ((["RElbowYaw", "RElbowYaw"], [1, 0]), "contradictory states for RElbowYaw"),
    ],
)
def test_a_bad_report_is_refused_with_its_reason_and_changes_nothing(response, entries, reason):
    names, states, *peaks = entries
    out = response.report(1.0, "operator", names, states, peaks[0] if peaks else [], [], CURRENT, 0)
    (line,) = out.lines
    assert reason in line.text and line.severity == Severity.WARN and line.kind.startswith("motor_health/")
    assert out.actions == () and response.failed == frozenset()
    assert refusal_kind(line.text) == line.kind


def detection(verdict, joint=None, missing=1.0):
    return Detection(verdict, joint, (joint,) if joint is not None else (0, 1), (0.99,), missing, 1.0, 3, "motor fault")


# 1.0: a cut on the exact engine; 0.75: a cut on MuJoCo, its friction standing in for part of the motor
@pytest.mark.parametrize("missing", [1.0, 0.75, FAILED_FRACTION])
def test_a_cut_found_by_the_detector_is_reported_failed_and_answered(config, response, missing):
    response.table = table(CURRENT, FallbackKind.SWITCH)
    out = response.detected(detection(Verdict.ISOLATED, 2, missing), 1.04, CURRENT, 0)
    assert out.report.source == "detector" and out.report.name == (config.joint_names[2],)
    assert out.report.state == (int(MotorState.FAILED),) and out.report.stamp == 1.04
    assert out.actions == ((2, Action.SWITCH),) and out.announce == (FALLBACK, 1000)
    assert response.detected(detection(Verdict.ISOLATED, 2), 1.05, CURRENT, 0).actions == ()  # known already


def test_a_weak_motor_found_is_reported_weak_and_only_its_peak_lowered(config, response):
    response.table = table(CURRENT, FallbackKind.SWITCH)
    out = response.detected(detection(Verdict.ISOLATED, 2, missing=0.3), 1.04, CURRENT, 0)
    assert out.report.state == (int(MotorState.WEAK),) and 0.0 <= out.report.peak_torque[0] <= config.peak_torque[2]
    assert out.actions == () and out.announce is None and response.failed == frozenset()


@pytest.mark.parametrize("verdict", [Verdict.AMBIGUOUS, Verdict.UNEXPLAINED])
def test_an_alarm_no_single_motor_explains_is_a_warning_only(response, verdict):
    out = response.detected(detection(verdict), 1.0, CURRENT, 0)
    assert out.actions == () and out.report is None and out.lines[0].kind == f"fault/{verdict}"


# ---------------------------------------------------------------- sequences
@given(st.integers(0, 10**7), st.integers(1, FAULT_SEQUENCE_STRIDE // 2))
def test_the_manager_and_a_fault_switch_never_take_the_same_sequence(after, announced):
    """From a base both know, ``announced`` sequences of the manager's (each waits for the driver:
    far fewer than half a stride before it hears of the fault switch) all stay below the fault's."""
    fault, manager = fault_sequence(after), [next_sequence(after)]
    for _ in range(announced - 1):
        manager.append(next_sequence(manager[-1]))
    assert is_fault_sequence(fault) and not any(is_fault_sequence(m) for m in manager)
    assert after < manager[0] and max(manager) < fault <= after + 2 * FAULT_SEQUENCE_STRIDE


@given(st.integers(0, 5000), st.booleans())
def test_a_fault_switch_supersedes_the_managers_switch_whatever_the_order(base, manager_first):
    """Both announce from the same base; the driver applies the fault switch, never the other."""
    transaction = SwitchTransaction(base)
    step = transaction.begin(0.0, 2.0, False, True)
    manager, fault = step.publish, fault_sequence(base)
    assert manager != fault
    protocol = DriverProtocol(Announcement(base, CURRENT, None), parse_mask, True, 0.01)
    order = [(manager, "manager"), (fault, "fault")]
    for sequence, who in order if manager_first else order[::-1]:
        verdict = protocol.announce(sequence, (CURRENT if who == "manager" else FALLBACK).mask, who, lambda *a: None)
        assert verdict.verdict == (
            SchemeVerdict.SUPERSEDED if who == "manager" and not manager_first else SchemeVerdict.PENDING
        )
    assert protocol.pending.sequence == fault
    assert protocol.command(manager, 0.0, 0.0, 0.05, "c", lambda *a: None) == CommandVerdict.WRONG_SEQUENCE
    assert protocol.command(fault, 0.0, 0.0, 0.05, "c", lambda *a: None) == CommandVerdict.SWITCH
    # the manager ratifies: the switch under way ends superseded, its next sequence after the fault's
    assert transaction.ratify(fault, 0.1).outcome == Phase.SUPERSEDED and not transaction.busy
    assert transaction.begin(0.2, 2.0, False, True).publish == fault + 1
    # the revert of the superseded switch, had it come, is below the fault switch: ignored
    revert = next_sequence(manager)
    assert protocol.announce(revert, CURRENT.mask, "revert", lambda *a: None).verdict == SchemeVerdict.SUPERSEDED


def test_a_command_for_a_fault_switch_before_its_announcement_is_held_then_applied():
    protocol = DriverProtocol(Announcement(3, CURRENT, None), parse_mask, True, 0.01)
    assert protocol.command(1000, 0.0, 0.0, 0.05, "first", lambda *a: None) == CommandVerdict.EARLY
    assert protocol.announce(1000, FALLBACK.mask, "fault", lambda *a: None).released == "first"
    assert protocol.command(1000, 0.0, 0.0, 0.05, "first", lambda *a: None) == CommandVerdict.SWITCH
    assert protocol.applied.scheme == FALLBACK and np.isfinite(protocol.fault_floor)
