"""What the composed driver and controller hand each other in-process (``control_loop``), beside
their topics: as ros2_control's loop reads the hardware, updates its controllers and writes the
commands in one thread, and leaves the broadcast to the others.

The driver hands each state's bytes to the controller before it publishes them
(:meth:`SimDriver.add_local_reader`), the controller hands its command back before it publishes
it (``Controller.command_sink``), and each skips the copies DDS delivers after (by the state's
stamp, and the command's state and scheme sequence). Real time only: in
lock-step the controller's clock is the ``/clock`` topic, which the executor has not taken yet
when a state is handed over.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

# how many handed messages each side remembers to tell their DDS copies: the executor may run a
# few steps before it takes the copies of the first (a timer ready with them is served first)
HANDED = 16


class Stamp(NamedTuple):
    """A builtin_interfaces/Time's fields, as :func:`stamps.stamp_seconds` reads them."""

    sec: int
    nanosec: int


class Command(NamedTuple):
    """An EffortCommand's fields as the driver reads them (``SimDriver.on_command``): the same
    checks apply to it as to a command from DDS (names, stamp window, scheme sequence)."""

    name: Sequence[str]
    effort: np.ndarray  # [N m], NAO's signs, in ``name``'s order
    joint_states_stamp: Stamp
    scheme_sequence: int


def command_key(command) -> tuple[int, int, int]:
    """(sec, nanosec, sequence) of an EffortCommand or a :class:`Command`: what tells a handed
    command's DDS copy (the state it answers and its scheme)."""
    stamp = command.joint_states_stamp
    return stamp.sec, stamp.nanosec, command.scheme_sequence
