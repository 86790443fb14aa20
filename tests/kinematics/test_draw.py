"""The three-view picture: one scale in every view, the legend off the views, the hull of the boxes."""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.model.object_box import grasped_box
from nao_coop_kinematics.schemes import parse_mask
from nao_coop_kinematics.viz.draw import VIEWS, convex_hull, figure, project

GRASP_NAO = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])


def test_three_views_at_one_scale(config, model):
    q = config.from_nao(GRASP_NAO)
    chain = ClosedChain(with_grasp(model, q, None))
    box = grasped_box(model, q, [0.1, 0.05, 0.05], 0.2)
    fig = figure(chain, q, config=config, box=box, scheme=parse_mask("11100-00100"), paper_number=4)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == [view.title for view in VIEWS.values()]
    spans = [(np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim())) for ax in axes]
    assert np.allclose(spans, spans[0][0])
    (legend,) = fig.legends
    assert all(not legend.get_window_extent(renderer).overlaps(ax.get_window_extent(renderer)) for ax in axes)
    assert any("no. 4" in text.get_text() for text in fig.texts)


def test_views_look_along_the_torso_axes():
    point = np.array([[0.1, 0.2, 0.3]])
    assert np.allclose(project(point, VIEWS["front"]), [[0.2, 0.3]])
    assert np.allclose(project(point, VIEWS["side"]), [[0.1, 0.3]])
    assert np.allclose(project(point, VIEWS["top"]), [[0.2, -0.1]])


def test_convex_hull_keeps_the_corners_only():
    rng = np.random.default_rng(0)
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    hull = convex_hull(np.vstack([square, rng.uniform(0.1, 0.9, size=(20, 2))]))
    assert sorted(map(tuple, hull)) == sorted(map(tuple, square))
    area = 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(hull, np.roll(hull, -1, axis=0)))
    assert area > 0.99  # counter-clockwise


def test_constraint_force_lines_run_through_b_along_ab(config, model):
    """Eq. 24-25: the force of arm i acts along A_iB_i through B_i (A, B from the closure's points)."""
    from nao_coop_kinematics.viz.draw import force_lines
    from nao_coop_kinematics.viz.scene import Scene, SceneInputs

    q = config.from_nao(GRASP_NAO) + 0.1
    chain = ClosedChain(with_grasp(model, config.from_nao(GRASP_NAO), None))
    _, _, named, _ = chain.joint_axes(q)
    lines = force_lines(Scene(config, model, None).markers(SceneInputs(q=q)))
    for line, (a, b) in zip(lines, (("A1", "B1"), ("A2", "B2"))):
        middle, direction = line.mean(axis=0), line[1] - line[0]
        assert np.allclose(middle, named[b], atol=1e-12)
        assert np.allclose(np.cross(direction, named[b] - named[a]), 0.0, atol=1e-12)
