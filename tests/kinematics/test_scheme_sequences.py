"""Who announces which sequence on actuation_scheme (scheme_sequences.py)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.runtime.scheme_sequences import (
    FAULT_SEQUENCE_STRIDE,
    fault_sequence,
    is_fault_sequence,
    next_sequence,
)


def test_a_fault_sequence_is_a_positive_multiple_of_the_stride():
    assert [is_fault_sequence(s) for s in (0, 1, 999, 1000, 1001, 2000, -1000)] == [
        False,
        False,
        False,
        True,
        False,
        True,
        False,
    ]


@given(st.integers(0, 10**9))
def test_the_manager_never_takes_a_fault_sequence(after):
    sequence = next_sequence(after)
    assert not is_fault_sequence(sequence) and after < sequence <= after + 2


@given(st.integers(0, 10**9))
def test_a_fault_sequence_is_more_than_half_a_stride_above_what_the_loop_knows(after):
    sequence = fault_sequence(after)
    assert is_fault_sequence(sequence)
    assert after + FAULT_SEQUENCE_STRIDE // 2 < sequence <= after + FAULT_SEQUENCE_STRIDE + FAULT_SEQUENCE_STRIDE // 2


@given(st.integers(0, 10**7), st.integers(1, FAULT_SEQUENCE_STRIDE // 2))
def test_the_manager_counting_on_stays_below_a_fault_switch(after, steps):
    """Up to half a stride of the manager's switches after the loop's last known sequence: all below."""
    manager = [next_sequence(after)]
    for _ in range(steps - 1):
        manager.append(next_sequence(manager[-1]))
    assert max(manager) < fault_sequence(after)
