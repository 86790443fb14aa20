"""Grasped objects (objects.py): uniform rotations, the box inertia, the centre of mass between the hands."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.objects import box_inertia, box_object, random_object, random_rotation
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import LEFT_HAND_JOINT, RIGHT_HAND_JOINT

seeds = st.integers(0, 2**32 - 1)
positive = st.floats(min_value=0.01, max_value=1.0)


@given(seed=seeds)
def test_a_random_rotation_is_a_rotation(seed):
    r = random_rotation(np.random.default_rng(seed))
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)


def test_random_rotations_are_spread_over_so3():
    rng = np.random.default_rng(0)
    mean = np.mean([random_rotation(rng) for _ in range(2000)], axis=0)
    np.testing.assert_allclose(mean, 0.0, atol=0.05)  # the Haar measure has zero mean


@given(mass=positive, a=positive, b=positive, c=positive)
def test_the_box_inertia_is_a_solid_box_s(mass, a, b, c):
    inertia = box_inertia(mass, np.array([a, b, c]))
    assert inertia[0, 0] == pytest.approx(mass * (b * b + c * c) / 12)
    assert np.all(np.diag(inertia) > 0) and np.count_nonzero(inertia - np.diag(np.diag(inertia))) == 0
    # the triangle inequality of principal moments, with equality only for a flat box
    d = np.diag(inertia)
    assert d[0] + d[1] >= d[2] * (1 - 1e-12) and d[1] + d[2] >= d[0] * (1 - 1e-12)
    cube = box_inertia(mass, np.array([a, a, a]))
    np.testing.assert_allclose(cube, cube[0, 0] * np.eye(3))


def hands(model, q):
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    return data.oMi[RIGHT_HAND_JOINT], data.oMi[LEFT_HAND_JOINT]


@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_a_random_object_has_its_centre_on_the_segment_between_the_hands(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    right, left = hands(model, q)
    com = right.act(grasped.com)
    along = np.dot(com - right.translation, left.translation - right.translation)
    span = np.linalg.norm(left.translation - right.translation)
    assert -1e-12 <= along / span**2 <= 1 + 1e-12
    assert np.linalg.norm(np.cross(com - right.translation, left.translation - right.translation)) < 1e-12
    assert 0.05 <= grasped.mass <= 0.5
    eigenvalues = np.linalg.eigvalsh(grasped.inertia_com)
    assert eigenvalues.min() > 0 and eigenvalues.max() <= grasped.mass * 2 * 0.15**2 / 12 * (1 + 1e-9)


def test_the_suite_s_box_sits_midway_in_frame_5_axes(config, model):
    q = config.from_nao([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])
    grasped = box_object(model, q, 0.2, np.array([0.1, 0.05, 0.05]))
    right, left = hands(model, q)
    np.testing.assert_allclose(right.act(grasped.com), 0.5 * (right.translation + left.translation), atol=1e-12)
    np.testing.assert_allclose(grasped.inertia_com, box_inertia(0.2, np.array([0.1, 0.05, 0.05])))
