"""runtime/pair_switcher.py: the scheme manager's switcher on a described robot: requests read by
the robot's parse (a Table 2 number, a redundant set and an inadmissible mask refused in one
line, the last with the census' reason), a switch planned and carried out at the initial
configuration, list_schemes' rows, the automatic choice, and what is refused at start."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.control.switch_transaction import Phase
from nao_coop_dynamics.runtime.pair_switcher import PairChoose, minimal_parse, pair_switcher, refusals
from nao_coop_kinematics.runtime.suite_robot import default_scheme, holding_schemes, load_described_robot
from nao_coop_kinematics.schemes import SchemeError

ROBOTS = {name: load_described_robot(name) for name in ("so101_pair", "baxter")}
SO101 = ROBOTS["so101_pair"]
SETTINGS = {
    "rest_velocity": 1e-6,
    "singularity_margin": 1e-2,
    "default_strictness": 2,
    "default_timeout": 2.0,
    "auto": True,
    "auto_dwell": 0.0,
    "auto_threshold": -1.0,  # any saving will do
    "thermal_rotation": False,
}


def values(robot, **changes):
    return SimpleNamespace(**{"census_samples": 30, "max_motors": robot.m, "thermal_rotation": False, **changes})


def switcher(robot=SO101, active: str | None = None, **settings):
    live = {**SETTINGS, "max_motors": robot.m, **settings}
    start = robot.parse(active if active is not None else default_scheme(robot))
    return pair_switcher(robot, values(robot), start, live.get)


def at_rest(s, robot=SO101):
    """The measured state and two reference samples at the initial configuration, at rest."""
    q, z = robot.pair.q_initial, np.zeros(robot.n)
    s.inputs.measured(0.0, q)
    s.inputs.streamed(0.0, (q, z, z))
    s.inputs.streamed(0.01, (q, z, z))
    return s


SO = switcher()


def test_an_inadmissible_mask_is_refused_with_the_reason():
    plan = SO.screen("10001-10001", 0, 0.0)
    assert plan.answer == (
        False,
        "refused: 10001-10001 is inadmissible: free translation along [0.0, 0.0, 1.0], "
        "the object would not be controllable",
    )


@pytest.mark.parametrize(
    "text, words",
    [
        ("41", "Table 2's numbers are NAO's; so101_pair takes a mask of 5+5 digits or joint names"),
        ("11100-11000", "11100-11000 actuates 5 joints: so101_pair takes 4 motors exactly so far"),
        ("1010-1", "mask '1010-1' is not 5+5 digits"),
        ("RShoulderPitch", "no joint 'RShoulderPitch'"),
    ],
)
def test_a_request_the_robot_cannot_take_is_refused_in_one_line(text, words):
    ok, message = SO.screen(text, 0, 0.0).answer
    assert not ok and message.startswith("refused: ") and words in message and "\n" not in message


def test_joint_names_name_a_scheme_too():
    names = ", ".join(SO101.joint_names[j] for j in (1, 3, 6, 8))
    assert minimal_parse(SO101)(names) == SO101.joint_set((1, 3, 6, 8))
    with pytest.raises(SchemeError, match="takes 4 motors exactly so far"):
        minimal_parse(SO101)(", ".join(SO101.joint_names[:5]))


@pytest.mark.parametrize("name", ROBOTS)
def test_a_switch_to_another_admissible_scheme_is_planned_and_carried_out_at_rest(name):
    robot = ROBOTS[name]
    s = at_rest(switcher(robot), robot)
    other = robot.joint_set(holding_schemes(robot)[1][0])  # the next easiest to hold
    plan = s.screen(other.mask, 0, 0.0)
    assert plan.answer is None and plan.scheme == other
    assert plan.check.sigma >= SETTINGS["singularity_margin"] and plan.check.torque_ratio <= 1.0
    step = s.begin(plan, other.mask, True, 0.0)
    assert step.publish == 1
    step = s.applied(1, 0.01)
    assert step.outcome == Phase.SWITCHED and s.active == other
    answer = s.answer(step, 0)
    assert answer.ok and answer.message.startswith(f"switched to {other.mask} ({robot.m} motors)")


def test_no_joint_states_yet_refuses_an_admissible_request():
    other = SO101.joint_set(holding_schemes(SO101)[1][0])
    assert SO.screen(other.mask, 0, 0.0).answer == (False, "refused: no joint_states received yet")


def test_list_schemes_has_every_scheme_with_its_verdict():
    rows = SO.scheme_rows(None, False, False)
    assert len(rows) == math.comb(SO101.n, SO101.m)
    assert [r.mask for r in rows if not r.admissible] == ["10001-10001"]
    assert len(SO.scheme_rows(None, False, True)) == math.comb(SO101.n, SO101.m) - 1
    # two SO-101s are each other's image: one scheme per image pair, as Table 2 has NAO's 110
    distinct = SO.scheme_rows(None, True, False)
    symmetric = [r for r in distinct if r.self_symmetric]
    assert len(symmetric) == math.comb(5, 2) and len(distinct) == (len(rows) + len(symmetric)) // 2 == 110
    assert all(r.mirror_mask == r.mask.split("-")[1] + "-" + r.mask.split("-")[0] for r in distinct)
    assert [r.mask for r in distinct if not r.admissible] == ["10001-10001"]


def test_the_automatic_choice_from_the_hardest_hold_is_an_admissible_saving_scheme():
    hardest = SO101.joint_set(holding_schemes(SO101)[-1][0]).mask
    s = at_rest(switcher(active=hardest))
    found = s.auto(10.0)
    assert found is not None
    choice, info = found
    assert choice in s.census.admissible and choice != s.active and info["best_eta"] < info["current_eta"]


def test_the_automatic_choice_stays_when_no_saving_is_that_large():
    s = at_rest(switcher(active=SO101.joint_set(holding_schemes(SO101)[-1][0]).mask, auto_threshold=1.0))
    assert s.auto(10.0) is None


class Special:
    """The pair's automatic choice meeting a special configuration on the reference."""

    def choose(self, *args):
        raise ValueError("J_c's rank here is not 6: a special configuration")


def test_a_special_configuration_ahead_makes_the_automatic_choice_stay():
    choice, info = PairChoose(SO101, Special())(SO.active, [], [(0.0, (None, None, None))] * 2, 0.01, None, 0.1, 4)
    assert choice is None and info["saving"] == 0.0


@pytest.mark.parametrize(
    "start, changes, words",
    [
        ("11100-11000", {}, "initial_scheme: 11100-11000 actuates 5 joints: so101_pair takes 4 motors exactly so far"),
        ("10001-10001", {}, "initial_scheme: 10001-10001 is inadmissible"),
        (None, {"max_motors": 5}, "parameter max_motors: so101_pair takes 4 motors exactly so far"),
        (None, {"thermal_rotation": True}, "parameter thermal_rotation: so101_pair has no heat model yet"),
    ],
)
def test_what_a_described_robot_cannot_start_with_is_refused_in_one_line(start, changes, words):
    scheme = SO101.parse(start if start is not None else default_scheme(SO101))
    with pytest.raises(ValueError) as error:
        pair_switcher(SO101, values(SO101, **changes), scheme, SETTINGS.get)
    assert str(error.value) == words


def test_a_later_change_is_refused_in_the_words_of_a_start():
    checks = refusals(SO101)
    assert checks["max_motors"](4) is None and checks["thermal_rotation"](False) is None
    assert checks["max_motors"](5) == "max_motors: so101_pair takes 4 motors exactly so far"
    assert checks["thermal_rotation"](True) == "thermal_rotation: so101_pair has no heat model yet"


AT_REST = at_rest(switcher())


@settings(max_examples=100)
@given(st.text(alphabet="01-, _LRleftright9", max_size=16) | st.sampled_from(SO101.joint_names))
def test_any_request_text_is_answered_in_one_line_or_planned(text):
    plan = AT_REST.screen(text, 0, 0.0)  # screening changes nothing: one switcher for every example
    if plan.answer is None:  # a scheme of the robot's, checked
        assert plan.scheme in SO.census.admissible
    else:
        assert "\n" not in plan.answer[1] and (plan.answer[0] or plan.answer[1].startswith("refused: "))
