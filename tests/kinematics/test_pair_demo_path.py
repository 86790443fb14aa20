"""planning/pair_demo_path.py: the demo motion of a described pair is closed at every sample,
starts and ends at rest at the initial configuration, its rates keep the loop closed and match
its positions' finite differences (and its accelerations the rates'), on every shipped pair and
any scheme regular there that stays regular along it (one that does not is refused, truly); one
that cannot close is refused in one line."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics.robots import SHIPPED, pair
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.planning.pair_demo_path import demo_path, demo_step
from nao_coop_kinematics.planning.reference import PlanningError
from nao_coop_kinematics.runtime.suite_robot import DescribedRobot, holding_schemes


@functools.cache
def setup(name: str):
    """The pair and its schemes regular at the initial configuration (a path is parametrized by
    one; the census' admissible schemes are regular at generic configurations only)."""
    robot = DescribedRobot(closed_initial(pair(name)), pair(name).n - 6)
    closure = PairClosure(robot.pair)
    jacobian = closure.jacobian(robot.pair.q_initial)

    def margin(scheme) -> float:
        return closure.dependent_sigma(jacobian, [j for j in range(robot.n) if j not in scheme])

    # regular with the suite's singularity margin (1e-2): Baxter's (0, 1, 3, 8, 9, 10, 11, 13),
    # at 6e-4, cannot be followed 0.2 s along its path
    return robot.pair, [s for s, _ in holding_schemes(robot) if margin(s) > 1e-2]


@settings(max_examples=12, deadline=None)
@given(name=st.sampled_from(SHIPPED), pick=st.integers(0, 10**6))
def test_the_demo_path_is_closed_and_consistent(name, pick):
    p, admissible = setup(name)
    scheme = admissible[pick % len(admissible)]
    closure = PairClosure(p)
    try:
        path = demo_path(p, scheme, 2.0, 0.05, 200.0)
    except PlanningError as error:
        # regular at the start is not regular along the way (two SO-101s' (1, 6, 7, 9), 1.15e-2
        # at the start, loses rank within 0.05 rad in both senses): the refusal must be true
        assert str(error).startswith(f"{p.name}: the demo path does not close at ")
        step = demo_step(p, scheme, 0.05, closure)
        assert all(not _closes_along(closure, scheme, sense) for sense in (step, -step)), scheme
        return
    assert path.t[0] == 0.0 and path.t[-1] == pytest.approx(2.0)
    np.testing.assert_allclose(path.q[0], p.q_initial, atol=1e-12)
    np.testing.assert_allclose(path.q[-1], p.q_initial, atol=1e-9)
    assert np.abs(path.qd[[0, -1]]).max() < 1e-12  # at rest at both ends
    for k in range(0, len(path.t), 40):
        assert np.linalg.norm(closure.error(path.q[k])) < 1e-10
        assert np.abs(closure.jacobian(path.q[k]) @ path.qd[k]).max() < 1e-9
    h = path.t[1] - path.t[0]
    for x, dx in ((path.q, path.qd), (path.qd, path.qdd)):
        central = (x[2:] - x[:-2]) / (2 * h)
        scale = max(1.0, np.abs(dx).max())
        # second order in h: central differences err by h^2 x^(3) / 6 (x^(3) from dx's own
        # differences: near a singularity the path bends fast)
        bend = np.abs(np.diff(dx, 2, axis=0)).max() / 3.0
        assert np.abs(central - dx[1:-1]).max() < 2e-2 * scale + bend


def _closes_along(closure: PairClosure, scheme, step, points: int = 200) -> bool:
    """Whether the closure follows the straight move ``step`` of ``scheme``'s joints to its end."""
    p = closure.pair
    q = p.q_initial.copy()
    for r in np.linspace(0.0, 1.0, points)[1:]:
        solved = closure.solve(tuple(scheme), p.q_initial[list(scheme)] + r * step, q)
        if not solved.residual < 1e-9:
            return False
        q = solved.q
    return True


def test_a_path_that_cannot_close_is_one_line():
    p, admissible = setup("so101_pair")
    with pytest.raises(PlanningError, match="the demo path does not close at"):
        demo_path(p, admissible[0], 2.0, 3.0, 100.0)
