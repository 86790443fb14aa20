"""The scene of the closed chain as marker descriptions, in NAO's torso frame.

What a viewer (Foxglove, RViz, a matplotlib picture) needs to show the suite at a state: the
torso and the links of both arms, the ten joints coloured by their role under the active
scheme (actuated, passive, or saturated), the object box, the two grasp frames (the hands,
MDH frames 5 and 10), and text: the scheme (mask and Table 2 number), eta so far, the
singularity margin (in a warning colour near a singularity) and the tracking error with a
saturation cue. Plain dataclasses; the ROS side turns them into
``visualization_msgs/MarkerArray`` (``ros/scene_markers.py``). Pure.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.object_box import ObjectBox
from nao_coop_kinematics.model.robot_config import ARM_JOINTS, N_JOINTS, RobotConfig
from nao_coop_kinematics.model.urdf import (
    BASE_LINK,
    JOINT_LENGTH,
    JOINT_RADIUS,
    LINK_RADIUS,
    torso_box,
    torso_box_between,
)
from nao_coop_kinematics.schemes import Scheme

FRAME_ID = BASE_LINK  # NAO's torso frame, MDH frame 0
Rgba = tuple[float, float, float, float]

ACTUATED: Rgba = (1.0, 0.55, 0.0, 1.0)  # orange
PASSIVE: Rgba = (0.55, 0.62, 0.72, 1.0)  # grey blue
SATURATED: Rgba = (0.9, 0.05, 0.05, 1.0)  # red
RIGHT_ARM: Rgba = (0.85, 0.33, 0.25, 1.0)
LEFT_ARM: Rgba = (0.25, 0.45, 0.85, 1.0)
TORSO: Rgba = (0.75, 0.75, 0.75, 0.6)
OBJECT: Rgba = (0.95, 0.75, 0.2, 0.85)
TEXT: Rgba = (0.95, 0.95, 0.95, 1.0)
GOOD: Rgba = (0.2, 0.8, 0.2, 1.0)
WARNING: Rgba = (1.0, 0.65, 0.0, 1.0)
DANGER: Rgba = (0.9, 0.05, 0.05, 1.0)
AXES: tuple[Rgba, Rgba, Rgba] = ((0.9, 0.1, 0.1, 1.0), (0.1, 0.8, 0.1, 1.0), (0.1, 0.3, 0.95, 1.0))
# the margin turns to WARNING below this multiple of the singularity threshold, DANGER below it
WARNING_FACTOR = 3.0
AXIS_LENGTH = 0.04  # grasp frames' axes [m]
TEXT_HEIGHT = 0.014  # [m]
GRASP_FRAMES = ((ARM_JOINTS, "right hand grasp (frame 5)"), (N_JOINTS, "left hand grasp (frame 10)"))

# namespaces
LINKS, JOINTS, OBJECT_NS, TORSO_NS, GRASP_NS, STATUS = "links", "joints", "object", "torso", "grasp_frames", "status"


@dataclass(frozen=True)
class Marker:
    """One marker, as visualization_msgs/Marker has it (type by name, pose as position and
    quaternion x, y, z, w), in the scene's frame (NAO's: :data:`FRAME_ID`; a described pair's: its
    base link). ``mesh_resource``: a MESH_RESOURCE's URI, drawn in ``colour``."""

    kind: str  # CUBE, SPHERE, CYLINDER, LINE_STRIP, LINE_LIST, TEXT_VIEW_FACING, MESH_RESOURCE
    id: int
    namespace: str
    position: np.ndarray
    orientation: np.ndarray  # (4,) x, y, z, w
    scale: np.ndarray
    colour: Rgba
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    colours: tuple[Rgba, ...] = ()
    text: str = ""
    mesh_resource: str = ""


@dataclass
class SceneInputs:
    """What the scene shows; None where nothing was received yet.

    ``q``: 10 MDH angles [rad] (a described pair's scene: its N angles, description order).
    ``sigma``: smallest singular value of J_s,dep (kinematics
    status); ``margin``: the singularity threshold it is compared with. ``eta`` [N^2 m^2 s],
    ``tracking_error`` [rad] and ``saturated_joints`` (NAO names) from the controller.
    """

    q: np.ndarray | None = None
    scheme: Scheme | None = None
    paper_number: int | None = None
    eta: float | None = None
    sigma: float | None = None
    margin: float = 1e-2
    tracking_error: float | None = None
    saturated_joints: tuple[str, ...] = ()
    nearest_singularity: str = ""


def joint_colour(j: int, scheme: Scheme | None, saturated: bool) -> Rgba:
    """Colour of joint ``j`` (0-based): saturated, actuated or passive under ``scheme``."""
    if saturated:
        return SATURATED
    return ACTUATED if scheme is not None and j in scheme.actuated else PASSIVE


def margin_colour(sigma: float | None, margin: float) -> Rgba:
    """GOOD, WARNING (within WARNING_FACTOR of the threshold) or DANGER (below it)."""
    if sigma is None:
        return TEXT
    if sigma < margin:
        return DANGER
    return WARNING if sigma < WARNING_FACTOR * margin else GOOD


def _quaternion(rotation: np.ndarray) -> np.ndarray:
    return np.asarray(pin.Quaternion(np.asarray(rotation, float)).coeffs(), float).copy()  # x, y, z, w


IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


class Scene:
    """Builds the markers of the two arms at a state.

    Args:
        config: the robot; None: what the scene needs is taken from ``model`` alone.
        model: the two-arm model (``model.build_model``; a grasped copy works too).
        box: the grasped object, or None.
    """

    def __init__(self, config: RobotConfig | None, model: pin.Model, box: ObjectBox | None):
        self.model, self.box = model, box
        self.data = model.createData()
        self.mdh_frames = [model.getFrameId(f"mdh_{j}") for j in range(1, N_JOINTS + 1)]
        if config is not None:
            self.joint_names = list(config.joint_names)
            self.torso_centre, self.torso_sides = torso_box(config)
            wrists = (config.nao_links[ARM_JOINTS - 1], config.nao_links[N_JOINTS - 1])
            self.wrist_frames = [model.getFrameId(f"nao_{link.name}") for link in wrists]
            # the hands drawn as in the URDF: along the wrist link's x to twice its centre of mass
            self.hand_tips = [np.array([2.0 * link.com[0], 0.0, 0.0]) for link in wrists]
        else:
            self._from_model()

    def _from_model(self) -> None:
        """The same from the model alone (its joint names, the shoulder joints' placements,
        NAO's wrist frames and the inertia on them): for callers without the config."""
        model = self.model
        self.joint_names = [str(name) for name in model.names[1 : N_JOINTS + 1]]
        self.torso_centre, self.torso_sides = torso_box_between(
            model.jointPlacements[1].translation, model.jointPlacements[ARM_JOINTS + 1].translation
        )
        self.wrist_frames, self.hand_tips = [], []
        for joint in (ARM_JOINTS, N_JOINTS):
            frame = next(
                f
                for f in range(model.nframes)
                if model.frames[f].parentJoint == joint and model.frames[f].name.startswith("nao_")
            )
            self.wrist_frames.append(frame)
            com = model.frames[frame].placement.actInv(np.asarray(model.inertias[joint].lever))
            self.hand_tips.append(np.array([2.0 * max(float(com[0]), 0.0), 0.0, 0.0]))

    def frames(self, q: np.ndarray) -> list[pin.SE3]:
        """MDH frames 1-10 in the torso frame at ``q``."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        return [self.data.oMf[f] for f in self.mdh_frames]

    def markers(self, inputs: SceneInputs) -> list[Marker]:
        """Every marker of the scene; the arms only once ``inputs.q`` is known."""
        out = [Marker("CUBE", 0, TORSO_NS, self.torso_centre.copy(), IDENTITY.copy(), self.torso_sides.copy(), TORSO)]
        if inputs.q is not None:
            out += self._arms(inputs)
        out += self._texts(inputs)
        return out

    def _arms(self, inputs: SceneInputs) -> list[Marker]:
        frames = self.frames(inputs.q)
        out = []
        shoulder_height = self.torso_centre[2] + 0.5 * self.torso_sides[2]
        for arm, colour in ((0, RIGHT_ARM), (1, LEFT_ARM)):
            first = arm * ARM_JOINTS
            wrist = self.data.oMf[self.wrist_frames[arm]]
            # neck, shoulder (frames 1-2), elbow (3-4), wrist (5), hand tip
            points = np.array(
                [
                    [0.0, 0.0, shoulder_height],
                    frames[first].translation,
                    frames[first + 2].translation,
                    frames[first + 4].translation,
                    wrist.act(self.hand_tips[arm]),
                ]
            )
            out.append(
                Marker(
                    "LINE_STRIP",
                    arm,
                    LINKS,
                    np.zeros(3),
                    IDENTITY.copy(),
                    np.array([2 * LINK_RADIUS, 0.0, 0.0]),
                    colour,
                    points=points,
                )
            )
        saturated = set(inputs.saturated_joints)
        for j, frame in enumerate(frames):
            colour = joint_colour(j, inputs.scheme, self.joint_names[j] in saturated)
            out.append(
                Marker(
                    "CYLINDER",
                    j,
                    JOINTS,
                    frame.translation.copy(),
                    _quaternion(frame.rotation),
                    np.array([2 * JOINT_RADIUS, 2 * JOINT_RADIUS, JOINT_LENGTH]),
                    colour,
                )
            )
        if self.box is not None and self.box.mass > 0:
            visual = self.box.visual  # spanning the two grasp frames: both hands hold it
            pose = frames[ARM_JOINTS - 1].homogeneous @ visual.pose
            out.append(
                Marker("CUBE", 0, OBJECT_NS, pose[:3, 3].copy(), _quaternion(pose[:3, :3]), visual.sides.copy(), OBJECT)
            )
        for index, (joint, label) in enumerate(GRASP_FRAMES):
            frame = frames[joint - 1]
            origin = frame.translation
            out.append(axes_marker(index, frame, AXIS_LENGTH, 0.004))
            out.append(
                Marker(
                    "TEXT_VIEW_FACING",
                    10 + index,
                    GRASP_NS,
                    origin + np.array([0, 0, 0.03]),
                    IDENTITY.copy(),
                    np.array([0, 0, 0.8 * TEXT_HEIGHT]),
                    TEXT,
                    text=label,
                )
            )
        return out

    def _texts(self, inputs: SceneInputs) -> list[Marker]:
        top = self.torso_centre[2] + 0.5 * self.torso_sides[2] + 0.2
        return status_texts(inputs, self.joint_names, np.array([0.0, 0.0, top]))


def axes_marker(index: int, frame: pin.SE3, length: float, width: float) -> Marker:
    """A frame's three axes as one LINE_LIST (x red, y green, z blue) in GRASP_NS.

    Args:
        index: the marker's id. frame: the frame, in the scene's frame.
        length, width: the axes' length and line width [m].
    """
    origin = frame.translation
    points = np.vstack([(origin, origin + length * frame.rotation[:, k]) for k in range(3)])
    colours = tuple(c for c in AXES for _ in range(2))
    width_scale = np.array([width, 0.0, 0.0])
    return Marker("LINE_LIST", index, GRASP_NS, np.zeros(3), IDENTITY.copy(), width_scale, AXES[0], points, colours)


def status_texts(inputs: SceneInputs, joint_names, top: np.ndarray, height: float = TEXT_HEIGHT) -> list[Marker]:
    """The status lines (the scheme, eta so far, the singularity margin, the tracking error),
    stacked down from ``top`` (a point in the scene's frame [m]), in the colours of their state.

    Args:
        inputs: what the scene shows.
        joint_names: the robot's joints, by index (the scheme's actuated ones are named).
        top: where the first line goes.
        height: the letters' height [m].
    """
    scheme = inputs.scheme
    if scheme is None:
        scheme_text = "scheme: none received yet"
    else:
        names = ", ".join(joint_names[j] for j in scheme.actuated)
        number = f" (Table 2 no. {inputs.paper_number})" if inputs.paper_number is not None else ""
        scheme_text = f"scheme {scheme.mask}{number}\nactuated: {names}"
    eta_text = (
        "eta so far: no controller status yet" if inputs.eta is None else f"eta so far: {inputs.eta:.4g} N^2 m^2 s"
    )
    if inputs.sigma is None:
        margin_text = "singularity margin: no kinematics status yet"
    else:
        near = (
            f", near a {inputs.nearest_singularity} singularity"
            if inputs.nearest_singularity not in ("", "none")
            else ""
        )
        margin_text = f"singularity margin: sigma_min {inputs.sigma:.3g} (limit {inputs.margin:g}{near})"
    if inputs.tracking_error is None:
        tracking_text, tracking_colour = "tracking error: no controller status yet", TEXT
    elif inputs.saturated_joints:
        tracking_text = (
            f"tracking error {inputs.tracking_error:.2e} rad; SATURATED: {', '.join(inputs.saturated_joints)}"
        )
        tracking_colour = DANGER
    else:
        tracking_text, tracking_colour = f"tracking error {inputs.tracking_error:.2e} rad; no saturation", GOOD
    lines = (
        (scheme_text, TEXT),
        (eta_text, TEXT),
        (margin_text, margin_colour(inputs.sigma, inputs.margin)),
        (tracking_text, tracking_colour),
    )
    out, z = [], float(top[2])
    for index, (text, colour) in enumerate(lines):
        out.append(
            Marker(
                "TEXT_VIEW_FACING",
                index,
                STATUS,
                np.array([top[0], top[1], z]),
                IDENTITY.copy(),
                np.array([0.0, 0.0, height]),
                colour,
                text=text,
            )
        )
        z -= height * (1.6 * (text.count("\n") + 1) + 0.4)
    return out
