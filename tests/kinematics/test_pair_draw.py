"""viz/pair_draw.py: a described pair drawn where Pinocchio puts it: the arms' polylines through
the joints' placements, the second tip on the grasp when the loop is closed, the object from
hand to hand, the actuated joints coloured; every shipped robot draws."""

from __future__ import annotations

import dataclasses

import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
import pytest

from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.object_visual import inertia_sides
from nao_coop_kinematics.model.robot_description import ObjectSpec
from nao_coop_kinematics.viz.draw import VIEWS, project
from nao_coop_kinematics.viz.pair_draw import ARM_GIDS, object_span, pair_points
from nao_coop_kinematics.viz.pair_draw import figure as pair_figure
from nao_coop_kinematics.viz.scene import ACTUATED

from .robots import SHIPPED, pair


def arm_lines(ax) -> dict[str, np.ndarray]:
    return {line.get_gid(): line.get_xydata() for line in ax.lines if line.get_gid() in ARM_GIDS}


def joints_in(ax, colour) -> int:
    """Circles drawn in ``colour`` (the joint markers)."""
    return sum(1 for line in ax.lines if line.get_marker() == "o" and line.get_markerfacecolor() == colour)


@pytest.fixture(scope="module")
def so101():
    return closed_initial(pair("so101_pair"))


def test_the_polylines_go_through_pinocchios_joint_placements(so101):
    q = so101.q_initial + 0.1
    data = so101.model.createData()
    pin.forwardKinematics(so101.model, data, so101.to_pinocchio(q))
    pin.updateFramePlacements(so101.model, data)
    fig = pair_figure(so101, q)
    try:
        for ax, view in zip(fig.axes, VIEWS.values()):
            lines = arm_lines(ax)
            for k, joints in enumerate(so101.arms):
                placements = [data.oMi[so101.model.getJointId(so101.joint_names[j])].translation for j in joints]
                expected = np.vstack([placements, data.oMf[so101.tip_frames[k]].translation])
                np.testing.assert_allclose(lines[ARM_GIDS[k]], project(expected, view), atol=1e-12)
    finally:
        plt.close(fig)


def test_the_second_tip_is_on_the_grasp_when_the_loop_is_closed(so101):
    closed = pair_points(so101, so101.q_initial)
    np.testing.assert_allclose(closed.tips[1], closed.grasp, atol=1e-9)
    np.testing.assert_allclose(closed.arms[1][-1], closed.tips[1])
    opened = pair_points(so101, np.zeros(so101.n))
    assert np.linalg.norm(opened.tips[1] - opened.grasp) > 1e-3


def test_the_cross_section_is_from_the_box_of_the_object_s_inertia(so101):
    spec = ObjectSpec(mass=2.0, com=np.array([0.01, 0.0, 0.02]), inertia=np.diag([0.0125, 0.0085, 0.0050]))
    a, b, c = inertia_sides(spec)
    box_inertia = spec.mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    # the sides along the principal axes in eigvalsh's order (ascending moments)
    np.testing.assert_allclose(box_inertia, np.sort(np.diag(spec.inertia)), rtol=1e-9)
    for nothing in (dataclasses.replace(spec, inertia=np.zeros((3, 3))), dataclasses.replace(spec, mass=0.0)):
        assert inertia_sides(nothing) is None  # a point mass, no mass: no box


@pytest.mark.parametrize("name", SHIPPED)
def test_the_object_is_drawn_from_the_first_tip_to_the_grasp(name):
    described = closed_initial(pair(name))
    points = pair_points(described, described.q_initial)
    span = object_span(described, points)
    rotation, centre = span.pose[:3, :3], span.pose[:3, 3]
    half = 0.5 * span.sides[0] * rotation[:, 0]
    np.testing.assert_allclose(centre - half, points.tips[0], atol=1e-12)
    np.testing.assert_allclose(centre + half, points.grasp, atol=1e-12)
    np.testing.assert_allclose(points.grasp, points.tips[1], atol=1e-8)  # closed: both hands on it


def test_the_actuated_joints_are_coloured(so101):
    fig = pair_figure(so101, so101.q_initial, actuated=(0, 1, 5, 7))
    try:
        assert all(joints_in(ax, ACTUATED) == 4 for ax in fig.axes)
        assert "scheme 11000-10100: actuated left_shoulder_pan" in " ".join(t.get_text() for t in fig.texts)
    finally:
        plt.close(fig)


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_robot_draws(name):
    described = closed_initial(pair(name))
    fig = pair_figure(described, described.q_initial)
    try:
        front = fig.axes[0]
        lines = arm_lines(front)
        assert [len(lines[g]) for g in ARM_GIDS] == [described.n_first + 1, described.n - described.n_first + 1]
        assert joints_in(front, ACTUATED) == 0 and described.name in fig._suptitle.get_text()
        # every joint is numbered once in the front view, coincident ones together ("5,6,7")
        numbers = [int(n) for t in front.texts for n in t.get_text().split(",")]
        assert sorted(numbers) == list(range(1, described.n + 1))
    finally:
        plt.close(fig)
