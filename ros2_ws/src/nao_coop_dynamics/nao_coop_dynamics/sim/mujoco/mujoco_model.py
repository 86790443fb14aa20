"""The closed chain as a MuJoCo model, built in code (``mujoco.MjSpec``) from the config.

The same bodies, frames and inertias as the Pinocchio model of
:func:`nao_coop_kinematics.model.model.build_model` (read from it, so that no number is typed
twice): body ``link_j`` is MDH frame j, its hinge turns about its own z, so MuJoCo's
``qpos`` of joint j is the MDH angle theta_j. NAO's joint ranges are the joint limits, one
motor per joint with the motor's peak torque as its control and force range, and each
joint has the armature (rotor inertia x reduction^2), damping and friction loss of the config.

The object is a free body of its own, held to both hands by two weld equality constraints
at the grasp (its pose relative to each hand as at the grasp configuration): a soft
closure, so the hands' closure residual is small but never zero. ``rigid_object=True``
builds the project's tree instead (object fixed on link 5, no welds), for the comparison
with Pinocchio's RNEA.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from nao_coop_dynamics.sim.mujoco.mujoco_config import MujocoSettings
from nao_coop_kinematics.model.model import LEFT_HAND_JOINT, RIGHT_HAND_JOINT, GraspedObject, build_model
from nao_coop_kinematics.model.robot_config import N_JOINTS, RobotConfig

OBJECT_BODY = "object"
WELD_NAMES = ("grasp_right", "grasp_left")
INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
SOLVERS = {"PGS": mujoco.mjtSolver.mjSOL_PGS, "CG": mujoco.mjtSolver.mjSOL_CG, "Newton": mujoco.mjtSolver.mjSOL_NEWTON}


def link_body(j: int) -> str:
    """Name of the body of MDH link j (1-based)."""
    return f"link_{j}"


@dataclass(frozen=True)
class PlantBuild:
    """What the plant's model is built from, the plant-only mismatch included.

    Args:
        q_grasp: the grasp configuration (MDH angles) that defines the object's pose on the hands.
        grasped: the object as the plant has it (mass, centre of mass and inertia in frame 5), or None.
        link_mass_scale: a factor on every link's mass and inertia (1: as configured).
        losses: armature, damping and friction loss from the config (False: all zero).
        rigid_object: the object fixed on link 5 and no welds (the project's tree).
    """

    q_grasp: np.ndarray
    grasped: GraspedObject | None
    link_mass_scale: float = 1.0
    losses: bool = True
    rigid_object: bool = False


def _quat(rotation: np.ndarray) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation, float).reshape(9))
    return quat


def _full_inertia(inertia: np.ndarray) -> list[float]:
    """3x3 -> MuJoCo's fullinertia order [ixx, iyy, izz, ixy, ixz, iyz]."""
    return [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]


def _set_inertial(body, mass: float, com: np.ndarray, inertia: np.ndarray) -> None:
    body.explicitinertial = True
    body.mass = float(mass)
    body.ipos = np.asarray(com, float)
    body.fullinertia = _full_inertia(np.asarray(inertia, float))


def grasp_hand_placements(config: RobotConfig, q_grasp: np.ndarray) -> tuple[pin.SE3, pin.SE3]:
    """World poses of MDH frames 5 and 10 (the hands) at the grasp configuration."""
    model = build_model(config)
    data = model.createData()
    pin.forwardKinematics(model, data, np.asarray(q_grasp, float))
    return data.oMi[RIGHT_HAND_JOINT].copy(), data.oMi[LEFT_HAND_JOINT].copy()


def build_spec(config: RobotConfig, settings: MujocoSettings, build: PlantBuild) -> mujoco.MjSpec:
    """The MuJoCo spec of the two arms and the object.

    Args:
        config: the robot (nao_t14.yaml).
        settings: the engine's numerics (mujoco.yaml).
        build: grasp, object and plant-only changes.

    Returns:
        An uncompiled ``MjSpec`` (``spec.compile()`` gives the ``MjModel``).
    """
    tree = build_model(config)
    spec = mujoco.MjSpec()
    spec.modelname = "nao_t14_arms"
    spec.compiler.degree = False  # joint ranges in radians (MJCF's default is degrees)
    option = spec.option
    option.timestep = settings.timestep
    option.integrator = INTEGRATORS[settings.integrator]
    option.solver = SOLVERS[settings.solver]
    option.iterations = settings.iterations
    option.tolerance = settings.tolerance
    option.gravity = np.asarray(config.gravity, float)
    option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)  # no geometry, no contacts
    armature = config.armature if build.losses else np.zeros(N_JOINTS)
    damping = config.damping if build.losses else np.zeros(N_JOINTS)
    friction = config.friction_loss if build.losses else np.zeros(N_JOINTS)

    bodies = {0: spec.worldbody}
    for row in config.mdh:
        j = row.j
        placement = tree.jointPlacements[j]
        body = bodies[row.antecedent].add_body(
            name=link_body(j), pos=placement.translation.copy(), quat=_quat(placement.rotation)
        )
        inertia = tree.inertias[j]
        _set_inertial(
            body, inertia.mass * build.link_mass_scale, inertia.lever, inertia.inertia * build.link_mass_scale
        )
        joint = body.add_joint(
            name=config.joint_names[j - 1], type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0], pos=[0.0, 0.0, 0.0]
        )
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        joint.range = [config.lower_mdh[j - 1], config.upper_mdh[j - 1]]
        joint.solref_limit = list(settings.limit_solref)
        joint.solimp_limit = list(settings.limit_solimp)
        joint.armature = float(armature[j - 1])
        joint.damping = [float(damping[j - 1]), 0.0, 0.0]  # linear term; no higher-order terms
        joint.frictionloss = float(friction[j - 1])
        peak = config.peak_torque[j - 1]
        actuator = spec.add_actuator(
            name=f"motor_{j}", target=config.joint_names[j - 1], trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        actuator.set_to_motor()
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.ctrlrange = [-peak, peak]
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.forcerange = [-peak, peak]
        bodies[j] = body

    if build.grasped is not None:
        grasped = build.grasped
        if build.rigid_object:
            child = bodies[RIGHT_HAND_JOINT].add_body(name=OBJECT_BODY, pos=np.asarray(grasped.com, float))
            _set_inertial(child, grasped.mass, np.zeros(3), grasped.inertia_com)
        else:
            right, left = grasp_hand_placements(config, build.q_grasp)
            pose = right * pin.SE3(np.eye(3), np.asarray(grasped.com, float))  # object frame: frame 5 axes at the com
            free = spec.worldbody.add_body(name=OBJECT_BODY, pos=pose.translation.copy(), quat=_quat(pose.rotation))
            free.add_freejoint(name="object_free")
            _set_inertial(free, grasped.mass, np.zeros(3), grasped.inertia_com)
            for name, hand, hand_pose in zip(WELD_NAMES, (RIGHT_HAND_JOINT, LEFT_HAND_JOINT), (right, left)):
                relative = hand_pose.actInv(pose)  # the object seen from the hand, held fixed
                weld = spec.add_equality(
                    name=name,
                    type=mujoco.mjtEq.mjEQ_WELD,
                    objtype=mujoco.mjtObj.mjOBJ_BODY,
                    name1=link_body(hand),
                    name2=OBJECT_BODY,
                )
                # data: anchor (in body2, the object: its com), relpose of body2 in body1, torque scale
                weld.data = np.concatenate(
                    [np.zeros(3), relative.translation, _quat(relative.rotation), [1.0], np.zeros(weld.data.size - 11)]
                )
                weld.solref = list(settings.weld_solref)
                weld.solimp = list(settings.weld_solimp)
    return spec


def build_mujoco_model(config: RobotConfig, settings: MujocoSettings, build: PlantBuild) -> mujoco.MjModel:
    """The compiled MuJoCo model (see :func:`build_spec`)."""
    return build_spec(config, settings, build).compile()


def body_pose(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> pin.SE3:
    """World pose of a body after ``mj_kinematics`` (or a step)."""
    body = model.body(name).id
    return pin.SE3(data.xmat[body].reshape(3, 3).copy(), data.xpos[body].copy())


def hands_residual(model: mujoco.MjModel, data: mujoco.MjData, grasp_5t10: pin.SE3) -> float:
    """The closure residual of the hands, as the project measures it: the norm of
    log6((5T10 at the grasp)^-1 5T10 now), metres and radians."""
    right = body_pose(model, data, link_body(RIGHT_HAND_JOINT))
    left = body_pose(model, data, link_body(LEFT_HAND_JOINT))
    return float(np.linalg.norm(pin.log6(grasp_5t10.actInv(right.actInv(left))).vector))
