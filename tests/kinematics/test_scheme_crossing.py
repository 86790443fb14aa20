"""The search for a scheme that can cross a goal (scheme_crossing.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.planning.reference import PlanningError
from nao_coop_kinematics.planning.scheme_crossing import CrossingSearch, crossing_candidates
from nao_coop_kinematics.schemes import SchemeTable, all_schemes

TABLE = SchemeTable(load_table2())


def test_candidates_share_most_joints_first_and_use_only_given_joints():
    active = TABLE.parse("4")
    cooperative = [s for s in all_schemes() if s.cooperative]
    given = {0, 1, 2, 5, 7}
    candidates = crossing_candidates(cooperative, active, given)
    assert active not in candidates and all(set(s.actuated) <= given for s in candidates)
    shared = [len(set(s.actuated) & set(active.actuated)) for s in candidates]
    assert shared == sorted(shared, reverse=True) and shared[0] == 3


def test_the_search_skips_what_does_not_plan_and_stops_at_the_deadline():
    candidates = [TABLE.parse(n) for n in ("41", "40", "12")]
    search = CrossingSearch(candidates, np.zeros(10), 1.0, "singular", np.zeros(10), 0, deadline=10.0)

    def plan(scheme):
        if scheme == candidates[0]:
            raise PlanningError("no")
        return f"path of {scheme}"

    assert search.next_plan(plan, lambda: 0.0) == (candidates[1], f"path of {candidates[1]}")
    search.refuse(candidates[1], "torques")
    assert search.next_plan(plan, lambda: 10.4) == (candidates[2], f"path of {candidates[2]}")  # +0.5 s a refusal
    assert search.next_plan(plan, lambda: 0.0) is None
    assert "switches refused" in search.failure() and "torques" in search.failure()
    late = CrossingSearch(candidates, np.zeros(10), 1.0, "x", np.zeros(10), 0, deadline=0.0)
    assert late.next_plan(plan, lambda: 1.0) is None


# The crossing protocol as data: candidates (Table 2 numbers) of which some do not plan, a
# deadline of 1 s, then events ("start", now, manager_ready) and ("answer", ok, message,
# timeline_changed, now, manager_ready); after each, the step (action, Table 2 number or None).
# An answer that is a refusal is followed by a start, as the node does.
CROSSING_CASES = [
    {
        "name": "the first that plans is requested, then accepted",
        "candidates": ["41", "40"],
        "unplannable": ["41"],
        "events": [("start", 0.0, True), ("answer", True, "switched", False, 0.1, True)],
        "steps": [("request", "40"), ("accepted", "40")],
    },
    {
        "name": "a refused switch moves on to the next candidate",
        "candidates": ["41", "40"],
        "unplannable": [],
        "events": [("start", 0.0, True), ("answer", False, "torques", False, 0.1, True)],
        "steps": [("request", "41"), ("request", "40")],
    },
    {
        "name": "every switch refused: the goal is refused",
        "candidates": ["41"],
        "unplannable": [],
        "events": [("start", 0.0, True), ("answer", False, "torques", False, 0.1, True)],
        "steps": [("request", "41"), ("refused", None)],
    },
    {
        "name": "nothing plans: refused at once",
        "candidates": ["41", "40"],
        "unplannable": ["41", "40"],
        "events": [("start", 0.0, True)],
        "steps": [("refused", None)],
    },
    {
        "name": "no scheme manager: refused",
        "candidates": ["41"],
        "unplannable": [],
        "events": [("start", 0.0, False)],
        "steps": [("refused", None)],
    },
    {
        "name": "the time is up: refused",
        "candidates": ["41"],
        "unplannable": [],
        "events": [("start", 1.01, True)],
        "steps": [("refused", None)],
    },
    {
        "name": "a refusal gives half a second more",
        "candidates": ["41", "40"],
        "unplannable": [],
        "events": [("start", 0.0, True), ("answer", False, "torques", False, 1.4, True)],
        "steps": [("request", "41"), ("request", "40")],
    },
    {
        "name": "another goal came first while switching: superseded",
        "candidates": ["41"],
        "unplannable": [],
        "events": [("start", 0.0, True), ("answer", True, "switched", True, 0.1, True)],
        "steps": [("request", "41"), ("superseded", "41")],
    },
]


def run_crossing(case) -> list[tuple[str, str | None]]:
    """Feed a case's events to a CrossingSearch; the steps, as (action, Table 2 number or None)."""
    candidates = [TABLE.parse(n) for n in case["candidates"]]
    unplannable = {TABLE.parse(n) for n in case["unplannable"]}
    q_from = np.zeros(10)
    search = CrossingSearch(candidates, np.ones(10), 1.0, "singular", q_from, 3, deadline=1.0)

    def plan(scheme):
        if scheme in unplannable:
            raise PlanningError("no")
        return f"path of {scheme}"

    steps, request = [], None
    for kind, *args in case["events"]:
        if kind == "start":
            now, ready = args
            step = search.start(plan, lambda: now, ready)  # noqa: B023
        else:
            ok, message, changed, now, ready = args
            step = search.answered(request, ok, message, 4 if changed else 3, q_from)
            step = step or search.start(plan, lambda: now, ready)  # noqa: B023
        if step.action == "request":
            request = step
            assert step.path == f"path of {step.scheme}"
        if step.action == "refused":
            assert step.message == search.failure()
        steps.append((str(step.action), None if step.scheme is None else str(TABLE.number(step.scheme))))
    return steps


@pytest.mark.parametrize("case", CROSSING_CASES, ids=[c["name"] for c in CROSSING_CASES])
def test_each_crossing_event_leads_to_its_step(case):
    assert run_crossing(case) == case["steps"]


def test_an_accepted_crossing_carries_the_planned_path_and_the_managers_message():
    scheme = TABLE.parse("41")
    search = CrossingSearch([scheme], np.ones(10), 1.0, "singular", np.zeros(10), 0, deadline=1.0)
    request = search.start(lambda s: "path", lambda: 0.0, True)
    step = search.answered(request, True, "switched in 3 ms", 0, np.zeros(10))
    assert (step.action, step.path, step.message) == ("accepted", "path", "switched in 3 ms")
    moved = search.answered(request, True, "switched", 0, np.ones(10))  # same count, another end
    assert moved.action == "superseded"


@given(st.lists(st.booleans(), min_size=1, max_size=8), st.lists(st.booleans(), max_size=8))
def test_refusals_end_the_search_each_candidate_asked_at_most_once(plans, answers):
    candidates = [s for s in all_schemes() if s.cooperative][: len(plans)]
    plannable = {s for s, ok in zip(candidates, plans, strict=False) if ok}
    search = CrossingSearch(candidates, np.ones(10), 1.0, "singular", np.zeros(10), 0, deadline=100.0)

    def plan(scheme):
        if scheme not in plannable:
            raise PlanningError("no")
        return "path"

    step, asked = search.start(plan, lambda: 0.0, True), []
    for ok in [*answers, *[False] * len(candidates)]:  # then refusals until it ends
        if step.action != "request":
            break
        assert step.scheme in plannable and step.scheme not in asked
        asked.append(step.scheme)
        step = search.answered(step, ok, "refused", 0, np.zeros(10)) or search.start(plan, lambda: 0.0, True)
    assert step.action in ("accepted", "refused")
    assert (step.action == "refused") == (len(asked) == len(plannable) and not any(answers[: len(asked)]))
