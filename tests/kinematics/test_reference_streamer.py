"""The kinematics node's reference stream (reference_streamer.py).

:data:`CASES` is the stream as data, event -> outcome: any implementation (the compiled one
planned next) is run against it through :func:`run_case`.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.planning.reference import PlanningError, ReferencePath
from nao_coop_kinematics.planning.reference_streamer import ReferenceStreamer


def ramp(q0: float, q1: float, duration: float, n: int = 11) -> ReferencePath:
    t = np.linspace(0.0, duration, n)
    q = np.outer(q0 + (q1 - q0) * t / duration, np.ones(10))
    qd = np.full((n, 10), (q1 - q0) / duration)
    return ReferencePath(t=t, q=q, qd=qd, qdd=np.zeros((n, 10)), min_sigma=1.0)


# dt 0.1 s, 2 samples ahead, passive joints at most 5 times a second. Events: ("state", t)
# (begin + due + passive_due), ("reset",), ("append", duration) (a 0 -> 1 ramp), ("hold", q).
# Expected per event: the stamps streamed and whether the passive joints are solved
# (("state", ...)), the start time (("append", ...), ("hold", ...)), and now() after it.
CASES = [
    {
        "name": "the first state streams sample 0 and the lookahead",
        "events": [("state", 5.0)],
        "outcomes": [([5.0, 5.1, 5.2], True)],
        "now": [5.1],
    },
    {
        "name": "each step streams one more; the same state again streams nothing",
        "events": [("state", 5.0), ("state", 5.1), ("state", 5.1), ("state", 5.3)],
        "outcomes": [([5.0, 5.1, 5.2], True), ([5.3], False), ([], False), ([5.4, 5.5], True)],
        "now": [5.1, 5.2, 5.2, 5.4],
    },
    {
        "name": "a path starts now (when the next sample falls due), the next one when the first ends",
        "events": [("state", 1.0), ("append", 1.0), ("append", 0.5)],
        "outcomes": [([1.0, 1.1, 1.2], True), 1.1, 2.1],
        "now": [1.1, 1.1, 1.1],
    },
    {
        "name": "a hold restarts after the last measured sample: the samples ahead are streamed again",
        "events": [("state", 1.0), ("state", 1.1), ("hold", 0.0), ("state", 1.1)],
        "outcomes": [([1.0, 1.1, 1.2], True), ([1.3], False), 1.3, ([1.3], False)],
        "now": [1.1, 1.2, 1.1, 1.2],
    },
    {
        "name": "time going back starts the stream again",
        "events": [("state", 3.0), ("reset",), ("state", 0.0)],
        "outcomes": [([3.0, 3.1, 3.2], True), None, ([0.0, 0.1, 0.2], True)],
        "now": [3.1, 0.0, 0.1],
    },
]


def run_case(streamer, events) -> tuple[list, list[float]]:
    """Feed ``events`` to ``streamer``; (each event's outcome, now() after each)."""
    outcomes, nows = [], []
    for kind, *args in events:
        if kind == "state":
            t = args[0]
            streamer.begin(t)
            stamps = [round(stamp, 9) for stamp, _ in streamer.due(t)]
            outcomes.append((stamps, streamer.passive_due(t)))
        elif kind == "reset":
            outcomes.append(streamer.reset())
        elif kind == "append":
            outcomes.append(round(streamer.append(ramp(0.0, 1.0, args[0])), 9))
        else:
            outcomes.append(round(streamer.restart(np.full(10, args[0])), 9))
        nows.append(round(streamer.now(), 9))
    return outcomes, nows


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_each_event_leads_to_its_outcome(case):
    outcomes, nows = run_case(ReferenceStreamer(np.zeros(10), 0.1, 2, passive_rate=5.0), case["events"])
    assert outcomes == case["outcomes"] and nows == case["now"]


def test_the_samples_follow_the_timeline_and_at_rest_before_it():
    streamer = ReferenceStreamer(np.zeros(10), 0.1, 2)
    streamer.begin(0.0)
    before = {round(stamp, 9): sample for stamp, sample in streamer.due(0.0)}
    path = ramp(0.0, 1.0, 1.0)
    start = streamer.append(path)
    assert start == pytest.approx(0.1)
    streamed = streamer.due(0.5)
    assert np.allclose(before[0.2][0], 0.0) and np.allclose(before[0.2][1], 0.0)  # streamed before the path
    assert [round(stamp, 9) for stamp, _ in streamed] == [0.3, 0.4, 0.5, 0.6, 0.7]
    for stamp, sample in streamed:
        assert all(np.array_equal(a, b) for a, b in zip(sample, path.sample(stamp - start), strict=True))
    q = np.full(10, 0.2)
    q[3] = 0.9  # the largest distance, of an actuated joint
    assert streamer.tracking_error(0.5, q, [0, 3]) == abs(path.sample(0.5 - start)[0][3] - 0.9)


def test_the_demo_chains_its_moves_and_stops_at_one_that_does_not_plan():
    streamer = ReferenceStreamer(np.zeros(10), 0.1, 2)

    def plan(q, goal):
        if goal == 9.0:
            raise PlanningError("singular")
        return ramp(float(q[0]), goal, 1.0)

    streamer.plan_demo(2.0, plan, [1.0, 0.0])
    assert streamer.timeline.end_time == 4.0 and np.allclose(streamer.timeline.end_configuration(), 0.0)
    with pytest.raises(PlanningError):
        streamer.plan_demo(4.0, plan, [1.0, 9.0])
    assert streamer.timeline.end_time == 5.0  # the moves before it stay


@given(st.floats(0.0, 100.0), st.lists(st.floats(0.0, 0.35), max_size=30), st.integers(1, 5))
def test_every_sample_is_streamed_once_in_order_and_lookahead_ahead(t0, gaps, lookahead):
    streamer, dt = ReferenceStreamer(np.zeros(10), 0.01, lookahead), 0.01
    t, stamps = t0, []
    streamer.begin(t)
    for gap in [0.0, *gaps]:
        t += gap
        stamps += [stamp for stamp, _ in streamer.due(t)]
        assert stamps[-1] == pytest.approx(t0 + (np.floor((t - t0) / dt + 1e-9) + lookahead) * dt)
    assert np.allclose(np.diff(stamps), dt)  # each once, none skipped


@given(st.lists(st.floats(0.0, 0.05), max_size=60), st.floats(1.0, 50.0))
def test_the_passive_joints_are_solved_at_most_once_per_slot(gaps, rate):
    streamer, t = ReferenceStreamer(np.zeros(10), 0.001, 1, passive_rate=rate), 0.0
    streamer.begin(t)
    solved = []
    for gap in [0.0, *gaps]:
        t += gap
        if streamer.passive_due(t):
            solved.append(t)
    slots = [int(s * rate + 1e-6) for s in solved]
    assert solved[0] == 0.0 and slots == sorted(set(slots))
