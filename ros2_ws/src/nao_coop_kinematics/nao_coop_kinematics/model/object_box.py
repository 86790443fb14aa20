"""The grasped box as a shape: where it sits on the right hand, its sides and its mass.

The suite's object (``config/suite.yaml``: ``grasp_nao``, ``object_sides``, ``object_mass``)
is a solid box whose centre is midway between the hands at the grasp configuration and whose
axes are those of MDH frame 5, the convention of ``nao_coop_dynamics.model.objects.box_object``
(its inertia). This module gives the pose the pictures and the URDF need, and what a viewer
draws: the box spanning the two grasp frames (model/object_visual.py). Pure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.model import LEFT_HAND_JOINT, RIGHT_HAND_JOINT
from nao_coop_kinematics.model.object_visual import SpanBox, cross_section, span_box


@dataclass(frozen=True)
class ObjectBox:
    """A box carried by the right hand.

    ``in_frame_5`` is the 4x4 pose of the box (centre, axes) in MDH frame 5; ``sides`` its
    edge lengths along its own x, y, z [m]; ``mass`` [kg] (0: no object). ``visual`` is what
    a viewer draws, in frame 5: the box from the origin of frame 5 to that of frame 10, its
    cross-section the two smaller sides.
    """

    in_frame_5: np.ndarray
    sides: np.ndarray
    mass: float
    visual: SpanBox


def grasped_box(model: pin.Model, q_grasp: np.ndarray, sides, mass: float) -> ObjectBox:
    """The suite's box at a grasp configuration.

    Args:
        model: the two-arm model (``model.build_model``; a grasped copy works too).
        q_grasp: the grasp configuration, 10 MDH angles [rad].
        sides: the box's 3 edge lengths [m], along the axes of frame 5.
        mass: its mass [kg].

    Returns:
        The box, its centre midway between the hands (origins of frames 5 and 10), and its
        visual spanning them.
    """
    sides = np.asarray(sides, dtype=float)
    if sides.shape != (3,) or not np.all(np.isfinite(sides)) or np.any(sides < 0):
        raise ValueError(f"object sides must be 3 non-negative lengths, got {sides.tolist()}")
    data = model.createData()
    pin.forwardKinematics(model, data, np.asarray(q_grasp, dtype=float))
    right, left = data.oMi[RIGHT_HAND_JOINT], data.oMi[LEFT_HAND_JOINT]
    pose = np.eye(4)
    pose[:3, 3] = right.actInv(0.5 * (right.translation + left.translation))
    left_in_5 = right.actInv(left.translation)
    visual = span_box(np.zeros(3), left_in_5, cross_section(sides, float(np.linalg.norm(left_in_5))))
    return ObjectBox(in_frame_5=pose, sides=sides, mass=float(mass), visual=visual)
