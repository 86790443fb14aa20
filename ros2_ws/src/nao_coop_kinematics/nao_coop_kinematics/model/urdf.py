"""A URDF of the two arms and the grasped box, generated from the config.

The tree is NAO's own: the base link ``torso`` (NAO's torso frame, MDH frame 0), then per
arm five revolute joints with NAO's names, origins, axes and ranges (``nao_description`` of
``config/nao_t14.yaml``), each moving the link NAO names (RShoulder ... r_wrist). Joint
values are NAO's angles. Limits: the joint ranges, Table 4's joint-side peak torque and
speed. Inertials: NAO's link data. Visuals: cylinders and boxes only (NAO's meshes may not
be shipped). The object is a link ``object`` fixed to ``r_wrist``, a box with the suite's
sides and mass (:mod:`object_box`). A URDF holds a tree only: the loop closure through the
left hand is the model's business (``model.with_grasp``), not the URDF's.

Pure: :func:`robot_urdf` returns the XML text.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.model import nao_link_transforms
from nao_coop_kinematics.model.object_box import ObjectBox
from nao_coop_kinematics.model.robot_config import ARM_JOINTS, RobotConfig

BASE_LINK = "torso"
OBJECT_LINK = "object"
OBJECT_JOINT = "object_fixed"
ROBOT_NAME = "nao_t14_arms"
# Visual sizes: drawing choices, not robot data [m].
LINK_RADIUS = 0.012
JOINT_RADIUS = 0.018
JOINT_LENGTH = 0.03
COLOURS = {
    "right_arm": (0.85, 0.33, 0.25, 1.0),
    "left_arm": (0.25, 0.45, 0.85, 1.0),
    "joint": (0.3, 0.3, 0.3, 1.0),
    "torso": (0.75, 0.75, 0.75, 1.0),
    "object": (0.95, 0.75, 0.2, 0.9),
}


def _numbers(values, digits: int = 9) -> str:
    return " ".join(f"{float(v) + 0.0:.{digits}g}" for v in values)  # + 0.0: no "-0"


def _origin(parent: ET.Element, pose: np.ndarray, digits: int = 9) -> None:
    xyz, rpy = _numbers(pose[:3, 3], digits), _numbers(pin.rpy.matrixToRpy(pose[:3, :3]), digits)
    ET.SubElement(parent, "origin", xyz=xyz, rpy=rpy)


def z_towards(direction: np.ndarray) -> np.ndarray:
    """A rotation whose z axis is along ``direction`` (a cylinder's axis in URDF is z).

    Args:
        direction: a non-zero 3-vector.

    Returns:
        3x3 rotation matrix.
    """
    z = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _visual(link: ET.Element, pose: np.ndarray, material: str, shape: str, **size: str) -> None:
    visual = ET.SubElement(link, "visual")
    _origin(visual, pose)
    geometry = ET.SubElement(visual, "geometry")
    ET.SubElement(geometry, shape, **size)
    ET.SubElement(visual, "material", name=material)


def _segment(link: ET.Element, start: np.ndarray, end: np.ndarray, material: str) -> None:
    """A cylinder of radius LINK_RADIUS from ``start`` to ``end`` (link frame); none if they meet."""
    length = float(np.linalg.norm(end - start))
    if length < 1e-9:
        return
    pose = np.eye(4)
    pose[:3, :3] = z_towards(end - start)
    pose[:3, 3] = 0.5 * (start + end)
    _visual(link, pose, material, "cylinder", radius=f"{LINK_RADIUS:g}", length=f"{length:.9g}")


def inertial(
    link: ET.Element, mass: float, com: np.ndarray, rotation: np.ndarray, inertia: np.ndarray, digits: int = 9
) -> None:
    """A link's <inertial>: ``mass`` [kg] at ``com`` [m], ``inertia`` [kg m^2] about it in axes
    ``rotation``, written to ``digits`` significant digits (17: the numbers exactly)."""
    element = ET.SubElement(link, "inertial")
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, com
    _origin(element, pose, digits)
    ET.SubElement(element, "mass", value=f"{mass:.{digits}g}")
    names = {"ixx": (0, 0), "ixy": (0, 1), "ixz": (0, 2), "iyy": (1, 1), "iyz": (1, 2), "izz": (2, 2)}
    ET.SubElement(element, "inertia", **{k: f"{inertia[i, j]:.{digits}g}" for k, (i, j) in names.items()})


def box_inertia(mass: float, sides: np.ndarray) -> np.ndarray:
    """Inertia of a solid box about its centre, in its own axes [kg m^2]."""
    a, b, c = sides
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def torso_box(config: RobotConfig) -> tuple[np.ndarray, np.ndarray]:
    """The torso drawn as a box below the shoulders: (centre (3,), sides (3,)) in the torso frame,
    from the shoulder pitch joints' origins (:func:`torso_box_between`)."""
    return torso_box_between(config.nao_joints[0].origin, config.nao_joints[ARM_JOINTS].origin)


def torso_box_between(right: np.ndarray, left: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A box below two shoulder points: as wide as they are apart (less a joint radius each
    side, so the shoulders stand out), as high as the shoulders, half as deep as wide.

    Args:
        right, left: the shoulders in the torso frame [m].

    Returns:
        (centre (3,), sides (3,)) in the torso frame.
    """
    width = float(abs(left[1] - right[1])) - 2 * JOINT_RADIUS
    height = float(max(right[2], left[2]))
    sides = np.array([0.5 * width, width, 1.5 * height])
    centre = np.array([0.0, 0.5 * float(left[1] + right[1]), height - 0.5 * sides[2]])
    return centre, sides


def robot_urdf(config: RobotConfig, box: ObjectBox | None = None) -> str:
    """The URDF text of the arms (and the box on the right hand when given).

    Args:
        config: the robot (``config_io.load_robot_config``).
        box: the grasped object (``object_box.grasped_box``); None or mass 0 leaves it out.

    Returns:
        The XML document as a string.
    """
    robot = ET.Element("robot", name=ROBOT_NAME)
    for name, rgba in COLOURS.items():
        ET.SubElement(ET.SubElement(robot, "material", name=name), "color", rgba=_numbers(rgba))
    torso = ET.SubElement(robot, "link", name=BASE_LINK)
    centre, sides = torso_box(config)
    pose = np.eye(4)
    pose[:3, 3] = centre
    _visual(torso, pose, "torso", "box", size=_numbers(sides))
    links = config.nao_links
    for index, joint in enumerate(config.nao_joints):
        first = index % ARM_JOINTS == 0
        last = index % ARM_JOINTS == ARM_JOINTS - 1
        material = "right_arm" if index < ARM_JOINTS else "left_arm"
        parent = BASE_LINK if first else links[index - 1].name
        element = ET.SubElement(robot, "joint", name=joint.name, type="revolute")
        ET.SubElement(element, "parent", link=parent)
        ET.SubElement(element, "child", link=links[index].name)
        placement = np.eye(4)
        placement[:3, 3] = joint.origin
        _origin(element, placement)
        ET.SubElement(element, "axis", xyz=_numbers(joint.axis))
        motor = config.motors[index]
        ET.SubElement(
            element,
            "limit",
            lower=f"{joint.lower:.9g}",
            upper=f"{joint.upper:.9g}",
            effort=f"{motor.peak_torque_joint:.9g}",
            velocity=f"{motor.speed_limit_joint:.9g}",
        )
        link = ET.SubElement(robot, "link", name=links[index].name)
        inertial(link, links[index].mass, links[index].com, np.eye(3), links[index].inertia_com)
        axis_pose = np.eye(4)
        axis_pose[:3, :3] = z_towards(joint.axis)
        _visual(link, axis_pose, "joint", "cylinder", radius=f"{JOINT_RADIUS:g}", length=f"{JOINT_LENGTH:g}")
        # the link runs to the next joint's origin; the hand as far again as its centre of mass
        end = 2.0 * links[index].com * np.array([1.0, 0.0, 0.0]) if last else config.nao_joints[index + 1].origin
        _segment(link, np.zeros(3), np.asarray(end, float), material)
    if box is not None and box.mass > 0:
        # frame 5 seen from NAO's r_wrist frame: X_5^-1
        in_wrist = np.linalg.inv(nao_link_transforms(config)[ARM_JOINTS - 1]) @ box.in_frame_5
        element = ET.SubElement(robot, "joint", name=OBJECT_JOINT, type="fixed")
        ET.SubElement(element, "parent", link=links[ARM_JOINTS - 1].name)
        ET.SubElement(element, "child", link=OBJECT_LINK)
        _origin(element, in_wrist)
        link = ET.SubElement(robot, "link", name=OBJECT_LINK)
        inertial(link, box.mass, np.zeros(3), np.eye(3), box_inertia(box.mass, box.sides))
        # drawn spanning the two grasp frames (the inertia stays the box's): both hands hold it
        _visual(link, np.linalg.inv(box.in_frame_5) @ box.visual.pose, "object", "box", size=_numbers(box.visual.sides))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
