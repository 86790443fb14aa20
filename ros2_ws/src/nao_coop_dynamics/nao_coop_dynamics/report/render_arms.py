"""The arms as one frame of ``render`` draws them (report/render.py): NAO's through the suite's
scene (viz/scene.py, viz/draw.py), a described pair's through viz/pair_draw.py with the object
spanning its two grasps. Each turns a frame's inputs into its extent and its views; the
animation around them is the same for every robot. Pure.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from nao_coop_kinematics.schemes import parse_mask
from nao_coop_kinematics.viz import draw, pair_draw
from nao_coop_kinematics.viz.scene import Scene, SceneInputs


class NaoArms:
    """NAO's arms and the suite's object.

    Args:
        config: NAO's robot (its messages' angles and names).
        scene: the markers of a frame (``viz.scene.Scene`` with the run's object).
    """

    def __init__(self, config, scene: Scene):
        self.config, self.scene = config, scene
        self.joint_names: Sequence[str] = config.joint_names

    def from_message(self, q: np.ndarray) -> np.ndarray:
        """A joint_states' positions as the model's angles."""
        return self.config.from_nao(q)

    def parse(self, mask: str):
        return parse_mask(mask)

    def extent(self, inputs: SceneInputs) -> tuple[np.ndarray, np.ndarray]:
        return draw.scene_extent(self.scene.markers(inputs))

    def draw(self, ax, inputs: SceneInputs, view) -> None:
        draw.draw_view(ax, self.scene.markers(inputs), view, labels=True)

    def legend(self) -> list:
        return draw.legend_handles(self.scene.box is not None and self.scene.box.mass > 0)


class PairArms:
    """A described pair (runtime/suite_robot.DescribedRobot) holding its object.

    Args:
        robot: the described robot the run drove.
    """

    def __init__(self, robot):
        self.robot, self.pair = robot, robot.pair
        self.joint_names: Sequence[str] = robot.joint_names
        # whether the object spans the grasps (it does unless they coincide): the legend says which
        self.spans = pair_draw.object_span(self.pair, pair_draw.pair_points(self.pair, self.pair.q_initial)) is not None

    def from_message(self, q: np.ndarray) -> np.ndarray:
        return self.robot.from_nao(q)

    def parse(self, mask: str):
        return self.robot.parse(mask)

    def frame(self, inputs: SceneInputs):
        """The frame's points and the object's corners (None: no span, the object's frame)."""
        points = pair_draw.pair_points(self.pair, inputs.q)
        span = pair_draw.object_span(self.pair, points)
        return points, None if span is None else span.corners()

    def extent(self, inputs: SceneInputs) -> tuple[np.ndarray, np.ndarray]:
        points, box = self.frame(inputs)
        everything = np.vstack([*points.arms, points.grasp[None], points.object.translation[None], np.zeros((1, 3))])
        if box is not None:
            everything = np.vstack([everything, box])
        return everything.min(axis=0), everything.max(axis=0)

    def draw(self, ax, inputs: SceneInputs, view) -> None:
        points, box = self.frame(inputs)
        actuated = () if inputs.scheme is None else tuple(inputs.scheme.actuated)
        pair_draw.draw_pair_view(ax, self.pair, points, view, actuated, box, numbers=True)

    def legend(self) -> list:
        return pair_draw.legend_handles(self.spans)
