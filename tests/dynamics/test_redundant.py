"""The generalized CLIDM: k = 4 is today's CLIDM, the KKT multipliers, power balance, k > 4."""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics, PassiveFriction
from nao_coop_dynamics.model.direct import ClosedChainDynamics
from nao_coop_dynamics.model.internal_wrench import squeeze_wrench
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.model.redundant import DistributionSettings, RedundantDynamics
from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.closure.closure import dependent_sigma
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

ADMISSIBLE = [
    "10100-10001",
    "11100-00100",
    "11000-10100",
    "10011-01000",
    "00001-11100",
    "10001-10001",
    "11110-00000",
    "01000-10011",
]
seeds = st.integers(min_value=0, max_value=2**32 - 1)
extra_joints = st.lists(st.integers(0, 9), min_size=1, max_size=6, unique=True)
FRICTION = PassiveFriction(viscous=0.05, coulomb=0.02)


def closed_state(config, model, seed, mask, friction=None):
    """A random object, a regular closed state of scheme ``mask``; None near its singularity."""
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    grasped_model = with_grasp(model, q, grasped)
    minimal = ClosedLoopDynamics(grasped_model, friction=friction)
    scheme = parse_mask(mask)
    if dependent_sigma(minimal.chain.constraint_jacobian(q), scheme.dependent) < 1e-2:
        return None
    qd, qdd, result = minimal.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
    redundant = RedundantDynamics(grasped_model, grasped, friction=friction)
    return grasped_model, grasped, minimal, redundant, scheme, q, qd, qdd, result, rng


def superset(scheme, extra):
    return ActuatedSet(tuple(sorted(set(scheme.actuated) | set(extra))))


@settings(max_examples=30, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), friction=st.booleans())
def test_k4_reduces_to_todays_clidm(config, model, seed, mask, friction):
    drawn = closed_state(config, model, seed, mask, FRICTION if friction else None)
    if drawn is None:
        return
    *_, redundant, scheme, q, qd, qdd, minimal_result, _ = drawn
    result = redundant.inverse(q, qd, qdd, scheme)
    assert result.status == "ok" and result.distribution == "ok"
    np.testing.assert_allclose(result.tau, minimal_result.tau, rtol=1e-9, atol=1e-10)
    # with bounds nothing can move: the same torques, infeasible where they exceed the peak
    bounded = redundant.inverse(q, qd, qdd, scheme, DistributionSettings(peak=config.peak_torque))
    np.testing.assert_allclose(bounded.tau, minimal_result.tau, rtol=1e-9, atol=1e-10)
    exceeds = bool(np.any(np.abs(minimal_result.tau) > config.peak_torque))
    assert bounded.distribution == ("infeasible" if exceeds else "ok")


@settings(max_examples=30, deadline=None)
@given(
    seed=seeds,
    mask=st.sampled_from(ADMISSIBLE),
    extra=extra_joints,
    friction=st.booleans(),
    squeeze=st.floats(0.0, 3.0),
)
def test_cut_wrench_equals_the_kkt_direct_dynamics(config, model, seed, mask, extra, friction, squeeze):
    """The KKT system driven by the distributed torques gives back the accelerations and the
    same multipliers: the torques produce the motion, and lambda is the cut's wrench."""
    drawn = closed_state(config, model, seed, mask, FRICTION if friction else None)
    if drawn is None:
        return
    grasped_model, _, _, redundant, scheme, q, qd, qdd, _, _ = drawn
    actuated = superset(scheme, extra)
    target = squeeze_wrench(grasped_model, squeeze) if actuated.k > 4 else None
    result = redundant.inverse(q, qd, qdd, actuated, DistributionSettings(internal_target=target))
    passive = np.ones(10, dtype=bool)
    passive[actuated.actuated] = False
    direct = ClosedChainDynamics(grasped_model, friction=FRICTION if friction else None, passive=passive)
    solution = direct.accelerations(q, qd, result.tau)
    scale = max(1.0, np.abs(qdd).max())
    np.testing.assert_allclose(solution.qdd, qdd, rtol=1e-7, atol=1e-9 * scale)
    np.testing.assert_allclose(result.multipliers, solution.constraint_force, rtol=1e-7, atol=1e-9)


@settings(max_examples=30, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), extra=extra_joints, friction=st.booleans())
def test_power_balance_and_the_generalized_force(config, model, seed, mask, extra, friction):
    drawn = closed_state(config, model, seed, mask, FRICTION if friction else None)
    if drawn is None:
        return
    *_, redundant, scheme, q, qd, qdd, _, _ = drawn
    actuated = superset(scheme, extra)
    result = redundant.inverse(q, qd, qdd, actuated)
    # N_A^T tau_A = N^T (Gamma - tau_f), exactly
    np.testing.assert_allclose(
        result.basis[actuated.actuated].T @ result.tau[actuated.actuated],
        result.generalized_force,
        rtol=1e-10,
        atol=1e-11,
    )
    # the motors' power is the tree's power less the passive friction's (the cut does no work)
    tree_power = result.gamma_tree @ qd
    friction_power = (FRICTION.torque(qd[actuated.passive]) @ qd[actuated.passive]) if friction else 0.0
    assert result.tau @ qd == pytest.approx(tree_power - friction_power, rel=1e-9, abs=1e-11)


@settings(max_examples=25, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), extra=extra_joints)
def test_more_motors_never_cost_more_power(config, model, seed, mask, extra):
    """Least norm over the superset: the minimal scheme's torques are one of its solutions."""
    drawn = closed_state(config, model, seed, mask)
    if drawn is None:
        return
    *_, redundant, scheme, q, qd, qdd, minimal_result, _ = drawn
    actuated = superset(scheme, extra)
    result = redundant.inverse(q, qd, qdd, actuated)
    assert result.tau @ result.tau <= minimal_result.tau @ minimal_result.tau * (1 + 1e-12)
    # and weights move the load away from the heavily weighted joints
    weights = np.ones(actuated.k)
    heavy = int(np.argmax(np.abs(result.tau[actuated.actuated])))
    weights[heavy] = 100.0
    weighted = redundant.inverse(q, qd, qdd, actuated, DistributionSettings(weights=weights))
    joint = actuated.actuated[heavy]
    if actuated.k > 4:
        assert abs(weighted.tau[joint]) <= abs(result.tau[joint]) + 1e-12
    np.testing.assert_allclose(
        weighted.basis[actuated.actuated].T @ weighted.tau[actuated.actuated],
        weighted.generalized_force,
        rtol=1e-10,
        atol=1e-11,
    )


def test_a_reachable_internal_target_is_reached_and_the_squeeze_reports_its_missing_part(config, model):
    checked = 0
    for seed in itertools.count():
        drawn = closed_state(config, model, seed, "10100-10001")
        if drawn is None:
            continue
        grasped_model, _, _, redundant, scheme, q, qd, qdd, _, rng = drawn
        actuated = superset(scheme, [1, 6])  # 6 motors: a 2-D internal space
        free = redundant.inverse(q, qd, qdd, actuated)
        # a target inside the controllable internal space: the internal wrench of other torques
        n_act = free.basis[actuated.actuated]
        null = np.linalg.svd(n_act.T)[2][4:].T
        other = free.tau.copy()
        other[actuated.actuated] += null @ rng.normal(scale=0.05, size=2)
        # the internal wrench is affine in tau: measure it at ``other`` through the multipliers
        target = free.wrenches.internal + (
            _internal_at(redundant, q, qd, qdd, actuated, other)
            - _internal_at(redundant, q, qd, qdd, actuated, free.tau)
        )
        reached = redundant.inverse(
            q, qd, qdd, actuated, DistributionSettings(internal_target=target, peak=config.peak_torque * 10)
        )
        np.testing.assert_allclose(reached.wrenches.internal, target, atol=1e-8)
        np.testing.assert_allclose(reached.target_missing, 0.0, atol=1e-8)
        assert reached.distribution == "ok"
        # the pure squeeze is not in that space: reached + missing = target, missing reported
        squeeze = free.wrenches.internal + squeeze_wrench(grasped_model, 2.0)
        squeezed = redundant.inverse(q, qd, qdd, actuated, DistributionSettings(internal_target=squeeze))
        np.testing.assert_allclose(squeezed.wrenches.internal + squeezed.target_missing, squeeze, atol=1e-10)
        assert np.linalg.norm(squeezed.target_missing) > 1e-6
        assert np.linalg.norm(squeezed.target_missing) <= np.linalg.norm(squeeze - free.wrenches.internal) + 1e-9
        checked += 1
        if checked == 4:
            break


def _internal_at(redundant, q, qd, qdd, actuated, tau):
    """The internal wrench that torques ``tau`` (a solution) produce, via the multipliers."""
    from nao_coop_dynamics.model.internal_wrench import cut_to_left_wrench, decompose, object_rotation6, object_wrench

    constraint = redundant.chain.constraint_jacobian(q)
    gamma = pin.rnea(redundant.model, redundant.data, q, qd, qdd).copy()
    net = object_wrench(redundant.model, redundant.data, redundant.grasped, q, qd, qdd)
    left = cut_to_left_wrench(constraint, object_rotation6(redundant.model, redundant.data)) @ (gamma - tau)
    return decompose(left, net).internal


def test_bounds_move_the_torques_within_the_peak_and_keep_the_motion(config, model):
    found = 0
    for seed in range(200):
        drawn = closed_state(config, model, seed, "10100-10001")
        if drawn is None:
            continue
        *_, redundant, scheme, q, qd, qdd, _, rng = drawn
        actuated = superset(scheme, [1, 6])
        free = redundant.inverse(q, qd, qdd, actuated)
        tau = free.tau[actuated.actuated]
        # bounds the least-norm torques break but a nearby solution meets
        null = np.linalg.svd(free.basis[actuated.actuated].T)[2][4:].T
        other = tau + null @ rng.normal(scale=0.3 * np.abs(tau).max(), size=2)
        peak = np.full(10, 1e3)
        peak[actuated.actuated] = np.abs(other) * 1.001
        if np.all(np.abs(tau) <= peak[actuated.actuated]):
            continue
        bounded = redundant.inverse(q, qd, qdd, actuated, DistributionSettings(peak=peak))
        assert bounded.distribution == "bounded"
        assert np.all(np.abs(bounded.tau) <= peak * (1 + 1e-6))
        assert bounded.tau @ bounded.tau <= other @ other * (1 + 1e-6)
        assert bounded.tau @ bounded.tau >= free.tau @ free.tau * (1 - 1e-9)
        np.testing.assert_allclose(
            bounded.basis[actuated.actuated].T @ bounded.tau[actuated.actuated],
            bounded.generalized_force,
            rtol=1e-10,
            atol=1e-11,
        )
        # bounds no torque meets: reported infeasible, the unbounded torques returned
        hopeless = redundant.inverse(q, qd, qdd, actuated, DistributionSettings(peak=np.full(10, 1e-6)))
        assert hopeless.distribution == "infeasible"
        np.testing.assert_allclose(hopeless.tau, free.tau, atol=1e-12)
        found += 1
        if found == 5:
            break
    assert found == 5


def test_a_set_that_cannot_serve_the_motion_is_singular(config, model):
    drawn = closed_state(config, model, 3, "10100-10001")
    *_, redundant, _, q, qd, qdd, _, _ = drawn
    result = redundant.inverse(q, qd, qdd, ActuatedSet((1, 2, 3, 4, 6, 7)))  # neither 1 nor 6
    assert result.status == "singular" and np.all(np.isnan(result.tau)) and result.min_sigma < 1e-7
