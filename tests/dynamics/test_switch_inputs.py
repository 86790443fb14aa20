"""What the scheme manager screens a switch against (runtime/switch_inputs.py).

:data:`CASES` is the buffer as data, event -> outcome: any implementation (the compiled one
planned next) is run against it through :func:`run_case`.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.runtime.switch_inputs import SwitchInputs


def sample(value: float, rate: float = 0.0):
    """A sample told apart by ``value`` (its q), moving at ``rate`` on every joint."""
    return np.full(10, value), np.full(10, rate), np.zeros(10)


# Events: ("streamed", t, rate) (a reference sample for t, q = t), ("measured", t),
# ("planned", [t, ...]) (plan samples, q = 100 + t). Expected after the last event: the q of
# each sample ahead, at_rest(0.1), known.
CASES = [
    {"name": "nothing yet: at rest, nothing ahead, not known", "events": [], "ahead": [], "rest": True, "known": False},
    {
        "name": "the streamed samples, in order",
        "events": [("streamed", 1.0, 0.0), ("streamed", 1.1, 0.0), ("measured", 1.0)],
        "ahead": [1.0, 1.1],
        "rest": True,
        "known": True,
    },
    {
        "name": "a measured state drops the samples it has passed",
        "events": [("streamed", 1.0, 0.0), ("streamed", 1.1, 0.0), ("streamed", 1.2, 0.0), ("measured", 1.1)],
        "ahead": [1.1, 1.2],
        "rest": True,
        "known": True,
    },
    {
        "name": "a re-planned sample replaces the ones from its time on",
        "events": [("streamed", 1.0, 0.0), ("streamed", 1.1, 0.0), ("streamed", 1.2, 0.0), ("streamed", 1.1, 0.0)],
        "ahead": [1.0, 1.1],
        "rest": True,
        "known": False,
    },
    {
        "name": "the plan past the last streamed sample follows",
        "events": [("streamed", 1.0, 0.0), ("planned", [0.5, 1.0, 1.5, 2.0])],
        "ahead": [1.0, 101.5, 102.0],
        "rest": True,
        "known": False,
    },
    {
        "name": "nothing streamed: the plan past the measured time",
        "events": [("measured", 1.0), ("planned", [0.5, 1.0, 1.5])],
        "ahead": [101.5],
        "rest": True,
        "known": False,
    },
    {
        "name": "a streamed sample moving faster than the limit: not at rest",
        "events": [("streamed", 1.0, 0.0), ("streamed", 1.1, 0.2), ("measured", 1.0)],
        "ahead": [1.0, 1.1],
        "rest": False,
        "known": True,
    },
    {
        "name": "the moving sample passed: at rest again",
        "events": [("streamed", 1.0, 0.2), ("streamed", 1.1, 0.0), ("measured", 1.1)],
        "ahead": [1.1],
        "rest": True,
        "known": False,
    },
]


def run_case(inputs: SwitchInputs, events) -> tuple[list[float], bool, bool]:
    """Feed ``events`` to ``inputs``; (the q of each sample ahead, at rest under 0.1 rad/s, known)."""
    for kind, *args in events:
        if kind == "streamed":
            inputs.streamed(args[0], sample(args[0], args[1]))
        elif kind == "measured":
            inputs.measured(args[0], np.zeros(10))
        else:
            inputs.planned([(t, sample(100.0 + t)) for t in args[0]])
    ahead = [round(float(q[0]), 9) for q, _, _ in inputs.ahead()]
    return ahead, inputs.at_rest(0.1), inputs.known


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_each_event_leads_to_its_outcome(case):
    assert run_case(SwitchInputs(), case["events"]) == (case["ahead"], case["rest"], case["known"])


EVENT = st.one_of(
    st.tuples(st.just("streamed"), st.integers(0, 30).map(lambda k: 0.1 * k), st.sampled_from([0.0, 0.2])),
    st.tuples(st.just("measured"), st.integers(0, 30).map(lambda k: 0.1 * k)),
    st.tuples(st.just("planned"), st.lists(st.integers(0, 40).map(lambda k: 0.1 * k), unique=True).map(sorted)),
)


@given(st.lists(EVENT, max_size=20))
def test_the_reference_ahead_is_in_time_order_and_never_behind_the_measured_time(events):
    inputs = SwitchInputs()
    run_case(inputs, events)
    times = [t for t, _ in inputs.reference]
    assert times == sorted(set(times))  # one sample per time, in order
    last = max((i for i, e in enumerate(events) if e[0] == "measured"), default=None)
    if last is not None and not any(e[0] == "streamed" for e in events[last:]):  # nothing streamed since
        assert all(t >= events[last][1] - 1e-9 for t in times)
    # the plan adds only what comes after the last streamed sample
    assert len(inputs.ahead()) == len(times) + sum(
        t > (times[-1] if times else inputs.now) + 1e-9 for t, _ in inputs.plan
    )
    assert inputs.at_rest(0.1) == all(np.abs(qd).max() <= 0.1 for _, (_, qd, _) in inputs.reference)
