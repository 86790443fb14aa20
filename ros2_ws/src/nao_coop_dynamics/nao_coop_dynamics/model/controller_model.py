"""The controller's model of the arms: the grasped model with or without the rotor inertia. Pure.

The motors' rotors, seen through the gears, add ``armature`` (rotor inertia x reduction^2)
to the diagonal of the joint-space mass matrix. Pinocchio's RNEA and CRBA take it from
``model.armature``, so the CLIDM and the KKT dynamics include it once it is set there.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics, PassiveFriction
from nao_coop_kinematics.model.robot_config import RobotConfig


def with_armature(model: pin.Model, armature: np.ndarray) -> pin.Model:
    """A copy of ``model`` with the reflected rotor inertia of each joint.

    Args:
        model: a Pinocchio model of the arms (10 revolute joints).
        armature: (nv,) kg m^2.

    Returns:
        The copy; ``model`` is unchanged.
    """
    armature = np.asarray(armature, float)
    if armature.shape != (model.nv,) or np.any(armature < 0):
        raise ValueError(f"armature must be {model.nv} values >= 0, got {armature}")
    copy = pin.Model(model)
    copy.armature = armature.copy()
    return copy


def controller_dynamics(
    config: RobotConfig,
    grasped_model: pin.Model,
    armature_modelled: bool = True,
    friction: PassiveFriction | None = None,
) -> ClosedLoopDynamics:
    """The CLIDM the controller computes its torques with.

    Args:
        config: the robot (its armature).
        grasped_model: the grasped model of the object the controller is told about.
        armature_modelled: include the rotor inertia (default), or leave it out ("armature unmodelled").
        friction: the passive-joint friction the controller compensates.
    """
    model = with_armature(grasped_model, config.armature) if armature_modelled else grasped_model
    return ClosedLoopDynamics(model, friction)
