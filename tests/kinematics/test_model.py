"""The Pinocchio model against independent references: eq. 1, NAO's description, Section 2."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings

from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.model.model import GRASP_FRAME, GraspedObject, grasp_placement, with_grasp
from nao_coop_kinematics.model.nao_description import nao_forward_kinematics

from .strategies import configurations


def frames_of(model, q):
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return data


@settings(max_examples=60, deadline=None)
@given(q=configurations)
def test_pinocchio_frames_equal_product_of_eq1(config, model, q):
    data = frames_of(model, q)
    expected = forward_kinematics(config.mdh, q)
    for j in range(1, 11):
        np.testing.assert_allclose(data.oMf[model.getFrameId(f"mdh_{j}")].homogeneous, expected[j - 1], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(q=configurations)
def test_mdh_model_matches_nao_description_through_offsets_and_signs(config, model, q):
    """Each NAO link frame, placed on the MDH model, is where NAO's own FK puts it."""
    data = frames_of(model, q)
    nao = nao_forward_kinematics(config.nao_joints, config.to_nao(q))
    for j, link in enumerate(config.nao_links):
        np.testing.assert_allclose(data.oMf[model.getFrameId(f"nao_{link.name}")].homogeneous, nao[j], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(q=configurations)
def test_nao_joint_axes_are_the_mdh_z_axes(config, q):
    """Independent of X_j: NAO's joint j lies on MDH z_j, pointing along nao_sign * z_j."""
    mdh = forward_kinematics(config.mdh, q)
    nao = nao_forward_kinematics(config.nao_joints, config.to_nao(q))
    for j, joint in enumerate(config.nao_joints):
        z_axis, origin = mdh[j][:3, 2], mdh[j][:3, 3]
        nao_axis = nao[j][:3, :3] @ joint.axis
        np.testing.assert_allclose(nao_axis, joint.nao_sign * z_axis, atol=1e-12)
        offset = nao[j][:3, 3] - origin
        np.testing.assert_allclose(np.cross(offset, z_axis), 0.0, atol=1e-12)


def test_nao_zero_pose_points_the_arms_forward(config):
    """At NAO's zero pose both arms are straight and point along x0 (NAO's documentation)."""
    frames = forward_kinematics(config.mdh, config.from_nao(np.zeros(10)))
    for wrist, shoulder in ((4, 0), (9, 5)):
        arm = frames[wrist][:3, 3] - frames[shoulder][:3, 3]
        assert arm[0] > 0.15 and abs(arm[2]) < 1e-12


def closest_points(p1, d1, p2, d2):
    """Closest points of two lines p + t d; None for parallel lines."""
    n = np.cross(d1, d2)
    if np.linalg.norm(n) < 1e-12:
        return None
    t1 = np.dot(np.cross(p2 - p1, d2), n) / np.dot(n, n)
    t2 = np.dot(np.cross(p2 - p1, d1), n) / np.dot(n, n)
    return p1 + t1 * d1, p2 + t2 * d2


@settings(max_examples=60, deadline=None)
@given(q=configurations)
def test_universal_and_spherical_joints_of_section_2(config, q):
    frames = forward_kinematics(config.mdh, q)
    axis = [(f[:3, 3], f[:3, 2]) for f in frames]
    # axes 1 and 6 coincide (same line)
    (p1, d1), (p6, d6) = axis[0], axis[5]
    np.testing.assert_allclose(np.cross(d1, d6), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(p6 - p1, d1), 0.0, atol=1e-12)
    for first in (0, 5):
        # U joint: axes 1-2 (6-7) meet at A
        a, a_other = closest_points(*axis[first], *axis[first + 1])
        np.testing.assert_allclose(a, a_other, atol=1e-12)
        # S joint: axes 3-4-5 (8-9-10) meet at B, the origin of frames 4 and 5
        b = frames[first + 3][:3, 3]
        for k in (2, 3, 4):
            p, d = axis[first + k]
            np.testing.assert_allclose(np.cross(b - p, d), 0.0, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(q_grasp=configurations, q=configurations)
def test_grasp_frame_11_coincides_with_frame_10_at_the_grasp(config, model, q_grasp, q):
    grasped = GraspedObject(mass=0.2, com=np.array([0.01, 0.0, 0.05]), inertia_com=np.diag([1e-4, 2e-4, 3e-4]))
    grasped_model = with_grasp(model, q_grasp, grasped)
    data = frames_of(grasped_model, q_grasp)
    frame_10 = data.oMf[grasped_model.getFrameId("mdh_10")]
    frame_11 = data.oMf[grasped_model.getFrameId(GRASP_FRAME)]
    np.testing.assert_allclose(frame_11.homogeneous, frame_10.homogeneous, atol=1e-12)
    # 5T11 is a constant of the object: computed at q it is something else in general
    assert grasp_placement(model, q_grasp).isApprox(
        grasped_model.frames[grasped_model.getFrameId(GRASP_FRAME)].placement
    )
    assert np.isclose(grasped_model.inertias[5].mass, model.inertias[5].mass + 0.2)
    assert np.isclose(model.inertias[5].mass, config.nao_links[4].mass)  # the original is untouched


def test_table4_joint_speeds_agree_with_nao_description(config):
    """Independent data: no-load speed / reduction against the URDF's velocity limits."""
    for motor, joint in zip(config.motors, config.nao_joints):
        assert abs(motor.speed_limit_joint / joint.velocity - 1.0) < 0.01, joint.name


def test_gravity_is_along_minus_z0(model):
    np.testing.assert_allclose(model.gravity.linear, [0.0, 0.0, -9.81])
