"""The grasped box (object_box.py): centred between the hands, in frame 5, drawn from hand to
hand, bad sides refused."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings

from nao_coop_kinematics.model.model import LEFT_HAND_JOINT, RIGHT_HAND_JOINT
from nao_coop_kinematics.model.object_box import grasped_box

from .strategies import configurations


@settings(max_examples=30, deadline=None)
@given(q=configurations)
def test_the_box_centre_is_midway_between_the_hands(model, q):
    box = grasped_box(model, q, [0.1, 0.2, 0.05], 0.3)
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    right, left = data.oMi[RIGHT_HAND_JOINT], data.oMi[LEFT_HAND_JOINT]
    centre_world = right.act(box.in_frame_5[:3, 3])
    np.testing.assert_allclose(centre_world, 0.5 * (right.translation + left.translation), atol=1e-12)
    np.testing.assert_array_equal(box.in_frame_5[:3, :3], np.eye(3))  # the axes of frame 5
    np.testing.assert_array_equal(box.sides, [0.1, 0.2, 0.05])
    assert box.mass == 0.3
    # drawn from hand to hand: its end faces on the origins of frames 5 and 10
    visual = right.homogeneous @ box.visual.pose
    half = 0.5 * box.visual.sides[0] * visual[:3, 0]
    np.testing.assert_allclose(visual[:3, 3] - half, right.translation, atol=1e-12)
    np.testing.assert_allclose(visual[:3, 3] + half, left.translation, atol=1e-12)
    span = np.linalg.norm(left.translation - right.translation)
    np.testing.assert_allclose(box.visual.sides[1:], [min(0.05, span), min(0.1, span)], rtol=1e-12)  # the smaller two


@pytest.mark.parametrize("sides", [[0.1, 0.2], [0.1, -0.2, 0.1], [0.1, np.nan, 0.1]])
def test_bad_sides_are_refused(model, sides):
    with pytest.raises(ValueError, match="object sides must be 3 non-negative lengths"):
        grasped_box(model, np.zeros(10), sides, 0.1)
