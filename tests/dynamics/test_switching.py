"""The checks of a scheme switch (switching.py)."""

from __future__ import annotations

import pathlib
import re

import numpy as np
import pytest

from nao_coop_dynamics.control.switching import (
    Strictness,
    SwitchContext,
    auto_choice,
    auto_due,
    auto_report,
    best_grown_scheme,
    best_scheme,
    check_switch,
    plan_switch,
    predicted_eta,
)
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite, suite_redundant_dynamics
from nao_coop_kinematics.actuation import actuated_sigma, motion_basis, parse_actuated
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.model import build_model

REPO = pathlib.Path(__file__).resolve().parents[2]
GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
CONFIG, TABLE = load_suite()
MODEL, Q_GRASP = grasped_suite_model(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05])
DYNAMICS = ClosedLoopDynamics(MODEL)
REDUNDANT = suite_redundant_dynamics(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05], DYNAMICS)
ADMISSIBLE = {
    s for s, v in admissibility(build_model(CONFIG), CONFIG.lower_mdh, CONFIG.upper_mdh).items() if v.admissible
}
REST = (Q_GRASP, np.zeros(10), np.zeros(10))


def context(**changes) -> SwitchContext:
    fields = dict(
        table=TABLE,
        joint_names=CONFIG.joint_names,
        active=TABLE.parse("4"),
        admissible=ADMISSIBLE,
        busy=False,
        q_measured=Q_GRASP,
        reference=[REST],
        margin=1e-2,
        peak=CONFIG.peak_torque,
        default_strictness=2,
        default_timeout=2.0,
    )
    fields.update(changes)
    return SwitchContext(**fields)


def test_strictness_values_are_the_service_constants():
    text = (REPO / "ros2_ws" / "src" / "nao_coop_msgs" / "srv" / "SetScheme.srv").read_text()
    constants = dict(re.findall(r"^int32 (\w+) = (\d+)", text, re.M))
    assert constants == {
        "STRICTNESS_DEFAULT": str(Strictness.DEFAULT.value),
        "BEST_EFFORT": str(Strictness.BEST_EFFORT.value),
        "STRICT": str(Strictness.STRICT.value),
    }


@pytest.mark.parametrize(
    "text, strictness, timeout, changes, answer",
    [
        ("41", 7, 0.0, {}, (False, "strictness 7")),
        ("41", 0, -1.0, {}, (False, "negative timeout")),
        ("1010-1", 0, 0.0, {}, (False, "not 5+5 bits")),
        ("4", 0, 0.0, {}, (True, "already active")),
        ("83", 0, 0.0, {}, (False, "inadmissible")),
        ("41", 0, 0.0, {"busy": True}, (False, "in progress")),
        ("41", 0, 0.0, {"q_measured": None}, (False, "no joint_states")),
    ],
)
def test_requests_answered_at_once(text, strictness, timeout, changes, answer):
    plan = plan_switch(text, strictness, timeout, context(**changes), DYNAMICS)
    assert plan.answer is not None and plan.answer[0] == answer[0] and answer[1] in plan.answer[1]


def test_a_good_request_proceeds_with_the_defaults():
    plan = plan_switch("41", 0, 0.0, context(), DYNAMICS)
    assert plan.answer is None and plan.scheme == TABLE.parse("41")
    assert plan.strictness == Strictness.STRICT and plan.timeout == 2.0
    assert "switched to" in plan.success_message(0.01, 41)


def test_best_effort_never_switches_into_a_singularity():
    """No. 14 is singular at the suite's grasp: refused whatever the strictness."""
    singular = TABLE.parse("14")
    check = check_switch(DYNAMICS, singular, ADMISSIBLE | {singular}, Q_GRASP, [REST], 1e-2, CONFIG.peak_torque)
    assert check.fatal and "singular" in check.fatal[0]
    assert check.refused(Strictness.BEST_EFFORT) and check.refused(Strictness.STRICT)


def test_best_effort_waives_the_torque_check_strict_does_not():
    scheme = TABLE.parse("41")
    low_peak = CONFIG.peak_torque * 1e-3  # no torque is within this
    check = check_switch(DYNAMICS, scheme, ADMISSIBLE, Q_GRASP, [REST], 1e-2, low_peak)
    assert not check.fatal and check.failures and check.torque_ratio > 1
    assert check.refused(Strictness.STRICT) and not check.refused(Strictness.BEST_EFFORT)
    assert "warning:" in check.message(Strictness.BEST_EFFORT)


def test_the_margin_is_the_sigma_of_j_s_dep_at_the_measured_configuration():
    from nao_coop_kinematics.closure.closure import dependent_sigma

    scheme = TABLE.parse("41")
    check = check_switch(DYNAMICS, scheme, ADMISSIBLE, Q_GRASP, [], 1e-2, CONFIG.peak_torque)
    expected = dependent_sigma(DYNAMICS.chain.constraint_jacobian(Q_GRASP), scheme.dependent)
    assert check.sigma == expected and not check.failures


def test_a_robots_own_parse_and_reason_are_the_contexts():
    """A described robot's requests: its parse read instead of Table 2's, its census' reason said."""
    seen = []

    def parse(text):
        seen.append(text)
        return TABLE.parse("83")  # an inadmissible scheme, whatever the text

    plan = plan_switch("left, right", 0, 0.0, context(parse=parse, why_inadmissible=lambda s: f"{s} rises"), DYNAMICS)
    mask = TABLE.parse("83").mask
    assert seen == ["left, right"]
    assert plan.answer == (
        False,
        f"refused: {mask} is inadmissible: {mask} rises, the object would not be controllable",
    )


@pytest.mark.parametrize(
    "text, max_motors, redundant, answer",
    [
        ("10110-10001", 4, REDUNDANT, "max_motors parameter (4)"),  # 41 plus joint 4: 5 motors
        ("11111-11111", 9, REDUNDANT, "actuates 10 joints"),
        ("01110-01100", 5, REDUNDANT, "contains no admissible 4-joint scheme"),
        ("10110-10001", 5, None, "no redundant dynamics"),
    ],
)
def test_redundant_requests_refused_at_once(text, max_motors, redundant, answer):
    plan = plan_switch(text, 0, 0.0, context(max_motors=max_motors, redundant=redundant), DYNAMICS)
    assert plan.answer is not None and not plan.answer[0] and answer in plan.answer[1], plan.answer


def test_a_redundant_request_is_checked_on_n_a_and_the_bounded_distribution():
    names = "RShoulderPitch, RElbowYaw, RElbowRoll, LShoulderPitch, LWristYaw"
    plan = plan_switch(names, 0, 0.0, context(max_motors=5, redundant=REDUNDANT), DYNAMICS)
    assert plan.answer is None and plan.scheme == parse_actuated("10110-10001")
    sigma = actuated_sigma(motion_basis(DYNAMICS.chain.constraint_jacobian(Q_GRASP)), plan.scheme.actuated)
    assert plan.check.sigma == pytest.approx(sigma, rel=1e-12) and 0.0 < sigma <= 1.0
    assert 0.0 < plan.check.torque_ratio < 1.0  # holding the pose within the peaks
    assert "5 motors" in plan.success_message(0.01, 0)
    # a fifth motor never needs more of the peak than the 4-joint scheme it extends
    minimal = check_switch(DYNAMICS, TABLE.parse("41"), ADMISSIBLE, Q_GRASP, [REST], 1e-2, CONFIG.peak_torque)
    assert plan.check.torque_ratio <= minimal.torque_ratio * (1 + 1e-9)
    # a margin above sigma fails the check; STRICT refuses, BEST_EFFORT warns
    strict = plan_switch(names, 2, 0.0, context(max_motors=5, redundant=REDUNDANT, margin=0.999), DYNAMICS)
    assert strict.answer is not None and "smallest singular value of N_A" in strict.answer[1]
    lenient = plan_switch(names, 1, 0.0, context(max_motors=5, redundant=REDUNDANT, margin=0.999), DYNAMICS)
    assert lenient.answer is None and "warning" in lenient.check.message(1)


def test_a_redundant_active_scheme_switches_back_and_the_automatic_mode_weighs_redundant_sets():
    active = parse_actuated("10110-10001")
    plan = plan_switch("41", 0, 0.0, context(active=active, max_motors=5, redundant=REDUNDANT), DYNAMICS)
    assert plan.answer is None and plan.scheme == TABLE.parse("41")
    # along a reference at rest, a superset never loses more power: with it as a candidate the
    # automatic mode finds the set predicted lowest
    reference = [(0.0, REST), (0.1, REST)]
    choice, info = best_scheme(
        DYNAMICS, TABLE.parse("41"), [active], reference, 1e-2, CONFIG.peak_torque, 0.0, REDUNDANT
    )
    assert info["best_eta"] <= info["current_eta"] * (1 + 1e-12)
    assert choice in (active, None) and (choice is None) == (info["best_eta"] >= info["current_eta"])


def test_the_automatic_mode_grows_redundant_sets_from_the_best_minimal_scheme():
    reference = [(0.01 * i, REST) for i in range(5)]
    cooperative = sorted(s for s in ADMISSIBLE if s.cooperative)
    current = TABLE.parse("4")
    args = (reference, 1e-2, CONFIG.peak_torque, 0.0)
    minimal, minimal_info = best_scheme(DYNAMICS, current, cooperative, *args)
    same, same_info = best_grown_scheme(DYNAMICS, REDUNDANT, current, cooperative, ADMISSIBLE, *args, 4)
    assert same == minimal and same_info["best_eta"] == pytest.approx(minimal_info["best_eta"], rel=1e-12)
    previous = minimal_info["best_eta"]
    for max_motors in (5, 6):
        grown, info = best_grown_scheme(DYNAMICS, REDUNDANT, current, cooperative, ADMISSIBLE, *args, max_motors)
        # more motors never lose more power: the choice has more joints, contains the best
        # minimal scheme, and is predicted no worse than it
        assert len(grown.joints) == max_motors and set(minimal.joints) <= set(grown.joints)
        assert info["best_eta"] <= previous * (1 + 1e-12)
        assert info["best_eta"] == pytest.approx(predicted_eta(DYNAMICS, grown, reference, REDUNDANT)[0], rel=1e-12)
        previous = info["best_eta"]
    # the current scheme already the best one found: no switch
    again, info = best_grown_scheme(DYNAMICS, REDUNDANT, grown, cooperative, ADMISSIBLE, *args, 6)
    assert again is None and info["saving"] == 0.0


# (enabled, busy, since the last switch, dwell, known) -> whether the automatic mode looks now
AUTO_DUE = [
    ("on, idle, dwell passed, known", (True, False, 5.0, 5.0, True), True),
    ("off", (False, False, 9.0, 5.0, True), False),
    ("a switch under way", (True, True, 9.0, 5.0, True), False),
    ("too soon after the last switch", (True, False, 4.9, 5.0, True), False),
    ("no measured state or reference yet", (True, False, 9.0, 5.0, False), False),
]


@pytest.mark.parametrize("name, args, due", AUTO_DUE, ids=[c[0] for c in AUTO_DUE])
def test_the_automatic_mode_looks_only_when_due(name, args, due):
    assert auto_due(*args) is due


def test_the_automatic_choice_is_the_best_minimal_scheme_or_the_grown_one():
    reference = [(0.01 * i, REST) for i in range(3)]
    cooperative = sorted(s for s in ADMISSIBLE if s.cooperative)
    current, args = TABLE.parse("4"), (reference, 1e-2, CONFIG.peak_torque, 0.0)
    minimal = best_scheme(DYNAMICS, current, cooperative, *args, REDUNDANT)
    assert auto_choice(DYNAMICS, REDUNDANT, current, cooperative, ADMISSIBLE, *args, 4) == minimal
    grown = best_grown_scheme(DYNAMICS, REDUNDANT, current, cooperative, ADMISSIBLE, *args, 5)
    choice = auto_choice(DYNAMICS, REDUNDANT, current, cooperative, ADMISSIBLE, *args, 5)
    assert choice[0] == grown[0] and len(choice[0].joints) == 5
    info = {"current_eta": 0.5, "best_eta": 0.25, "saving": 0.5}
    assert auto_report(current, choice[0], info, "switched") == (
        f"auto: {current} -> {choice[0]} (predicted eta 0.5 -> 0.25, saving 50 %): switched"
    )
