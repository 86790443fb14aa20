"""The two-arm Pinocchio model of the closed chain, built from the config.

Joints 1-5 (right arm) and 6-10 (left arm) hang from one base, MDH frame 0 (NAO's
torso frame). Pinocchio joint j is MDH joint j (q[j-1] = theta_j): its placement is the
constant part of eq. 1 and it turns about its own z. Every MDH frame j has a frame
``mdh_j``; NAO's link frames are there too (``nao_<link>``), at the constant X_j.

The grasp (eq. 2): at a grasp configuration, frame 11 is fixed on link 5 where frame 10
is, and the object's inertia rides on link 5 (:func:`with_grasp`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.inertia import link_inertias
from nao_coop_kinematics.model.mdh import forward_kinematics, mdh_placement
from nao_coop_kinematics.model.nao_description import mdh_to_nao_links, nao_forward_kinematics
from nao_coop_kinematics.model.robot_config import N_JOINTS, RobotConfig

GRASP_FRAME = "mdh_11"
RIGHT_HAND_JOINT = 5  # Pinocchio joint id of MDH joint 5
LEFT_HAND_JOINT = 10


@dataclass(frozen=True)
class GraspedObject:
    """A rigid object carried by the hands: mass, centre of mass and inertia about it,
    both in MDH frame 5."""

    mass: float
    com: np.ndarray  # (3,)
    inertia_com: np.ndarray  # (3, 3)

    def as_pinocchio(self) -> pin.Inertia:
        return pin.Inertia(self.mass, np.asarray(self.com, float), np.asarray(self.inertia_com, float))


def nao_link_transforms(config: RobotConfig) -> list[np.ndarray]:
    """The constant X_j from MDH frame j to NAO's link frame j (evaluated at q = 0)."""
    q_mdh = np.zeros(N_JOINTS)
    return mdh_to_nao_links(
        forward_kinematics(config.mdh, q_mdh), nao_forward_kinematics(config.nao_joints, config.to_nao(q_mdh))
    )


def build_model(config: RobotConfig) -> pin.Model:
    """Two serial arms on one base, MDH joints, inertias at the frame origins."""
    model = pin.Model()
    model.name = "nao_t14_arms"
    model.gravity = pin.Motion(np.asarray(config.gravity, float), np.zeros(3))
    x_links = nao_link_transforms(config)
    inertias = link_inertias(config, x_links)
    joint_id_of = {0: 0}
    for row, nao_joint, x_j, inertia in zip(config.mdh, config.nao_joints, x_links, inertias):
        parent = joint_id_of[row.antecedent]
        placement = pin.SE3(mdh_placement(row))
        joint_id = model.addJoint(
            parent,
            pin.JointModelRZ(),
            placement,
            nao_joint.name,
            max_effort=np.array([config.motors[row.j - 1].peak_torque_joint]),
            max_velocity=np.array([config.motors[row.j - 1].speed_limit_joint]),
            min_config=np.array([config.lower_mdh[row.j - 1]]),
            max_config=np.array([config.upper_mdh[row.j - 1]]),
        )
        assert joint_id == row.j, "joints must be added in MDH order"
        joint_id_of[row.j] = joint_id
        model.appendBodyToJoint(joint_id, inertia, pin.SE3.Identity())
        parent_frame = model.addJointFrame(joint_id)
        model.addFrame(pin.Frame(f"mdh_{row.j}", joint_id, parent_frame, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
        link_name = config.nao_links[row.j - 1].name
        model.addFrame(pin.Frame(f"nao_{link_name}", joint_id, parent_frame, pin.SE3(x_j), pin.FrameType.BODY))
    return model


def grasp_placement(model: pin.Model, q_grasp: np.ndarray) -> pin.SE3:
    """5T11: frame 10 seen from frame 5 at the grasp configuration (eq. 2 holds there)."""
    data = model.createData()
    pin.forwardKinematics(model, data, np.asarray(q_grasp, float))
    return data.oMi[RIGHT_HAND_JOINT].actInv(data.oMi[LEFT_HAND_JOINT])


def with_grasp(model: pin.Model, q_grasp: np.ndarray, grasped: GraspedObject | None) -> pin.Model:
    """A copy of ``model`` holding an object: frame ``mdh_11`` on link 5 and the object's
    inertia added to link 5. ``grasped=None`` adds the frame only."""
    grasped_model = pin.Model(model)
    placement = grasp_placement(model, q_grasp)
    parent_frame = grasped_model.getFrameId("mdh_5")
    grasped_model.addFrame(pin.Frame(GRASP_FRAME, RIGHT_HAND_JOINT, parent_frame, placement, pin.FrameType.OP_FRAME))
    if grasped is not None:
        grasped_model.inertias[RIGHT_HAND_JOINT] = grasped_model.inertias[RIGHT_HAND_JOINT] + grasped.as_pinocchio()
    return grasped_model
