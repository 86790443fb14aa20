"""A description's URDF reduced once, to the two chains on their base: the one tree that
Pinocchio, MuJoCo and the scene are built from.

- The two-copies form becomes one tree first: a link ``pair_base`` and each copy fixed to it
  at its base pose, every link and joint of a copy prefixed ``left_`` (first) or ``right_``.
- A chain is the movable joints from the base to a tip. Joints on both chains (a torso, a
  waist) must be held; the base then becomes the link where the arms branch.
- Every other movable joint is held: at its ``held`` value, else 0. A held joint becomes a
  fixed one, its motion folded into its origin; mimic joints (grippers) are held too.
- Links above the base are dropped; gravity (the URDF's -z, 9.81 m/s^2) is re-expressed in the
  base's frame through the held joints on the way (G1's waist tilts it).
- A continuous chain joint becomes revolute with limits of +-2 pi (Pinocchio would give it two
  configuration entries); a prismatic, floating or planar one is refused, with the reason.
- The description's ``joints`` overrides are written into the chains' ``limit`` and
  ``dynamics`` elements; the armature (which URDF has no element for) is returned beside.

Pure but for reading the file (xacro files expanded with the ``xacro`` package).
"""

from __future__ import annotations

import math
import pathlib
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.config_reader import ConfigError
from nao_coop_kinematics.model.robot_description import (
    FIRST_PREFIX,
    GENERATED_NAO,
    SECOND_PREFIX,
    CopiesSource,
    RobotDescription,
    pose_matrix,
)

PAIR_BASE = "pair_base"
GRAVITY = np.array([0.0, 0.0, -9.81])  # the URDF's world: z up (REP 103)
MOVABLE = ("revolute", "continuous", "prismatic", "floating", "planar")
WIDE_LIMIT = 2.0 * math.pi  # a continuous joint's range [rad]
MIN_ARM_JOINTS, MAX_ARM_JOINTS = 2, 8


@dataclass(frozen=True)
class ReducedRobot:
    """The reduced tree and what the model builders need beside it.

    urdf: its text; base: its root link; tips: (first, second) links.
    first, second: each chain's joints, base to tip (the description's joint order: first, then second).
    gravity: in the base's frame [m/s^2]; held: every joint held, at its value [rad or m].
    armature: per chain joint [kg m^2] (0 unless described); source: the URDF file read.
    """

    urdf: str
    base: str
    tips: tuple[str, str]
    first: tuple[str, ...]
    second: tuple[str, ...]
    gravity: np.ndarray
    held: dict[str, float]
    armature: dict[str, float]
    source: pathlib.Path

    @property
    def joints(self) -> tuple[str, ...]:
        return self.first + self.second


def read_urdf_text(path: pathlib.Path) -> str:
    """A URDF's text; a ``.xacro`` file expanded (xacro on PyPI).

    Raises:
        ConfigError: the file cannot be read or expanded (one line).
    """
    if str(path) == GENERATED_NAO:  # one source of truth: the MDH model's own URDF (model/urdf.py)
        from nao_coop_kinematics.model.config_io import load_robot_config
        from nao_coop_kinematics.model.urdf import robot_urdf

        return robot_urdf(load_robot_config())
    if not path.is_file():
        raise ConfigError(f"{path}: no such URDF file")
    if path.suffix == ".xacro":
        try:
            import xacro

            return xacro.process_file(str(path)).toxml()
        except Exception as error:  # noqa: BLE001 - xacro raises many kinds; one line names the file
            raise ConfigError(f"{path}: xacro could not expand it: {str(error).splitlines()[0]}") from None
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        raise ConfigError(f"{path}: cannot read: {error}") from None


def _parse(text: str, where: str) -> ET.Element:
    try:
        root = ET.fromstring(text)
    except ET.ParseError as error:
        raise ConfigError(f"{where}: not a URDF: {error}") from None
    if root.tag != "robot":
        raise ConfigError(f"{where}: not a URDF: the root element is <{root.tag}>, not <robot>")
    return root


def _origin(joint: ET.Element) -> np.ndarray:
    origin = joint.find("origin")
    xyz = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()]
    rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()]
    return pose_matrix(np.array(xyz + rpy))


def _axis(joint: ET.Element) -> np.ndarray:
    axis = joint.find("axis")
    direction = np.array([float(v) for v in (axis.get("xyz", "1 0 0") if axis is not None else "1 0 0").split()])
    return direction / np.linalg.norm(direction)


def _motion(joint: ET.Element, value: float) -> np.ndarray:
    """The joint's own motion at ``value`` (rotation about its axis, or translation along it)."""
    out = np.eye(4)
    if joint.get("type") in ("revolute", "continuous"):
        out[:3, :3] = pin.AngleAxis(value, _axis(joint)).matrix()
    elif joint.get("type") == "prismatic":
        out[:3, 3] = value * _axis(joint)
    return out


def _set_origin(joint: ET.Element, transform: np.ndarray) -> None:
    for old in joint.findall("origin"):
        joint.remove(old)
    rpy = pin.rpy.matrixToRpy(transform[:3, :3])
    origin = ET.Element("origin", xyz=" ".join(repr(float(v)) for v in transform[:3, 3]))
    origin.set("rpy", " ".join(repr(float(v)) for v in rpy))
    joint.insert(0, origin)


def _prefixed(arm: ET.Element, prefix: str) -> list[ET.Element]:
    """The arm's links and joints, renamed with ``prefix`` (materials and the rest left out)."""
    out = []
    for element in arm:
        if element.tag not in ("link", "joint"):
            continue
        copy = ET.fromstring(ET.tostring(element))
        copy.set("name", prefix + copy.get("name", ""))
        if copy.tag == "joint":
            for tag in ("parent", "child"):
                if (ref := copy.find(tag)) is not None:
                    ref.set("link", prefix + ref.get("link", ""))
            if (mimic := copy.find("mimic")) is not None:
                mimic.set("joint", prefix + mimic.get("joint", ""))
        out.append(copy)
    return out


def _two_copies(source: CopiesSource, arm: ET.Element) -> tuple[ET.Element, str, tuple[str, str]]:
    links = {link.get("name") for link in arm.iter("link")}
    if source.tip not in links:
        raise ConfigError(f"source.tip: no link {source.tip!r} in {source.arm_urdf}")
    children = {joint.find("child").get("link") for joint in arm.iter("joint") if joint.find("child") is not None}
    roots = sorted(links - children)
    if len(roots) != 1:
        raise ConfigError(f"{source.arm_urdf}: not one tree (root links: {', '.join(roots) or 'none'})")
    robot = ET.Element("robot", name=f"{arm.get('name', 'arm')}_pair")
    ET.SubElement(robot, "link", name=PAIR_BASE)
    for prefix, pose in zip((FIRST_PREFIX, SECOND_PREFIX), source.bases):
        robot.extend(_prefixed(arm, prefix))
        mount = ET.SubElement(robot, "joint", name=f"{prefix}mount", type="fixed")
        ET.SubElement(mount, "parent", link=PAIR_BASE)
        ET.SubElement(mount, "child", link=prefix + roots[0])
        _set_origin(mount, pose_matrix(pose))
    return robot, PAIR_BASE, (FIRST_PREFIX + source.tip, SECOND_PREFIX + source.tip)


class _Tree:
    """Links and joints of a URDF by name, and each link's parent joint."""

    def __init__(self, robot: ET.Element, where: str):
        self.links = {link.get("name"): link for link in robot.findall("link")}
        self.joints = {joint.get("name"): joint for joint in robot.findall("joint")}
        self.parent_joint: dict[str, str] = {}
        for name, joint in self.joints.items():
            parent, child = joint.find("parent"), joint.find("child")
            if parent is None or child is None:
                raise ConfigError(f"{where}: joint {name!r} has no parent or child link")
            self.parent_joint[child.get("link")] = name

    def parent(self, joint: str) -> str:
        return self.joints[joint].find("parent").get("link")

    def child(self, joint: str) -> str:
        return self.joints[joint].find("child").get("link")

    def joints_up_to(self, link: str, top: str | None) -> list[str] | None:
        """The joints from ``top`` (the root when None) down to ``link``, in that order; None if
        ``top`` is not above ``link``."""
        out = []
        while link != top:
            if link not in self.parent_joint:
                return out[::-1] if top is None else None
            joint = self.parent_joint[link]
            out.append(joint)
            link = self.parent(joint)
        return out[::-1]

    def subtree(self, link: str) -> tuple[set[str], set[str]]:
        """The links and joints below ``link`` (it included)."""
        links, joints, frontier = {link}, set(), [link]
        while frontier:
            here = frontier.pop()
            for name, joint in self.joints.items():
                if joint.find("parent").get("link") == here and name not in joints:
                    joints.add(name)
                    links.add(self.child(name))
                    frontier.append(self.child(name))
        return links, joints


def _chain(tree: _Tree, base: str, tip: str, which: str, where: str) -> list[str]:
    if tip not in tree.links:
        raise ConfigError(f"{where}: no link {tip!r} (the {which} tip)")
    path = tree.joints_up_to(tip, base)
    if path is None:
        raise ConfigError(f"{where}: the {which} tip {tip!r} is not below the base {base!r}")
    return path


def _check_chain(tree: _Tree, joints: list[str], which: str, where: str) -> None:
    for name in joints:
        kind, joint = tree.joints[name].get("type"), tree.joints[name]
        if kind in ("prismatic", "floating", "planar"):
            raise ConfigError(
                f"{where}: joint {name!r} of the {which} chain is {kind}: the method takes revolute joints"
            )
        if joint.find("mimic") is not None:
            raise ConfigError(
                f"{where}: joint {name!r} of the {which} chain mimics another: hold it or choose another tip"
            )
    if not MIN_ARM_JOINTS <= len(joints) <= MAX_ARM_JOINTS:
        raise ConfigError(
            f"{where}: the {which} chain has {len(joints)} movable joints ({', '.join(joints) or 'none'}); "
            f"an arm has {MIN_ARM_JOINTS} to {MAX_ARM_JOINTS}"
        )


def _write_chain_joint(joint: ET.Element, overrides: dict[str, float]) -> None:
    """A chain joint as the model builders take it: revolute, limited, with its overrides."""
    limit = joint.find("limit")
    if limit is None:
        limit = ET.SubElement(joint, "limit", effort="0", velocity="0")
    if joint.get("type") == "continuous":
        joint.set("type", "revolute")
        limit.set("lower", repr(-WIDE_LIMIT))
        limit.set("upper", repr(WIDE_LIMIT))
    for key in ("lower", "upper", "effort", "velocity"):
        if key in overrides:
            limit.set(key, repr(float(overrides[key])))
    if "damping" in overrides or "friction" in overrides:
        dynamics = joint.find("dynamics")
        if dynamics is None:
            dynamics = ET.SubElement(joint, "dynamics")
        for key in ("damping", "friction"):
            if key in overrides:
                dynamics.set(key, repr(float(overrides[key])))


def _hold(joint: ET.Element, value: float) -> None:
    _set_origin(joint, _origin(joint) @ _motion(joint, value))
    joint.set("type", "fixed")
    for tag in ("axis", "limit", "mimic", "dynamics", "calibration", "safety_controller"):
        for element in joint.findall(tag):
            joint.remove(element)


def reduce_description(description: RobotDescription) -> ReducedRobot:
    """The description's URDF reduced (module docstring).

    Returns:
        The reduced tree and its chains.

    Raises:
        ConfigError: one line: the URDF does not parse, a link is missing, the chains share
        joints not held, a chain joint cannot be taken, a held joint does not exist.
    """
    source = description.source
    path = source.arm_urdf if isinstance(source, CopiesSource) else source.urdf
    where = str(path)
    robot = _parse(read_urdf_text(path), where)
    if isinstance(source, CopiesSource):
        robot, base, tips = _two_copies(source, robot)
    else:
        base, tips = source.base, source.tips
    tree = _Tree(robot, where)
    if base not in tree.links:
        raise ConfigError(f"{where}: no link {base!r} (the base)")
    first = _chain(tree, base, tips[0], "first", where)
    second = _chain(tree, base, tips[1], "second", where)
    movable = {name for name, joint in tree.joints.items() if joint.get("type") in MOVABLE}
    for name in description.held:
        if name not in tree.joints:
            raise ConfigError(f"held.{name}: no such joint in {where}")
    shared = [j for j in first if j in set(second)]
    if unheld := [j for j in shared if j in movable and j not in description.held]:
        raise ConfigError(
            f"{where}: the chains share joints {', '.join(unheld)} (before the arms branch): hold them in held"
        )
    if shared:  # the base moves down to where the arms branch
        base = tree.child(shared[-1])
        first, second = first[len(shared) :], second[len(shared) :]
    chains = {"first": [j for j in first if j in movable], "second": [j for j in second if j in movable]}
    for which, joints in chains.items():
        _check_chain(tree, joints, which, where)
        if held := [j for j in joints if j in description.held]:
            raise ConfigError(f"held.{held[0]}: joint of the {which} chain; a chain joint cannot be held")
    chain_joints = set(chains["first"]) | set(chains["second"])
    for name in description.joints:
        if name not in chain_joints:
            raise ConfigError(f"joints.{name}: not a joint of either chain ({', '.join(sorted(chain_joints))})")
    # gravity in the base's frame, through what lies above it (held where movable)
    above = tree.joints_up_to(base, None) or []
    held = {}
    to_base = np.eye(4)
    for name in above:
        value = description.held.get(name, 0.0) if name in movable else 0.0
        if name in movable:
            held[name] = value
        to_base = to_base @ _origin(tree.joints[name]) @ _motion(tree.joints[name], value)
    gravity = to_base[:3, :3].T @ GRAVITY
    links, joints = tree.subtree(base)
    reduced = ET.Element("robot", name=robot.get("name", description.name))
    for element in robot:
        if element.tag == "link" and element.get("name") in links:
            reduced.append(element)
        elif element.tag == "joint" and element.get("name") in joints:
            name = element.get("name")
            if name in chain_joints:
                _write_chain_joint(element, dict(description.joints.get(name, {})))
            elif name in movable:
                held[name] = description.held.get(name, 0.0)
                _hold(element, held[name])
            reduced.append(element)
        elif element.tag == "material":
            reduced.append(element)
    armature = {j: float(description.joints.get(j, {}).get("armature", 0.0)) for j in sorted(chain_joints)}
    return ReducedRobot(
        urdf=ET.tostring(reduced, encoding="unicode"),
        base=base,
        tips=tips,
        first=tuple(chains["first"]),
        second=tuple(chains["second"]),
        gravity=gravity,
        held=held,
        armature=armature,
        source=path,
    )
