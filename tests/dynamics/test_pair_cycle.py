"""control/pair_cycle.py: the described robot's cycle gives the pair law's torques in the kernel's
result: the saturated flags are exactly the clamped joints, the tracking error is the actuated
joints' error norm, the gains are the ones passed at the cycle, a singular set is "singular"
with zero torque, and a redundant set takes the readable law's least-power torques."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque
from nao_coop_dynamics.control.pair_cycle import PairCycle
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.model.arm_pair import peak_torques
from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_described_robot


@functools.cache
def robot(name: str):
    return load_described_robot(name)


def state(r, seed: int):
    rng = np.random.default_rng(seed)
    p = r.pair
    qd = PairDynamics(p).basis(p.q_initial, r.m) @ rng.normal(size=r.m)
    reference = (p.q_initial + 0.01 * rng.normal(size=p.n), qd, rng.normal(size=p.n))
    return p.q_initial, qd, reference


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_it_is_the_pair_law_with_the_gains_passed(name):
    r = robot(name)
    scheme = r.parse(default_scheme(r))
    q, qd, reference = state(r, 1)
    cycle = PairCycle(r, friction_feedforward=True).cycle(q, qd, reference, scheme, 400.0, 40.0)
    friction = PairCycle(r, True).law.friction
    law = PairComputedTorque(
        PairDynamics(r.pair), PairClosure(r.pair), 400.0, 40.0, peak_torques(r.pair), r.m, friction
    )
    expected = law.command(scheme.joints, q, qd, *reference)
    np.testing.assert_allclose(cycle.tau, expected.tau, atol=1e-9 * max(1.0, np.abs(expected.tau).max()))
    a = scheme.actuated
    assert cycle.tracking_error == pytest.approx(np.linalg.norm(reference[0][a] - q[a]))
    assert cycle.status == expected.status and not cycle.saturated.any()
    softer = PairCycle(r, True).cycle(q, qd, reference, scheme, 100.0, 20.0)
    assert not np.allclose(softer.tau, cycle.tau)  # the gains are the cycle's


def test_the_saturated_flags_are_the_clamped_joints():
    r = robot("baxter")
    scheme = r.parse(default_scheme(r))
    q, qd, reference = state(r, 2)
    out = PairCycle(r, False).cycle(q, qd, (reference[0] + 0.5, *reference[1:]), scheme, 4e4, 400.0)
    peak = peak_torques(r.pair)
    assert out.saturated.any()
    np.testing.assert_array_equal(out.saturated, np.abs(out.tau) == peak)
    assert not out.saturated[scheme.dependent].any()


def test_a_singular_set_is_singular_with_zero_torque_and_a_redundant_one_least_power():
    r = robot("so101_pair")
    q, qd, reference = state(r, 3)
    (bad,) = [v.actuated for v in pair_census(r.pair).verdicts if not v.admissible]
    out = PairCycle(r, False).cycle(q, qd, reference, r.joint_set(bad), 400.0, 40.0)
    assert out.status == "singular" and np.all(out.tau == 0.0)
    scheme = r.parse(default_scheme(r))
    extra = next(j for j in range(r.n) if j not in scheme.joints)
    redundant = r.joint_set((*scheme.joints, extra))
    out = PairCycle(r, False).cycle(q, qd, reference, redundant, 400.0, 40.0)
    law = PairComputedTorque(PairDynamics(r.pair), PairClosure(r.pair), 400.0, 40.0, peak_torques(r.pair), r.m)
    np.testing.assert_allclose(out.tau, law.command(redundant.joints, q, qd, *reference).tau, atol=1e-9)
    assert np.count_nonzero(out.tau) == 5 and out.status in ("ok", "near_singular")
