"""model/object_visual.py: the drawn object spans the two grasp points (its end faces centred on
them), with a right-handed frame, a fixed choice of axes and the inertia's cross-section."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.object_visual import CROSS_FRACTION, cross_section, span_box

points = st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3).map(np.array)
lengths = st.floats(1e-3, 0.5)


@given(points, points, lengths, lengths)
def test_the_end_faces_are_centred_on_the_grasp_points(a, b, width, height):
    if np.linalg.norm(b - a) < 1e-6:
        return
    box = span_box(a, b, (width, height))
    rotation, centre = box.pose[:3, :3], box.pose[:3, 3]
    np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    half = 0.5 * box.sides[0] * rotation[:, 0]
    np.testing.assert_allclose(centre - half, a, atol=1e-12)
    np.testing.assert_allclose(centre + half, b, atol=1e-12)
    assert box.sides[1:].tolist() == [width, height]
    corners = box.corners()
    # every corner on an end face: at a or b along the axis, within the cross-section across it
    along = (corners - centre) @ rotation[:, 0]
    np.testing.assert_allclose(np.abs(along), 0.5 * box.sides[0], atol=1e-12)
    np.testing.assert_allclose(np.abs((corners - centre) @ rotation[:, 1]), 0.5 * width, atol=1e-12)
    assert span_box(a, b, (width, height)).pose.tolist() == box.pose.tolist()  # deterministic


@pytest.mark.parametrize("b", [np.zeros(3), np.full(3, 1e-12), np.array([np.nan, 0.0, 0.0])])
def test_no_span_between_coinciding_or_unknown_points(b):
    with pytest.raises(ValueError, match="no span"):
        span_box(np.zeros(3), b, (0.1, 0.1))


@given(st.lists(st.floats(1e-3, 1.0), min_size=3, max_size=3), lengths)
def test_the_cross_section_is_the_inertia_s_two_smaller_sides_within_the_span(sides, length):
    width, height = cross_section(sides, length)
    small = sorted(sides)[:2]
    assert (width, height) == (min(small[0], length), min(small[1], length))


@pytest.mark.parametrize("sides", [None, [0.0, 0.1, 0.1], [np.nan, 0.1, 0.1]])
def test_without_an_inertial_box_the_cross_section_is_a_fraction_of_the_span(sides):
    assert cross_section(sides, 0.3) == (CROSS_FRACTION * 0.3, CROSS_FRACTION * 0.3)
