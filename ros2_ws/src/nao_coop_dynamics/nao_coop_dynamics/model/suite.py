"""The suite's shared set-up: the robot config and the grasped model from node parameters."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.controller_model import controller_dynamics
from nao_coop_dynamics.model.objects import box_object
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import GraspedObject, build_model, with_grasp
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.schemes import SchemeTable


def grasped_suite_model(
    config: RobotConfig, grasp_nao: list[float], mass: float, sides: list[float]
) -> tuple[pin.Model, np.ndarray]:
    """The grasped model (object on link 5) and the grasp configuration in MDH angles."""
    base = build_model(config)
    q_grasp = config.from_nao(np.asarray(grasp_nao, float))
    grasped = box_object(base, q_grasp, mass, np.asarray(sides, float)) if mass > 0 else None
    return with_grasp(base, q_grasp, grasped), q_grasp


def suite_object(
    config: RobotConfig, grasp_nao: list[float], mass: float, sides: list[float]
) -> tuple[GraspedObject | None, np.ndarray]:
    """The object the suite's parameters describe (None without mass) and the grasp in MDH angles."""
    q_grasp = config.from_nao(np.asarray(grasp_nao, float))
    grasped = box_object(build_model(config), q_grasp, mass, np.asarray(sides, float)) if mass > 0 else None
    return grasped, q_grasp


def suite_dynamics(
    config: RobotConfig, grasp_nao: list[float], mass: float, sides: list[float], armature_modelled: bool
) -> ClosedLoopDynamics:
    """The controller's CLIDM: the grasped model, with the motors' rotor inertia unless it is
    left unmodelled (the plant always has it)."""
    model, _ = grasped_suite_model(config, grasp_nao, mass, sides)
    return controller_dynamics(config, model, armature_modelled)


def load_suite() -> tuple[RobotConfig, SchemeTable]:
    return load_robot_config(), SchemeTable(load_table2())


def suite_redundant_dynamics(
    config: RobotConfig, grasp_nao: list[float], mass: float, sides: list[float], minimal: ClosedLoopDynamics
) -> RedundantDynamics:
    """The generalized CLIDM (any 4 to 10 motors, the internal wrench) of the same model as
    ``minimal`` (:func:`suite_dynamics`'s, rotor inertia included or not), with the object held."""
    grasped, _ = suite_object(config, grasp_nao, mass, sides)
    return RedundantDynamics(minimal.model, grasped)
