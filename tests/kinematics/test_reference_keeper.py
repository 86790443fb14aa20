"""The kinematics node's reference decisions (runtime/reference_keeper.py).

:data:`CASES` is the keeper as data, event -> outcome: any implementation (the compiled one
planned next) is run against it through :func:`run_case`. Each outcome is written as
(the log lines' kinds or texts' starts, the plan changed, the scheme of a switch requested).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.planning.recovery import TrackingMonitor
from nao_coop_kinematics.planning.reference_streamer import ReferenceStreamer
from nao_coop_kinematics.runtime.kinematics_chain import KinematicsChain
from nao_coop_kinematics.runtime.reference_keeper import NOTHING, ReferenceKeeper
from nao_coop_kinematics.runtime.scheme_follower import SchemeFollower
from nao_coop_kinematics.schemes import SchemeTable

GRASP_NAO = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])  # config/suite.yaml
CONFIG = load_robot_config()
TABLE = SchemeTable(load_table2())
Q_GRASP = CONFIG.from_nao(GRASP_NAO)
GRASPED = with_grasp(build_model(CONFIG), Q_GRASP, None)
KERNEL, CHAIN = ClosureKernel(GRASPED), ClosedChain(GRASPED)
# the cooperative candidate: scheme 4 alone (a crossing's search stays short)
CANDIDATES = KinematicsChain(
    KERNEL, lambda q, s: "regular", [TABLE.parse("4")], None, Q_GRASP, CONFIG.lower_mdh, CONFIG.upper_mdh,
    ClosureKernel(GRASPED),
)  # fmt: skip
SETTINGS = {
    "singularity_margin": 1e-2,
    "max_goal_duration": 30.0,
    "auto_scheme": False,
    "auto_search_time": 2.0,
    "recover_threshold": 0.1,
    "recover_speed": 0.5,
}


def keeper(scheme: str = "4", ready: bool = True, moves: int = 0, **settings) -> ReferenceKeeper:
    """A keeper at 100 Hz, 2 samples ahead, under ``scheme``, the cooperative candidate scheme 4."""
    values = {**SETTINGS, **settings}
    follower, monitor = SchemeFollower(TABLE, TABLE.parse(scheme)), TrackingMonitor(0.1, 3)
    stream = ReferenceStreamer(Q_GRASP, 0.01, 2)
    demo = ([0.1, 0.0, 0.0, 0.0], 0.5, moves)
    return ReferenceKeeper(CONFIG, CANDIDATES, stream, follower, monitor, values.get, lambda: 0.0, lambda: ready, demo)


def goal_point(offset: float = 0.05, duration: float = 1.0):
    """Every joint named, the first one ``offset`` off the grasp (NAO angles)."""
    return list(CONFIG.joint_names), ((GRASP_NAO + offset * np.eye(10)[0]).tolist(), duration)


NAMES, POINT = goal_point()

# Events: ("state", t) (begin_cycle, then watch at the grasp), ("state_at", t, offset) (the
# actuated joints `offset` off, the chain closed), ("restart", t), ("goal", names, point), ("no_points",),
# ("hold",), ("answer", ok) (to the last switch requested). "scheme 14" is singular at the grasp.
# The first state plans the demo (``moves`` moves, none by default): the plan changes.
CASES = [
    {
        "name": "the first state plans the demo",
        "keeper": {"moves": 2},
        "events": [("state", 1.0)],
        "outcomes": [((), True, None)],
    },
    {
        "name": "a demo that cannot be planned is refused with an error",
        "keeper": {"scheme": "14", "moves": 2},
        "events": [("state", 1.0)],
        "outcomes": [(("error:demo trajectory refused",), False, None)],
    },
    {
        "name": "time going back starts the stream again",
        "keeper": {},
        "events": [("state", 5.0), ("restart", 0.0)],
        "outcomes": [((), True, None), (("time went back to 0.000 s",), True, None)],
    },
    {
        "name": "a goal without points, or with unknown joints, is invalid",
        "keeper": {},
        "events": [("no_points",), ("goal", ["nope"], ([0.0], 1.0))],
        "outcomes": [
            (("kinematics/joint_trajectory/invalid",), False, None),
            (("kinematics/joint_trajectory/invalid",), False, None),
        ],
    },
    {
        "name": "a goal the active scheme follows is accepted",
        "keeper": {},
        "events": [("state", 1.0), ("goal", NAMES, POINT)],
        "outcomes": [((), True, None), (("joint_trajectory accepted: 1.00 s from t = 1.01 s",), True, None)],
    },
    {
        "name": "a goal the active scheme cannot follow is refused without the automatic mode",
        "keeper": {"scheme": "14"},
        "events": [("goal", NAMES, POINT)],
        "outcomes": [(("kinematics/joint_trajectory/unplannable",), False, None)],
    },
    {
        "name": "with the automatic mode, a switch to a scheme that follows it is requested, then accepted",
        "keeper": {"scheme": "14", "auto_scheme": True},
        "events": [("goal", NAMES, POINT), ("answer", True)],
        "outcomes": [
            (("joint_trajectory: not followable under",), False, "11100-00100"),
            (("joint_trajectory accepted under 11100-00100",), True, None),
        ],
    },
    {
        "name": "a refused switch and no candidate left: the goal is refused, naming the refusal",
        "keeper": {"scheme": "14", "auto_scheme": True},
        "events": [("goal", NAMES, POINT), ("answer", False)],
        "outcomes": [
            (("joint_trajectory: not followable under",), False, "11100-00100"),
            (("kinematics/joint_trajectory/unplannable",), False, None),
        ],
    },
    {
        "name": "no scheme manager: the goal is refused",
        "keeper": {"scheme": "14", "auto_scheme": True, "ready": False},
        "events": [("goal", NAMES, POINT)],
        "outcomes": [(("kinematics/joint_trajectory/unplannable",), False, None)],
    },
    {
        "name": "a hold before any state is refused; after one the reference holds",
        "keeper": {},
        "events": [("hold",), ("state", 1.0), ("hold",)],
        "outcomes": [
            (False, "no joint_states yet: nothing to hold", ((), False, None)),
            ((), True, None),
            (True, "holding at the measured pose under 11100-00100", (("recovery/hold",), True, None)),
        ],
    },
    {
        "name": "tracking lost for 3 cycles in a row: re-planned from the measured state",
        "keeper": {},
        "events": [("state", 1.0), ("state_at", 1.01, 0.2), ("state_at", 1.02, 0.2), ("state_at", 1.03, 0.2)],
        "outcomes": [
            ((), True, None),
            ((), False, None),
            ((), False, None),
            (("recovery/planning", "recovery/replanned"), True, None),
        ],
    },
]


def summary(outcome) -> tuple:
    """(each line's kind, or its severity and the start of its text; the plan changed; the scheme requested)."""
    lines = []
    for line in outcome.lines:
        if line.kind is not None:
            lines.append(line.kind)
        else:
            lines.append(("error:" if line.severity == "error" else "") + line.text)
    return tuple(lines), outcome.plan_changed, outcome.request.scheme.mask if outcome.request else None


def state(k: ReferenceKeeper, t: float, offset: float = 0.0, restarted: bool = False):
    act = k.follower.scheme.actuated
    q = CHAIN.solve_positions(k.follower.scheme, Q_GRASP[act] + offset, Q_GRASP).q if offset else Q_GRASP
    switched, outcome = k.begin_cycle(t, restarted)
    k.stream.due(t)
    return outcome.then(k.watch(t, q, switched))


def planned(k: ReferenceKeeper, outcome):
    """The outcome followed by its recovery plan's, computed at once (the node's worker does it
    off the cycle: runtime/plan_worker.py)."""
    if outcome.recovery is None:
        return outcome
    return outcome.then(k.recovered(outcome.recovery, outcome.recovery.plan()))


def run_case(k: ReferenceKeeper, events) -> list:
    """Feed ``events`` to ``k``; each event's outcome (see :func:`summary`)."""
    outcomes, pending = [], None
    for kind, *args in events:
        if kind == "state":
            outcome = state(k, args[0])
        elif kind == "state_at":
            outcome = state(k, args[0], args[1])
        elif kind == "restart":
            outcome = state(k, args[0], restarted=True)
        elif kind == "goal":
            outcome = k.goal(args[0], args[1])
        elif kind == "no_points":
            outcome = k.goal(NAMES, None)
        elif kind == "hold":
            ok, message, outcome = k.hold()
            outcomes.append((ok, message, summary(outcome)))
            continue
        else:
            outcome = k.answered(pending.search, pending.request, args[0], "switched" if args[0] else "refused: no")
        pending = outcome if outcome.request is not None else pending
        outcomes.append(summary(planned(k, outcome)))
    return outcomes


def starts(actual, expected) -> bool:
    """Outcomes equal, a line's text matched by its start."""
    if isinstance(expected, tuple) and expected and isinstance(expected[0], str) and isinstance(actual, tuple):
        return len(actual) == len(expected) and all(a.startswith(e) for a, e in zip(actual, expected, strict=True))
    if isinstance(expected, tuple) and isinstance(actual, tuple):
        return len(actual) == len(expected) and all(starts(a, e) for a, e in zip(actual, expected, strict=True))
    return actual == expected


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_each_event_leads_to_its_outcome(case):
    outcomes = run_case(keeper(**case["keeper"]), case["events"])
    assert len(outcomes) == len(case["outcomes"])
    for actual, expected in zip(outcomes, case["outcomes"], strict=True):
        assert starts(actual, expected), (actual, expected)


def test_a_refused_crossing_names_every_refusal():
    k = keeper("14", auto_scheme=True)
    first = k.goal(NAMES, POINT)
    refused = k.answered(first.search, first.request, False, "refused: too near a singularity")
    assert refused.lines[0].text.endswith("(switches refused: 11100-00100: refused: too near a singularity)")


def test_a_crossing_is_dropped_when_another_goal_came_first():
    k = keeper("14", auto_scheme=True)
    first = k.goal(NAMES, POINT)
    k.stream.append(first.request.path)  # another goal, accepted meanwhile
    dropped = k.answered(first.search, first.request, True, "switched")
    assert summary(dropped) == (("kinematics/joint_trajectory/superseded",), False, None)


@settings(max_examples=20)
@given(st.lists(st.sampled_from([0.0, 0.05, 0.15, 0.25]), min_size=1, max_size=12))  # clear of the 0.1 threshold
def test_recovery_only_after_three_bad_cycles_in_a_row(offsets):
    k, run = keeper(), 0
    state(k, 1.0)
    for i, offset in enumerate(offsets):
        error = offset  # the reference holds at the grasp: the error is the offset
        run = run + 1 if error > 0.1 else 0
        outcome = state(k, 1.0 + 0.01 * (i + 1), offset)
        recovered = bool(outcome.lines)
        assert recovered == (run == 3)
        if recovered:
            assert outcome.lines[0].kind == "recovery/planning" and outcome.plan_changed and outcome.recovery
            return  # the reference is re-planned: the error is measured against it from now on


def lost(k: ReferenceKeeper, offset: float = 0.2):
    """Tracking lost at 1.03 s (3 cycles ``offset`` off): the outcome, its job not yet planned."""
    state(k, 1.0)
    for i in range(3):
        outcome = state(k, 1.01 + 0.01 * i, offset)
    assert outcome.recovery is not None, outcome
    return outcome


def test_the_reference_holds_at_the_measured_pose_while_the_way_back_is_planned():
    k = keeper()
    outcome = lost(k)
    job = outcome.recovery
    q_now = CHAIN.solve_positions(k.follower.scheme, Q_GRASP[k.follower.scheme.actuated] + 0.2, Q_GRASP).q
    np.testing.assert_allclose(job.q_from, q_now)
    ahead = k.stream.due(1.1)  # the hold streams from the next sample on
    assert ahead and all(np.allclose(q, q_now) and not qd.any() for _, (q, qd, _) in ahead)
    back = k.recovered(job, job.plan())
    assert summary(back)[:2] == (("recovery/replanned",), True)
    later = k.stream.due(2.0)
    assert np.abs(later[-1][1][0] - q_now).max() > 0.05  # the way back moves


@pytest.mark.parametrize("event", ["goal", "hold", "recovery"])
def test_a_plan_whose_reference_changed_meanwhile_is_dropped(event):
    k = keeper()
    job = lost(k).recovery
    if event == "goal":
        assert k.goal(NAMES, POINT).plan_changed
    elif event == "hold":
        assert k.hold()[0]
    else:
        k.recover("tracking lost again")
    timeline = k.stream.timeline
    assert k.recovered(job, job.plan()) == NOTHING
    assert k.stream.timeline is timeline  # what came first stands


def test_a_scheme_adopted_meanwhile_plans_again_under_it():
    k = keeper()
    job = lost(k).recovery
    k.follower.offer("41", 1)
    assert k.follower.adopt()
    again = k.recovered(job, job.plan())
    assert again.recovery is not None and again.recovery.scheme == TABLE.parse("41")
    assert "adopted meanwhile" in again.lines[0].text


def test_no_way_back_or_a_failed_planner_keeps_the_hold_and_says_why():
    k = keeper()
    job = lost(k).recovery
    timeline = k.stream.timeline
    none = k.recovered(job, None)
    assert summary(none) == (("recovery/hold",), False, None) and "no way back can be planned" in none.lines[0].text
    failed = k.recovered(job, None, "RuntimeError: boom")
    assert "planning failed (RuntimeError: boom)" in failed.lines[0].text
    assert k.stream.timeline is timeline
