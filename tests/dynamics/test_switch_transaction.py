"""The scheme manager's switch transaction (control/switch_transaction.py).

:data:`CASES` is the protocol as data, event -> outcome: any implementation (the compiled one
planned next) is run against it through :func:`run_case`.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.control.switch_transaction import (
    Phase,
    Step,
    SwitchTransaction,
    screened_answer,
    switch_answer,
)
from nao_coop_dynamics.control.switching import SwitchPlan
from nao_coop_kinematics.schemes import parse_mask

# Events: ("begin", now, timeout, wait_for_rest, at_rest), ("tick", now, at_rest),
# ("applied", sequence, now), ("close", now). Expected: what was announced, in order
# (("publish", sequence) / ("revert", sequence)), the outcome of the last event that had one,
# its waited time, and the active sequence at the end.
CASES = [
    {
        "name": "asap: the driver applies it, switched",
        "events": [("begin", 10.0, 2.0, False, False), ("applied", 1, 10.1)],
        "announced": [("publish", 1)],
        "outcome": "switched",
        "waited": 0.1,
        "active": 1,
    },
    {
        "name": "asap: the driver is silent, reverted under a new sequence at the deadline",
        "events": [("begin", 0.0, 2.0, False, False), ("tick", 1.0, True), ("tick", 2.0, True)],
        "announced": [("publish", 1), ("revert", 2)],
        "outcome": "reverted",
        "waited": 2.0,
        "active": 2,
    },
    {
        "name": "waits for rest, then publishes and switches",
        "events": [
            ("begin", 0.0, 2.0, True, False),
            ("tick", 0.5, False),
            ("tick", 0.6, True),
            ("applied", 1, 0.7),
        ],
        "announced": [("publish", 1)],
        "outcome": "switched",
        "waited": 0.7,
        "active": 1,
    },
    {
        "name": "at rest already: published at once",
        "events": [("begin", 0.0, 2.0, True, True), ("applied", 1, 0.01)],
        "announced": [("publish", 1)],
        "outcome": "switched",
        "waited": 0.01,
        "active": 1,
    },
    {
        "name": "never at rest: refused past the timeout, nothing published",
        "events": [("begin", 0.0, 2.0, True, False), ("tick", 2.0, False), ("tick", 2.001, False)],
        "announced": [],
        "outcome": "not_at_rest",
        "waited": 2.001,
        "active": 0,
    },
    {
        "name": "at rest only after the timeout: published, then reverted at once",
        "events": [("begin", 0.0, 2.0, True, False), ("tick", 2.5, True)],
        "announced": [("publish", 1), ("revert", 2)],
        "outcome": "reverted",
        "waited": 2.5,
        "active": 2,
    },
    {
        "name": "another sequence applied: ignored",
        "events": [("begin", 0.0, 1.0, False, False), ("applied", 7, 0.2), ("tick", 1.0, True)],
        "announced": [("publish", 1), ("revert", 2)],
        "outcome": "reverted",
        "waited": 1.0,
        "active": 2,
    },
    {
        "name": "the driver is ahead (restarted): the next sequence comes after its report",
        "events": [("applied", 3, 0.0), ("begin", 0.0, 1.0, False, False), ("applied", 4, 0.1)],
        "announced": [("publish", 4)],
        "outcome": "switched",
        "waited": 0.1,
        "active": 4,
    },
    {
        "name": "applied at the deadline, before any tick: too late, reverted",
        "events": [("begin", 0.0, 1.0, False, False), ("applied", 1, 1.0)],
        "announced": [("publish", 1), ("revert", 2)],
        "outcome": "reverted",
        "waited": 1.0,
        "active": 2,
    },
    {
        "name": "shutdown while waiting for the driver: reverted",
        "events": [("begin", 0.0, 2.0, False, False), ("close", 0.3)],
        "announced": [("publish", 1), ("revert", 2)],
        "outcome": "reverted",
        "waited": 0.3,
        "active": 2,
    },
    {
        "name": "shutdown while waiting for rest: refused, nothing published",
        "events": [("begin", 0.0, 2.0, True, False), ("close", 0.3)],
        "announced": [],
        "outcome": "not_at_rest",
        "waited": 0.3,
        "active": 0,
    },
    {
        "name": "after the end, events change nothing",
        "events": [
            ("begin", 0.0, 1.0, False, False),
            ("applied", 1, 0.1),
            ("applied", 1, 0.2),
            ("tick", 5.0, True),
            ("close", 6.0),
        ],
        "announced": [("publish", 1)],
        "outcome": "switched",
        "waited": 0.1,
        "active": 1,
    },
    {
        "name": "a second switch after a revert: the sequence goes on",
        "events": [
            ("begin", 0.0, 1.0, False, False),
            ("tick", 1.0, True),
            ("begin", 2.0, 1.0, False, False),
            ("applied", 3, 2.5),
        ],
        "announced": [("publish", 1), ("revert", 2), ("publish", 3)],
        "outcome": "switched",
        "waited": 0.5,
        "active": 3,
    },
]


def run_case(transaction, events) -> tuple[list[tuple[str, int]], Step | None]:
    """Feed ``events`` to ``transaction``; (what was announced, the last step with an outcome)."""
    announced, last = [], None
    for kind, *args in events:
        step = getattr(transaction, kind)(*args)
        if step.publish is not None:
            announced.append(("publish", step.publish))
        if step.revert is not None:
            announced.append(("revert", step.revert))
        if step.outcome is not None:
            last = step
    return announced, last


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_each_event_leads_to_its_outcome(case):
    transaction = SwitchTransaction()
    announced, last = run_case(transaction, case["events"])
    assert announced == case["announced"]
    assert last is not None and last.outcome == case["outcome"]
    assert last.waited == pytest.approx(case["waited"])
    assert transaction.active_sequence == case["active"] and not transaction.busy


def test_one_switch_at_a_time():
    transaction = SwitchTransaction()
    transaction.begin(0.0, 1.0, True, False)
    assert transaction.busy and transaction.phase == Phase.AWAITING_REST
    with pytest.raises(RuntimeError):
        transaction.begin(0.1, 1.0, False, False)


# after a begin at 0 with a timeout of 1 s: ticks, the driver's reports (of the candidate or
# others, before or after it is published) and a shutdown, at random times in any order
EVENT = st.one_of(
    st.tuples(st.just("tick"), st.floats(0.0, 3.0), st.booleans()),
    st.tuples(st.just("applied"), st.integers(0, 3), st.floats(0.0, 3.0)),
    st.tuples(st.just("close"), st.floats(0.0, 3.0)),
)


def event_time(event) -> float:
    return event[2] if event[0] == "applied" else event[1]


@given(st.booleans(), st.booleans(), st.lists(EVENT, max_size=12))
def test_any_order_of_events_ends_in_exactly_one_outcome(wait_for_rest, at_rest, events):
    events = sorted(events, key=event_time)  # time only goes on
    transaction = SwitchTransaction()
    steps = [transaction.begin(0.0, 1.0, wait_for_rest, at_rest)]
    steps += [getattr(transaction, kind)(*args) for kind, *args in events]
    steps.append(transaction.tick(3.5, at_rest=False))  # past the deadline: it must have ended
    outcomes = [s.outcome for s in steps if s.outcome is not None]
    assert len(outcomes) == 1 and not transaction.busy
    ended = next(i for i, s in enumerate(steps) if s.outcome is not None)
    assert all(s == Step() for s in steps[ended + 1 :])  # nothing after the end
    published = [s.publish for s in steps if s.publish is not None]
    reverts = [s.revert for s in steps if s.revert is not None]
    assert len(published) <= 1 and len(reverts) <= 1
    if outcomes[0] == Phase.SWITCHED:  # only by the candidate's report, in time
        assert len(published) == 1 and not reverts and transaction.active_sequence == published[0]
        assert steps[ended].waited < 1.0
    elif outcomes[0] == Phase.REVERTED:  # a timeout always reverts, under a new sequence
        assert len(published) == 1 and reverts == [published[0] + 1] == [transaction.active_sequence]
    else:
        assert outcomes[0] == Phase.NOT_AT_REST and not published and transaction.active_sequence == 0


@given(st.integers(0, 50), st.integers(0, 50))
def test_the_new_sequence_comes_after_every_one_announced_or_applied(active, applied):
    transaction = SwitchTransaction(active)
    transaction.applied(applied, 0.0)
    step = transaction.begin(0.0, 1.0, False, False)
    assert step.publish == max(active, applied) + 1


# The answers: (outcome, waited, revert sequence) -> (ok, message, the log line's kind and severity)

PLAN = SwitchPlan(None, parse_mask("11100-00100"), timeout=2.0)
ANSWERS = [
    {
        "name": "switched: the success message, a plain line from the previous scheme",
        "step": Step(publish=1, outcome=Phase.SWITCHED, waited=0.0123),
        "answer": (True, "switched to 11100-00100 (no. 7) in 12.3 ms", None, "info"),
        "line": "10110-00100 -> switched to 11100-00100 (no. 7) in 12.3 ms",
    },
    {
        "name": "not at rest: refused, counted as switch/refused",
        "step": Step(outcome=Phase.NOT_AT_REST, waited=2.0),
        "answer": (False, "refused: the reference did not come to rest within 2 s", "switch/refused", "info"),
        "line": "set_scheme '7': refused: the reference did not come to rest within 2 s",
    },
    {
        "name": "reverted: refused, the previous scheme stays under the revert's sequence, a warning",
        "step": Step(revert=4, outcome=Phase.REVERTED, waited=2.0),
        "answer": (
            False,
            "refused: the driver did not apply 11100-00100 within 2 s; 10110-00100 stays (sequence 4)",
            "switch/timeout",
            "warn",
        ),
        "line": "refused: the driver did not apply 11100-00100 within 2 s; 10110-00100 stays (sequence 4)",
    },
]


@pytest.mark.parametrize("case", ANSWERS, ids=[c["name"] for c in ANSWERS])
def test_each_outcome_is_answered_and_logged(case):
    answer = switch_answer(case["step"], PLAN, "7", "10110-00100", 7)
    assert (answer.ok, answer.message, answer.line.kind, answer.line.severity) == case["answer"]
    assert answer.line.text == case["line"]


@pytest.mark.parametrize(
    "plan, kind",
    [
        (SwitchPlan((False, "refused: no joint_states received yet")), "switch/refused"),
        (SwitchPlan((True, "x")), "switch/noop"),
    ],
)
def test_a_screened_request_is_answered_at_once(plan, kind):
    answer = screened_answer(plan, "7")
    assert (answer.ok, answer.message) == plan.answer
    assert answer.line == (f"set_scheme '7': {plan.answer[1]}", kind, "info")
