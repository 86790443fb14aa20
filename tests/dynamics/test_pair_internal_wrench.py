"""model/pair_internal_wrench.py across the shipped pairs: each hand's wrench is the one its
own arm's bare dynamics need (tau = Gamma_bare + J^T w on every joint of each arm, an
independent check of the cut, the balance and the frames), the affine model is exact in tau_A,
and a squeeze is a pure force along the tips' line."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, pair

from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.model.pair_internal_wrench import PairInternalWrench, object_inertia
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.closure.pair_constraint import LWA

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


def to_world(data, frame_id: int, point: np.ndarray, wrench: np.ndarray) -> np.ndarray:
    """An object-frame wrench as [force; moment] in world axes, moments about ``point``."""
    at = pin.SE3(np.eye(3), point)
    return np.linalg.solve((data.oMf[frame_id].inverse() * at).toDualActionMatrix(), wrench)


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_each_hands_wrench_is_what_its_bare_arm_needs(name, seed):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    model = p.with_grasp(q)
    dynamics, closure, wrench = PairDynamics(p, model), PairClosure(p, model), PairInternalWrench(p, model)
    m = p.n - 6
    qd = dynamics.basis(q, m) @ rng.normal(size=m)
    actuated = tuple(sorted(rng.choice(p.n, m, replace=False)))
    qdd = closure.accelerations(q, qd, rng.normal(size=m), actuated)
    result = dynamics.inverse(q, qd, qdd, actuated)
    assume(result.status == DynamicsStatus.OK)  # near a singularity the torques lose digits as 1 / sigma
    hands = wrench.wrenches(q, qd, qdd, result.gamma, actuated, result.tau[list(actuated)])
    np.testing.assert_allclose(
        hands.first + hands.second, hands.object, atol=1e-12 * max(1.0, np.abs(hands.object).max())
    )
    # the bare arms (no object) with each hand's wrench on them: the CLIDM's torques, joint by joint
    bare, data = p.bare, p.bare.createData()
    v, a = np.zeros(bare.nv), np.zeros(bare.nv)
    v[p.v_index], a[p.v_index] = qd, qdd
    gamma_bare = pin.rnea(bare, data, p.to_pinocchio(q), v, a)[p.v_index]
    full = model.createData()
    pin.computeJointJacobians(model, full, p.to_pinocchio(q))
    pin.updateFramePlacements(model, full)
    first_at = full.oMf[p.object_frame].translation
    second_at = full.oMf[p.tip_frames[1]].translation
    j_first = pin.getFrameJacobian(model, full, p.object_frame, LWA)[:, p.v_index]
    j_second = pin.getFrameJacobian(model, full, p.tip_frames[1], LWA)[:, p.v_index]
    expected = (
        gamma_bare
        + j_first.T @ to_world(full, p.object_frame, first_at, hands.first)
        + j_second.T @ to_world(full, p.object_frame, second_at, hands.second)
    )
    scale = max(1.0, np.abs(result.gamma).max())
    np.testing.assert_allclose(result.tau, expected, rtol=0, atol=1e-8 * scale)


@settings(max_examples=15, deadline=None)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_affine_model_is_exact_and_a_squeeze_is_internal(name, seed):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    model = p.with_grasp(q)
    wrench = PairInternalWrench(p, model)
    qd, qdd, gamma = rng.normal(size=p.n), rng.normal(size=p.n), rng.normal(size=p.n)
    actuated = tuple(sorted(rng.choice(p.n, p.n - 5, replace=False)))
    offset, mapping, net = wrench.affine(q, qd, qdd, gamma, actuated)
    tau = rng.normal(size=len(actuated))
    hands = wrench.wrenches(q, qd, qdd, gamma, actuated, tau)
    np.testing.assert_allclose(hands.internal, offset - mapping @ tau, atol=1e-12 * max(1.0, np.abs(offset).max()))
    np.testing.assert_allclose(
        hands.internal, 0.5 * (hands.second - hands.first), atol=1e-9 * max(1.0, np.abs(net).max())
    )
    squeeze = wrench.squeeze(q, 3.0)
    assert np.linalg.norm(squeeze[:3]) == pytest.approx(3.0, rel=1e-12)
    # a pure force along the tips' line: no moment about either tip, and directed from the second to the first
    data = model.createData()
    pin.framesForwardKinematics(model, data, p.to_pinocchio(q))
    frame = data.oMf[p.object_frame]
    first, second = (frame.rotation.T @ (data.oMf[f].translation - frame.translation) for f in p.tip_frames)
    for tip in (first, second):
        moment = squeeze[3:] - np.cross(tip, squeeze[:3])
        assert np.linalg.norm(moment) < 1e-12 * max(1.0, np.linalg.norm(tip))
    np.testing.assert_allclose(squeeze[:3], -3.0 * (second - first) / np.linalg.norm(second - first), atol=1e-12)


def test_the_objects_inertia_is_the_described_one():
    p = pair("so101_pair")
    inertia = object_inertia(p, p.model)
    spec = p.description.object
    assert inertia.mass == pytest.approx(spec.mass, rel=1e-12)
    in_object = p.model.frames[p.object_frame].placement.actInv(inertia)  # the description's frame
    np.testing.assert_allclose(in_object.lever, spec.com, atol=1e-12)
    np.testing.assert_allclose(in_object.inertia, pin.Inertia(spec.mass, spec.com, spec.inertia).inertia, atol=1e-12)
