"""Loop closure: solved positions close the loop; rates and Jacobians match finite differences."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.sampling import nearby_closed_configuration, random_grasp
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import Scheme, all_schemes

SCHEMES = all_schemes()
schemes = st.sampled_from(SCHEMES)
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def closed_setup(config, model, seed, scheme, spread=0.3):
    """A random object (grasp), a chain, and a second closed configuration for ``scheme``."""
    rng = np.random.default_rng(seed)
    q_grasp = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, q_grasp, None))
    result = nearby_closed_configuration(chain, scheme, q_grasp, rng, spread)
    return chain, q_grasp, result, rng


def regular(chain, q, scheme, sigma=1e-3):
    dep = chain.constraint_jacobian(q)[:, list(scheme.dependent)]
    return np.linalg.svd(dep, compute_uv=False)[-1] > sigma


@settings(max_examples=80, deadline=None)
@given(scheme=schemes, seed=seeds)
def test_solved_positions_close_the_loop(config, model, scheme, seed):
    chain, q_grasp, result, _ = closed_setup(config, model, seed, scheme)
    assert chain.residual(q_grasp) < 1e-12  # the grasp configuration is closed by construction
    if result is None:  # inadmissible schemes and singular grasps may have no regular neighbour
        return
    assert result.status == "ok"
    assert result.residual < 1e-10
    assert chain.residual(result.q) < 1e-10  # re-evaluated independently of the solver's bookkeeping
    # solved again from the grasp for the same actuated values: they are kept exactly, the loop closes
    target = result.q[scheme.actuated]
    again = chain.solve_positions(scheme, target, q_grasp)
    np.testing.assert_array_equal(again.q[scheme.actuated], target)
    assert again.status != "ok" or chain.residual(again.q) < 1e-10


@settings(max_examples=60, deadline=None)
@given(scheme=schemes, seed=seeds)
def test_rates_satisfy_the_velocity_and_acceleration_constraints(config, model, scheme, seed):
    chain, q, _, rng = closed_setup(config, model, seed, scheme)
    if not regular(chain, q, scheme):
        return
    qd_act, qdd_act = rng.normal(size=4), rng.normal(size=4)
    qd = chain.velocities(q, scheme, qd_act)
    qdd = chain.accelerations(q, qd, scheme, qdd_act)
    constraint = chain.constraint_jacobian(q)
    # round-off: relative to the size of the rates (large near a singularity)
    np.testing.assert_allclose(constraint @ qd, 0.0, atol=1e-14 * (1 + np.abs(qd).max()))
    np.testing.assert_allclose(
        constraint @ qdd + chain.drift(q, qd), 0.0, atol=1e-14 * (1 + np.abs(qdd).max() + np.abs(qd).max() ** 2)
    )
    np.testing.assert_array_equal(qd[list(scheme.actuated)], qd_act)


def test_drift_equals_pinocchio_jacobian_time_variation(config, model):
    """Jdot_s qd from classical accelerations equals dJ/dt qd from Pinocchio's own dJ."""
    import pinocchio as pin

    rng = np.random.default_rng(3)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = with_grasp(model, q, None)
    chain = ClosedChain(grasped)
    scheme = Scheme((0, 2, 5, 9))
    qd = chain.velocities(q, scheme, rng.normal(size=4))
    data = grasped.createData()
    pin.computeJointJacobiansTimeVariation(grasped, data, q, qd)
    pin.updateFramePlacements(grasped, data)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    jdot = pin.getFrameJacobianTimeVariation(grasped, data, chain.frame_10, lwa) - pin.getFrameJacobianTimeVariation(
        grasped, data, chain.frame_11, lwa
    )
    np.testing.assert_allclose(chain.drift(q, qd), jdot @ qd, atol=1e-12)


@pytest.mark.parametrize("seed", range(8))
def test_velocities_and_accelerations_equal_finite_differences_along_a_path(config, model, seed):
    """Solve positions along q_act(t) = q0 + t v + t^2 a / 2; differentiate numerically."""
    scheme = Scheme((0, 2, 5, 9))  # 10100-10001, the paper's choice (Table 2 no. 41)
    chain, q0, _, rng = closed_setup(config, model, 1000 + seed, scheme)
    if not regular(chain, q0, scheme, 1e-2):
        pytest.skip("random grasp too close to a singularity for finite differences")
    v, a = rng.normal(size=4) * 0.3, rng.normal(size=4) * 0.3
    act = list(scheme.actuated)
    h = 1e-4
    path = {}
    q_prev = q0
    for k in (-2, -1, 0, 1, 2):
        t = k * h
        result = chain.solve_positions(scheme, q0[act] + t * v + 0.5 * t * t * a, q_prev)
        assert result.ok
        path[k] = result.q
    qd_fd = (path[1] - path[-1]) / (2 * h)
    qdd_fd = (path[1] - 2 * path[0] + path[-1]) / h**2
    qd = chain.velocities(path[0], scheme, v)
    qdd = chain.accelerations(path[0], qd, scheme, a)
    np.testing.assert_allclose(qd, qd_fd, rtol=1e-5, atol=1e-6)  # O(h^2) truncation
    np.testing.assert_allclose(qdd, qdd_fd, rtol=1e-3, atol=2e-3)


@settings(max_examples=40, deadline=None)
@given(scheme=schemes, seed=seeds)
def test_actuated_jacobian_equals_finite_differences_of_the_object_pose(config, model, scheme, seed):
    import pinocchio as pin

    chain, q, _, _ = closed_setup(config, model, seed, scheme)
    if not regular(chain, q, scheme, 1e-2):
        return
    j_act = chain.actuated_jacobian(q, scheme)
    act = list(scheme.actuated)
    h = 1e-5  # solver tolerance 1e-12 / h and O(h^2) truncation both near 1e-7

    def object_pose(q_act):
        # the solution error is the residual over sigma_min(J_s,dep): solve tightly
        result = chain.solve_positions(scheme, q_act, q, tol=1e-14)
        assert result.ok
        chain.closure_error(result.q)
        return chain.data.oMf[chain.frame_10].copy()

    centre = object_pose(q[act])
    for column in range(4):
        step = np.zeros(4)
        step[column] = h
        plus, minus = object_pose(q[act] + step), object_pose(q[act] - step)
        linear = (plus.translation - minus.translation) / (2 * h)
        angular = pin.log3(plus.rotation @ minus.rotation.T) / (2 * h)  # world axes
        np.testing.assert_allclose(j_act[:3, column], linear, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(j_act[3:, column], angular, rtol=1e-5, atol=1e-5)
    del centre


def test_unreachable_pose_is_a_reported_failure(config, model):
    rng = np.random.default_rng(5)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    chain = ClosedChain(with_grasp(model, q, None))
    scheme = Scheme((0, 1, 5, 6))  # both shoulders actuated
    # pull the shoulders far apart in pitch: the hands cannot stay on the object
    q_act = q[[0, 1, 5, 6]] + np.array([0.0, -1.2, 0.0, 1.2])
    result = chain.solve_positions(scheme, q_act, q, max_iterations=60)
    assert result.status in ("unreachable", "singular")
    assert not result.ok
