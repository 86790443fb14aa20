"""Whether two described pairs are the same robot: the reduced chain's kinematics and inertias
compared, not its names or files.

The numbers are what the models compute from, read the same way from any URDF that describes
the chain: at two fixed configurations (all joints 0, all 0.3 rad), each chain joint's world
placement and axis (its column of the world-aligned Jacobian), each moving body's spatial
inertia in world axes (the object included), the tips' and the grasp frame's placements, and
gravity; in the description's joint order. Joint, link and file names do not enter: a copy of
the description elsewhere, or the chain renamed, is the same robot; another mass or length is not.

:func:`same_robot` decides, each number within ``RTOL`` of itself (and ``ATOL`` near zero): a
URDF written back with 9 significant digits is the same robot, a link's inertia 1 % off is not.
:func:`robot_fingerprint` is a short hash of the numbers rounded, a label (e.g. for a log line):
equal labels mean the same robot, but a hash of rounded floats cannot decide alone (a number at
a rounding boundary flips the label for a difference of 1e-12).
"""

from __future__ import annotations

import hashlib

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.arm_pair import ArmPair

RTOL, ATOL = 1e-6, 1e-9  # above a 9-digit URDF's rounding, below any real change
DECIMALS = 6  # the label's rounding
CONFIGURATIONS = (0.0, 0.3)  # [rad] every joint at once


def fingerprint_numbers(pair: ArmPair) -> np.ndarray:
    """The numbers compared (module docstring)."""
    model = pair.model
    data = model.createData()
    joints = [model.getJointId(name) for name in pair.joint_names]
    frames = (*pair.tip_frames, pair.grasp_frame)
    parts = [np.asarray(model.gravity.linear)]
    for value in CONFIGURATIONS:
        q = pair.to_pinocchio(np.full(pair.n, value))
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for j, joint in enumerate(joints):
            parts.append(data.oMi[joint].homogeneous.ravel())
            axis = pin.getJointJacobian(model, data, joint, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, pair.v_index[j]]
            parts.append(axis)
            parts.append(data.oMi[joint].act(model.inertias[joint]).matrix().ravel())
        parts += [data.oMf[f].homogeneous.ravel() for f in frames]
    return np.concatenate(parts)


def same_robot(a: ArmPair, b: ArmPair) -> bool:
    """Whether ``a`` and ``b`` are the same robot (module docstring)."""
    x, y = fingerprint_numbers(a), fingerprint_numbers(b)
    return x.shape == y.shape and bool(np.allclose(x, y, rtol=RTOL, atol=ATOL))


def robot_fingerprint(pair: ArmPair) -> str:
    """A 16-digit label of the robot: the hash of its numbers rounded to ``DECIMALS``."""
    rounded = np.round(fingerprint_numbers(pair), DECIMALS) + 0.0  # + 0.0: no -0
    return hashlib.sha256(rounded.tobytes()).hexdigest()[:16]


def urdf_chain_numbers(text: str, joint_names, configurations=CONFIGURATIONS) -> list[np.ndarray]:
    """A URDF's chain as the numbers that make it one robot, per chain joint: its placement from
    the first chain joint, its motion axis (local) and its body's inertia (local; fixed children
    merged), at each configuration of the chain joints (every other joint at its neutral value).
    Relative to the first joint, so that the links above the base (a pedestal, a world frame)
    do not enter; the held object (model/pair_urdf.OBJECT_LINK) is left out, so that the
    description with its object and without compare alike.

    Args:
        text: the URDF.
        joint_names: the chain joints, in the description's order.

    Returns:
        One array per chain joint.

    Raises:
        ValueError: one line: not a URDF Pinocchio builds, or a chain joint missing.
    """
    import xml.etree.ElementTree as ET

    from nao_coop_kinematics.model.pair_urdf import OBJECT_LINK

    try:
        root = ET.fromstring(text)
    except ET.ParseError as error:
        raise ValueError(f"not XML ({error})") from None
    for element in list(root):
        if element.get("name") in (OBJECT_LINK, f"{OBJECT_LINK}_fixed"):
            root.remove(element)
    try:
        model = pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))
    except (RuntimeError, ValueError) as error:
        raise ValueError(f"not a URDF Pinocchio builds ({str(error).splitlines()[0][:120]})") from None
    if missing := [name for name in joint_names if not model.existJointName(name)]:
        raise ValueError(f"it has no joint {missing[0]!r}")
    data = model.createData()
    joints = [model.getJointId(name) for name in joint_names]
    numbers = [[] for _ in joints]
    for value in configurations:
        q = pin.neutral(model)
        for joint in joints:
            q[model.joints[joint].idx_q] = value
        pin.computeJointJacobians(model, data, q)
        first = data.oMi[joints[0]].inverse()
        for k, joint in enumerate(joints):
            axis = pin.getJointJacobian(model, data, joint, pin.ReferenceFrame.LOCAL)[:, model.joints[joint].idx_v]
            placement = (first * data.oMi[joint]).homogeneous.ravel()
            numbers[k] += [placement, axis, model.inertias[joint].toDynamicParameters()]
    return [np.concatenate(parts) for parts in numbers]


def urdf_difference(ours: list[np.ndarray], theirs: list[np.ndarray], joint_names) -> str | None:
    """Where two chains' numbers (:func:`urdf_chain_numbers`) differ: the first joint whose
    placement, axis or inertia is not within ``RTOL``/``ATOL``, in words; None: the same robot."""
    for name, a, b in zip(joint_names, ours, theirs):
        if a.shape != b.shape or not np.allclose(a, b, rtol=RTOL, atol=ATOL):
            return f"joint {name!r}: its placement, axis or body inertia differs"
    return None
