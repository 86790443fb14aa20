"""The simulated driver's decisions around its plant (runtime/driver_core.py).

:data:`CASES` is the core as data, event -> reaction, on a recording stand-in for the stepper:
("announce", sequence, mask, now), ("command", sequence, answered, now, ready), ("tick", steady,
ready), ("watch", steady). Each reaction is written as (the sequence just applied or None, the
state published, on /clock too, steps taken so far, the lines' kinds or texts' starts).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from nao_coop_dynamics.runtime.driver_core import DriverCore, Incoming
from nao_coop_dynamics.runtime.driver_protocol import Announcement, DriverProtocol
from nao_coop_kinematics.actuation import parse_joint_set
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.schemes import SchemeTable

CONFIG = load_robot_config()
NAMES = list(CONFIG.joint_names)
TABLE = SchemeTable(load_table2())
M4, M41 = TABLE.parse("4").mask, TABLE.parse("41").mask
SETTINGS = {
    "command_timeout": 0.05,
    "start_commands": 2,
    "lockstep_timeout": 1.0,
    "stale_damping": 0.05,
    "free_substep": 0.001,
    "runaway_speed": 20.0,
    "joint_stops": True,
}


class Stepper:
    """Records what the core asks of the plant: the scheme set, each step's torque."""

    def __init__(self):
        self.plant = SimpleNamespace(schemes=[], set_scheme=lambda actuated: self.plant.schemes.append(actuated))
        self.step_count, self.torques = 0, []

    def step(self, tau, damping, free_substep, runaway_speed, joint_stops):
        self.step_count += 1
        self.torques.append(tau)
        lines = ((True, "joint_stop", "held at the stop"),) if tau is not None and tau[0] > 1.0 else ()
        return SimpleNamespace(lines=lines)

    def motor_torque(self, effort_nao, actuated):
        tau = np.zeros(10)
        tau[list(actuated)] = np.asarray(effort_nao)[list(actuated)]
        return tau


def core(lockstep: bool, lines: list) -> DriverCore:
    scheme = TABLE.parse("4")
    protocol = DriverProtocol(
        Announcement(0, scheme, SimpleNamespace(mask=scheme.mask)),
        lambda mask: parse_joint_set(TABLE, mask),
        lockstep,
        0.01,
    )
    return DriverCore(protocol, Stepper(), NAMES, SETTINGS.get, lines.append, 0.0)


def command(sequence: int, answered: float, effort: float = 0.1, names=NAMES) -> Incoming:
    return Incoming(list(names), [effort] * len(names), answered, sequence)


CASES = [
    {
        "name": "real time: a command is kept, the timer steps under it once control is established",
        "lockstep": False,
        "events": [("command", 0, 1.0, 1.0, True), ("tick", 1.0, True), ("tick", 1.01, True)],
        "reactions": [(None, False, False, 0, ()), (None, True, True, 1, ()), (None, True, True, 2, ())],
    },
    {
        "name": "real time: before every participant listens nothing happens; before control the state is held",
        "lockstep": False,
        "events": [("tick", 1.0, False), ("tick", 1.01, True)],
        "reactions": [(None, False, False, 0, ()), (None, True, True, 0, ())],
    },
    {
        "name": "real time: commands stop after control: damping alone, one line, then a line when they resume",
        "lockstep": False,
        "events": [
            ("command", 0, 1.0, 1.0, True),
            ("tick", 1.0, True),
            ("tick", 1.01, True),
            ("tick", 1.2, True),
            ("tick", 1.21, True),
            ("command", 0, 1.3, 1.3, True),
            ("tick", 1.3, True),
        ],
        "reactions": [
            (None, False, False, 0, ()),
            (None, True, True, 1, ()),
            (None, True, True, 2, ()),
            (None, True, True, 3, ("stale_input",)),
            (None, True, True, 4, ()),
            (None, False, False, 4, ()),
            (None, True, True, 5, ("recovered",)),
        ],
    },
    {
        "name": "a command with a name missing is dropped whole, with a line",
        "lockstep": False,
        "events": [("command_names", 0, 1.0, 1.0, NAMES[:-1])],
        "reactions": [(None, False, False, 0, ("controller/commands/missing_names",))],
    },
    {
        "name": "a command answering an old state, or for another scheme, is dropped with a line",
        "lockstep": False,
        "events": [("command", 0, 1.0, 1.2, True), ("command", 7, 1.0, 1.0, True)],
        "reactions": [
            (None, False, False, 0, ("controller/commands/old_command",)),
            (None, False, False, 0, ("controller/commands/wrong_sequence",)),
        ],
    },
    {
        "name": "an announced scheme is applied by its first command: the plant switches, a line, announced",
        "lockstep": False,
        "events": [("announce", 1, M41, 1.0), ("command", 1, 1.0, 1.0, True)],
        "reactions": [(None, False, False, 0, ()), (1, False, False, 0, ("applied scheme",))],
    },
    {
        "name": "an early command is held, then taken when its scheme is announced",
        "lockstep": True,
        "events": [("command", 0, 0.0, 0.0, True), ("command", 1, 0.0, 0.0, True), ("announce", 1, M41, 0.0)],
        "reactions": [(None, True, True, 0, ()), (None, False, False, 0, ()), (1, True, True, 1, ("applied scheme",))],
    },
    {
        "name": "lock-step: the first command offers the state again once all listen, then each command is a step",
        "lockstep": True,
        "events": [("command", 0, 0.0, 0.0, False), ("command", 0, 0.0, 0.0, True), ("command", 0, 0.0, 0.0, True)],
        "reactions": [(None, False, False, 0, ()), (None, True, True, 0, ()), (None, True, True, 1, ())],
    },
    {
        "name": "lock-step: the step's lines are emitted",
        "lockstep": True,
        "events": [("command", 0, 0.0, 0.0, True), ("command_effort", 0, 0.0, 0.0, 2.0)],
        "reactions": [(None, True, True, 0, ()), (None, True, True, 1, ("joint_stop",))],
    },
    {
        "name": "lock-step: the watch offers the state again, then steps without a command after the timeout",
        "lockstep": True,
        "events": [("watch", 0.05), ("watch", 0.2), ("command", 0, 0.0, 0.0, True), ("command", 0, 0.0, 0.0, True)]
        + [("watch", 0.05), ("watch", 1.2)],
        "reactions": [
            (None, False, False, 0, ()),
            (None, True, True, 0, ()),
            (None, True, True, 0, ()),
            (None, True, True, 1, ()),
            (None, False, False, 1, ()),
            (None, True, True, 2, ("no command from the controller",)),
        ],
    },
]


def run_case(case: dict) -> tuple[DriverCore, list]:
    lines: list = []
    c = core(case["lockstep"], lines)
    got = []
    for event in case["events"]:
        before, kind = len(lines), event[0]
        if kind == "announce":
            reaction = c.announce(event[1], event[2], SimpleNamespace(mask=event[2]), event[3], event[3], True)
        elif kind == "command":
            reaction = c.command(command(event[1], event[2]), event[3], event[3], event[4])
        elif kind == "command_names":
            reaction = c.command(command(event[1], event[2], names=event[4]), event[3], event[3], True)
        elif kind == "command_effort":
            reaction = c.command(command(event[1], event[2], effort=event[4]), event[3], event[3], True)
        elif kind == "tick":
            reaction = c.tick(event[2], event[1])
        else:
            reaction = c.watch(event[1])
        applied = None if reaction.applied is None else reaction.applied.sequence
        texts = tuple(line.kind or line.text for line in lines[before:])
        got.append((applied, reaction.publish, reaction.clock, c.stepper.step_count, texts))
    return c, got


@pytest.mark.parametrize("case", CASES, ids=[case["name"] for case in CASES])
def test_case(case):
    _, got = run_case(case)
    expected = case["reactions"]
    assert len(got) == len(expected)
    for reaction, want in zip(got, expected):
        assert reaction[:4] == want[:4], (reaction, want)
        assert len(reaction[4]) == len(want[4]) and all(t.startswith(w) for t, w in zip(reaction[4], want[4]))


def test_a_switch_sets_the_plant_and_the_torques_go_to_the_new_scheme_only():
    c, _ = run_case(CASES[6])
    assert c.stepper.plant.schemes == [TABLE.parse("41").actuated]
    tau = c.stepper.torques[-1]
    assert set(np.flatnonzero(tau)) == set(TABLE.parse("41").actuated)


def test_real_time_round_trips_are_recorded_and_lock_step_ones_are_not():
    for lockstep, count in ((False, 1), (True, 0)):
        c = core(lockstep, [])
        c.command(command(0, 1.0), 1.002, 1.002, True)
        assert c.round_trips.count == count
