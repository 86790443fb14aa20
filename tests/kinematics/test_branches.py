"""Every closure branch for given actuated joints (nao_coop_kinematics.analysis.branches): each one
closes, they are distinct, and a known closed configuration is found again from its
actuated joints."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.branches import MIN_STARTS, SAME_BRANCH, solve_branches, starts, wrap
from nao_coop_kinematics.analysis.census import random_grasp
from nao_coop_kinematics.analysis.margins import nearest, singularity_margins
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

SCHEMES = ["10100-10001", "11110-00000", "11100-10000", "10011-10000"]


def _case(model, config, seed: int, mask: str, move: float = 0.15):
    """A grasp, and a second closed configuration of the same object: the actuated joints
    moved, the others followed by closure in small steps (continuation)."""
    rng = np.random.default_rng(seed)
    grasp = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, grasp, None))
    scheme = parse_mask(mask)
    target = grasp[scheme.actuated] + rng.uniform(-move, move, 4)
    q = grasp.copy()
    for s in np.linspace(0.0, 1.0, 11)[1:]:
        result = chain.solve_positions(scheme, (1 - s) * grasp[scheme.actuated] + s * target, q)
        if not result.ok:
            return None
        q = result.q
    return chain, scheme, grasp, q


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000), mask=st.sampled_from(SCHEMES))
def test_branches_close_are_distinct_and_hold_the_known_configuration(model, config, seed, mask):
    case = _case(model, config, seed, mask)
    if case is None:
        return  # the continuation met a fold: no known configuration to look for
    chain, scheme, grasp, known = case
    branches = solve_branches(chain, scheme, known[scheme.actuated], grasp, config.lower_mdh, config.upper_mdh)
    assert branches
    for b in branches:
        assert b.residual < 1e-10 and chain.residual(b.q) < 1e-10
        np.testing.assert_allclose(b.q[scheme.actuated], known[scheme.actuated], atol=1e-12)
        assert (b.nearest, b.margin) == nearest(singularity_margins(chain, b.q, scheme))
        assert b.in_range == bool(np.all((b.q >= config.lower_mdh - 1e-12) & (b.q <= config.upper_mdh + 1e-12)))
    for i, a in enumerate(branches):
        for b in branches[i + 1 :]:
            assert np.max(np.abs(wrap(a.q - b.q))) >= SAME_BRANCH
    assert min(np.max(np.abs(wrap(b.q - known))) for b in branches) < 1e-6
    assert [b.margin for b in branches] == sorted((b.margin for b in branches), reverse=True)


def test_deterministic_and_at_least_32_starts(model, config):
    case = _case(model, config, 3, "10100-10001")
    assert case is not None
    chain, scheme, grasp, known = case
    args = (chain, scheme, known[scheme.actuated], grasp, config.lower_mdh, config.upper_mdh)
    first, second = solve_branches(*args), solve_branches(*args)
    assert len(first) == len(second)
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a.q, b.q)
    with pytest.raises(ValueError, match="at least 32"):
        solve_branches(*args, count=MIN_STARTS - 1)
    points = starts(config.lower_mdh, config.upper_mdh, scheme, grasp, MIN_STARTS)
    assert len({tuple(p) for p in points}) == MIN_STARTS
    np.testing.assert_array_equal(points[0], grasp)
    dep = scheme.dependent
    assert np.all((points[:, dep] >= config.lower_mdh[dep]) & (points[:, dep] <= config.upper_mdh[dep]))


@given(st.floats(-100.0, 100.0, allow_nan=False))
def test_wrap_is_the_same_angle_in_minus_pi_pi(x):
    w = float(wrap(np.array([x]))[0])
    assert -np.pi < w <= np.pi + 1e-12
    turns = (x - w) / (2 * np.pi)
    assert abs(turns - round(turns)) < 1e-9
