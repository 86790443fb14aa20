"""closure/pair_closure.py across the shipped robots: a solve closes the loop from a warm start;
the rates and accelerations are the derivatives of the solved positions along a motion of the
actuated joints (finite differences); a singular scheme says so."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, PairClosureStatus

from .robots import SHIPPED, pair

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


def setup(name: str, seed: int):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(p.lower, p.upper)
    admissible = [v.actuated for v in pair_census(p).verdicts if v.admissible]
    actuated = admissible[rng.integers(len(admissible))]
    closure = PairClosure(p, p.with_grasp(q0))
    # a random scheme at a random configuration may be near a singularity, where Newton's steps
    # from a start 5 mrad away need not converge: the regular cases are tested
    assume(closure.dependent_sigma(closure.jacobian(q0), [j for j in range(p.n) if j not in actuated]) > 0.1)
    return p, closure, q0, actuated, rng


@settings(max_examples=25)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_a_solve_closes_the_loop_near_its_start(name, seed):
    p, closure, q0, actuated, rng = setup(name, seed)
    target = q0[list(actuated)] + rng.uniform(-0.005, 0.005, len(actuated))
    result = closure.solve(actuated, target, q0)
    assert result.status == PairClosureStatus.OK and result.residual < 1e-12
    np.testing.assert_array_equal(result.q[list(actuated)], target)
    assert np.linalg.norm(closure.error(result.q)) < 1e-12
    assert np.abs(result.q - q0).max() < 1.0  # the branch of the warm start


@settings(max_examples=20)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_rates_and_accelerations_are_the_derivatives_of_the_closure(name, seed):
    p, closure, q0, actuated, rng = setup(name, seed)
    rows = list(actuated)
    qd_a, qdd_a = rng.normal(size=len(rows)), rng.normal(size=len(rows))
    h = 1e-4

    def at(t):  # the closed configuration with the actuated joints on a parabola
        return closure.solve(actuated, q0[rows] + t * qd_a + 0.5 * t**2 * qdd_a, q0).q

    before, here, after = at(-h), at(0.0), at(h)
    qd = closure.rates(here, qd_a, actuated)
    qdd = closure.accelerations(here, qd, qdd_a, actuated)
    fine = 1e-5  # the rates by a finer central difference: its error is h^2/6 of a third derivative
    np.testing.assert_allclose(qd, (at(fine) - at(-fine)) / (2 * fine), atol=1e-5 * (1 + np.abs(qd).max()))
    np.testing.assert_allclose(qdd, (after - 2 * here + before) / h**2, atol=2e-3 * (1 + np.abs(qdd).max()))
    np.testing.assert_allclose(closure.jacobian(here) @ qd, 0.0, atol=1e-10)


def test_an_inadmissible_scheme_is_singular():
    p = pair("so101_pair")
    (bad,) = [v.actuated for v in pair_census(p).verdicts if not v.admissible]
    closure = PairClosure(p)
    q = p.q_initial.copy()
    result = closure.solve(bad, q[list(bad)] + 0.01, q)
    assert result.status == PairClosureStatus.SINGULAR


def test_a_given_second_grasp_is_closed_from_the_initial_configuration_or_refused():
    import dataclasses

    import pytest

    from nao_coop_kinematics.closure.pair_closure import closed_initial
    from nao_coop_kinematics.model.arm_pair import build_arm_pair
    from nao_coop_kinematics.model.config_reader import ConfigError

    from .robots import description

    d = description("so101_pair")
    p = pair("so101_pair")
    assert closed_initial(p) is p  # "as at the initial configuration": closed already
    # the second tip 1 cm off where it is at the initial configuration: closed nearby
    model = p.model
    data = model.createData()
    import pinocchio as pin

    pin.framesForwardKinematics(model, data, p.to_pinocchio(p.q_initial))
    second = data.oMf[p.object_frame].actInv(data.oMf[p.tip_frames[1]])
    pose = np.concatenate([second.translation + [0.01, 0.0, 0.0], pin.rpy.matrixToRpy(second.rotation)])
    moved = build_arm_pair(dataclasses.replace(d, grasp=dataclasses.replace(d.grasp, second_in_object=pose)))
    closed = closed_initial(moved)
    assert np.linalg.norm(PairClosure(closed).error(closed.q_initial)) < 1e-12
    assert 0.0 < np.abs(closed.q_initial - p.q_initial).max() < 0.5
    far = np.array([5.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # 5 m away: no closed configuration
    unreachable = build_arm_pair(dataclasses.replace(d, grasp=dataclasses.replace(d.grasp, second_in_object=far)))
    with pytest.raises(ConfigError, match="grasp.second: the loop cannot be closed from the initial configuration"):
        closed_initial(unreachable)
