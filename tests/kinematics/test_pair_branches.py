"""analysis/pair_branches.py: every branch closes the described loop with the actuated joints at
the given values, no two are the same pose, the warm start's own branch is among them, and
the starts are deterministic."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_kinematics.analysis.pair_branches import MIN_STARTS, _turns_into_range, pair_branches, pair_starts
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial

from .robots import pair


@pytest.mark.parametrize(("name", "actuated"), [("so101_pair", (2, 3, 4, 8)), ("ur5_pair", (0, 1, 2, 6, 7, 8))])
def test_every_branch_closes_the_loop_at_the_given_values(name, actuated):
    p = closed_initial(pair(name))
    values = p.q_initial[list(actuated)]
    branches = pair_branches(p, actuated, values, p.n - 6)
    assert branches
    closure = PairClosure(p)
    for b in branches:
        assert np.linalg.norm(closure.error(b.q)) < 1e-10
        assert np.allclose(b.q[list(actuated)], values, atol=1e-12)
    for i, a in enumerate(branches):
        for b in branches[i + 1 :]:
            assert np.max(np.abs(np.angle(np.exp(1j * (a.q - b.q))))) > 1e-6
    # the initial configuration's branch is found (its warm start is the first)
    assert any(np.allclose(b.q, p.q_initial, atol=1e-8) for b in branches)
    margins = [min(b.status.parallel_margin, b.status.serial_margin) for b in branches]
    assert margins == sorted(margins, reverse=True)


def test_the_starts_are_deterministic_and_within_the_limits():
    p = closed_initial(pair("so101_pair"))
    a, b = pair_starts(p, (2, 3, 4, 8), p.q_initial, 40), pair_starts(p, (2, 3, 4, 8), p.q_initial, 40)
    assert np.array_equal(a, b) and np.array_equal(a[0], p.q_initial)
    assert np.all(a >= p.lower) and np.all(a <= p.upper)
    assert np.all(a[:, [2, 3, 4, 8]] == p.q_initial[[2, 3, 4, 8]])
    with pytest.raises(ValueError, match=f"at least {MIN_STARTS}"):
        pair_branches(p, (2, 3, 4, 8), p.q_initial[[2, 3, 4, 8]], 4, count=3)
    with pytest.raises(ValueError, match="exactly m = 4"):
        pair_branches(p, (2, 3, 4, 8, 9), p.q_initial[[2, 3, 4, 8, 9]], 4)


def test_whole_turns_bring_a_joint_into_its_limits_only_where_they_can():
    lower, upper = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
    out = _turns_into_range(np.array([0.5 + 2 * np.pi, 3.0]), lower, upper)
    assert out[0] == pytest.approx(0.5) and out[1] == 3.0
