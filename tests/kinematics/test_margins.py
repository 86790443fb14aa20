"""The margins to each singularity (margins.py): zero at the singularity, scheme-blind where they should be."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.margins import nearest, singularity_margins
from nao_coop_kinematics.closure.closure import ClosedChain, dependent_sigma
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

seeds = st.integers(0, 2**32 - 1)
KINDS = {"actuation", "serial right arm", "serial left arm", "constraint"}
A, B = parse_mask("11100-00100"), parse_mask("10100-10001")


def generic(config, seed):
    return np.random.default_rng(seed).uniform(config.lower_mdh, config.upper_mdh)


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_margins_are_non_negative_and_only_actuation_depends_on_the_scheme(config, model, seed):
    q = generic(config, seed)
    chain = ClosedChain(with_grasp(model, q, None))
    a, b = singularity_margins(chain, q, A), singularity_margins(chain, q, B)
    assert set(a) == KINDS and all(0.0 <= m < 10.0 for m in a.values())
    assert {k: v for k, v in a.items() if k != "actuation"} == {k: v for k, v in b.items() if k != "actuation"}
    # the actuation margin is no larger than the closure's own measure for the scheme
    assert a["actuation"] <= dependent_sigma(chain.constraint_jacobian(q), A.dependent) + 1e-15


@pytest.mark.parametrize("arm, joint", [("right", 3), ("left", 8)])
def test_a_straight_elbow_zeroes_that_arm_s_margin(config, model, arm, joint):
    q = generic(config, 7)
    q[joint] = 0.0
    margins = singularity_margins(ClosedChain(with_grasp(model, q, None)), q, A)
    other = "left" if arm == "right" else "right"
    assert margins[f"serial {arm} arm"] < 1e-9 < margins[f"serial {other} arm"]
    assert nearest(margins)[1] < 1e-9  # the nearest singularity is that one (the actuation may degenerate with it)


def test_nearest_is_the_smallest():
    assert nearest({"a": 0.3, "b": 0.1, "c": 0.2}) == ("b", 0.1)
