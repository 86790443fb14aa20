"""The switch transaction of the scheme manager (docs/nodes.md, "The switch protocol", steps 2-4).

A screened request (switching.plan_switch) becomes a transaction: wait for the reference to
come to rest (unless ``activate_asap``), publish the new scheme under the next sequence, wait
for the driver to report that sequence applied; within ``timeout`` of the start it ends
switched, otherwise not at rest (nothing was published) or reverted (the previous scheme is
published again under a new sequence), or superseded by a fault switch the loop made meanwhile.
The manager's sequences skip the multiples of :data:`FAULT_SEQUENCE_STRIDE`, which only a fault
switch takes (docs/nodes.md, "A fault switch"): the two can never announce the same one.
Pure: events and times are passed in, and each event returns what to publish and how the
transaction ended, so the node only converts messages; :func:`screened_answer` and
:func:`switch_answer` word the service's answer and its log line.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple

from nao_coop_dynamics.control.switching import SwitchPlan
from nao_coop_kinematics.runtime.log_line import LogLine, Severity

# a fault switch's sequence is the next multiple of this above every one announced: the manager never takes one
FAULT_SEQUENCE_STRIDE = 1000


def is_fault_sequence(sequence: int) -> bool:
    """A sequence only a fault switch announces (a positive multiple of the stride)."""
    return sequence > 0 and sequence % FAULT_SEQUENCE_STRIDE == 0


def next_sequence(after: int) -> int:
    """The manager's next sequence after ``after``: the next one that is not a fault switch's."""
    sequence = after + 1
    return sequence + 1 if is_fault_sequence(sequence) else sequence


def fault_sequence(after: int) -> int:
    """A fault switch's sequence: the first multiple of :data:`FAULT_SEQUENCE_STRIDE` more than half
    a stride above ``after`` (the highest sequence the loop knows), so that the manager, announcing
    one at a time and waiting for the driver each time, cannot reach it before it has heard of it:
    every sequence it announced meanwhile is below it, and ignored once the fault switch is known."""
    return ((after + FAULT_SEQUENCE_STRIDE // 2) // FAULT_SEQUENCE_STRIDE + 1) * FAULT_SEQUENCE_STRIDE


class Phase(StrEnum):
    """Where the transaction is: waiting, or how it ended."""

    IDLE = "idle"  # no switch under way
    AWAITING_REST = "awaiting_rest"
    AWAITING_DRIVER = "awaiting_driver"
    SWITCHED = "switched"
    NOT_AT_REST = "not_at_rest"  # refused: the reference did not come to rest in time; nothing published
    REVERTED = "reverted"  # the driver did not apply it in time: the previous scheme published again
    SUPERSEDED = "superseded"  # a fault switch came first: its scheme is in force, nothing published

    @property
    def waiting(self) -> bool:
        """A switch is under way."""
        return self in (Phase.AWAITING_REST, Phase.AWAITING_DRIVER)


@dataclass(frozen=True)
class Step:
    """What one event leads to.

    Attributes:
        publish: publish the requested scheme under this sequence.
        revert: publish the previous scheme again under this sequence (it is active again).
        outcome: how the transaction ended with this event (answer the request now), or None.
        waited: seconds from the start to this event.
    """

    publish: int | None = None
    revert: int | None = None
    outcome: Phase | None = None
    waited: float = 0.0


NOTHING = Step()


class SwitchTransaction:
    """The scheme manager's switches, one at a time, and the sequences they are announced under.

    Args:
        active_sequence: the sequence of the scheme in force at start (0).
    """

    def __init__(self, active_sequence: int = 0):
        self.active_sequence = active_sequence
        self.applied_sequence = 0  # the highest the driver reported
        self.phase = Phase.IDLE
        self.start = 0.0
        self.timeout = 0.0
        self.sequence: int | None = None  # the requested scheme's, once published

    @property
    def busy(self) -> bool:
        """A switch is under way."""
        return self.phase.waiting

    def begin(self, now: float, timeout: float, wait_for_rest: bool, at_rest: bool) -> Step:
        """A screened request starts a switch.

        Args:
            now: steady time [s].
            timeout: from now to the driver's report [s] (> 0).
            wait_for_rest: wait for the reference to be at rest first (``activate_asap`` false).
            at_rest: the reference is at rest now.

        Returns:
            The step: the scheme published at once unless it waits for rest.
        """
        if self.busy:
            raise RuntimeError("a switch is already under way")  # the node runs one at a time
        self.phase, self.start, self.timeout, self.sequence = Phase.AWAITING_REST, now, timeout, None
        if not wait_for_rest:
            return self._publish(now)
        return self.tick(now, at_rest)

    def tick(self, now: float, at_rest: bool) -> Step:
        """Time passes (``now``, steady [s]); ``at_rest``: the reference is at rest now."""
        if self.phase == Phase.AWAITING_REST:
            if at_rest:
                return self._publish(now)
            if now - self.start > self.timeout:
                return self._end(Phase.NOT_AT_REST, now)
        elif self.phase == Phase.AWAITING_DRIVER and now - self.start >= self.timeout:
            return self._revert(now)
        return NOTHING

    def applied(self, sequence: int, now: float) -> Step:
        """The driver reports ``sequence`` applied (``sim_driver/applied_scheme``) at ``now``."""
        self.applied_sequence = max(self.applied_sequence, sequence)
        if self.phase != Phase.AWAITING_DRIVER or sequence != self.sequence:
            return NOTHING
        if now - self.start >= self.timeout:  # late: what a tick at the deadline would have done
            return self._revert(now)
        self.active_sequence = sequence
        return self._end(Phase.SWITCHED, now)

    def ratify(self, sequence: int, now: float) -> Step:
        """A fault switch the loop announced under ``sequence``: in force from now (the next sequence
        comes after it); a switch under way ends superseded (nothing published, nothing reverted)."""
        self.active_sequence = max(self.active_sequence, sequence)
        if self.busy:
            return self._end(Phase.SUPERSEDED, now)
        return NOTHING

    def close(self, now: float) -> Step:
        """The node shuts down: a switch under way ends as if its time were up."""
        if self.phase == Phase.AWAITING_REST:
            return self._end(Phase.NOT_AT_REST, now)
        if self.phase == Phase.AWAITING_DRIVER:
            return self._revert(now)
        return NOTHING

    def _publish(self, now: float) -> Step:
        # after every sequence announced or applied: a restarted driver may be ahead of us
        self.sequence = next_sequence(max(self.active_sequence, self.applied_sequence))
        self.phase = Phase.AWAITING_DRIVER
        step = self.tick(now, True)  # a zero time left reverts at once
        return Step(self.sequence, step.revert, step.outcome, now - self.start)

    def _revert(self, now: float) -> Step:
        self.active_sequence = next_sequence(self.sequence)
        return Step(revert=self.active_sequence, outcome=self._finish(Phase.REVERTED), waited=now - self.start)

    def _end(self, outcome: Phase, now: float) -> Step:
        return Step(outcome=self._finish(outcome), waited=now - self.start)

    def _finish(self, outcome: Phase) -> Phase:
        self.phase = outcome
        return outcome


class Answer(NamedTuple):
    """A set_scheme answer (``ok``, ``message``) and the line logged with it."""

    ok: bool
    message: str
    line: LogLine


def screened_answer(plan: SwitchPlan, requested: str) -> Answer:
    """The answer of a request the screening settled at once (``plan.answer``: refused or already active)."""
    ok, message = plan.answer
    kind = "switch/noop" if ok else "switch/refused"
    return Answer(ok, message, LogLine(f"set_scheme {requested!r}: {message}", kind))


def switch_answer(step: Step, plan: SwitchPlan, requested: str, previous_mask: str, paper_number: int) -> Answer:
    """The answer once the transaction ended with ``step``.

    Args:
        step: the step with the outcome.
        plan: the screened request.
        requested: the request's scheme, as written.
        previous_mask: the scheme the switch would replace.
        paper_number: the requested scheme's Table 2 number (0: a redundant one).
    """
    if step.outcome == Phase.SWITCHED:
        message = plan.success_message(step.waited, paper_number)
        return Answer(True, message, LogLine(f"{previous_mask} -> {message}"))
    if step.outcome == Phase.SUPERSEDED:
        message = f"refused: a fault switch came first (a motor was lost); {plan.scheme} not switched to"
        return Answer(False, message, LogLine(f"set_scheme {requested!r}: {message}", "switch/refused"))
    if step.outcome == Phase.NOT_AT_REST:
        message = f"refused: the reference did not come to rest within {plan.timeout:g} s"
        return Answer(False, message, LogLine(f"set_scheme {requested!r}: {message}", "switch/refused"))
    message = (
        f"refused: the driver did not apply {plan.scheme} within {plan.timeout:g} s; "
        f"{previous_mask} stays (sequence {step.revert})"
    )
    return Answer(False, message, LogLine(message, "switch/timeout", Severity.WARN))
