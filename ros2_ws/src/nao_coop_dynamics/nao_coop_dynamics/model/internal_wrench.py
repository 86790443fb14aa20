"""The constraint wrench at the cut, each hand's wrench on the object, and their internal part.

The tree is cut at the left grasp (:mod:`clidm`): frame 10 (left hand) is held to frame 11
(on link 5, where the object rides) by a 6-D constraint whose multipliers lambda solve

    M qdd + h - tau_f - S_A^T tau_A = J_s^T lambda        (the KKT rows of :mod:`direct`).

Since J_s = J_10 - J_11 (world axes at the common origin), lambda = [f; m] is the wrench the
cut applies to the left hand at frame 10's origin, world axes; the left hand's wrench on the
object is its opposite. Once the torques satisfy N^T (Gamma - S_A^T tau_A) = 0, the
residual lies in range(J_s^T) and lambda = (J_s J_s^T)^-1 J_s (Gamma - S_A^T tau_A) exactly.

The object is rigid on link 5 in the tree, so the right hand's wrench is not a multiplier:
it comes from the object's Newton-Euler balance, w_R = w_obj - w_L, with w_obj the wrench
the hands must apply together, I a + v x* I v - I g (Pinocchio's spatial algebra in frame 5).

Convention (all wrenches here): [force; moment], in the object frame, i.e. frame 11's axes
(fixed in the object), moments about its origin (the left grasp point). Both hands'
wrenches at one point, the grasp map is G = [I I], and the standard decomposition splits
w = (w_L, w_R) into the part in range(G^T) (each hand carries half the object's wrench)
and the part in null(G), the internal wrench: left w_int = (w_L - w_R) / 2, right -w_int.
The split does not depend on the common point chosen (both halves shift as wrenches).
A squeeze of s newtons (hands pushing towards each other along the line between the grasp
points) is w_int = [-s u; 0], u the unit vector from the right grasp point (frame 5's
origin) to the left one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.closure.linalg import solve
from nao_coop_kinematics.model.model import GRASP_FRAME, RIGHT_HAND_JOINT, GraspedObject


@dataclass(frozen=True)
class HandWrenches:
    """Object frame, [force; moment] about its origin (see the module's convention)."""

    left: np.ndarray  # the left hand's wrench on the object
    right: np.ndarray  # the right hand's, from the object's balance
    internal: np.ndarray  # the left hand's internal part (the right's is its opposite)
    object: np.ndarray  # what the hands apply together: w_left + w_right


def object_rotation6(model: pin.Model, data: pin.Data) -> np.ndarray:
    """6x6 block diagonal of R^T, R the object frame's rotation (frame 11, placements current)."""
    rotation = data.oMf[model.getFrameId(GRASP_FRAME)].rotation
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = rotation.T
    return out


def multiplier_map(constraint: np.ndarray) -> np.ndarray:
    """(J_s J_s^T)^-1 J_s (6x10): lambda (world axes, [force; moment] on frame 10) from the
    generalized-force residual Gamma - S_A^T tau_A. J_s (6x10) of full row rank."""
    return solve(constraint @ constraint.T, constraint)


def cut_to_left_wrench(
    constraint: np.ndarray, rotation6: np.ndarray, multipliers: np.ndarray | None = None
) -> np.ndarray:
    """P (6x10): the left hand's wrench on the object from the generalized-force residual.

    Args:
        constraint: J_s (6x10, world axes), full row rank.
        rotation6: :func:`object_rotation6`.
        multipliers: :func:`multiplier_map` if already computed.

    Returns:
        P with w_L = P (Gamma - S_A^T tau_A), i.e. -R6 (J_s J_s^T)^-1 J_s.
    """
    return -rotation6 @ (multiplier_map(constraint) if multipliers is None else multipliers)


def object_wrench(
    model: pin.Model, data: pin.Data, grasped: GraspedObject | None, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> np.ndarray:
    """The wrench the hands apply together on the object, object frame, about its origin.

    Args:
        model, data: the grasped model and a workspace (its kinematics is updated to the state,
            frame placements included).
        grasped: the object (inertia in frame 5); None: a massless object (zero).
        q, qd, qdd: the state of all 10 joints.

    Returns:
        I (a - g) + v x* I v of the object, as the RNEA writes a body's net wrench.
    """
    pin.forwardKinematics(model, data, q, qd, qdd)
    pin.updateFramePlacements(model, data)
    if grasped is None:
        return np.zeros(6)
    inertia = grasped.as_pinocchio()
    v, a = data.v[RIGHT_HAND_JOINT], data.a[RIGHT_HAND_JOINT]
    gravity = pin.Motion(data.oMi[RIGHT_HAND_JOINT].rotation.T @ model.gravity.linear, np.zeros(3))
    net = inertia * (a - gravity) + v.cross(inertia * v)
    to_object = model.frames[model.getFrameId(GRASP_FRAME)].placement  # 5T11
    return to_object.actInv(net).vector.copy()


def decompose(left: np.ndarray, net: np.ndarray) -> HandWrenches:
    """Both hands' wrenches and the internal part from the left hand's and the object's (6 each)."""
    right = net - left
    return HandWrenches(left=left, right=right, internal=0.5 * (left - right), object=net)


def squeeze_wrench(model: pin.Model, squeeze: float) -> np.ndarray:
    """The internal wrench of a pure squeeze of ``squeeze`` newtons between the grasp points.

    Args:
        model: a grasped model (frame 11 on link 5).
        squeeze: the force each hand pushes towards the other with, N (negative: pull apart).

    Returns:
        [-squeeze u; 0], u the unit vector from the right grasp point to the left one,
        object frame (constant: both points are fixed in the object).
    """
    placement = model.frames[model.getFrameId(GRASP_FRAME)].placement  # 5T11
    between = placement.rotation.T @ placement.translation  # left minus right point, object frame
    return np.concatenate([-squeeze * between / np.linalg.norm(between), np.zeros(3)])


def internal_wrench_map(
    left_map: np.ndarray, generalized: np.ndarray, net: np.ndarray, actuated: list[int]
) -> tuple[np.ndarray, np.ndarray]:
    """The internal wrench as w_int = offset - map tau_A (the model :mod:`torque_distribution` uses).

    Args:
        left_map: P of :func:`cut_to_left_wrench`, (..., 6, 10).
        generalized: Gamma - tau_f (the tree's torques, passive friction taken out), (..., 10).
        net: :func:`object_wrench`, (..., 6).
        actuated: the actuated joints (k indices).

    Returns:
        (offset (..., 6), map (..., 6, k)): w_int = w_L - w_obj / 2 with w_L = P (Gamma - S_A^T tau_A).
    """
    offset = np.einsum("...ij,...j->...i", left_map, generalized) - 0.5 * net
    return offset, left_map[..., :, actuated]
