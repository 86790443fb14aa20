"""The simulated driver's protocol (driver_protocol.py): sequence, pending and early commands,
holding until control is established.

:data:`CASES` is the table, as data: a mode, the events and what each event comes to. Any
implementation of the protocol (the compiled one planned next) is checked against it by
replaying the events the way :func:`play` does, the node's way (nodes/sim_driver.py).
"""

from __future__ import annotations

from typing import NamedTuple

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.runtime.driver_protocol import (
    Announcement,
    CommandVerdict,
    DriverProtocol,
    SchemeVerdict,
    StepVerdict,
)
from nao_coop_kinematics.schemes import SchemeError

RATE = 100.0  # lock-step: a command must answer a state within 0.005 s
COMMAND_TIMEOUT = 0.05  # real time: the window, and how long a command stays fresh
START_COMMANDS = 2  # real time: steps under a fresh command before a missing one means damping
LOCKSTEP_TIMEOUT = 1.0


class Case(NamedTuple):
    """Events, in order, and the outcome of each; ``applied``: the sequence in force at the end.

    Events: ``("scheme", sequence, mask, now)``; ``("command", sequence, answered, now)``;
    ``("tick", now)`` (real time: the step timer); ``("watch", waited)`` (lock-step: the watch
    timer, ``waited`` s after the last step); ``("listeners", ready)`` (every participant
    listens, or not). Times in s; ``now`` is both the node's clock and the steady one here.

    Outcomes: a scheme's :class:`SchemeVerdict`, and for a released early command ``"pending,
    then <its outcome>"``; a command's :class:`CommandVerdict`, in lock-step followed by the
    step it makes (``"taken: controlled"``) or the start's verdict alone (``"wait"``,
    ``"hold"``); a tick's or a watch's :class:`StepVerdict`; ``"-"`` for ``listeners``.
    """

    name: str
    mode: str  # "realtime" or "lockstep"
    events: list[tuple]
    outcomes: list[str]
    applied: int


CASES = [
    # ------------------------------------------------------------ sequencing (either mode)
    Case("a command for the applied scheme is taken", "realtime", [("command", 0, 1.0, 1.0)], ["taken"], 0),
    Case(
        "a command answering an old state is dropped",
        "realtime",
        [("command", 0, 1.0, 1.06)],
        ["old_command"],
        0,
    ),
    Case(
        "a command answering a state from the future is dropped too",
        "realtime",
        [("command", 0, 1.1, 1.0)],
        ["old_command"],
        0,
    ),
    Case(
        "an announced scheme is applied by the first command carrying its sequence",
        "realtime",
        [("scheme", 1, "b", 1.0), ("command", 0, 1.0, 1.0), ("command", 1, 1.01, 1.01), ("command", 1, 1.02, 1.02)],
        ["pending", "taken", "switch", "taken"],
        1,
    ),
    Case(
        "after a switch a command for the old scheme is dropped",
        "realtime",
        [("scheme", 1, "b", 1.0), ("command", 1, 1.0, 1.0), ("command", 0, 1.01, 1.01)],
        ["pending", "switch", "wrong_sequence"],
        1,
    ),
    Case(
        "a command for the next scheme before its announcement is held, then taken",
        "realtime",
        [("command", 1, 1.0, 1.0), ("scheme", 1, "b", 1.001)],
        ["early", "pending, then switch"],
        1,
    ),
    Case(
        "a held early command is checked again when released: too old by then, dropped",
        "realtime",
        [("command", 1, 1.0, 1.0), ("scheme", 1, "b", 1.2)],
        ["early", "pending, then old_command"],
        0,
    ),
    Case(
        "a later early command replaces the held one",
        "realtime",
        [("command", 1, 1.0, 1.0), ("command", 1, 1.01, 1.01), ("scheme", 1, "b", 1.02)],
        ["early", "early", "pending, then switch"],
        1,
    ),
    Case(
        "an announcement of another sequence drops the held early command",
        "realtime",
        [("command", 1, 1.0, 1.0), ("scheme", 2, "b", 1.0), ("command", 2, 1.01, 1.01)],
        ["early", "pending", "switch"],
        2,
    ),
    Case(
        "a command two sequences ahead is dropped, not held",
        "realtime",
        [("command", 2, 1.0, 1.0)],
        ["wrong_sequence"],
        0,
    ),
    Case(
        "with a scheme pending, a command for another new sequence is dropped",
        "realtime",
        [("scheme", 2, "b", 1.0), ("command", 1, 1.0, 1.0)],
        ["pending", "wrong_sequence"],
        0,
    ),
    Case(
        "a newer announcement replaces the pending one",
        "realtime",
        [("scheme", 1, "b", 1.0), ("scheme", 2, "c", 1.0), ("command", 1, 1.0, 1.0), ("command", 2, 1.0, 1.0)],
        ["pending", "pending", "wrong_sequence", "switch"],
        2,
    ),
    Case(
        "the applied scheme announced again changes nothing",
        "realtime",
        [("scheme", 0, "a", 1.0), ("command", 0, 1.0, 1.0)],
        ["current", "taken"],
        0,
    ),
    Case(
        "a mask that cannot be parsed is bad even under the applied sequence (counted, as the other followers do)",
        "realtime",
        [("scheme", 0, "bad", 1.0), ("command", 0, 1.0, 1.0)],
        ["bad_scheme", "taken"],
        0,
    ),
    Case(
        "a scheme that cannot be parsed is ignored",
        "realtime",
        [("scheme", 1, "bad", 1.0), ("command", 1, 1.0, 1.0)],
        ["bad_scheme", "early"],
        0,
    ),
    Case(
        "below a fault switch a good scheme is superseded, a bad one still counted as bad",
        "realtime",
        [("scheme", 1000, "b", 1.0), ("scheme", 5, "c", 1.0), ("scheme", 6, "bad", 1.0)],
        ["pending", "superseded", "bad_scheme"],
        0,
    ),
    Case(
        "a dropped command changes nothing: the pending scheme waits for a good one",
        "realtime",
        [("scheme", 1, "b", 1.0), ("command", 1, 0.5, 1.0), ("command", 1, 1.0, 1.0)],
        ["pending", "old_command", "switch"],
        1,
    ),
    # ------------------------------------------------------------ real time: holding until control
    Case("the arms wait for every participant", "realtime", [("listeners", False), ("tick", 1.0)], ["-", "wait"], 0),
    Case("no command yet: the arms are held", "realtime", [("tick", 1.0), ("tick", 1.01)], ["hold", "hold"], 0),
    Case(
        "held until start_commands steps ran under a fresh command, then damped without one",
        "realtime",
        [("command", 0, 1.0, 1.0), ("tick", 1.01), ("tick", 1.2), ("command", 0, 1.2, 1.2), ("tick", 1.21)]
        + [("tick", 1.4), ("tick", 1.41)],
        ["taken", "controlled", "hold", "taken", "controlled", "silent", "free"],
        0,
    ),
    Case(
        "commands coming back after a silence resume control",
        "realtime",
        [("command", 0, 1.0, 1.0), ("tick", 1.0), ("tick", 1.01), ("tick", 1.1), ("command", 0, 1.1, 1.1)]
        + [("tick", 1.11), ("tick", 1.12)],
        ["taken", "controlled", "controlled", "silent", "taken", "resumed", "controlled"],
        0,
    ),
    Case(
        "a command is fresh for command_timeout after it came",
        "realtime",
        [("command", 0, 1.0, 1.0), ("tick", 1.04), ("tick", 1.06)],
        ["taken", "controlled", "hold"],
        0,
    ),
    # ------------------------------------------------------------ lock-step
    Case(
        "at time 0 a command waits for every participant",
        "lockstep",
        [("listeners", False), ("command", 0, 0.0, 0.0)],
        ["-", "wait"],
        0,
    ),
    Case(
        "at time 0 the first command, once all listen, has the state offered again; the next steps",
        "lockstep",
        [("command", 0, 0.0, 0.0), ("command", 0, 0.0, 0.0), ("command", 0, 0.01, 0.01)],
        ["hold", "taken: controlled", "taken: controlled"],
        0,
    ),
    Case(
        "in lock-step the window is half a step",
        "lockstep",
        [("command", 0, 0.0, 0.0), ("command", 0, 0.0, 0.0), ("command", 0, 0.004, 0.01)]
        + [("command", 0, 0.007, 0.01)],
        ["hold", "taken: controlled", "old_command", "taken: controlled"],
        0,
    ),
    Case(
        "in lock-step a switch is a step under the new scheme",
        "lockstep",
        [("command", 0, 0.0, 0.0), ("scheme", 1, "b", 0.0), ("command", 1, 0.0, 0.0)],
        ["hold", "pending", "switch: controlled"],
        1,
    ),
    Case(
        "in lock-step an early command released at time 0 goes through the start first",
        "lockstep",
        [("command", 1, 0.0, 0.0), ("scheme", 1, "b", 0.0), ("command", 1, 0.0, 0.0)],
        ["hold", "pending", "switch: controlled"],
        1,
    ),
    Case(
        "before the first step the watch offers the state again, never steps",
        "lockstep",
        [("watch", 0.05), ("watch", 0.2), ("watch", 5.0)],
        ["wait", "hold", "hold"],
        0,
    ),
    Case(
        "after lockstep_timeout without a command the arms step under damping; a command resumes",
        "lockstep",
        [("command", 0, 0.0, 0.0), ("command", 0, 0.0, 0.0), ("watch", 0.5), ("watch", 1.5), ("watch", 1.2)]
        + [("command", 0, 0.03, 0.03), ("command", 0, 0.04, 0.04)],
        ["hold", "taken: controlled", "hold", "silent", "free", "taken: resumed", "taken: controlled"],
        0,
    ),
]


def parse(mask: str) -> str:
    """A stand-in for Table 2: any mask but "bad" is a scheme."""
    if mask == "bad":
        raise SchemeError("bad: not a scheme")
    return mask


def protocol_for(mode: str) -> DriverProtocol:
    return DriverProtocol(Announcement(0, "a", None), parse, mode == "lockstep", 1.0 / RATE)


class Driver:
    """The events replayed on a protocol as nodes/sim_driver.py does: a taken command is a step
    in lock-step, and in real time fresh until COMMAND_TIMEOUT; at time 0 in lock-step a command
    goes through the start first."""

    def __init__(self, protocol: DriverProtocol):
        self.protocol, self.steps, self.ready, self.command_at = protocol, 0, True, None
        self.warned: list[str] = []
        self.taken: list[tuple[int, int]] = []  # (command sequence, applied sequence when taken)

    def warn(self, kind: str, message: str) -> None:
        self.warned.append(kind)

    def step(self, verdict: StepVerdict) -> str:
        self.steps += verdict.steps
        return verdict

    def command(self, sequence: int, answered: float, now: float) -> str:
        p = self.protocol
        if p.lockstep and self.steps == 0 and (start := p.lockstep_start(self.ready)) is not None:
            return self.step(start)
        verdict = p.command(sequence, answered, now, COMMAND_TIMEOUT, (sequence, answered), self.warn)
        if verdict.taken:
            self.taken.append((sequence, p.applied.sequence))
            if p.lockstep:
                return f"{verdict}: {self.step(p.commanded())}"
            self.command_at = now
        return verdict

    def play(self, event: tuple) -> str:
        kind, *args = event
        p = self.protocol
        if kind == "scheme":
            sequence, mask, now = args
            announced = p.announce(sequence, mask, None, self.warn)
            if announced.released is None:
                return announced.verdict
            return f"{announced.verdict}, then {self.command(announced.released[0], announced.released[1], now)}"
        if kind == "command":
            return self.command(*args)
        if kind == "tick":
            return self.step(
                p.tick(self.steps > 0 or self.ready, args[0], self.command_at, COMMAND_TIMEOUT, START_COMMANDS)
            )
        if kind == "watch":
            return self.step(p.watch(self.steps > 0, args[0], LOCKSTEP_TIMEOUT))
        self.ready = args[0]
        return "-"


def play(protocol: DriverProtocol, events: list[tuple]) -> list[str]:
    """The outcome of each event (see :class:`Case`)."""
    driver = Driver(protocol)
    return [driver.play(event) for event in events]


@pytest.mark.parametrize("case", CASES, ids=lambda case: case.name)
def test_the_table(case: Case):
    protocol = protocol_for(case.mode)
    assert play(protocol, case.events) == case.outcomes
    assert protocol.applied.sequence == case.applied


def test_an_early_command_whose_scheme_never_comes_is_dropped_and_counted():
    """A command under a fault-like sequence nobody announces is held early, then dropped and warned
    (counted on /diagnostics) once the commands have moved past its window."""
    protocol, warned = protocol_for("realtime"), []

    def warn(kind, message):
        warned.append(kind)

    assert protocol.command(5000, 1.0, 1.0, COMMAND_TIMEOUT, None, warn) == CommandVerdict.EARLY
    assert protocol.command(0, 1.01, 1.01, COMMAND_TIMEOUT, None, warn) == CommandVerdict.TAKEN and warned == []
    assert protocol.command(0, 1.2, 1.2, COMMAND_TIMEOUT, None, warn) == CommandVerdict.TAKEN
    assert warned == ["controller/commands/old_command"] and protocol.early is None


def test_a_dropped_command_is_warned_with_its_kind_and_why():
    protocol, warned = protocol_for("realtime"), []
    protocol.command(0, 1.0, 1.2, COMMAND_TIMEOUT, None, lambda kind, message: warned.append((kind, message)))
    protocol.command(5, 1.0, 1.0, COMMAND_TIMEOUT, None, lambda kind, message: warned.append((kind, message)))
    protocol.announce(1, "bad", None, lambda kind, message: warned.append((kind, message)))
    assert warned == [
        (
            "controller/commands/old_command",
            "command for the joint_states of 1.000 s dropped at 1.200 s (window 0.05 s)",
        ),
        ("controller/commands/wrong_sequence", "command for scheme sequence 5 dropped; applying sequence 0"),
        ("actuation_scheme/bad_scheme", "actuation_scheme ignored: bad: not a scheme"),
    ]


def test_the_verdicts_are_named_as_the_log_kinds():
    assert {CommandVerdict.OLD_COMMAND, CommandVerdict.WRONG_SEQUENCE} == {"old_command", "wrong_sequence"}
    assert SchemeVerdict.BAD_SCHEME == "bad_scheme"
    assert [v for v in CommandVerdict if v.taken] == [CommandVerdict.TAKEN, CommandVerdict.SWITCH]


def test_the_applied_scheme_carries_its_announcement():
    protocol = protocol_for("realtime")
    protocol.announce(3, "b", "the message", lambda kind, message: None)
    assert protocol.command(3, 1.0, 1.0, COMMAND_TIMEOUT, None, lambda kind, message: None) == CommandVerdict.SWITCH
    assert protocol.applied == Announcement(3, "b", "the message") and protocol.pending is None


events = st.lists(
    st.one_of(
        st.tuples(st.just("scheme"), st.integers(0, 4), st.sampled_from(["b", "c", "bad"]), st.just(1.0)),
        st.tuples(st.just("command"), st.integers(0, 4), st.sampled_from([1.0, 0.9]), st.just(1.0)),
        st.tuples(st.just("tick"), st.floats(1.0, 1.2)),
        st.tuples(st.just("listeners"), st.booleans()),
    ),
    max_size=40,
)


@given(events, st.sampled_from(["realtime", "lockstep"]))
def test_no_command_is_ever_taken_out_of_sequence(events, mode):
    """Any interleaving: a command is taken only under the scheme of its own sequence, and the
    scheme in force is always the initial one or an announced one."""
    driver = Driver(protocol_for(mode))
    announced = {0}
    for event in events:
        if event[0] == "scheme" and event[2] != "bad":
            announced.add(event[1])
        driver.play(event)
        assert driver.protocol.applied.sequence in announced
    assert all(sequence == applied for sequence, applied in driver.taken)


@given(st.lists(st.tuples(st.booleans(), st.floats(0.0, 0.2)), max_size=60))
def test_in_real_time_the_arms_are_never_free_before_control_is_established(steps):
    """Whatever the commands' timing: no step without a command before START_COMMANDS steps
    under one."""
    protocol, now, command_at, controlled = protocol_for("realtime"), 0.0, None, 0
    for commanded, gap in steps:
        now += gap
        if commanded:
            command_at = now
        verdict = protocol.tick(True, now, command_at, COMMAND_TIMEOUT, START_COMMANDS)
        if verdict in (StepVerdict.FREE, StepVerdict.SILENT):
            assert controlled >= START_COMMANDS
        controlled += verdict in (StepVerdict.CONTROLLED, StepVerdict.RESUMED)
        assert verdict != StepVerdict.WAIT


def test_a_step_is_worth_a_line_when_commands_stop_or_resume():
    """Lock-step: plain lines; real time: throttled and counted under their kinds (/diagnostics)."""
    lockstep, realtime = protocol_for("lockstep"), protocol_for("realtime")
    lines = {
        (mode, verdict): (line.kind, line.severity) if (line := p.step_line(verdict)) else None
        for mode, p in (("lockstep", lockstep), ("realtime", realtime))
        for verdict in StepVerdict
    }
    assert {key: value for key, value in lines.items() if value is not None} == {
        ("lockstep", StepVerdict.RESUMED): (None, "info"),
        ("lockstep", StepVerdict.SILENT): (None, "warn"),
        ("realtime", StepVerdict.RESUMED): ("recovered", "info"),
        ("realtime", StepVerdict.SILENT): ("stale_input", "warn"),
    }
    assert [v for v in StepVerdict if v.commanded] == [StepVerdict.CONTROLLED, StepVerdict.RESUMED]
