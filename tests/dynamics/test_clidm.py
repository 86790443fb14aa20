"""CLIDM (eq. 44-47) against the KKT solution, friction, the singular status, statics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics, PassiveFriction
from nao_coop_dynamics.model.direct import ClosedChainDynamics
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import GraspedObject, with_grasp
from nao_coop_kinematics.schemes import parse_mask

from .strategies import ADMISSIBLE, grasped_model, random_regular_state, seeds


@settings(max_examples=40, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE))
def test_clidm_equals_the_kkt_solution_with_the_same_actuated_joints(config, model, seed, mask):
    drawn = random_regular_state(config, model, seed, mask)
    if drawn is None:
        return
    grasped, dynamics, scheme, q, qd, qdd, result = drawn
    assert result.status == "ok"
    assert np.all(result.tau[scheme.dependent] == 0.0)
    # the same motion by Lagrange multipliers: M qdd + h = S^T tau + J_s^T lambda, solved
    # for the 4 actuator torques and the 6 multipliers together
    data = grasped.createData()
    mass = pin.crba(grasped, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    bias = pin.nonLinearEffects(grasped, data, q, qd)
    constraint = dynamics.chain.constraint_jacobian(q)
    selection = np.eye(10)[:, scheme.actuated]
    unknowns = np.linalg.solve(np.hstack([selection, constraint.T]), mass @ qdd + bias)
    np.testing.assert_allclose(result.tau[scheme.actuated], unknowns[:4], rtol=1e-8, atol=1e-9)


def test_friction_off_by_default_changes_nothing(config, model):
    grasped, q, rng = grasped_model(config, model, 3)
    scheme = parse_mask("11000-10100")
    qd, qdd, plain = ClosedLoopDynamics(grasped).inverse_from_actuated(q, np.ones(4), np.ones(4), scheme)
    explicit = ClosedLoopDynamics(grasped, PassiveFriction(0.0, 0.0)).inverse(q, qd, qdd, scheme)
    np.testing.assert_array_equal(plain.tau, explicit.tau)
    with_friction = ClosedLoopDynamics(grasped, PassiveFriction(viscous=0.01)).inverse(q, qd, qdd, scheme)
    assert not np.allclose(with_friction.tau, plain.tau)
    # friction on passive joints: its power is the dissipation, tau.qd grows by viscous |qd_dep|^2
    dep = scheme.dependent
    extra = (with_friction.tau - plain.tau) @ qd
    assert np.isclose(extra, 0.01 * qd[dep] @ qd[dep])


def test_singular_pose_gets_a_status_not_huge_numbers(config, model):
    q = random_grasp(config.lower_mdh, config.upper_mdh, np.random.default_rng(4))
    q[5] = q[0]  # theta1 = theta6: actuation singularity of scheme 5 (11100-01000)
    grasped = with_grasp(model, q, GraspedObject(0.2, np.zeros(3), np.eye(3) * 1e-4))
    result = ClosedLoopDynamics(grasped).inverse(q, np.zeros(10), np.zeros(10), parse_mask("11100-01000"))
    assert result.status == "singular" and np.all(np.isnan(result.tau))
    # an inadmissible scheme is singular everywhere
    result = ClosedLoopDynamics(grasped).inverse(q, np.zeros(10), np.zeros(10), parse_mask("01100-01100"))
    assert result.status == "singular"


def test_gravity_only_statics_hold_the_object(config, model):
    """At rest, CLIDM torques balance gravity: the KKT accelerations are zero."""
    grasped, q, _ = grasped_model(config, model, 9)
    scheme = parse_mask("10100-10001")
    result = ClosedLoopDynamics(grasped).inverse(q, np.zeros(10), np.zeros(10), scheme)
    solution = ClosedChainDynamics(grasped).accelerations(q, np.zeros(10), result.tau)
    np.testing.assert_allclose(solution.qdd, 0.0, atol=1e-8)
