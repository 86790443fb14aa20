"""The grasp and the object of a run, as a suite params file (``config/suite.yaml``, section
``/**``) gives them.

The grasp and the object are node parameters, not robot data: the URDF, the scene and the
bag tools read them from the params file a run used (``runtime.params_file.load_suite_object``,
checked against the shared parameters' schema).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.object_box import ObjectBox, grasped_box
from nao_coop_kinematics.model.robot_config import RobotConfig

SUITE_FILE = "suite.yaml"


@dataclass(frozen=True)
class SuiteObject:
    """The grasp and the object of a run: NAO angles [rad], mass [kg], sides [m], scheme at start."""

    grasp_nao: np.ndarray
    mass: float
    sides: np.ndarray
    initial_scheme: str

    def box(self, config: RobotConfig, model: pin.Model) -> ObjectBox:
        """The object as a box on the right hand (:func:`object_box.grasped_box`)."""
        return grasped_box(model, config.from_nao(self.grasp_nao), self.sides, self.mass)
