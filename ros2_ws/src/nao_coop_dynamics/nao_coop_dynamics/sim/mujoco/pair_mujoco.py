"""A described pair as a MuJoCo model, loaded from the same reduced URDF as Pinocchio's model
(model/urdf_reduction.py), for checking the pair's dynamics against a second engine.

MuJoCo's URDF import needs three things done first (issue 24):

- the geometry is stripped: MuJoCo cannot load Baxter's ``.DAE`` meshes, and the dynamics use
  the URDF's inertials only;
- it fuses the links of fixed joints into their parents, so the tips vanish: each tip is marked
  by a site on its moving parent body, at the tip frame's placement (Pinocchio's, read from the
  model, not typed again);
- zero-inertia links survive only fused, which the reduction's held joints are.

Gravity is the reduction's (in the base's frame: G1's held waist tilts it); damping, friction
loss and contacts are off, so that ``mj_inverse`` gives the tree's torques alone. The grasped
object is a body added to the first tip's parent, as Pinocchio appends it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.arm_pair import ArmPair

OBJECT_BODY = "grasped_object"
TIP_SITES = ("first_tip", "second_tip")


@dataclass(frozen=True)
class PairMujoco:
    """model, data; qpos and dof addresses of each joint (description order)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    qpos: np.ndarray
    dofs: np.ndarray


def without_geometry(urdf: str) -> str:
    """The URDF with every visual and collision element removed."""
    root = ET.fromstring(urdf)
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    return ET.tostring(root, encoding="unicode")


def quaternion(rotation: np.ndarray) -> np.ndarray:
    """MuJoCo's quaternion (w x y z) of a rotation matrix."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation, float).reshape(9))
    return quat


def parent_body(spec: mujoco.MjSpec, pair: ArmPair, frame: int):
    """The MuJoCo body that moves a Pinocchio frame: its parent joint's body."""
    joint_name = pair.bare.names[pair.bare.frames[frame].parentJoint]
    return spec.joint(joint_name).parent


def pair_spec(pair: ArmPair, body: tuple[pin.Inertia, pin.SE3] | None = None) -> mujoco.MjSpec:
    """The uncompiled MuJoCo model of ``pair``'s reduced URDF (module docstring): the tips marked
    by sites, the object a body on the first tip's parent.

    Args:
        pair: the arms.
        body: the grasped object: its inertia and its frame in the first tip's joint frame (as
            ``ArmPair.with_grasp``); None: the arms alone.
    """
    spec = mujoco.MjSpec.from_string(without_geometry(pair.reduced.urdf))
    for name, frame in zip(TIP_SITES, pair.tip_frames):
        placement = pair.bare.frames[frame].placement  # in its parent joint's frame, the body's
        site = parent_body(spec, pair, frame).add_site()
        site.name, site.pos, site.quat = name, placement.translation, quaternion(placement.rotation)
    if body is not None:
        inertia, placement = body
        added = parent_body(spec, pair, pair.tip_frames[0]).add_body()
        added.name, added.pos, added.quat = OBJECT_BODY, placement.translation, quaternion(placement.rotation)
        added.explicitinertial = True
        added.mass, added.ipos = inertia.mass, inertia.lever
        i = inertia.inertia  # about the centre of mass
        added.fullinertia = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]
    return spec


def joint_addresses(model: mujoco.MjModel, pair: ArmPair) -> tuple[np.ndarray, np.ndarray]:
    """Each joint's qpos and dof address (description order)."""
    qpos = np.array([model.joint(name).qposadr[0] for name in pair.joint_names])
    dofs = np.array([model.joint(name).dofadr[0] for name in pair.joint_names])
    return qpos, dofs


def build_pair_mujoco(pair: ArmPair, body: tuple[pin.Inertia, pin.SE3] | None = None) -> PairMujoco:
    """MuJoCo's model of ``pair``'s reduced URDF, the tips marked by sites (:func:`pair_spec`),
    damping and friction loss off.

    Returns:
        The model and its data, with each joint's addresses.
    """
    model = pair_spec(pair, body).compile()
    model.opt.gravity[:] = pair.reduced.gravity
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model.dof_damping[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    qpos, dofs = joint_addresses(model, pair)
    return PairMujoco(model, mujoco.MjData(model), qpos, dofs)


def tree_torques(plant: PairMujoco, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """Gamma, the tree's inverse dynamics by MuJoCo (``mj_inverse``) [N m], description order."""
    plant.data.qpos[plant.qpos], plant.data.qvel[plant.dofs], plant.data.qacc[plant.dofs] = q, qd, qdd
    mujoco.mj_inverse(plant.model, plant.data)
    return plant.data.qfrc_inverse[plant.dofs].copy()


def site_placement(plant: PairMujoco, name: str) -> pin.SE3:
    """A site's placement in the world after the last kinematics."""
    site = plant.data.site(name)
    return pin.SE3(site.xmat.reshape(3, 3).copy(), site.xpos.copy())
