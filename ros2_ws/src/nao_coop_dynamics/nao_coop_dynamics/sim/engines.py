"""The plant of an engine by name: the driver's one-line choice, importing MuJoCo only when asked."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from nao_coop_dynamics.sim.exact import exact_plant
from nao_coop_dynamics.sim.plant import ENGINES, Plant, PlantMismatch
from nao_coop_kinematics.model.model import GraspedObject
from nao_coop_kinematics.model.robot_config import RobotConfig


def make_plant(
    engine: str,
    config: RobotConfig,
    q_grasp: np.ndarray,
    grasped: GraspedObject | None,
    actuated: Sequence[int],
    mismatch: PlantMismatch | None = None,
    **options,
) -> Plant:
    """The plant of ``engine`` ("exact" or "mujoco"): the driver's one-line choice.

    Args:
        engine: "exact" or "mujoco".
        config: the robot.
        q_grasp: the grasp configuration (MDH), also the initial state.
        grasped: the object the controller is told about (None: no object).
        actuated: the 0-based joints with a live motor at start.
        mismatch: plant-only changes (object, links, push).
        options: engine-specific keywords (exact: armature, passive_friction; mujoco: settings (required,
            from ``mujoco_io.load_mujoco_settings()``), losses).
    """
    if engine == "exact":
        return exact_plant(config, q_grasp, grasped, actuated, mismatch, **options)
    if engine == "mujoco":
        from nao_coop_dynamics.sim.mujoco.mujoco_plant import mujoco_plant  # imports mujoco only when asked for

        return mujoco_plant(config, q_grasp, grasped, actuated, mismatch, **options)
    raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
