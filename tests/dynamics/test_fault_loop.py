"""The controller's fault loop (runtime/fault_loop.py): the first table at start, the table request
(the reference ahead, or a hold at the last pose), a new table taken after a cycle, a lost motor
answered from it, the detector's silence on a healthy cycle."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from nao_coop_dynamics.model.suite import load_suite, suite_dynamics, suite_redundant_dynamics
from nao_coop_dynamics.runtime.fault_loop import suite_fault_loop
from nao_coop_dynamics.runtime.fault_response import Action
from nao_coop_dynamics.runtime.reference_buffer import ReferenceBuffer

CONFIG, TABLE = load_suite()
GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
DYNAMICS = suite_dynamics(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05], True)
REDUNDANT = suite_redundant_dynamics(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05], DYNAMICS)
VALUES = SimpleNamespace(fault_detection=True, fault_threshold=0.15, fallback_period=1.0, grasp_nao=GRASP, rate=100.0)
FOUR = TABLE.parse("4")
Q = CONFIG.from_nao(np.array(GRASP))


def loop(**values):
    return suite_fault_loop(
        CONFIG, DYNAMICS, REDUNDANT, SimpleNamespace(**{**vars(VALUES), **values}), lambda: 0.01, False
    )


def test_without_two_samples_the_request_is_a_hold_at_the_last_pose():
    f = loop()
    request = f.table_request(FOUR, ReferenceBuffer())
    assert request.current == FOUR and request.lost == frozenset()
    assert len(request.reference) == 2 and all(np.array_equal(s[0], Q) for _, s in request.reference)
    buffer = ReferenceBuffer()
    for t in (0.0, 0.01, 0.02):
        buffer.add(t, np.stack([Q, np.zeros(10), np.zeros(10)]))
    assert [t for t, _ in f.table_request(FOUR, buffer).reference] == [0.0, 0.01, 0.02]


def test_the_first_table_is_taken_after_a_cycle_and_a_lost_motor_is_answered_from_it():
    f = loop(fault_detection=False)
    f.start(FOUR, ReferenceBuffer(), 0.0)
    assert f.new_table is not None and f.response.table is None
    assert f.after_cycle(0.0, Q, np.zeros(10), np.zeros(10), FOUR, 0, 0.0) == []  # taken; nothing to answer
    assert f.new_table is None and f.response.table.current == FOUR
    outcome = f.response.report(0.0, "operator", ["RElbowYaw"], [1], [], [], FOUR, 0)
    assert outcome.actions == ((2, Action.SWITCH),) and 2 not in outcome.announce[0].joints


def test_a_lost_motor_before_its_table_is_answered_when_the_table_comes():
    f = loop(fault_detection=False)
    assert f.response.report(0.0, "operator", ["RElbowYaw"], [1], [], [], FOUR, 0).actions == ((2, Action.PENDING),)
    f.renew(FOUR, ReferenceBuffer(), 0.0)  # unthreaded: computed at once
    (outcome,) = f.after_cycle(0.01, Q, np.zeros(10), np.zeros(10), FOUR, 0, 0.01)
    assert outcome.actions == ((2, Action.SWITCH),)


def test_a_lost_motor_without_a_table_for_the_scheme_in_force_gets_one_computed_at_once():
    # the worker's table is for no. 4; the loop is under no. 41 (a switch the worker has not caught up with)
    f, reference = loop(fault_detection=False), ReferenceBuffer()
    f.start(FOUR, reference, 0.0)
    f.after_cycle(0.0, Q, np.zeros(10), np.zeros(10), FOUR, 0, 0.0)
    fortyone = TABLE.parse("41")
    pending, answered = f.report((0.1, "operator", ["LWristYaw"], [1], [], []), fortyone, 5, 0.1)
    assert pending.actions == ((9, Action.PENDING),)
    assert [line.kind for line in pending.lines] == ["fault/table_at_once"]  # not "its torque is zero until"
    assert answered.actions == ((9, Action.SWITCH),) and 9 not in answered.announce[0].joints
    assert f.response.table.current == fortyone and f.tables.last_key[0] == fortyone


def test_a_table_computed_at_once_is_tried_once_per_request():
    f, calls = loop(fault_detection=False), []

    def compute(request):
        calls.append(request.current)
        raise ValueError("no reference")

    f.tables.compute = compute
    fortyone = TABLE.parse("41")
    (pending,) = f.report((0.1, "operator", ["LWristYaw"], [1], [], []), fortyone, 5, 0.1)
    assert pending.actions == ((9, Action.PENDING),) and pending.lines[0].kind == "fault/pending"
    assert f.unblocked(pending, fortyone, 5, 0.11) == [pending]  # the same request: not computed again
    assert calls == [fortyone] and "no reference" in f.tables.error


def test_a_table_for_another_scheme_does_not_replace_the_one_in_force():
    f = loop(fault_detection=False)
    f.start(FOUR, ReferenceBuffer(), 0.0)
    f.after_cycle(0.0, Q, np.zeros(10), np.zeros(10), FOUR, 0, 0.0)
    four = f.response.table
    f.renew(TABLE.parse("41"), ReferenceBuffer(), 0.05)  # asked for before a switch that did not come
    assert f.after_cycle(0.01, Q, np.zeros(10), np.zeros(10), FOUR, 0, 0.06) == []
    assert f.response.table is four
