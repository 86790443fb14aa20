"""Who announces which sequence on ``actuation_scheme`` (docs/nodes.md, "A fault switch"). Pure.

The scheme manager numbers its switches one by one, skipping the multiples of
:data:`FAULT_SEQUENCE_STRIDE`; only a fault switch (the control loop's own, when a motor is lost)
takes one, well above every sequence the loop has seen. So the two never announce the same
sequence, and every node that follows ``actuation_scheme`` (the driver, the controller, the
kinematics node) can tell a fault switch and ignore what was announced below it: a switch made
before the fault, for a scheme that may actuate the lost joint.
"""

from __future__ import annotations

# a fault switch's sequence is the next multiple of this above every one announced: the manager never takes one
FAULT_SEQUENCE_STRIDE = 1000


def is_fault_sequence(sequence: int) -> bool:
    """A sequence only a fault switch announces.

    Args:
        sequence: an ``actuation_scheme`` sequence.

    Returns:
        Whether it is a positive multiple of :data:`FAULT_SEQUENCE_STRIDE`.
    """
    return sequence > 0 and sequence % FAULT_SEQUENCE_STRIDE == 0


def next_sequence(after: int) -> int:
    """The manager's next sequence.

    Args:
        after: the highest sequence it knows.

    Returns:
        The next one after ``after`` that is not a fault switch's.
    """
    sequence = after + 1
    return sequence + 1 if is_fault_sequence(sequence) else sequence


def fault_sequence(after: int) -> int:
    """A fault switch's sequence, out of the manager's reach.

    The manager announces one sequence at a time and waits for the driver each time, so it
    cannot climb half a stride before it has heard of the fault switch: every sequence it
    announced meanwhile is below it, and ignored once the fault switch is known.

    Args:
        after: the highest sequence the loop knows.

    Returns:
        The first multiple of :data:`FAULT_SEQUENCE_STRIDE` more than half a stride above ``after``.
    """
    return ((after + FAULT_SEQUENCE_STRIDE // 2) // FAULT_SEQUENCE_STRIDE + 1) * FAULT_SEQUENCE_STRIDE
