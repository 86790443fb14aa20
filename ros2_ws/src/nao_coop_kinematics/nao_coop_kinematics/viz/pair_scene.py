"""The scene of a described pair of arms (model/arm_pair.py) as marker descriptions, in the frame
of its base link: what :mod:`nao_coop_kinematics.viz.scene` shows for NAO, on the robot itself.

- the URDF's own visuals (model/urdf_visuals.py): its meshes as MESH_RESOURCE markers with the
  URDF's ``package://`` URIs, its boxes, cylinders and spheres as such, each coloured by the role
  of the joint that moves its link under the active scheme (actuated, passive or saturated; the
  base's links in the base's colour);
- a sphere at every chain joint in the same colours, seen through the links;
- the object as a box spanning the first tip and the grasp frame (model/object_visual.py), both
  hands on its ends; the two tips' frames as axes;
- the status lines of :func:`viz.scene.status_texts` above the base.

The poses come from Pinocchio's forward kinematics of the pair's model. Pure.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.model.object_visual import pair_span
from nao_coop_kinematics.model.pair_urdf import pair_urdf
from nao_coop_kinematics.model.urdf_visuals import Visual, urdf_visuals
from nao_coop_kinematics.viz.scene import (
    ACTUATED,
    IDENTITY,
    JOINTS,
    LINKS,
    OBJECT,
    OBJECT_NS,
    PASSIVE,
    SATURATED,
    TORSO,
    Marker,
    SceneInputs,
    axes_marker,
    status_texts,
)

KINDS = {"mesh": "MESH_RESOURCE", "box": "CUBE", "cylinder": "CYLINDER", "sphere": "SPHERE"}
LINK_ALPHA = 0.75  # the links a little transparent: the joints' spheres show through
JOINT_SIZE = 0.25  # the joints' spheres, as a fraction of the description's length scale
TEXT_SIZE = 0.12  # the status lines' height, as a fraction of the length scale


def _scale(visual: Visual) -> np.ndarray:
    """A marker's scale for a visual: a mesh's scale, a box's sides, a cylinder's diameter twice
    and length, a sphere's diameter thrice."""
    if visual.kind in ("mesh", "box"):
        return np.array(visual.size, float)
    if visual.kind == "cylinder":
        return np.array([2 * visual.size[0], 2 * visual.size[0], visual.size[1]])
    return np.full(3, 2 * visual.size[0])


def _quaternion(rotation: np.ndarray) -> np.ndarray:
    return np.asarray(pin.Quaternion(np.asarray(rotation, float)).coeffs(), float).copy()


class PairScene:
    """Builds the markers of a described pair at a state.

    Args:
        pair: the described pair; its reduced URDF with the object (model/pair_urdf.py) gives
            the visuals, its model their links' poses.

    Attributes:
        frame_id: the base link, the markers' frame. joint_names: description order.
    """

    def __init__(self, pair: ArmPair):
        self.pair, self.model = pair, pair.model
        self.data = self.model.createData()
        self.frame_id = pair.reduced.base
        self.joint_names = list(pair.joint_names)
        # the description index of each chain joint, by Pinocchio's joint id (0: the base)
        role = {self.model.getJointId(name): j for j, name in enumerate(pair.joint_names)}
        self.visuals = []  # (visual, frame id, the joint moving it or None)
        for visual in urdf_visuals(pair_urdf(pair)):
            if not self.model.existFrame(visual.link):
                continue  # the held object's link: drawn as the span instead
            frame = self.model.getFrameId(visual.link)
            self.visuals.append((visual, frame, role.get(self.model.frames[frame].parentJoint)))
        self.joint_ids = [self.model.getJointId(name) for name in pair.joint_names]
        self.size = float(pair.length_scale)

    def markers(self, inputs: SceneInputs) -> list[Marker]:
        """Every marker of the scene; the arms only once ``inputs.q`` is known.

        Args:
            inputs: what the scene shows (``q``: the N angles, description order [rad]).
        """
        out = []
        if inputs.q is not None:
            out += self._robot(inputs)
        top = np.array([0.0, 0.0, 4.0 * self.size])
        return out + status_texts(inputs, self.joint_names, top, TEXT_SIZE * self.size)

    def colour(self, joint: int | None, inputs: SceneInputs, saturated: set[str]) -> tuple[float, ...]:
        """The colour of what joint ``joint`` moves (None: the base)."""
        if joint is None:
            return TORSO
        if self.joint_names[joint] in saturated:
            return SATURATED
        return ACTUATED if inputs.scheme is not None and joint in inputs.scheme.actuated else PASSIVE

    def _robot(self, inputs: SceneInputs) -> list[Marker]:
        model, data, pair = self.model, self.data, self.pair
        pin.framesForwardKinematics(model, data, pair.to_pinocchio(np.asarray(inputs.q, float)))
        saturated = set(inputs.saturated_joints)
        out = []
        for k, (visual, frame, joint) in enumerate(self.visuals):
            pose = data.oMf[frame].homogeneous @ visual.origin
            r, g, b, a = self.colour(joint, inputs, saturated)
            out.append(
                Marker(
                    KINDS[visual.kind],
                    k,
                    LINKS,
                    pose[:3, 3].copy(),
                    _quaternion(pose[:3, :3]),
                    _scale(visual),
                    (r, g, b, a * LINK_ALPHA),
                    mesh_resource=visual.uri,
                )
            )
        diameter = np.full(3, JOINT_SIZE * self.size)
        for j, joint_id in enumerate(self.joint_ids):
            colour = self.colour(j, inputs, saturated)
            position = data.oMi[joint_id].translation.copy()
            out.append(Marker("SPHERE", j, JOINTS, position, IDENTITY.copy(), diameter, colour))
        tips = [data.oMf[f] for f in pair.tip_frames]
        span = pair_span(pair.description.object, tips[0].translation, data.oMf[pair.grasp_frame].translation)
        if span is not None:
            pose = span.pose
            out.append(Marker("CUBE", 0, OBJECT_NS, pose[:3, 3].copy(), _quaternion(pose[:3, :3]), span.sides, OBJECT))
        for index, tip in enumerate(tips):
            out.append(axes_marker(index, tip, 0.5 * self.size, 0.04 * self.size))
        return out
