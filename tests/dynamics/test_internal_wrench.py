"""The object's Newton-Euler wrench, the hands' decomposition and the squeeze direction."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.internal_wrench import decompose, object_wrench, squeeze_wrench
from nao_coop_dynamics.model.objects import random_object
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import GRASP_FRAME, with_grasp


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_object_wrench_is_what_the_object_adds_to_the_tree(config, model, seed):
    """RNEA with the object minus without it = J_11^T w_obj (frame 11 = the object frame)."""
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    with_object, without = with_grasp(model, q, grasped), with_grasp(model, q, None)
    qd, qdd = rng.normal(size=10), rng.normal(size=10)  # any motion of the tree will do
    data, bare = with_object.createData(), without.createData()
    difference = pin.rnea(with_object, data, q, qd, qdd) - pin.rnea(without, bare, q, qd, qdd)
    net = object_wrench(with_object, data, grasped, q, qd, qdd)
    pin.computeJointJacobians(without, bare, q)
    jacobian = pin.getFrameJacobian(without, bare, without.getFrameId(GRASP_FRAME), pin.ReferenceFrame.LOCAL)
    np.testing.assert_allclose(difference, jacobian.T @ net, rtol=1e-9, atol=1e-12)
    assert np.all(object_wrench(without, bare, None, q, qd, qdd) == 0.0)


def test_decomposition_convention():
    rng = np.random.default_rng(0)
    left, net = rng.normal(size=6), rng.normal(size=6)
    hands = decompose(left, net)
    np.testing.assert_allclose(hands.left + hands.right, net)
    # internal part: opposite on the two hands; the rest splits the object's wrench equally
    np.testing.assert_allclose(hands.left - hands.internal, hands.right + hands.internal)
    np.testing.assert_allclose((hands.left - hands.internal) * 2, net)
    massless = decompose(left, np.zeros(6))
    np.testing.assert_allclose(massless.right, -left)
    np.testing.assert_allclose(massless.internal, left)


def test_squeeze_points_from_the_left_grasp_towards_the_right(config, model):
    rng = np.random.default_rng(1)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped_model = with_grasp(model, q, None)
    data = grasped_model.createData()
    pin.framesForwardKinematics(grasped_model, data, q)
    squeeze = squeeze_wrench(grasped_model, 2.0)
    left = data.oMf[grasped_model.getFrameId("mdh_10")].translation
    right = data.oMf[grasped_model.getFrameId("mdh_5")].translation
    rotation = data.oMf[grasped_model.getFrameId(GRASP_FRAME)].rotation
    np.testing.assert_allclose(rotation @ squeeze[:3], 2.0 * (right - left) / np.linalg.norm(right - left), atol=1e-12)
    assert np.all(squeeze[3:] == 0.0)
