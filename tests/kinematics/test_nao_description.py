"""NAO's own forward kinematics (nao_description.py): Rodrigues, the serial arms, the link offsets."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.model.nao_description import axis_rotation, mdh_to_nao_links, nao_forward_kinematics

from .strategies import angles, configurations

axes = (
    st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3)
    .map(np.array)
    .filter(lambda v: np.linalg.norm(v) > 0.1)
    .map(lambda v: v / np.linalg.norm(v))
)


@given(axis=axes, angle=angles)
def test_a_rotation_about_an_axis_keeps_the_axis_and_is_orthonormal(axis, angle):
    r = axis_rotation(axis, angle)[:3, :3]
    np.testing.assert_allclose(r @ axis, axis, atol=1e-12)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(r), 1.0)
    np.testing.assert_allclose(axis_rotation(axis, -angle)[:3, :3], r.T, atol=1e-12)
    assert np.isclose(np.trace(r), 1.0 + 2.0 * np.cos(angle))


def test_a_quarter_turn_about_z():
    np.testing.assert_allclose(axis_rotation(np.array([0.0, 0.0, 1.0]), np.pi / 2)[:3, 0], [0, 1, 0], atol=1e-15)


@given(q=configurations)
def test_each_arm_is_a_serial_chain_from_the_torso(config, q):
    frames = nao_forward_kinematics(config.nao_joints, q)
    assert len(frames) == 10
    for arm in (0, 5):  # the first link of an arm hangs from the torso
        np.testing.assert_allclose(frames[arm][:3, 3], config.nao_joints[arm].origin, atol=1e-12)
    moved = q.copy()
    moved[5:] += 0.3  # the left arm moves, the right does not
    for j in range(5):
        np.testing.assert_array_equal(nao_forward_kinematics(config.nao_joints, moved)[j], frames[j])


@given(q=configurations)
def test_the_link_offsets_do_not_depend_on_the_configuration(config, q):
    """With the angle convention of the config, MDH frame j and NAO's link j are rigidly attached."""
    zero = config.from_nao(np.zeros(10))
    at_zero = mdh_to_nao_links(
        forward_kinematics(config.mdh, zero), nao_forward_kinematics(config.nao_joints, np.zeros(10))
    )
    at_q = mdh_to_nao_links(
        forward_kinematics(config.mdh, q), nao_forward_kinematics(config.nao_joints, config.to_nao(q))
    )
    for a, b in zip(at_zero, at_q):
        np.testing.assert_allclose(a, b, atol=1e-9)
