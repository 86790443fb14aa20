"""NAO's joint ranges as stops on the closed chain (joint_limits.py)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.joint_limits import apply_stops
from nao_coop_kinematics.model.model import with_grasp

GRASP_NAO = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])  # config/suite.yaml


def setup(config, model):
    q = config.from_nao(GRASP_NAO)
    return ClosedChain(with_grasp(model, q, None)), q


def test_within_range_nothing_changes(config, model):
    chain, q = setup(config, model)
    qd = np.linspace(-1, 1, 10)
    result = apply_stops(chain, q, qd, config.lower_mdh, config.upper_mdh)
    assert not result.stopped.any() and np.array_equal(result.q, q) and np.array_equal(result.qd, qd)


@settings(max_examples=25, deadline=None)
@given(joint=st.integers(0, 9), side=st.sampled_from(["lower", "upper"]), seed=st.integers(0, 2**31))
def test_a_joint_past_its_range_is_stopped_and_the_chain_stays_closed(config, model, joint, side, seed):
    chain, q = setup(config, model)
    rng = np.random.default_rng(seed)
    lower, upper = config.lower_mdh.copy(), config.upper_mdh.copy()
    # the range moved so that this joint is 0.01 rad past it
    if side == "lower":
        lower[joint] = q[joint] + 0.01
    else:
        upper[joint] = q[joint] - 0.01
    qd = rng.normal(size=10)
    qd[joint] = -1.0 if side == "lower" else 1.0  # moving further out
    result = apply_stops(chain, q, qd, lower, upper)
    assert result.stopped[joint]
    assert np.isclose(result.q[joint], lower[joint] if side == "lower" else upper[joint])
    assert result.qd[joint] == 0.0  # the motion into the stop is taken
    # closed again (the other nine joints take up the 0.01 rad), the rates consistent with it
    assert result.residual < 1e-9
    assert np.abs(chain.constraint_jacobian(result.q) @ result.qd).max() < 1e-9
