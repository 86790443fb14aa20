"""The scheme manager without ROS (runtime/scheme_switcher.py).

:data:`CASES` is the manager as data, event -> outcome: any implementation (the compiled one
planned next) is run against it through :func:`run_case`.
"""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite, suite_redundant_dynamics
from nao_coop_dynamics.runtime.scheme_switcher import SchemeSwitcher
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.schemes import all_schemes

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
CONFIG, TABLE = load_suite()
MODEL, Q_GRASP = grasped_suite_model(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05])
DYNAMICS = ClosedLoopDynamics(MODEL)
REDUNDANT = suite_redundant_dynamics(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05], DYNAMICS)
CENSUS = AdmissibleSchemes(admissibility(build_model(CONFIG), CONFIG.lower_mdh, CONFIG.upper_mdh))
SETTINGS = {
    "rest_velocity": 0.05,
    "singularity_margin": 1e-2,
    "default_strictness": 2,
    "default_timeout": 2.0,
    "max_motors": 4,
    "auto": False,
    "auto_dwell": 5.0,
    "auto_threshold": 0.05,
}


def switcher(**settings) -> SchemeSwitcher:
    values = {**SETTINGS, **settings}
    args = (TABLE, CONFIG.joint_names, CONFIG.peak_torque, DYNAMICS, REDUNDANT, CENSUS)
    return SchemeSwitcher(*args, TABLE.parse("4"), values.get)


def rest(rate: float = 0.0):
    return Q_GRASP, np.full(10, rate), np.zeros(10)


# Events: ("measured", t) (at the grasp), ("streamed", t, rate), ("request", scheme, asap, now),
# ("tick", now), ("applied", sequence, now). Expected: the answer to the request (ok, the start
# of its message), the announced (("publish", seq) / ("revert", seq)), the active scheme at the end.
CASES = [
    {
        "name": "no joint_states yet: refused at once",
        "events": [("request", "41", True, 0.0)],
        "answer": (False, "refused: no joint_states received yet"),
        "announced": [],
        "active": "11100-00100",
    },
    {
        "name": "the active scheme again: nothing to do",
        "events": [("request", "4", True, 0.0)],
        "answer": (True, "11100-00100 is already active"),
        "announced": [],
        "active": "11100-00100",
    },
    {
        "name": "at rest, asap: published, applied, switched",
        "events": [("measured", 1.0), ("streamed", 1.0, 0.0), ("request", "41", True, 0.0), ("applied", 1, 0.02)],
        "answer": (True, "switched to"),
        "announced": [("publish", 1)],
        "active": str(TABLE.parse("41")),
    },
    {
        "name": "the reference moving, waiting for rest: refused at the timeout, nothing published",
        "events": [("measured", 1.0), ("streamed", 1.0, 0.2), ("request", "41", False, 0.0), ("tick", 2.5)],
        "answer": (False, "refused: the reference did not come to rest within 2 s"),
        "announced": [],
        "active": "11100-00100",
    },
    {
        "name": "the driver silent: reverted under a new sequence, the previous scheme active",
        "events": [("measured", 1.0), ("streamed", 1.0, 0.0), ("request", "41", True, 0.0), ("tick", 2.0)],
        "answer": (False, f"refused: the driver did not apply {TABLE.parse('41')} within 2 s; 11100-00100 stays"),
        "announced": [("publish", 1), ("revert", 2)],
        "active": "11100-00100",
    },
]


def run_case(s: SchemeSwitcher, events):
    """Feed ``events`` to ``s``; (the request's answer (ok, message), what was announced)."""
    announced, answer = [], None
    for kind, *args in events:
        if kind == "measured":
            s.inputs.measured(args[0], Q_GRASP)
            continue
        if kind == "streamed":
            s.inputs.streamed(args[0], rest(args[1]))
            continue
        if kind == "request":
            text, asap, now = args
            plan = s.screen(text, 0, 0.0)
            if plan.answer is not None:
                answer = plan.answer
                continue
            step = s.begin(plan, text, asap, now)
        elif kind == "tick":
            step = s.tick(args[0])
        else:
            step = s.applied(*args)
        announced += [(k, v) for k, v in (("publish", step.publish), ("revert", step.revert)) if v is not None]
        if step.outcome is not None:
            a = s.answer(step, TABLE.number(s.plan.scheme))
            answer = (a.ok, a.message)
    return answer, announced


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_each_event_leads_to_its_outcome(case):
    s = switcher()
    answer, announced = run_case(s, case["events"])
    assert answer[0] == case["answer"][0] and answer[1].startswith(case["answer"][1]), answer
    assert announced == case["announced"]
    assert str(s.active) == case["active"] and not s.busy


def test_an_inadmissible_initial_scheme_is_refused():
    inadmissible = next(s for s in TABLE.distinct() if s not in CENSUS.admissible)
    with pytest.raises(ValueError, match=f"initial_scheme: {inadmissible} is inadmissible"):
        SchemeSwitcher(TABLE, CONFIG.joint_names, CONFIG.peak_torque, DYNAMICS, REDUNDANT, CENSUS, inadmissible, {}.get)


def test_the_context_is_what_is_known_now():
    s = switcher(max_motors=6)
    s.inputs.measured(1.0, Q_GRASP)
    s.inputs.streamed(1.0, rest())
    s.inputs.planned([(0.5, rest(1.0)), (1.5, rest(2.0))])
    context = s.context()
    assert context.active == TABLE.parse("4") and context.max_motors == 6 and context.q_measured is Q_GRASP
    assert [float(qd[0]) for _, qd, _ in context.reference] == [0.0, 2.0]  # the stream, then the plan past it


@pytest.mark.parametrize(
    "settings, known, since, found",
    [
        ({"auto": False}, True, 10.0, False),  # off
        ({"auto": True}, False, 10.0, False),  # nothing known yet
        ({"auto": True, "auto_threshold": 10.0}, True, 10.0, False),  # no saving can be that large
        ({"auto": True, "auto_threshold": -1.0}, True, 1.0, False),  # too soon after the last switch
    ],
)
def test_the_automatic_mode_chooses_only_when_due(settings, known, since, found):
    s = switcher(**settings)
    if known:
        s.inputs.measured(0.0, Q_GRASP)
        s.inputs.streamed(0.0, rest())
        s.inputs.streamed(0.01, rest())
    s.last_switch = 0.0
    assert (s.auto(since) is not None) == found


def test_the_automatic_mode_finds_a_saving_scheme_when_any_saving_will_do():
    s = switcher(auto=True, auto_threshold=-1.0)
    s.inputs.measured(0.0, Q_GRASP)
    s.inputs.streamed(0.0, rest())
    s.inputs.streamed(0.01, rest())
    choice, info = s.auto(10.0)
    assert choice in CENSUS.cooperative and choice != s.active and info["best_eta"] <= info["current_eta"]


def thermal_switcher(**settings):
    """A switcher with the thermal rotation on, holding still at the grasp."""
    from nao_coop_dynamics.model.motor_heat import heat_coefficients
    from nao_coop_dynamics.model.thermal_config import load_thermal_config
    from nao_coop_dynamics.runtime.hold_rotation import HoldRotation

    values = {**SETTINGS, "thermal_rotation": True, "thermal_margin": 5.0, "thermal_hysteresis": 5.0}
    values.update({"thermal_dwell": 10.0, **settings})
    rotation = HoldRotation(load_thermal_config().joint_model(), heat_coefficients(CONFIG.motors), DYNAMICS)
    args = (TABLE, CONFIG.joint_names, CONFIG.peak_torque, DYNAMICS, REDUNDANT, CENSUS)
    s = SchemeSwitcher(*args, TABLE.parse("4"), values.get, rotation)
    s.inputs.measured(0.0, Q_GRASP)
    s.inputs.streamed(0.0, rest())
    s.inputs.streamed(0.01, rest())
    return s


def hot_shoulder() -> np.ndarray:
    temperature = np.full(10, 25.0)
    temperature[0] = 84.0  # RShoulderPitch, which no. 4 heats most, 1 K under its limit
    return temperature


def test_the_thermal_rotation_asks_for_a_switch_in_a_hold_and_the_auto_mode_yields_to_it():
    s = thermal_switcher(auto=True, auto_threshold=-1.0)
    assert s.thermal_look(0.0, hot_shoulder()).request is None  # the first report: no interval yet
    request = s.thermal_look(1.0, hot_shoulder()).request
    assert request is not None and request.scheme != s.active and s.rotation.holding
    assert s.auto(10.0) is None  # the rotation is in charge of the hold


def test_a_report_that_finds_the_reference_buffer_short_keeps_the_hold():
    """The manager's batches may take a joint_states after the reference samples it passes: the
    hold goes on, and ends on the first streamed sample that moves."""
    s = thermal_switcher()
    s.thermal_look(0.0, hot_shoulder())
    s.inputs.measured(0.011, Q_GRASP)  # both samples passed: none buffered
    assert not s.inputs.known
    request = s.thermal_look(1.0, hot_shoulder()).request
    assert request is not None and s.rotation.holding
    s.rotation.answered(False)
    s.inputs.streamed(0.02, rest(0.3))  # the reference moves again: the hold is over
    assert s.thermal_look(2.0, hot_shoulder()).request is None and not s.rotation.holding


@pytest.mark.parametrize(
    "what, settings, moving",
    [("off", {"thermal_rotation": False}, False), ("no hold: the reference moves", {}, True)],
)
def test_the_thermal_rotation_asks_nothing(what, settings, moving):
    s = thermal_switcher(**settings)
    if moving:
        s.inputs.streamed(0.02, rest(0.3))
    s.thermal_look(0.0, hot_shoulder())
    assert s.thermal_look(1.0, hot_shoulder()).request is None and not s.rotation.holding


def test_the_thermal_rotation_never_asks_for_a_scheme_actuating_a_failed_joint():
    s = thermal_switcher()
    first = TABLE.parse("4")
    s.thermal_look(0.0, hot_shoulder())
    usual = s.thermal_look(1.0, hot_shoulder()).request.scheme
    lost = next(j for j in usual.actuated if j not in first.actuated)
    s = thermal_switcher()
    assert s.health_report(0.0, "operator", [CONFIG.joint_names[lost]], [1], [], []) is None
    s.thermal_look(0.0, hot_shoulder())
    request = s.thermal_look(1.0, hot_shoulder()).request
    assert s.rotation.holding and all(lost not in c.actuated for c in s.rotation.candidates)
    assert request is None or lost not in request.scheme.actuated  # here none is cooler: it stays


def test_list_reason_and_the_ratified_line_name_the_failed_joint():
    s = switcher()
    assert s.health_report(0.0, "operator", ["RElbowYaw"], [1], [], []) is None
    assert "RElbowYaw, whose motor failed" in s.list_reason("11100-00100", "")
    assert s.list_reason("11100-00100", "why").startswith("why; ")
    assert s.list_reason("10001-10001", "kept") == "kept"
    assert s.ratified_line("10100-10001", 1000).endswith("BEST_EFFORT; failed motors: RElbowYaw")


@pytest.mark.parametrize("distinct, admissible_only", [(True, False), (False, True), (False, False)])
def test_the_listed_rows_are_the_censuss_with_a_failed_joint_marked(distinct, admissible_only):
    s = switcher()
    schemes = TABLE.distinct() if distinct else all_schemes()
    before = s.scheme_rows(TABLE, distinct, admissible_only)
    assert before == s.census.rows(TABLE, schemes, admissible_only)
    assert s.health_report(0.0, "operator", ["RElbowYaw"], [1], [], []) is None
    after = s.scheme_rows(TABLE, distinct, admissible_only)
    assert [r.mask for r in after] == [r.mask for r in before]  # marked, not dropped
    for old, new in zip(before, after):
        marked = new.mask[2] == "1"  # RElbowYaw, joint 3
        assert (new.reason != old.reason) == marked and new._replace(reason=old.reason) == old
