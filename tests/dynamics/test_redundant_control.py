"""The controller's law with k >= 4 motors (redundant_control.py): k = 4 is today's computed
torque, the distribution serves the commanded motion exactly, the squeeze target is reached when
the bounds allow, an infeasible sample is reported."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.control.redundant_control import (
    QP_INFEASIBLE,
    QP_NOT_USED,
    QP_SINGULAR,
    QP_SOLVED,
    QP_UNBOUNDED,
    redundant_cycle,
    redundant_torque,
)
from nao_coop_dynamics.distribution.torque_distribution import WRENCH_SCALE
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.internal_wrench import squeeze_wrench
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_kinematics.actuation import ActuatedSet, motion_basis, parse_actuated
from nao_coop_kinematics.closure.closure import dependent_sigma
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

ADMISSIBLE = ["10100-10001", "11100-00100", "11000-10100", "10011-01000", "00001-11100", "10001-10001"]
seeds = st.integers(min_value=0, max_value=2**32 - 1)
extra_joints = st.lists(st.integers(0, 9), min_size=1, max_size=6, unique=True)
gains = st.tuples(st.floats(0.0, 1000.0), st.floats(0.0, 100.0))


def drawn_state(config, model, seed, mask):
    """A random object and a regular closed state of ``mask`` with a nearby reference; None
    near that scheme's singularity."""
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    grasped_model = with_grasp(model, q, grasped)
    minimal = ClosedLoopDynamics(grasped_model)
    scheme = parse_mask(mask)
    if dependent_sigma(minimal.chain.constraint_jacobian(q), scheme.dependent) < 1e-2:
        return None
    qd = minimal.chain.velocities(q, scheme, rng.normal(size=4))
    reference = (q + 0.02 * rng.normal(size=10), qd + 0.1 * rng.normal(size=10), rng.normal(size=10))
    return grasped_model, grasped, minimal, RedundantDynamics(grasped_model, grasped), scheme, q, qd, reference


def superset(scheme, extra):
    return ActuatedSet(tuple(sorted(set(scheme.actuated) | set(extra))))


@settings(max_examples=30, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), gain=gains)
def test_k4_is_todays_computed_torque(config, model, seed, mask, gain):
    drawn = drawn_state(config, model, seed, mask)
    if drawn is None:
        return
    _, _, minimal, redundant, scheme, q, qd, reference = drawn
    today = computed_torque(minimal, scheme, q, qd, *reference, *gain, config.peak_torque)
    cycle = redundant_torque(redundant, scheme, q, qd, *reference, *gain, config.peak_torque)
    assert cycle.qp_status == QP_NOT_USED and cycle.status == today.status
    np.testing.assert_allclose(cycle.tau, today.tau, rtol=1e-10, atol=1e-10)
    np.testing.assert_array_equal(cycle.saturated, today.saturated)
    assert abs(cycle.tracking_error - today.tracking_error) < 1e-12
    # the same call with an ActuatedSet of 4 joints is the same law
    as_set = redundant_torque(redundant, ActuatedSet.of(scheme), q, qd, *reference, *gain, config.peak_torque)
    np.testing.assert_allclose(as_set.tau, today.tau, rtol=1e-10, atol=1e-10)


@settings(max_examples=30, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), extra=extra_joints, gain=gains)
def test_the_torques_serve_the_commanded_motion_exactly(config, model, seed, mask, extra, gain):
    """N_A^T tau_A = N^T Gamma_tree at the commanded (closed) motion, the motors' power is the
    tree's, and the commanded acceleration is the least-squares projection on the 4 DoF."""
    drawn = drawn_state(config, model, seed, mask)
    if drawn is None:
        return
    grasped_model, _, _, redundant, scheme, q, qd, (q_ref, qd_ref, qdd_ref) = drawn
    actuated = superset(scheme, extra)
    act = actuated.actuated
    unbounded = np.full(10, np.inf)
    cycle = redundant_torque(redundant, actuated, q, qd, q_ref, qd_ref, qdd_ref, *gain, unbounded)
    assert cycle.status in ("ok", "near_singular")
    assert cycle.qp_status == (QP_NOT_USED if actuated.k == 4 else QP_UNBOUNDED)
    constraint = redundant.chain.constraint_jacobian(q)
    basis = motion_basis(constraint)
    # the rates and accelerations are admissible (the closure holds to second order)
    scale = max(1.0, np.abs(cycle.qdd).max())
    np.testing.assert_allclose(constraint @ cycle.qd, 0.0, atol=1e-12 * max(1.0, np.abs(qd).max()))
    drift = redundant.chain.drift(q, cycle.qd)
    np.testing.assert_allclose(constraint @ cycle.qdd + drift, 0.0, atol=1e-10 * scale)
    # the actuated acceleration error is orthogonal to what the 4 DoF can do (least squares)
    kp, kd = gain
    qdd_cmd = qdd_ref[act] + kd * (qd_ref[act] - qd[act]) + kp * (q_ref[act] - q[act])
    np.testing.assert_allclose(basis[act].T @ (cycle.qdd[act] - qdd_cmd), 0.0, atol=1e-9 * scale)
    gamma = pin.rnea(grasped_model, grasped_model.createData(), q, cycle.qd, cycle.qdd)
    force_scale = max(1.0, np.abs(gamma).max())
    np.testing.assert_allclose(basis[act].T @ cycle.tau[act], basis.T @ gamma, rtol=1e-10, atol=1e-11 * force_scale)
    assert abs(cycle.qd @ cycle.tau - cycle.qd @ gamma) <= 1e-9 * force_scale * max(1.0, np.abs(cycle.qd).max())
    assert np.all(cycle.tau[actuated.passive] == 0.0)


@settings(max_examples=20, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), squeeze=st.floats(0.2, 3.0))
def test_a_squeeze_is_reached_with_ten_motors_when_the_bounds_allow(config, model, seed, mask, squeeze):
    """With all 10 joints actuated the internal directions span the 6-D internal wrenches: the
    pure squeeze is reachable; within the peak torques it is reached."""
    drawn = drawn_state(config, model, seed, mask)
    if drawn is None:
        return
    grasped_model, _, _, redundant, scheme, q, qd, reference = drawn
    target = squeeze_wrench(grasped_model, squeeze)
    every = ActuatedSet(tuple(range(10)))
    unbounded = np.full(10, np.inf)
    reached = redundant_torque(redundant, every, q, qd, *reference, 100.0, 20.0, unbounded, None, target)
    assert reached.qp_status == QP_UNBOUNDED
    np.testing.assert_allclose(reached.internal, target, atol=1e-8 * max(1.0, squeeze))
    np.testing.assert_allclose(reached.missing, 0.0, atol=1e-8 * max(1.0, squeeze))
    # without a target: least power, which a target can only raise
    free = redundant_torque(redundant, every, q, qd, *reference, 100.0, 20.0, unbounded)
    assert free.tau @ free.tau <= reached.tau @ reached.tau * (1 + 1e-9)
    # within the peak torques: reached where the bounds allow it, and the bounds always hold
    bounded = redundant_torque(redundant, every, q, qd, *reference, 100.0, 20.0, config.peak_torque, None, target)
    if np.all(np.abs(reached.tau) <= config.peak_torque):
        assert bounded.qp_status == QP_UNBOUNDED
        np.testing.assert_allclose(bounded.missing, 0.0, atol=1e-8 * max(1.0, squeeze))
    elif bounded.qp_status == QP_SOLVED:
        assert np.all(np.abs(bounded.tau) <= config.peak_torque * (1 + 1e-6))
        # the QP reaches the target as closely as the bounds allow: no worse than without it
        miss = np.linalg.norm(WRENCH_SCALE * bounded.missing)
        assert miss <= np.linalg.norm(WRENCH_SCALE * (target - free.internal)) * (1 + 1e-6) + 1e-9
    else:
        assert bounded.qp_status == QP_INFEASIBLE


@settings(max_examples=20, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), extra=extra_joints)
def test_an_infeasible_sample_is_reported_and_clamped(config, model, seed, mask, extra):
    drawn = drawn_state(config, model, seed, mask)
    if drawn is None:
        return
    _, _, _, redundant, scheme, q, qd, reference = drawn
    actuated = superset(scheme, extra)
    free = redundant_torque(redundant, actuated, q, qd, *reference, 100.0, 20.0, np.full(10, np.inf))
    # bounds far below what the motion needs: even the least-infinity-norm torques exceed them
    tiny = np.full(10, 1e-3 * np.abs(free.tau).max())
    cycle = redundant_torque(redundant, actuated, q, qd, *reference, 100.0, 20.0, tiny)
    assert cycle.qp_status == (QP_NOT_USED if actuated.k == 4 else QP_INFEASIBLE)
    assert cycle.saturated.any() and np.all(np.abs(cycle.tau) <= tiny)


def test_an_inadmissible_set_is_singular_and_commands_nothing(config, model):
    drawn = drawn_state(config, model, 3, "10100-10001")
    assert drawn is not None
    _, _, _, redundant, _, q, qd, reference = drawn
    # no admissible 4-joint scheme in it (the actuation census): rank(N_A) < 4 everywhere
    cycle = redundant_torque(redundant, parse_actuated("01110-01100"), q, qd, *reference, 1.0, 1.0, config.peak_torque)
    assert cycle.status == "singular" and cycle.qp_status == QP_SINGULAR
    assert np.all(cycle.tau == 0.0) and not cycle.saturated.any()


@settings(max_examples=20, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), extra=extra_joints, weight=st.floats(0.01, 100.0))
def test_a_reachable_target_is_reached_with_five_motors_or_more(config, model, seed, mask, extra, weight):
    """The internal wrench of another distribution of the same motion (other weights) lies in the
    controllable internal space: as a target, it is reached exactly."""
    drawn = drawn_state(config, model, seed, mask)
    if drawn is None:
        return
    _, _, _, redundant, scheme, q, qd, reference = drawn
    actuated = superset(scheme, extra)
    if actuated.k == 4:
        return
    unbounded = np.full(10, np.inf)
    weights = np.ones(10)
    weights[actuated.actuated[0]] = weight
    other = redundant_torque(redundant, actuated, q, qd, *reference, 100.0, 20.0, unbounded, weights)
    cycle = redundant_torque(redundant, actuated, q, qd, *reference, 100.0, 20.0, unbounded, None, other.internal)
    scale = max(1.0, np.abs(other.internal).max())
    np.testing.assert_allclose(cycle.internal, other.internal, atol=1e-8 * scale)
    np.testing.assert_allclose(cycle.missing, 0.0, atol=1e-8 * scale)
    # the same motion: the torques differ only along the internal directions
    np.testing.assert_allclose(cycle.qdd, other.qdd, rtol=0, atol=0)


@settings(max_examples=10, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE), extra=extra_joints, squeeze=st.floats(0.2, 3.0))
def test_the_node_cycle_is_the_law_under_its_live_parameters(config, model, seed, mask, extra, squeeze):
    """redundant_cycle: the controller's parameters (a squeeze target, the motor weights) read by name."""
    drawn = drawn_state(config, model, seed, mask)
    if drawn is None:
        return
    grasped_model, _, _, redundant, scheme, q, qd, reference = drawn
    joints, weights = superset(scheme, extra), np.linspace(1.0, 2.0, 10)
    values = {"internal_target": "squeeze", "squeeze": squeeze, "internal_wrench_target": [0.0] * 6}
    values["motor_weights"] = list(weights)
    cycle = redundant_cycle(redundant, joints, q, qd, np.stack(reference), 100.0, 20.0, config.peak_torque, values.get)
    target = squeeze_wrench(grasped_model, squeeze)
    law = redundant_torque(redundant, joints, q, qd, *reference, 100.0, 20.0, config.peak_torque, weights, target)
    np.testing.assert_array_equal(cycle.tau, law.tau)
    np.testing.assert_array_equal(cycle.target, target)
    assert cycle.qp_status == law.qp_status
