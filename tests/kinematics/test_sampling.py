"""Random closed configurations (sampling.py): seeded, within ranges, on the grasp's closure branch."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.sampling import continue_closure, nearby_closed_configuration, random_grasp, within
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

seeds = st.integers(0, 2**32 - 1)
SCHEME = parse_mask("11100-00100")  # Table 2 no. 4, admissible


@given(seed=seeds)
def test_a_grasp_is_seeded_and_within_the_ranges(config, seed):
    q = random_grasp(config.lower_mdh, config.upper_mdh, np.random.default_rng(seed))
    assert q.shape == (10,) and within(q, config.lower_mdh, config.upper_mdh)
    np.testing.assert_array_equal(q, random_grasp(config.lower_mdh, config.upper_mdh, np.random.default_rng(seed)))


def test_within_includes_the_bounds():
    lower, upper = np.zeros(2), np.ones(2)
    assert within(np.array([0.0, 1.0]), lower, upper) and not within(np.array([0.0, 1.1]), lower, upper)


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_a_nearby_configuration_is_closed_and_near(config, model, seed):
    rng = np.random.default_rng(seed)
    q_grasp = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, q_grasp, None))
    result = nearby_closed_configuration(chain, SCHEME, q_grasp, rng, 0.1, config.lower_mdh, config.upper_mdh)
    if result is None:  # a grasp near a singularity of the scheme may have no regular neighbour
        return
    assert chain.residual(result.q) < 1e-10 and within(result.q, config.lower_mdh, config.upper_mdh)
    assert np.abs(result.q[SCHEME.actuated] - q_grasp[SCHEME.actuated]).max() <= 0.1 + 1e-12


def test_continuation_reaches_the_target_on_the_same_branch(config, model):
    rng = np.random.default_rng(3)
    q_grasp = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, q_grasp, None))
    target = q_grasp[SCHEME.actuated] + 0.05
    result = continue_closure(chain, SCHEME, q_grasp, target)
    assert result.ok and chain.residual(result.q) < 1e-10
    np.testing.assert_allclose(result.q[SCHEME.actuated], target, atol=1e-12)
    assert np.abs(result.q - q_grasp).max() < 0.5  # a small move: the dependent joints follow, no jump
    # going back returns to the grasp itself
    back = continue_closure(chain, SCHEME, result.q, q_grasp[SCHEME.actuated])
    np.testing.assert_allclose(back.q, q_grasp, atol=1e-8)


def test_no_configuration_within_impossible_ranges(config, model):
    rng = np.random.default_rng(0)
    q_grasp = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, q_grasp, None))
    away = q_grasp + 1.0  # ranges that exclude every configuration near the grasp
    assert nearby_closed_configuration(chain, SCHEME, q_grasp, rng, 0.1, away, away, attempts=3, steps=5) is None
