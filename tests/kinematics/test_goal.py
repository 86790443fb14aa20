"""Joint-space goals checked whole (goal.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.planning.goal import GoalError, parse_goal
from nao_coop_kinematics.schemes import SchemeTable

CONFIG = load_robot_config()
SCHEME = SchemeTable(load_table2()).parse("4")
NAMES = CONFIG.joint_names


def test_a_good_goal():
    goal = parse_goal(NAMES, [0.1 * j for j in range(10)], 1.5, NAMES, SCHEME, 30.0)
    assert np.allclose(goal.q_nao, [0.1 * j for j in range(10)]) and goal.given == frozenset(range(10))
    actuated = [NAMES[j] for j in SCHEME.actuated]
    goal = parse_goal(actuated, [0.2] * 4, 1.0, NAMES, SCHEME, 30.0)  # the actuated joints alone suffice
    assert goal.given == frozenset(SCHEME.actuated) and goal.q_nao[SCHEME.actuated].tolist() == [0.2] * 4


@pytest.mark.parametrize(
    "names, positions, duration, fragment",
    [
        (NAMES, [0.0] * 9, 1.0, "9 positions for 10"),
        (NAMES[:3], [0.0] * 3, 1.0, "are missing"),
        ([*NAMES[:9], "Nope"], [0.0] * 10, 1.0, "unknown joint names"),
        ([*NAMES[:9], NAMES[0]], [0.0] * 10, 1.0, "duplicated"),
        (NAMES, [0.0] * 10, 0.0, "must be positive"),
        (NAMES, [0.0] * 10, 31.0, "exceeds max_goal_duration"),
        (NAMES, [math.nan] + [0.0] * 9, 1.0, "not finite"),
    ],
)
def test_bad_goals_name_the_problem(names, positions, duration, fragment):
    with pytest.raises(GoalError, match=fragment):
        parse_goal(names, positions, duration, NAMES, SCHEME, 30.0)


@given(
    st.lists(st.sampled_from([*NAMES, "x"]), max_size=12), st.lists(st.floats(), max_size=12), st.floats(allow_nan=True)
)
def test_anything_is_a_goal_or_a_goal_error(names, positions, duration):
    try:
        goal = parse_goal(names, positions, duration, NAMES, SCHEME, 30.0)
    except GoalError as error:
        assert str(error)
    else:
        assert 0 < goal.duration <= 30.0 and np.all(np.isfinite(goal.q_nao))
