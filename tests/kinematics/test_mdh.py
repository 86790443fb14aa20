"""The plain-numpy MDH transform of eq. 1 (mdh.py): rigid transforms, factors, antecedents."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.mdh import (
    forward_kinematics,
    mdh_placement,
    mdh_transform,
    rot_x,
    rot_z,
    trans_x,
    trans_z,
)
from nao_coop_kinematics.model.robot_config import MdhJoint

from .strategies import angles, configurations

lengths = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
rows = st.builds(
    MdhJoint, j=st.just(1), antecedent=st.just(0), gamma=angles, b=lengths, alpha=angles, d=lengths, r=lengths
)


def is_rigid(t: np.ndarray) -> bool:
    return (
        np.allclose(t[:3, :3].T @ t[:3, :3], np.eye(3), atol=1e-12)
        and np.isclose(np.linalg.det(t[:3, :3]), 1.0)
        and np.array_equal(t[3], [0, 0, 0, 1])
    )


@given(row=rows, theta=angles)
def test_the_transform_is_rigid_and_factors_as_placement_then_rotation(row, theta):
    t = mdh_transform(row, theta)
    assert is_rigid(t)
    np.testing.assert_allclose(t, mdh_placement(row) @ rot_z(theta), atol=1e-12)


@given(a=angles, b=angles, length=lengths)
def test_elementary_transforms(a, b, length):
    np.testing.assert_allclose(rot_z(a) @ rot_z(b), rot_z(a + b), atol=1e-12)
    np.testing.assert_allclose(rot_x(a) @ rot_x(-a), np.eye(4), atol=1e-12)
    np.testing.assert_allclose(trans_x(length)[:3, 3], [length, 0, 0])
    np.testing.assert_allclose(trans_z(length)[:3, 3], [0, 0, length])
    # a rotation about z commutes with a translation along z (mdh_placement relies on it)
    np.testing.assert_allclose(rot_z(a) @ trans_z(length), trans_z(length) @ rot_z(a), atol=1e-12)


def test_the_parameters_act_as_eq_1_says():
    row = MdhJoint(j=1, antecedent=0, gamma=0.0, b=0.0, alpha=np.pi / 2, d=0.3, r=0.2)
    t = mdh_transform(row, 0.0)
    np.testing.assert_allclose(t[:3, 3], [0.3, -0.2, 0.0], atol=1e-15)  # d along x, then r along the new z (-y)
    np.testing.assert_allclose(t[:3, 2], [0.0, -1.0, 0.0], atol=1e-15)


@given(q=configurations)
def test_forward_kinematics_follows_the_antecedents(config, q):
    frames = forward_kinematics(config.mdh, q)
    assert len(frames) == 10
    for row, frame in zip(config.mdh, frames):
        parent = np.eye(4) if row.antecedent == 0 else frames[row.antecedent - 1]
        np.testing.assert_allclose(frame, parent @ mdh_transform(row, q[row.j - 1]), atol=1e-12)
        assert is_rigid(frame)


@given(q=configurations, delta=angles)
def test_a_joint_moves_only_its_descendants(config, q, delta):
    moved = q.copy()
    moved[7] += delta  # joint 8, on the left arm
    before, after = forward_kinematics(config.mdh, q), forward_kinematics(config.mdh, moved)
    for j in range(7):  # the right arm and the left arm's first two joints
        np.testing.assert_array_equal(before[j], after[j])
    # joint 8 turns about its own z axis: its origin and axis stay
    np.testing.assert_allclose(after[7][:3, 2:], before[7][:3, 2:], atol=1e-12)
