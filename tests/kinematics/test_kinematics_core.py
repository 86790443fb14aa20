"""The kinematics node's cycle without ROS (runtime/kinematics_core.py).

:data:`CASES` is the core as data, event -> outcome, run through :func:`run_case`: a state
("state", t, now) gives ("dropped",) or ("cycle", samples due, passive solve: None / valid /
invalid), an announcement ("scheme", mask, sequence) gives the follower's Offer (None: a bad
mask); each outcome also lists the kinds (or texts' starts) of the lines emitted meanwhile.
"""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.planning.recovery import TrackingMonitor
from nao_coop_kinematics.runtime.kinematics_chain import nao_chain
from nao_coop_kinematics.runtime.kinematics_core import KinematicsCore
from nao_coop_kinematics.runtime.scheme_follower import Offer, SchemeFollower
from nao_coop_kinematics.schemes import SchemeTable

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
CONFIG = load_robot_config()
TABLE = SchemeTable(load_table2())
Q_GRASP = CONFIG.from_nao(np.array(GRASP_NAO))
SETTINGS = {
    "singularity_margin": 1e-2,
    "max_goal_duration": 30.0,
    "auto_scheme": False,
    "auto_search_time": 0.1,
    "recover_threshold": 0.1,
    "recover_speed": 0.5,
}
M4, M41 = TABLE.parse("4").mask, TABLE.parse("41").mask
# the chain and its census, the same for every core: built once (the census takes seconds)
CHAIN = nao_chain(CONFIG, GRASP_NAO)


def core(scheme: str = "4", passive_rate: float = 0.0, lines: list | None = None) -> KinematicsCore:
    """A core at 100 Hz, 2 samples ahead, no demo, max_input_age 0.5 s; its lines go to ``lines``."""
    follower = SchemeFollower(TABLE, TABLE.parse(scheme))
    out = [] if lines is None else lines
    return KinematicsCore(
        CONFIG,
        follower,
        CHAIN,
        100.0,
        2,
        passive_rate,
        TrackingMonitor(0.1, 3),
        0.5,
        SETTINGS.get,
        lambda: 0.0,
        lambda: True,
        ([0.1, 0.0, 0.0, 0.0], 0.5, 0),
        out.append,
    )


CASES = [
    {
        "name": "the first state starts the stream: the samples up to lookahead due, the passive joints solved",
        "events": [("state", 1.0, 1.0)],
        "outcomes": [(("cycle", 3, "valid"), ())],
    },
    {
        "name": "the next step makes one more sample due",
        "events": [("state", 1.0, 1.0), ("state", 1.01, 1.01)],
        "outcomes": [(("cycle", 3, "valid"), ()), (("cycle", 1, "valid"), ())],
    },
    {
        "name": "a stale state and one from the future are dropped with a line each",
        "events": [("state", 1.0, 2.0), ("state", 3.0, 2.0)],
        "outcomes": [(("dropped",), ("joint_states/stale",)), (("dropped",), ("joint_states/from_the_future",))],
    },
    {
        "name": "a state before the last one is dropped: out of order",
        "events": [("state", 1.0, 1.0), ("state", 0.9, 1.0)],
        "outcomes": [(("cycle", 3, "valid"), ()), (("dropped",), ("joint_states/out_of_order",))],
    },
    {
        "name": "time going back with the clock starts the reference again",
        "events": [("state", 1.0, 1.0), ("state", 0.1, 0.1)],
        "outcomes": [(("cycle", 3, "valid"), ()), (("cycle", 3, "valid"), ("time went back to 0.100 s",))],
    },
    {
        "name": "passive_rate: one solve per slot of measured time",
        "core": {"passive_rate": 10.0},
        "events": [("state", 1.0, 1.0), ("state", 1.05, 1.05), ("state", 1.1, 1.1)],
        "outcomes": [(("cycle", 3, "valid"), ()), (("cycle", 5, None), ()), (("cycle", 5, "valid"), ())],
    },
    {
        "name": "a singular scheme: the passive joints are never valid, a warning each time",
        "core": {"scheme": "14"},
        "events": [("state", 1.0, 1.0)],
        "outcomes": [(("cycle", 3, "invalid"), ("singular",))],
    },
    {
        "name": "a scheme announced is pending until the next state; the same sequence again is current",
        "events": [("scheme", M41, 1), ("scheme", M41, 0), ("state", 1.0, 1.0)],
        "outcomes": [(Offer.PENDING, ()), (Offer.CURRENT, ()), (("cycle", 3, "valid"), ())],
    },
    {
        "name": "a mask that cannot be parsed is ignored with a line",
        "events": [("scheme", "1111", 7)],
        "outcomes": [(None, ("actuation_scheme/bad_scheme",))],
    },
    {
        "name": "below a fault switch an announcement is ignored with a line, and so is a bad mask",
        "events": [("scheme", M41, 3000), ("scheme", M4, 2), ("scheme", "1111", 5), ("scheme", M4, 3001)],
        "outcomes": [
            (Offer.PENDING, ()),
            (Offer.SUPERSEDED, ("actuation_scheme/superseded",)),
            (Offer.SUPERSEDED, ("actuation_scheme/superseded",)),
            (Offer.PENDING, ()),
        ],
    },
]


def run_case(case: dict) -> tuple[KinematicsCore, list]:
    """The case's events through a fresh core: each (outcome, its lines' kinds or text starts)."""
    lines: list = []
    c = core(**case.get("core", {}), lines=lines)
    got = []
    for event in case["events"]:
        before = len(lines)
        if event[0] == "scheme":
            outcome = c.offer(event[1], event[2])
        else:
            t, now = event[1], event[2]
            start = c.start(t, now)
            if start is None:
                outcome = ("dropped",)
            else:
                lines.extend(start.lines)
                samples = c.due(t)
                solved = c.passive(t, Q_GRASP, np.zeros(10))
                lines.extend(c.end(t, Q_GRASP).lines)
                passive = None if solved is None else ("valid" if solved.valid else "invalid")
                outcome = ("cycle", len(samples), passive)
        texts = tuple(line.kind or line.text for line in lines[before:])
        got.append((outcome, texts))
    return c, got


@pytest.mark.parametrize("case", CASES, ids=[case["name"] for case in CASES])
def test_case(case):
    _, got = run_case(case)
    expected = case["outcomes"]
    assert len(got) == len(expected)
    for (outcome, texts), (want, want_texts) in zip(got, expected):
        assert outcome == want
        assert len(texts) == len(want_texts) and all(t.startswith(w) for t, w in zip(texts, want_texts)), texts


def test_a_sample_carries_the_closure_figures_of_its_configuration():
    c = core()
    c.start(1.0, 1.0)
    samples = c.due(1.0)
    assert [s.stamp for s in samples] == pytest.approx([1.0, 1.01, 1.02])
    for s in samples:  # at rest at the grasp: closed, away from the scheme's singularity
        assert np.allclose(s.q, Q_GRASP) and not s.qd.any() and not s.qdd.any()
        assert s.residual == c.kernel.residual(s.q) and s.sigma == c.kernel.sigma(s.q, c.follower.scheme)
    assert c.actuated_flags() == [j in TABLE.parse("4").actuated for j in range(10)]


def test_a_scheme_is_adopted_at_the_cycle_start_and_the_valid_solve_warms_the_next():
    c = core()
    c.offer(M41, 1)
    assert c.follower.sequence == 0
    c.start(1.0, 1.0)
    assert c.follower.sequence == 1 and c.follower.scheme == TABLE.parse("41") and c.switched
    solved = c.passive(1.0, Q_GRASP, np.zeros(10))
    assert solved.valid and np.array_equal(c.q_solved, solved.state.q)
    assert not c.end(1.0, Q_GRASP).lines  # adopted at the reference: nothing to recover
