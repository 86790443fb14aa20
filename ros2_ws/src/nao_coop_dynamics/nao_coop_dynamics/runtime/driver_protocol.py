"""The simulated driver's protocol: which command's torque applies, and when the arms step.
Pure: the times are passed in; messages are opaque here.

Sequencing (the switch protocol): a scheme announced on ``actuation_scheme`` is pending until
the first command carrying its sequence, which applies it. A command for the next sequence that
comes before its announcement (the controller heard it first) is held early and offered again
when the announcement comes: dropped, it would stall a lock-step run until ``lockstep_timeout``.
A command for any other sequence, or answering a state outside the window, is dropped.

A fault switch (the controller's, under a sequence only it takes: switch_transaction's
``is_fault_sequence``) is sequenced the same way; a command for it that comes first is held
early too, and once one is announced every announcement of a lower sequence (a switch of the
manager's it superseded, or that switch's revert) is ignored: no scheme that actuates the lost
joint comes back behind it.

Stepping: in real time the arms are held (the state offered again, not integrated) until
``start_commands`` steps have run under a fresh command, as NAO holds its pose before a
controller takes over; after that a step without a fresh command runs under damping alone. In
lock-step each taken command is a step; at time 0 the first state is offered once more when
every participant listens; after ``lockstep_timeout`` without a command a step runs under damping.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import StrEnum
from typing import Any, NamedTuple

from nao_coop_dynamics.control.switch_transaction import is_fault_sequence
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.schemes import SchemeError

# lock-step: the state is offered again after this long without a command [s] (a late subscriber)
REOFFER_AFTER = 0.1


class Announcement(NamedTuple):
    """A scheme as the driver holds it: its sequence, the parsed scheme and the message that
    announced it (published again when the scheme is applied)."""

    sequence: int
    scheme: Any  # a Scheme or an ActuatedSet
    message: Any


class SchemeVerdict(StrEnum):
    """What :meth:`DriverProtocol.announce` did with an announcement."""

    CURRENT = "current"  # its sequence is the applied one: nothing to do
    SUPERSEDED = "superseded"  # below a fault switch announced: ignored
    BAD_SCHEME = "bad_scheme"  # its mask cannot be parsed: ignored
    PENDING = "pending"  # applied with the first command carrying its sequence


class Announced(NamedTuple):
    """An announcement's verdict and the early command it releases (to be offered again)."""

    verdict: SchemeVerdict
    released: Any = None


class CommandVerdict(StrEnum):
    """What :meth:`DriverProtocol.command` says of a command; the dropped ones are named as their log kinds."""

    TAKEN = "taken"  # for the applied scheme: its torque applies
    SWITCH = "switch"  # the first for the pending scheme: the scheme is applied, then the torque
    EARLY = "early"  # for the next scheme, not announced yet: held until it is
    OLD_COMMAND = "old_command"  # answers a state outside the window: dropped
    WRONG_SEQUENCE = "wrong_sequence"  # for a scheme neither applied nor pending: dropped

    @property
    def taken(self) -> bool:
        return self in (CommandVerdict.TAKEN, CommandVerdict.SWITCH)


class StepVerdict(StrEnum):
    """What the driver does at a step's occasion (a timer, a command, a watch)."""

    WAIT = "wait"  # nothing
    HOLD = "hold"  # offer the state again, without stepping
    CONTROLLED = "controlled"  # a step under the command
    RESUMED = "resumed"  # a step under the command, the first after a silence (a log line)
    FREE = "free"  # a step under joint damping alone
    SILENT = "silent"  # a step under damping, the first without a command (a log line)

    @property
    def steps(self) -> bool:
        return self not in (StepVerdict.WAIT, StepVerdict.HOLD)

    @property
    def commanded(self) -> bool:
        """A step under the command (else under damping alone)."""
        return self in (StepVerdict.CONTROLLED, StepVerdict.RESUMED)


RESUMED_TEXT = "commands are back: control resumes"
# (lock-step, verdict) -> its line: plain in lock-step; in real time throttled and counted on /diagnostics
STEP_LINES = {
    (True, StepVerdict.RESUMED): LogLine(RESUMED_TEXT),
    (True, StepVerdict.SILENT): LogLine(
        "no command from the controller: stepping with zero torque and damping", severity=Severity.WARN
    ),
    (False, StepVerdict.RESUMED): LogLine(RESUMED_TEXT, "recovered"),
    (False, StepVerdict.SILENT): LogLine(
        "no command from the controller: zero torque with joint damping", "stale_input", Severity.WARN
    ),
}


class DriverProtocol:
    """The sequence, pending and early commands, and holding until control is established.

    Args:
        applied: the scheme at start (sequence 0).
        parse: a mask to a scheme; raises SchemeError for one that cannot be parsed.
        lockstep: lock-step (each command a step) or real time (a timer steps).
        period: the step [s]; in lock-step a command must answer a state within half of it.
    """

    def __init__(self, applied: Announcement, parse: Callable[[str], Any], lockstep: bool, period: float):
        self.applied = applied
        self.pending: Announcement | None = None
        self.early: tuple[int, Any, float] | None = None  # (sequence, command, the time of the state it answers)
        self.parse, self.lockstep, self.period = parse, lockstep, period
        self.silent = False  # stepping without commands
        self.offered_to_all = False  # lock-step: the first state offered again once all listen
        self.controlled_steps = 0
        self.fault_floor = 0  # the last fault switch's sequence: nothing below it is taken any more

    def announce(self, sequence: int, mask: str, message: Any, warn: Callable[[str, str], None]) -> Announced:
        """A scheme announced with its sequence; a held early command for it is released. A bad
        mask is ``warn(kind, message)``-ed."""
        try:  # parsed first: a bad one is counted as bad whatever its sequence (as the other followers do),
            scheme = self.parse(mask)  # the applied one's too (a flood's 1000 once hit a fault switch's)
        except SchemeError as error:
            warn("actuation_scheme/bad_scheme", f"actuation_scheme ignored: {error}")
            return Announced(SchemeVerdict.BAD_SCHEME)
        if sequence == self.applied.sequence:
            return Announced(SchemeVerdict.CURRENT)
        if sequence < self.fault_floor:
            return Announced(SchemeVerdict.SUPERSEDED)
        self.pending = Announcement(sequence, scheme, message)
        if is_fault_sequence(sequence):
            self.fault_floor = sequence
        early, self.early = self.early, None
        return Announced(SchemeVerdict.PENDING, early[1] if early is not None and early[0] == sequence else None)

    def window(self, command_timeout: float) -> float:
        """How far [s] the state a command answers may be from now: half a step in lock-step."""
        return 0.5 * self.period if self.lockstep else command_timeout

    def command(
        self,
        sequence: int,
        answered: float,
        now: float,
        command_timeout: float,
        command: Any,
        warn: Callable[[str, str], None],
    ) -> CommandVerdict:
        """A command for scheme ``sequence`` answering the state of time ``answered``, at ``now`` [s].

        On SWITCH :attr:`applied` is the scheme just applied; an EARLY ``command`` is held; a
        dropped one is ``warn(kind, message)``-ed.
        """
        window = self.window(command_timeout)
        if self.early is not None and abs(self.early[2] - now) > window:
            # its scheme never came (a bad sequence that looked like a fault switch's): dropped, and counted
            warn(
                "controller/commands/old_command",
                f"early command for scheme sequence {self.early[0]} dropped at {now:.3f} s: that scheme never came",
            )
            self.early = None
        if abs(answered - now) > window:
            warn(
                "controller/commands/old_command",
                f"command for the joint_states of {answered:.3f} s dropped at {now:.3f} s (window {window:g} s)",
            )
            return CommandVerdict.OLD_COMMAND
        verdict = CommandVerdict.TAKEN
        if self.pending is not None and sequence == self.pending.sequence:
            self.applied, self.pending = self.pending, None
            verdict = CommandVerdict.SWITCH
        if self.is_early(sequence):
            self.early = (sequence, command, answered)
            return CommandVerdict.EARLY
        if sequence != self.applied.sequence:
            warn(
                "controller/commands/wrong_sequence",
                f"command for scheme sequence {sequence} dropped; applying sequence {self.applied.sequence}",
            )
            return CommandVerdict.WRONG_SEQUENCE
        return verdict

    def is_early(self, sequence: int) -> bool:
        """A command for a scheme not announced yet: the next sequence, or a fault switch's above
        every one announced (the controller announced it and commands under it at once)."""
        if sequence == self.applied.sequence + 1 and self.pending is None:
            return True
        newest = self.applied.sequence if self.pending is None else self.pending.sequence
        return is_fault_sequence(sequence) and sequence > newest

    def tick(
        self, ready: bool, now: float, command_at: float | None, command_timeout: float, start_commands: int
    ) -> StepVerdict:
        """Real time, at the timer: ``ready`` once every participant listens (or the run has
        started); ``command_at`` when the last taken command came (``now``'s clock)."""
        if not ready:
            return StepVerdict.WAIT
        fresh = command_at is not None and now - command_at <= command_timeout
        if not fresh and self.controlled_steps < start_commands:
            return StepVerdict.HOLD  # a controller still waiting for its reference would let the arms sag
        if fresh:
            self.controlled_steps += 1
            return self.commanded()
        return self._free()

    def lockstep_start(self, ready: bool) -> StepVerdict | None:
        """Lock-step, a command at time 0: WAIT (ignored: not every participant listens yet),
        HOLD (ignored: the first state offered again now that all listen, a recorder among them)
        or None (taken as any other)."""
        if not ready:
            return StepVerdict.WAIT
        if not self.offered_to_all:
            self.offered_to_all = True
            return StepVerdict.HOLD
        return None

    def step_line(self, verdict: StepVerdict) -> LogLine | None:
        """The line a step's verdict is worth: when commands stop (SILENT) or resume (RESUMED)."""
        return STEP_LINES.get((self.lockstep, verdict))

    def commanded(self) -> StepVerdict:
        """A step under a taken command (lock-step: every taken command)."""
        if self.silent:
            self.silent = False
            return StepVerdict.RESUMED
        return StepVerdict.CONTROLLED

    def watch(self, started: bool, waited: float, lockstep_timeout: float) -> StepVerdict:
        """Lock-step, ``waited`` s after the last step: a step without a command once the run
        has ``started`` and ``lockstep_timeout`` passed, else the state offered again now and then."""
        if started and waited > lockstep_timeout:
            return self._free()
        return StepVerdict.HOLD if waited > REOFFER_AFTER else StepVerdict.WAIT

    def _free(self) -> StepVerdict:
        if self.silent:
            return StepVerdict.FREE
        self.silent = True
        return StepVerdict.SILENT
