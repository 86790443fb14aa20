"""The controller's decisions around its law (controller_core.py): the stamp gate, the watchdog,
the scheme adopted at a cycle, the reference, eta by power.py's trapezoid, the lines at the edges.

:data:`CASES` is the table, as data: events and what each comes to. Any implementation of the
core (the compiled one planned next) is checked against it by replaying the events the way
:class:`Node` does, the node's way (nodes/controller.py).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.model.power import power_loss
from nao_coop_dynamics.runtime.controller_core import NO_JOINTS, ControllerCore
from nao_coop_kinematics.actuation import parse_joint_set
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.runtime.scheme_follower import SchemeFollower
from nao_coop_kinematics.schemes import SchemeError, SchemeTable

TABLE = SchemeTable(load_table2())
RATE, STALE_CYCLES, MAX_INPUT_AGE = 100.0, 3, 0.25  # the watchdog: stale after 0.03 s without a state
TOLERANCE = 0.006  # a reference holds this long past its last sample
NO_41 = "10100-10001"
TAU = {"regular": np.eye(10)[0], "saturated": np.eye(10)[0], "singular": np.zeros(10)}  # tau.tau: 1, 1, 0


class Case(NamedTuple):
    """Events, in order, and the outcome of each.

    Events (times in s): ``("reference", t)``: a reference sample for t, its value t in every
    entry; ``("scheme", mask, sequence)``: an ``actuation_scheme``; ``("state", t, now, steady,
    law)``: a joint_states of stamp t at the node's clock ``now`` and the steady clock ``steady``,
    the law's answer, if a cycle runs, ``"regular"``, ``"singular"`` (no torque) or
    ``"saturated"`` (joint ``j1`` clamped); ``("watch", steady)``: the watchdog's timer;
    ``("eta",)``: eta so far.

    Outcomes: a state's ``"dropped"``, ``"no reference"`` or ``"controlled"``; a watch's
    ``"nothing"`` or the stale status's message; ``"-"`` for a reference or a scheme taken,
    ``"ignored"`` for a scheme refused; ``"eta <value>"``. Each followed by ``" + "`` and the
    kinds of the lines it made, in order (``"plain"`` for a line of no kind).
    """

    name: str
    events: list[tuple]
    outcomes: list[str]


def references(*times: float) -> list[tuple]:
    return [("reference", t) for t in times]


CASES = [
    # ------------------------------------------------------------ the stamp gate and the reference
    Case(
        "a state in order with a reference is controlled",
        references(1.0, 1.02) + [("state", 1.0, 1.0, 10.0, "regular")],
        ["-", "-", "controlled"],
    ),
    Case("without a reference no torque: a status says so", [("state", 1.0, 1.0, 10.0, "regular")], ["no reference"]),
    Case(
        "a reference ends its tolerance after its last sample",
        references(1.0) + [("state", 1.005, 1.005, 10.0, "regular"), ("state", 1.01, 1.01, 10.01, "regular")],
        ["-", "controlled", "no reference"],
    ),
    Case(
        "a stale stamp is dropped, with its kind",
        references(1.0) + [("state", 1.0, 1.3, 10.0, "regular")],
        ["-", "dropped + joint_states/stale"],
    ),
    Case(
        "a stamp from the future is dropped",
        references(1.3) + [("state", 1.3, 1.0, 10.0, "regular")],
        ["-", "dropped + joint_states/from_the_future"],
    ),
    Case(
        "a stamp before the last one is dropped",
        references(1.0, 1.1) + [("state", 1.02, 1.02, 10.0, "regular"), ("state", 1.01, 1.02, 10.0, "regular")],
        ["-", "-", "controlled", "dropped + joint_states/out_of_order"],
    ),
    Case(
        "the same state again is controlled, and adds nothing to eta",
        references(1.0, 1.1) + [("state", 1.0, 1.0, 10.0, "regular"), ("state", 1.0, 1.0, 10.0, "regular"), ("eta",)],
        ["-", "-", "controlled", "controlled", "eta 0"],
    ),
    # ------------------------------------------------------------ eta: power.py's trapezoid
    Case(
        "eta is the trapezoid over the controlled cycles; a singular one's zero torque counts",
        references(1.0, 1.1)
        + [("state", 1.0, 1.0, 10.0, "regular"), ("state", 1.01, 1.01, 10.01, "singular"), ("eta",)]
        + [("state", 1.03, 1.03, 10.03, "regular"), ("eta",)],
        ["-", "-", "controlled", "controlled + singular", "eta 0.005", "controlled + singular_clear", "eta 0.015"],
    ),
    Case(
        "a cycle without a reference adds nothing to eta, and does not end its stretch",
        references(1.0)
        + [("state", 1.0, 1.0, 10.0, "regular"), ("state", 1.01, 1.01, 10.01, "regular")]
        + references(1.02)
        + [("state", 1.02, 1.02, 10.02, "regular"), ("eta",)],
        ["-", "controlled", "no reference", "-", "controlled", "eta 0.02"],
    ),
    Case(
        "time back with the clock: a restart; the reference starts again, eta carries on",
        references(5.0, 5.1)
        + [("state", 5.0, 5.0, 10.0, "regular"), ("state", 5.05, 5.05, 10.05, "regular"), ("eta",)]
        + [("state", 0.0, 0.0, 10.06, "regular")]
        + references(0.0, 0.1)
        + [("state", 0.01, 0.01, 10.07, "regular"), ("eta",), ("state", 0.02, 0.02, 10.08, "regular"), ("eta",)],
        ["-", "-", "controlled", "controlled", "eta 0.05", "no reference + plain"]
        + ["-", "-", "controlled", "eta 0.05", "controlled", "eta 0.06"],
    ),
    # ------------------------------------------------------------ the scheme
    Case(
        "a new scheme is adopted at the next cycle, its line at the cycle's end",
        references(1.0, 1.1)
        + [("scheme", NO_41, 1), ("state", 1.0, 1.0, 10.0, "regular"), ("state", 1.01, 1.01, 10.01, "regular")],
        ["-", "-", "-", "controlled + switch", "controlled"],
    ),
    Case(
        "the joints in force under a new sequence: adopted without a line",
        references(1.0) + [("scheme", "11100-00100", 1), ("state", 1.0, 1.0, 10.0, "regular")],
        ["-", "-", "controlled"],
    ),
    Case(
        "a scheme adopted at a cycle without a reference is logged too",
        [("scheme", NO_41, 1), ("state", 1.0, 1.0, 10.0, "regular")],
        ["-", "no reference + switch"],
    ),
    Case(
        "a scheme that cannot be parsed is ignored, with a line",
        references(1.0) + [("scheme", "1111", 1), ("state", 1.0, 1.0, 10.0, "regular")],
        ["-", "ignored + actuation_scheme/bad_scheme", "controlled"],
    ),
    Case(
        "a dropped state adopts nothing",
        [("scheme", NO_41, 1), ("state", 1.0, 1.3, 10.0, "regular")]
        + references(1.3)
        + [("state", 1.3, 1.3, 10.0, "regular")],
        ["-", "dropped + joint_states/stale", "-", "controlled + switch"],
    ),  # fmt: skip
    # ------------------------------------------------------------ the edges
    Case(
        "a singular pose: a line at its onset and at its clear",
        references(1.0, 1.1)
        + [("state", 1.0, 1.0, 10.0, "singular"), ("state", 1.01, 1.01, 10.01, "singular")]
        + [("state", 1.02, 1.02, 10.02, "regular")],
        ["-", "-", "controlled + singular", "controlled", "controlled + singular_clear"],
    ),
    Case(
        "a saturation: a line at its onset and at its clear",
        references(1.0, 1.1)
        + [("state", 1.0, 1.0, 10.0, "saturated"), ("state", 1.01, 1.01, 10.01, "saturated")]
        + [("state", 1.02, 1.02, 10.02, "regular")],
        ["-", "-", "controlled + saturation", "controlled", "controlled + saturation_clear"],
    ),
    Case(
        "a cycle without a reference leaves the edges as they were",
        references(1.0)
        + [("state", 1.0, 1.0, 10.0, "saturated"), ("state", 1.05, 1.05, 10.05, "regular")]
        + references(1.06)
        + [("state", 1.06, 1.06, 10.06, "regular")],
        ["-", "controlled + saturation", "no reference", "-", "controlled + saturation_clear"],
    ),
    Case(
        "the scheme's line comes before the edges'",
        references(1.0) + [("scheme", NO_41, 1), ("state", 1.0, 1.0, 10.0, "saturated")],
        ["-", "-", "controlled + switch, saturation"],
    ),
    # ------------------------------------------------------------ the watchdog
    Case("before the first torque the watch says nothing", [("watch", 100.0)], ["nothing"]),
    Case(
        "no torque yet (no reference): the watch says nothing",
        [("state", 1.0, 1.0, 10.0, "regular"), ("watch", 100.0)],
        ["no reference", "nothing"],
    ),
    Case(
        "stale after stale_cycles periods: one line, a status at every watch; recovered at the next state",
        references(1.0, 1.1)
        + [("state", 1.0, 1.0, 10.0, "regular"), ("watch", 10.02), ("watch", 10.045), ("watch", 10.055)]
        + [("state", 1.06, 1.06, 10.06, "regular"), ("watch", 10.07), ("state", 1.07, 1.07, 10.07, "regular")],
        [
            "-",
            "-",
            "controlled",
            "nothing",
            "no joint_states for 4 cycles + stale_input",
            "no joint_states for 5 cycles",
        ]
        + ["controlled + recovered", "nothing", "controlled"],
    ),
    Case(
        "a dropped state does not feed the watchdog",
        references(1.0, 1.1)
        + [("state", 1.0, 1.0, 10.0, "regular"), ("state", 1.0, 1.5, 10.02, "regular"), ("watch", 10.045)],
        ["-", "-", "controlled", "dropped + joint_states/stale", "no joint_states for 4 cycles + stale_input"],
    ),
    Case(
        "a state coming back without a reference is recovered input all the same",
        references(1.0)
        + [("state", 1.0, 1.0, 10.0, "regular"), ("watch", 10.045), ("state", 1.05, 1.05, 10.05, "regular")],
        ["-", "controlled", "no joint_states for 4 cycles + stale_input", "no reference + recovered"],
    ),
    # ------------------------------------------------------------ fault switches (a multiple of 1000)
    Case(
        "a fault switch is adopted and what is announced below it ignored, with a line",
        references(1.0) + [("scheme", NO_41, 1000), ("scheme", "11100-00100", 5), ("state", 1.0, 1.0, 10.0, "regular")],
        ["-", "-", "- + actuation_scheme/superseded", "controlled + switch"],
    ),
    Case(
        "a mask that cannot be parsed under a fault sequence is ignored and sets no floor",
        references(1.0) + [("scheme", "1111", 1000), ("scheme", NO_41, 5), ("state", 1.0, 1.0, 10.0, "regular")],
        ["-", "ignored + actuation_scheme/bad_scheme", "-", "controlled + switch"],
    ),
]


def new_core(emit) -> ControllerCore:
    follower = SchemeFollower(TABLE, TABLE.parse("4"))
    return ControllerCore(follower, RATE, STALE_CYCLES, MAX_INPUT_AGE, emit)


class Node:
    """The events replayed on a core as nodes/controller.py does: begin, the law, eta, end."""

    def __init__(self) -> None:
        self.lines: list[LogLine] = []
        self.core = new_core(self.lines.append)
        self.controlled: list[tuple[float, np.ndarray]] = []  # (t, tau) of each torque commanded

    def state(self, t: float, now: float, steady: float, law: str) -> str:
        core = self.core
        if not core.begin(t, now, steady, TOLERANCE):
            return "dropped"
        if core.sample is None:
            core.end(False)
            return "no reference"
        core.power.add(t, TAU[law])
        self.controlled.append((t, TAU[law]))
        core.end(True, law == "singular", ["j1"] if law == "saturated" else NO_JOINTS)
        return "controlled"

    def event(self, event: tuple) -> str:
        kind, *args = event
        core = self.core
        if kind == "reference":
            core.reference.add(args[0], np.full((3, 10), args[0]))
            return "-"
        if kind == "scheme":
            before = len(self.lines)
            core.offer(*args)
            return "ignored" if any(x.kind == "actuation_scheme/bad_scheme" for x in self.lines[before:]) else "-"
        if kind == "state":
            return self.state(*args)
        if kind == "watch":
            return core.watch(args[0]) or "nothing"
        return f"eta {core.power.eta:.6g}"

    def play(self, event: tuple) -> str:
        """The outcome of one event (see :class:`Case`)."""
        before = len(self.lines)
        outcome = self.event(event)
        kinds = [line.kind or "plain" for line in self.lines[before:]]
        return outcome + (f" + {', '.join(kinds)}" if kinds else "")


@pytest.mark.parametrize("case", CASES, ids=lambda case: case.name)
def test_the_table(case: Case):
    node = Node()
    assert [node.play(event) for event in case.events] == case.outcomes


def texts(events: list[tuple]) -> list[tuple[str | None, Severity, str]]:
    node = Node()
    for event in events:
        node.play(event)
    return [(line.kind, line.severity, line.text) for line in node.lines]


def scheme_error(mask: str) -> str:
    """What Table 2 says of a mask it cannot parse."""
    with pytest.raises(SchemeError) as error:
        parse_joint_set(TABLE, mask)
    return str(error.value)


def test_the_lines_are_worded_as_the_node_logged_them():
    """Their kinds are the counters on /diagnostics; the texts are the log lines."""
    assert texts(
        references(1.0, 1.1)
        + [("state", 1.0, 1.3, 10.0, "regular"), ("state", 1.0, 1.0, 10.0, "regular"), ("scheme", "1111", 1)]
        + [("scheme", NO_41, 1), ("state", 1.01, 1.01, 10.01, "singular"), ("state", 1.02, 1.02, 10.02, "saturated")]
        + [("state", 1.03, 1.03, 10.03, "regular"), ("watch", 10.07), ("state", 1.08, 1.08, 10.08, "regular")]
        + [("state", 0.0, 0.0, 10.09, "regular")]
    ) == [
        (
            "joint_states/stale",
            Severity.WARN,
            "joint_states dropped: joint_states stamp 1.000 s is 0.300 s from the node's clock 1.300 s "
            "(max_input_age 0.25 s)",
        ),
        (
            "actuation_scheme/bad_scheme",
            Severity.WARN,
            f"actuation_scheme ignored: {scheme_error('1111')}",
        ),
        ("switch", Severity.INFO, f"scheme {TABLE.parse(NO_41)} adopted (sequence 1)"),
        ("singular", Severity.WARN, f"singular configuration for {TABLE.parse(NO_41)}: no torque commanded"),
        ("singular_clear", Severity.INFO, f"regular again under {TABLE.parse(NO_41)}: torque commanded"),
        ("saturation", Severity.WARN, "peak torque reached on j1: the command is clamped"),
        ("saturation_clear", Severity.INFO, "no motor at its peak torque any more"),
        (
            "stale_input",
            Severity.WARN,
            "no joint_states for 4 cycles: no torque commanded until they come back",
        ),
        ("recovered", Severity.INFO, "joint_states are back: control resumes"),
        (None, Severity.INFO, "time went back to 0.000 s with the clock: the driver restarted"),
    ]


def test_the_singular_status_message_is_the_line():
    core = new_core(lambda line: None)
    assert core.singular_text == f"singular configuration for {TABLE.parse('4')}: no torque commanded"


def test_the_sequence_known_counts_a_fault_switch_only_once_its_mask_parses():
    core = new_core(lambda line: None)
    core.offer("1111", 2000)  # refused: no floor, nothing known above what was
    assert core.known_sequence == 0 and core.follower.fault_floor == 0
    core.offer(NO_41, 1000)
    assert core.known_sequence == 1000 and core.follower.fault_floor == 1000


def test_a_cycle_gives_the_reference_for_its_time():
    node = Node()
    for event in references(1.0, 1.01, 1.02) + [("state", 1.015, 1.015, 10.0, "regular")]:
        node.play(event)
    np.testing.assert_allclose(node.core.sample, np.full((3, 10), 1.015))


# ---------------------------------------------------------------- properties

steps = st.lists(
    st.tuples(
        st.sampled_from([0.0, 0.01, 0.013, -0.02]),  # the stamp's step from the last (back: dropped)
        st.sampled_from(["regular", "singular", "saturated"]),
        st.floats(-3.0, 3.0),  # the torque's scale
        st.booleans(),  # a stale stamp (dropped)
    ),
    max_size=60,
)


@given(steps)
def test_eta_is_power_loss_over_the_controlled_cycles(steps):
    """Whatever the stamps (repeated, back, stale): eta is power.py's power_loss over the cycles
    that commanded a torque, and never decreases."""
    node, t, clock, etas = Node(), 1.0, 1.0, [0.0]
    core = node.core
    core.reference.add(0.0, np.zeros((3, 10)))
    core.reference.add(100.0, np.zeros((3, 10)))
    for step, law, scale, stale in steps:
        t = t + step
        clock = max(clock, t)  # the node's clock never goes back: a stamp back is out of order
        if core.begin(t, clock + (1.0 if stale else 0.0), 10.0 + clock, TOLERANCE) and core.sample is not None:
            tau = TAU["singular"] if law == "singular" else TAU[law] * scale
            core.power.add(t, tau)
            node.controlled.append((t, tau))
            core.end(True, law == "singular", ["j1"] if law == "saturated" else NO_JOINTS)
        etas.append(core.power.eta)
    if len(node.controlled) > 1:
        times, taus = np.array([c[0] for c in node.controlled]), np.array([c[1] for c in node.controlled])
        assert np.isclose(node.core.power.eta, power_loss(times, taus), rtol=1e-12, atol=1e-15)
    else:
        assert node.core.power.eta == 0.0
    assert all(b >= a for a, b in zip(etas, etas[1:]))
    assert [c[0] for c in node.controlled] == sorted(c[0] for c in node.controlled)  # in order: none went back


events = st.lists(
    st.one_of(
        st.tuples(st.just("reference"), st.floats(0.0, 2.0)),
        st.tuples(st.just("scheme"), st.sampled_from([NO_41, "4", "1111"]), st.integers(0, 3)),
        st.tuples(
            st.just("state"),
            st.floats(0.0, 2.0),
            st.floats(0.0, 2.0),
            st.floats(10.0, 10.5),
            st.sampled_from(["regular", "singular", "saturated"]),
        ),
        st.tuples(st.just("watch"), st.floats(10.0, 11.0)),
    ),
    max_size=50,
)
ONSETS = {"singular": "singular_clear", "saturation": "saturation_clear", "stale_input": "recovered"}


@given(events)
def test_each_onset_has_one_line_and_its_clear_follows_before_the_next(events):
    """Any interleaving: the edge lines of a condition alternate, onset first; a warning is an onset
    or a dropped input, never a clear; every line has a kind but a restart's."""
    node = Node()
    for event in events:
        node.play(event)
    for onset, clear in ONSETS.items():
        kinds = [line.kind for line in node.lines if line.kind in (onset, clear)]
        assert kinds == [onset, clear] * (len(kinds) // 2) + [onset] * (len(kinds) % 2)
    for line in node.lines:
        if line.severity == Severity.WARN:
            assert line.kind in ONSETS or "/" in line.kind
        if line.kind is None:
            assert line.text.startswith("time went back to")
