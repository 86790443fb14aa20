"""bags/analysis.py: the share of the states a command answers."""

from __future__ import annotations

from builtin_interfaces.msg import Time
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.bags.analysis import answered_share
from nao_coop_msgs.msg import EffortCommand


def answering(stamps):
    return [EffortCommand(joint_states_stamp=s) for s in stamps]


@given(
    count=st.integers(1, 60),
    first=st.integers(0, 59),
    missed=st.sets(st.integers(0, 59), max_size=20),
    repeats=st.integers(1, 3),
)
def test_the_share_counts_each_state_once_from_the_first_answered(count, first, missed, repeats):
    first = min(first, count - 1)
    states = [Time(sec=k // 4, nanosec=250_000_000 * (k % 4)) for k in range(count)]
    missed = {k for k in missed if first < k < count}
    answered = [states[k] for k in range(first, count) if k not in missed]
    # a lock-step driver offers a state again while it waits, a command may be recorded twice
    share = answered_share(states * repeats, answering(answered * repeats))
    assert share == (count - first - len(missed)) / (count - first)


def test_no_command_answers_nothing():
    states = [Time(sec=1), Time(sec=2)]
    assert answered_share(states, []) == 0.0
    assert answered_share(states, answering([Time(sec=3)])) == 0.0  # a command for no recorded state
