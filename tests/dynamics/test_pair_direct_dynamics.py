"""model/pair_direct_dynamics.py across the shipped pairs: the CLIDM's torques for a closed motion
give back its accelerations, the accelerations keep the loop closed (J_c qdd = -Jdot qd), and
with no torque the chain falls under gravity alone, doing no work against the constraint."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, pair

from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_direct_dynamics import PairDirectDynamics
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.closure.pair_closure import PairClosure

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


@settings(max_examples=30)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_clidms_torques_give_back_the_motion(name, seed):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    model = p.with_grasp(q)
    inverse, direct, closure = PairDynamics(p, model), PairDirectDynamics(p, model), PairClosure(p, model)
    m = p.n - 6
    qd = inverse.basis(q, m) @ rng.normal(size=m)
    actuated = tuple(sorted(rng.choice(p.n, m, replace=False)))
    qdd = closure.accelerations(q, qd, rng.normal(size=m), actuated)
    result = inverse.inverse(q, qd, qdd, actuated)
    if result.status != DynamicsStatus.OK:
        return  # near a singularity the round trip loses digits as 1 / sigma
    got = direct.accelerations(q, qd, result.tau)
    np.testing.assert_allclose(got.qdd, qdd, rtol=0, atol=1e-8 * max(1.0, np.abs(qdd).max()))
    jacobian = closure.jacobian(q)
    np.testing.assert_allclose(jacobian @ got.qdd, -closure.drift(q, qd), atol=1e-8 * max(1.0, np.abs(qdd).max()))


@settings(max_examples=15)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_without_torque_the_chain_falls_closed_and_the_constraint_does_no_work(name, seed):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    model = p.with_grasp(q)
    inverse, direct, closure = PairDynamics(p, model), PairDirectDynamics(p, model), PairClosure(p, model)
    qd = inverse.basis(q, p.n - 6) @ rng.normal(size=p.n - 6)
    got = direct.accelerations(q, qd, np.zeros(p.n))
    jacobian = closure.jacobian(q)
    scale = max(1.0, np.abs(got.qdd).max())
    np.testing.assert_allclose(jacobian @ got.qdd, -closure.drift(q, qd), atol=1e-8 * scale)
    # the tree's torques for the falling motion are the constraint's alone, and do no work on qd
    gamma = inverse.tree_torques(q, qd, got.qdd)
    assert abs(gamma @ qd) < 1e-7 * max(1.0, np.abs(gamma).max() * np.abs(qd).max())
