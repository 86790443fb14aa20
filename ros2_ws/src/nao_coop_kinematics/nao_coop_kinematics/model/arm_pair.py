"""Two serial arms holding one object, as the method takes any robot: a Pinocchio model and
the description's joint order, built from a robot description (model/robot_description.py)
through its reduced URDF (model/urdf_reduction.py).

Joint order: the first arm base to tip, then the second; ``q_index`` maps it to Pinocchio's
configuration vector (Pinocchio orders joints by its own traversal of the tree). The object's
frame ``object`` rides on the first tip, at the description's grasp; the frame ``grasp_second``
on the first tip too, where the second tip holds the object: the loop is closed when it
coincides with the second tip (eq. 2 of the paper, for any pair). The object's inertia is
added to the first tip's body.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.config_reader import ConfigError
from nao_coop_kinematics.model.robot_description import RobotDescription, pose_matrix
from nao_coop_kinematics.model.urdf_reduction import ReducedRobot, reduce_description

OBJECT_FRAME = "object"
GRASP_FRAME = "grasp_second"


@dataclass(frozen=True)
class ArmPair:
    """A described pair of arms (module docstring).

    model: Pinocchio's, the object's inertia on the first tip's body (set ``grasp_second`` with
        :meth:`with_grasp` for another grasp). joint_names: the description's order.
    n_first: joints of the first arm. q_index, v_index: each joint's entry in q and v.
    tip_frames: (first, second) frame ids; object_frame, grasp_frame: frame ids on the first tip.
    lower, upper, effort, velocity: per joint, description order [rad, N m, rad/s].
    q_initial: the initial configuration, description order [rad]; length_scale [m].
    """

    name: str
    model: pin.Model
    joint_names: tuple[str, ...]
    n_first: int
    q_index: np.ndarray
    v_index: np.ndarray
    tip_frames: tuple[int, int]
    object_frame: int
    grasp_frame: int
    lower: np.ndarray
    upper: np.ndarray
    effort: np.ndarray
    velocity: np.ndarray
    q_initial: np.ndarray
    length_scale: float
    reduced: ReducedRobot
    description: RobotDescription
    bare: pin.Model  # the same without the object's inertia

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def arms(self) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """The joints of each arm, as indices in the description's order."""
        return tuple(range(self.n_first)), tuple(range(self.n_first, self.n))

    def to_pinocchio(self, q: np.ndarray) -> np.ndarray:
        """A configuration in the description's order as Pinocchio's q."""
        out = pin.neutral(self.model)
        out[self.q_index] = q
        return out

    def from_pinocchio(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(q)[self.q_index]

    def with_grasp(self, q: np.ndarray, body: tuple[pin.Inertia, pin.SE3] | None = None) -> pin.Model:
        """A copy of the model whose second grasp closes the loop at ``q`` (description order):
        the random objects of the census, as ``model.with_grasp`` for NAO.

        Args:
            q: the configuration the loop is closed at [rad].
            body: another object instead of the description's: its inertia, and its frame's
                placement in the first tip's joint frame.
        """
        if body is None:
            model = pin.Model(self.model)
        else:
            model = pin.Model(self.bare)
            model.appendBodyToJoint(model.frames[self.grasp_frame].parentJoint, body[0], body[1])
        data = model.createData()
        pin.framesForwardKinematics(model, data, self.to_pinocchio(q))
        parent = model.frames[self.grasp_frame].parentJoint
        model.frames[self.grasp_frame].placement = data.oMi[parent].actInv(data.oMf[self.tip_frames[1]])
        return model


def peak_torques(pair: ArmPair) -> np.ndarray:
    """Each joint's peak torque [N m]: its motor's, else the URDF's effort limit."""
    peaks = []
    for j, name in enumerate(pair.joint_names):
        motor = pair.description.motor(name)
        peaks.append(motor.peak_torque if motor is not None else pair.effort[j])
    return np.array(peaks)


def _index(model: pin.Model, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    q_index, v_index = [], []
    for name in names:
        joint = model.joints[model.getJointId(name)]
        if joint.nq != 1 or joint.nv != 1:
            raise ConfigError(f"joint {name!r}: {joint.shortname()} with nq {joint.nq}: expected one revolute angle")
        q_index.append(joint.idx_q)
        v_index.append(joint.idx_v)
    return np.array(q_index), np.array(v_index)


def pick_initial(model: pin.Model, q_index: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A quick look's initial configuration: each joint a third of the way from the middle of its
    range to its upper limit (all zeros is singular for many arms, a UR5's among them)."""
    del model, q_index
    return 0.5 * (lower + upper) + (upper - lower) / 6.0


def build_arm_pair(description: RobotDescription, reduced: ReducedRobot | None = None) -> ArmPair:
    """The pair of a description (module docstring).

    Args:
        description: the checked description.
        reduced: its reduced URDF, when already made (:func:`reduce_description` otherwise).

    Raises:
        ConfigError: one line: the reduced URDF does not build, the initial configuration names
        an unknown joint or lies outside the limits, the second grasp cannot be closed.
    """
    reduced = reduced if reduced is not None else reduce_description(description)
    try:
        model = pin.buildModelFromXML(reduced.urdf)
    except (RuntimeError, ValueError) as error:
        raise ConfigError(f"{reduced.source}: Pinocchio cannot build the reduced URDF: {error}") from None
    model.name = description.name
    model.gravity = pin.Motion(reduced.gravity, np.zeros(3))
    names = reduced.joints
    if unknown := sorted(set(description.motors) - set(names) - {"default"}):
        raise ConfigError(f"motors.{unknown[0]}: not a joint of either chain ({', '.join(names)}), nor default")
    if (missing := [n for n in names if description.motor(n) is None]) and description.motors:
        raise ConfigError(f"motors: no motor for {', '.join(missing)} (name each chain joint, or give a default)")
    q_index, v_index = _index(model, names)
    for name, v in zip(names, v_index):
        model.armature[v] = reduced.armature.get(name, 0.0)
    lower, upper = model.lowerPositionLimit[q_index].copy(), model.upperPositionLimit[q_index].copy()
    for j, name in enumerate(names):
        if not lower[j] < upper[j]:
            raise ConfigError(
                f"{reduced.source}: joint {name!r} has no range ({lower[j]} .. {upper[j]}): give joints.{name}"
            )
    effort, velocity = model.effortLimit[v_index].copy(), model.velocityLimit[v_index].copy()
    tips = tuple(model.getFrameId(t) for t in reduced.tips)
    first_tip = model.frames[tips[0]]
    object_placement = first_tip.placement * pin.SE3(pose_matrix(description.grasp.object_in_first))
    joint = first_tip.parentJoint
    object_frame = model.addFrame(pin.Frame(OBJECT_FRAME, joint, tips[0], object_placement, pin.FrameType.OP_FRAME))
    q_initial = _initial(description, names, q_index, lower, upper, model)
    second = description.grasp.second_in_object
    if second is None:  # as at the initial configuration
        data = model.createData()
        pin.framesForwardKinematics(model, data, _to_q(model, q_index, q_initial))
        grasp = data.oMi[joint].actInv(data.oMf[tips[1]])
    else:
        grasp = object_placement * pin.SE3(pose_matrix(second))
    grasp_frame = model.addFrame(pin.Frame(GRASP_FRAME, joint, tips[0], grasp, pin.FrameType.OP_FRAME))
    bare = pin.Model(model)  # the arms alone: the study's random objects are added to it
    spec = description.object
    model.appendBodyToJoint(joint, pin.Inertia(spec.mass, spec.com, spec.inertia), object_placement)
    return ArmPair(
        name=description.name,
        model=model,
        joint_names=names,
        n_first=len(reduced.first),
        q_index=q_index,
        v_index=v_index,
        tip_frames=(tips[0], tips[1]),
        object_frame=object_frame,
        grasp_frame=grasp_frame,
        lower=lower,
        upper=upper,
        effort=effort,
        velocity=velocity,
        q_initial=q_initial,
        length_scale=description.length_scale,
        reduced=reduced,
        description=description,
        bare=bare,
    )


def _to_q(model: pin.Model, q_index: np.ndarray, q: np.ndarray) -> np.ndarray:
    out = pin.neutral(model)
    out[q_index] = q
    return out


def _initial(description, names, q_index, lower, upper, model) -> np.ndarray:
    if not description.initial:
        return pick_initial(model, q_index, lower, upper)
    if unknown := sorted(set(description.initial) - set(names)):
        raise ConfigError(f"initial.{unknown[0]}: not a joint of either chain ({', '.join(names)})")
    if missing := [n for n in names if n not in description.initial]:
        raise ConfigError(f"initial: no angle for {', '.join(missing)} (give every chain joint, or none)")
    q = np.array([description.initial[n] for n in names])
    if outside := [n for j, n in enumerate(names) if not lower[j] <= q[j] <= upper[j]]:
        j = names.index(outside[0])
        raise ConfigError(f"initial.{outside[0]}: {q[j]} outside its limits [{lower[j]}, {upper[j]}]")
    return q
