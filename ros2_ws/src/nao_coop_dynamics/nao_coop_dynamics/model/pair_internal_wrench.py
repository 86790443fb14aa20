"""The hands' wrenches on the object of any described pair and their internal part
(model/internal_wrench.py for NAO's cut at the left hand).

The tree is cut at the second tip: the grasp frame (rigid with the first tip, where the
object rides) is held to the second tip by the loop's 6D constraint, J_c = J_second - J_grasp
(world axes at the common origin, pair_constraint). Its multiplier solves
Gamma - S_A^T tau_A = J_c^T lambda, and once the torques satisfy N^T (Gamma - S_A^T tau_A) = 0
(the CLIDM, or any distribution of a redundant set) the residual lies in range(J_c^T), so

    lambda = (J_c J_c^T)^-1 J_c (Gamma - S_A^T tau_A)        (J_c of rank 6)

exactly: the wrench the cut applies to the second arm at its tip, world axes; the second hand's
wrench on the object is its opposite. The object is rigid on the first tip's body in the tree,
so the first hand's wrench comes from the object's Newton-Euler balance, w_first = w_obj -
w_second, with w_obj = I (a - g) + v x* I v the wrench the hands must apply together; I is the
object's inertia, the model's on the first tip's joint less the bare arms' (arm_pair.bare).

Convention: [force; moment] in the object frame (``pair.object_frame``: its axes, moments
about its origin). The internal wrench is the second hand's internal part,
w_int = (w_second - w_first) / 2 (the first hand's is its opposite); a squeeze of s newtons
(each hand pushing towards the other along the line between the tips) is a pure force along
that line, -s u with u the unit vector from the first tip to the second (its moment about the
object frame's origin is that of a force through the tips' midpoint). The study's torque
distribution takes it as w_int = offset - map tau_A (distribution/torque_distribution.InternalModel).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.closure.pair_constraint import LWA
from nao_coop_kinematics.model.arm_pair import ArmPair


@dataclass(frozen=True)
class PairWrenches:
    """Each hand's wrench on the object, the internal part and the object's net wrench,
    [force; moment] in the object frame (module docstring)."""

    first: np.ndarray
    second: np.ndarray
    internal: np.ndarray
    object: np.ndarray


def object_inertia(pair: ArmPair, model: pin.Model) -> pin.Inertia:
    """The object's inertia in the first tip's joint frame: ``model``'s less the bare arms'."""
    joint = model.frames[pair.tip_frames[0]].parentJoint
    parameters = model.inertias[joint].toDynamicParameters() - pair.bare.inertias[joint].toDynamicParameters()
    return pin.Inertia.FromDynamicParameters(parameters)


class PairInternalWrench:
    """The hands' wrenches of ``pair`` on ``model`` (its own object, or a case's), any state."""

    def __init__(self, pair: ArmPair, model: pin.Model | None = None):
        self.pair = pair
        self.model = model if model is not None else pair.model
        self.data = self.model.createData()
        self.joint = self.model.frames[pair.tip_frames[0]].parentJoint
        self.inertia = object_inertia(pair, self.model)

    def _kinematics(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> None:
        v, a = np.zeros(self.model.nv), np.zeros(self.model.nv)
        v[self.pair.v_index], a[self.pair.v_index] = qd, qdd
        pin.forwardKinematics(self.model, self.data, self.pair.to_pinocchio(q), v, a)
        pin.computeJointJacobians(self.model, self.data, self.pair.to_pinocchio(q))
        pin.updateFramePlacements(self.model, self.data)

    def affine(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, gamma: np.ndarray, actuated) -> tuple:
        """The internal wrench as w_int = offset - map tau_A at a closed state.

        Args:
            q, qd, qdd: the closed motion's state [rad, rad/s, rad/s^2], description order.
            gamma: the tree's torques Gamma there (PairDynamics.tree_torques) [N m].
            actuated: the k actuated joints (description order).

        Returns:
            (offset (6,), map (6, k)), and the object's net wrench w_obj (6,).
        """
        self._kinematics(q, qd, qdd)
        pair, model, data = self.pair, self.model, self.data
        second = pair.tip_frames[1]
        j_c = (
            pin.getFrameJacobian(model, data, second, LWA)[:, pair.v_index]
            - pin.getFrameJacobian(model, data, pair.grasp_frame, LWA)[:, pair.v_index]
        )
        to_lambda = np.linalg.solve(j_c @ j_c.T, j_c)  # lambda = P (Gamma - S_A^T tau_A)
        # a wrench at the second tip, world axes -> the object frame at its origin
        at_tip = pin.SE3(np.eye(3), data.oMf[second].translation)
        to_object = (data.oMf[pair.object_frame].inverse() * at_tip).toDualActionMatrix()
        net = self.net_wrench()
        second_map = -to_object @ to_lambda  # w_second = second_map (Gamma - S_A^T tau_A)
        offset = second_map @ gamma - 0.5 * net  # w_int = w_second - w_obj / 2
        return offset, second_map[:, list(actuated)], net

    def net_wrench(self) -> np.ndarray:
        """w_obj in the object frame, from the kinematics last computed (I (a - g) + v x* I v)."""
        data, joint = self.data, self.joint
        gravity = data.oMi[joint].actInv(self.model.gravity)  # the joint frame's
        net = self.inertia * (data.a[joint] - gravity) + data.v[joint].cross(self.inertia * data.v[joint])
        placement = self.model.frames[self.pair.object_frame].placement  # in the joint frame
        return placement.actInv(net).vector.copy()

    def wrenches(self, q, qd, qdd, gamma, actuated, tau_actuated) -> PairWrenches:
        """Both hands' wrenches for the actuated torques ``tau_actuated`` (k values)."""
        offset, mapping, net = self.affine(q, qd, qdd, gamma, actuated)
        internal = offset - mapping @ np.asarray(tau_actuated, dtype=float)
        second = internal + 0.5 * net
        return PairWrenches(first=net - second, second=second, internal=internal, object=net)

    def squeeze(self, q: np.ndarray, squeeze: float) -> np.ndarray:
        """The internal wrench of a squeeze of ``squeeze`` newtons at ``q``, object frame: each
        hand pushing towards the other along the line between the tips, so the second hand's
        internal part is [-s u; -s (mid - o) x u] about the object frame's origin o (mid: the
        tips' midpoint), a pure force along that line."""
        pin.framesForwardKinematics(self.model, self.data, self.pair.to_pinocchio(q))
        first, second = (self.data.oMf[f].translation for f in self.pair.tip_frames)
        frame = self.data.oMf[self.pair.object_frame]
        u = frame.rotation.T @ (second - first)
        u /= np.linalg.norm(u)
        mid = frame.rotation.T @ (0.5 * (first + second) - frame.translation)
        return np.concatenate([-squeeze * u, -squeeze * np.cross(mid, u)])
