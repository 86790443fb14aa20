"""model/pair_dynamics.py across the shipped robots: N_A^T tau_A = N^T Gamma, the power of the
motors equals the tree's on every closed motion, the passive joints carry no torque, and a
singular N_A gives no finite torque."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, pair

from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


def closed_motion(name: str, seed: int):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    dynamics = PairDynamics(p, p.with_grasp(q))
    m = p.n - 6
    basis = dynamics.basis(q, m)
    return p, dynamics, q, basis @ rng.normal(size=m), rng.normal(size=p.n), basis, rng


@settings(max_examples=30)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_motors_power_is_the_trees_on_a_closed_motion(name, seed):
    p, dynamics, q, qd, qdd, basis, rng = closed_motion(name, seed)
    actuated = tuple(sorted(rng.choice(p.n, basis.shape[1], replace=False)))
    result = dynamics.inverse(q, qd, qdd, actuated)
    if result.status == DynamicsStatus.SINGULAR:
        assert np.isnan(result.tau[list(actuated)]).all()
        return
    passive = [j for j in range(p.n) if j not in actuated]
    assert np.all(result.tau[passive] == 0.0)
    np.testing.assert_allclose(basis[list(actuated)].T @ result.tau[list(actuated)], basis.T @ result.gamma, atol=1e-8)
    scale = np.abs(result.gamma).max() * np.abs(qd).max() + 1.0
    assert result.tau @ qd == pytest.approx(result.gamma @ qd, abs=1e-9 * scale / max(result.sigma, 1e-3))


def test_an_inadmissible_scheme_has_no_finite_torque():
    p = pair("so101_pair")
    (bad,) = [v.actuated for v in pair_census(p).verdicts if not v.admissible]
    _, dynamics, q, qd, qdd, _, _ = closed_motion("so101_pair", 3)
    result = dynamics.inverse(q, qd, qdd, bad)
    assert result.status == DynamicsStatus.SINGULAR and np.isnan(result.tau[list(bad)]).all()


@pytest.mark.parametrize("name", ROBOTS)
def test_gravity_alone_is_held_by_every_admissible_scheme_tried(name):
    """At rest, the motors hold the weight: the tree's gravity torques projected, finite."""
    p, dynamics, q, _, _, basis, _ = closed_motion(name, 11)
    zero = np.zeros(p.n)
    verdicts = [v for v in pair_census(p).verdicts if v.admissible][:: max(1, len(pair_census(p).verdicts) // 20)]
    for verdict in verdicts:
        result = dynamics.inverse(q, zero, zero, verdict.actuated)
        if result.status != DynamicsStatus.SINGULAR:
            assert np.isfinite(result.tau).all()
            np.testing.assert_allclose(
                basis[list(verdict.actuated)].T @ result.tau[list(verdict.actuated)], basis.T @ result.gamma, atol=1e-8
            )
